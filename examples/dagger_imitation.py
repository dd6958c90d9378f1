"""DAgger with the imitation library on the env's flat observation (an example).

    pip install -e ".[imitation]"
    python examples/dagger_imitation.py --timesteps 6000 --trials 30

imitation's ``SimpleDAggerTrainer`` asks an expert *policy* for the label of every
observation it records. The env's expert is not a function of the flat observation (it
reads the simulation: every agent's route and the right of way), so it is given to
imitation as :class:`EnvExpert`: an SB3 policy whose action is the ``info["expert_action"]``
each env of the vector env returned with that same observation (kept by the
:class:`KeepExpertAction` wrapper). Round by round DAgger plays the expert (with
probability beta, falling linearly over ``--rounds``) or its own clone, labels everything
with the expert's action and retrains imitation's BC on all of it; no injected noise is
needed (compare examples/bc_imitation.py): the clone's own mistakes are in the data.

The clone is then played by the benchmark's trial loop through
:func:`gcil.env.sb3_policy` on fresh seeds, beside the untrained policy. Scene
``easy-right`` on the training junction only: the benchmark's test junction stays held
out. Without the extra: one line saying so, exit 2.
"""
from __future__ import annotations

import argparse
import sys
import tempfile
import time

import numpy as np

from bc_imitation import ENV_KW, _imitation, quiet_logger, success_rate, train

ROLLOUT_EPISODES = 4
"""Episodes DAgger plays (at least) in every round."""


def _wrappers():
    """The two adapters (built here: gymnasium and SB3 are imported only once the extra is known)."""
    import gymnasium as gym
    import torch
    from stable_baselines3.common.policies import BasePolicy

    class KeepExpertAction(gym.Wrapper):
        """Keeps ``info["expert_action"]`` of the last reset or step as ``expert_action``."""

        def reset(self, **kw):
            obs, info = self.env.reset(**kw)
            self.expert_action = np.asarray(info["expert_action"], dtype=np.float32)
            return obs, info

        def step(self, action):
            obs, reward, term, trunc, info = self.env.step(action)
            self.expert_action = np.asarray(info["expert_action"], dtype=np.float32)
            return obs, reward, term, trunc, info

    class EnvExpert(BasePolicy):
        """The env's expert as an SB3 policy for imitation: for the observations the
        vector env just returned, each env's kept expert action (the observation itself
        is not read: the expert drives from the simulation's state)."""

        def __init__(self, venv) -> None:
            super().__init__(venv.observation_space, venv.action_space)
            self.venv = venv

        def _predict(self, observation, deterministic: bool = False):
            return torch.as_tensor(np.stack(self.venv.get_attr("expert_action")))

    return KeepExpertAction, EnvExpert


def dagger(timesteps: int, rounds: int, epochs: int, seed: int):
    """The DAgger-trained SB3 policy after ``timesteps`` env steps (seeded by ``seed``)."""
    import gymnasium as gym
    from imitation.algorithms.dagger import LinearBetaSchedule, SimpleDAggerTrainer
    from stable_baselines3.common.vec_env import DummyVecEnv

    import gcil.env as E
    KeepExpertAction, EnvExpert = _wrappers()
    venv = DummyVecEnv([lambda: KeepExpertAction(gym.make(E.ENV_ID, **ENV_KW))])  # libsumo: one env per process
    venv.seed(seed)
    logger = quiet_logger()  # BC keeps the logger it was built with: the same one for both
    trainer = train(None, 0, seed, logger)  # imitation's BC with the BC example's SB3 policy, no data yet
    with tempfile.TemporaryDirectory() as scratch:
        d = SimpleDAggerTrainer(venv=venv, scratch_dir=scratch, expert_policy=EnvExpert(venv),
                                bc_trainer=trainer, rng=np.random.default_rng(seed),
                                beta_schedule=LinearBetaSchedule(rounds),
                                custom_logger=logger)
        d.train(timesteps, rollout_round_min_episodes=ROLLOUT_EPISODES, rollout_round_min_timesteps=1,
                bc_train_kwargs=dict(n_epochs=epochs, progress_bar=False, log_interval=10**9,
                                             log_rollouts_venv=None))  # no evaluation episodes per round
        rounds_played = d.round_num
    venv.close()
    return trainer.policy, rounds_played


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python examples/dagger_imitation.py", description=__doc__.splitlines()[0])
    ap.add_argument("--timesteps", type=int, default=6000, help="env steps DAgger plays in all (default: 6000)")
    ap.add_argument("--rounds", type=int, default=5, help="rounds until only the clone drives (default: 5)")
    ap.add_argument("--epochs", type=int, default=10, help="BC epochs after every round (default: 10)")
    ap.add_argument("--trials", type=int, default=30, help="evaluation trials on fresh seeds (default: 30)")
    ap.add_argument("--seed", type=int, default=0, help="seed of the episodes and the training; evaluation "
                    "starts at 10,000 (default: 0)")
    args = ap.parse_args(argv)
    if min(args.timesteps, args.rounds, args.epochs, args.trials) < 1 or args.seed < 0:
        print("error: --timesteps, --rounds, --epochs and --trials must be at least 1, --seed non-negative",
              file=sys.stderr)
        return 2
    _imitation()
    t0 = time.perf_counter()
    policy, rounds = dagger(args.timesteps, args.rounds, args.epochs, args.seed)
    t1 = time.perf_counter()
    after = success_rate(policy, args.trials, 10_000 + args.seed)
    before = success_rate(train(None, 0, args.seed).policy, args.trials, 10_000 + args.seed)
    print(f"DAgger: {rounds} rounds, {args.timesteps} env steps or more, {t1 - t0:.1f} s; success on easy-right "
          f"(training junction, {args.trials} fresh seeds): {after:.1f} % (untrained: {before:.1f} %)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
