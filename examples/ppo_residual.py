"""RL fine-tuning of the shipped G-CIL with Stable-Baselines3's PPO: residual actions (an example).

    pip install -e ".[sb3]"
    python examples/ppo_residual.py --timesteps 60000 --trials 50

PPO from scratch learns nothing useful in a user's first budget (an ego that has never
reached the goal gets no success reward to learn from). Here it starts where the shipped
G-CIL is: the executed action is ``clip(gcil + RESIDUAL_SCALE * residual)``, where
``residual`` is PPO's action and G-CIL's own action is computed from the bridge
observation inside the env (:class:`ResidualOnPolicy`). PPO's actor sees the flat
observation (``observation="flat"``) with G-CIL's action appended, and its last layer
starts at zero, so the deterministic policy before any update *is* G-CIL, trial for
trial.

The scene is a reactive-tier one (the junction's right of way played between agents and
the ego, violators, flows: ``sumo_bridge.config.TIERS["reactive"]``) on the training
junction, where the shipped G-CIL often waits for agents that wait for it and times
out. Reward: the env's (:class:`gcil.env.RewardConfig`): +0.1 per metre gained along the
path, -0.1 per second, +10 on success, -10 on a collision, -5 off the route, nothing on a
timeout.

The policy kept is the best of the evaluations on *validation* seeds (every
``--eval-every`` steps, the start included), so the result cannot end below where it
started on them; success before and after is then measured on fresh test seeds, with
the wall time and the env steps per second of the training (``--workers`` processes,
one SUMO each). The benchmark's test junction stays held out. Without SB3: one line
saying so, exit 2.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

TRAIN_NET = str(Path(__file__).resolve().parent.parent / "networks" / "train" / "train.net.xml")
SCENE = "middle-forward"
RESIDUAL_SCALE = 0.5
"""How far (in action units) PPO's residual, in [-1, 1], may move G-CIL's action."""
VALID_SEEDS, TEST_SEEDS = 5_000, 10_000
"""First validation and first test seed (training episodes draw their seeds from --seed)."""


def _sb3():
    try:
        import stable_baselines3
    except ImportError:
        print('error: this example needs the sb3 extra: pip install -e ".[sb3]"', file=sys.stderr)
        sys.exit(2)
    return stable_baselines3


def trial_config():
    """The reactive tier's traffic at the scene's density (``sumo_bridge.config.TIERS``)."""
    from sumo_bridge.config import TIERS
    return TIERS["reactive"].trial_config(SCENE.split("-")[0])


def base_policy():
    """The shipped G-CIL (conflict features) as a benchmark policy."""
    from gcil.policy import LearnedPolicy
    from gcil.shipped import shipped_checkpoint
    return LearnedPolicy.from_checkpoint(shipped_checkpoint("gcil"))


def residual_action(base, residual) -> np.ndarray:
    """What is executed: ``clip(base + RESIDUAL_SCALE * residual, -1, 1)`` (float64: a zero
    residual executes the base policy's action bit for bit)."""
    return np.clip(np.asarray(base, dtype=float) + RESIDUAL_SCALE * np.asarray(residual, dtype=float), -1.0, 1.0)


def make_env():
    """The residual env: PPO's action moves the shipped G-CIL's (see the module doc)."""
    import gymnasium as gym
    from gymnasium import spaces

    import gcil.env as E
    cfg = trial_config()

    class ResidualOnPolicy(gym.Wrapper):
        """Executes :func:`residual_action` of the base policy's action and PPO's; the
        observation is the env's flat one followed by the base policy's action."""

        def __init__(self, env, base) -> None:
            super().__init__(env)
            self.base = base
            low = np.concatenate([env.observation_space.low, [-1.0, -1.0]]).astype(np.float32)
            high = np.concatenate([env.observation_space.high, [1.0, 1.0]]).astype(np.float32)
            self.observation_space = spaces.Box(low, high, dtype=np.float32)
            self._base = np.zeros(2)

        def _with_base(self, obs):
            u = self.env.unwrapped
            if u.observation is not None:  # None after the last step
                self._base = np.clip(np.asarray(u.base_act(), dtype=float), -1.0, 1.0)
            return np.concatenate([obs, self._base.astype(np.float32)])

        def reset(self, **kw):
            obs, info = self.env.reset(**kw)
            return self._with_base(obs), info

        def step(self, action):
            obs, reward, term, trunc, info = self.env.step(residual_action(self._base, action))
            return self._with_base(obs), reward, term, trunc, info

    env = gym.make(E.ENV_ID, net=TRAIN_NET, scene=SCENE, features="conflict", observation="flat", expert=False,
                   agent_mode=cfg.agent_mode, violators=cfg.violators, flow_vph=cfg.flow_vph, timeout_s=cfg.timeout_s)
    base = base_policy()
    u = env.unwrapped
    u.base_act = lambda: base.act(u.observation, u.spec_trial.command)
    return ResidualOnPolicy(env, base)


class ResidualPolicy:
    """G-CIL plus a PPO model's deterministic residual, as a benchmark policy
    (``act(observation, command)``): what the env executes, from the bridge observation."""

    name = "gcil+ppo-residual"

    def __init__(self, model, base=None) -> None:
        from gcil.env import feature_scales
        self.model, self.base = model, base or base_policy()
        self.scales = feature_scales("conflict")

    def act(self, obs, command: str) -> tuple[float, float]:
        from gcil.env import flatten_observation, observation_dict
        base = np.clip(np.asarray(self.base.act(obs, command), dtype=float), -1.0, 1.0)
        flat = flatten_observation(observation_dict(obs, "conflict", "n-close", 10), *self.scales)
        residual, _ = self.model.predict(np.concatenate([flat, base.astype(np.float32)]), deterministic=True)
        steer, throttle = residual_action(base, residual)
        return float(steer), float(throttle)


def success_rate(policy, first_seed: int, trials: int) -> float:
    """Success (%) of a benchmark policy over ``trials`` seeds from ``first_seed``, played by
    the benchmark's own trial loop in this process."""
    from sumo_bridge.episode import run_trial
    from sumo_bridge.junction import Junction
    from sumo_bridge.scenes import get_scene, make_trial
    from sumo_bridge.sim import Simulation, running_libsumo
    junction, cfg = Junction.from_net(TRAIN_NET), trial_config()
    sim = running_libsumo() or Simulation(TRAIN_NET, cfg)
    wins = sum(run_trial(sim, make_trial(get_scene(SCENE), junction, first_seed + k, cfg), policy,
                         trial_cfg=cfg, record=False).outcome == "success" for k in range(trials))
    return 100.0 * wins / trials


def fine_tune(timesteps: int, workers: int, eval_every: int, valid_trials: int, seed: int, log=print):
    """PPO on the residual env; returns (best model, its validation success, the start's,
    env steps per second of the training, the evaluations as (steps, success))."""
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import SubprocVecEnv

    torch.set_num_threads(1)  # a tiny MLP: more threads only contend with the env processes
    venv = make_vec_env(make_env, n_envs=workers, seed=seed, vec_env_cls=SubprocVecEnv)  # one SUMO per process
    model = PPO("MlpPolicy", venv, learning_rate=1e-4, n_steps=1024, batch_size=256, n_epochs=5, gamma=0.99,
                policy_kwargs=dict(net_arch=[64, 64], log_std_init=-1.0), seed=seed, device="cpu", verbose=0)
    with torch.no_grad():  # the actor's mean starts at zero: the start is G-CIL itself
        model.policy.action_net.weight.zero_()
        model.policy.action_net.bias.zero_()
    policy = ResidualPolicy(model)
    history = [(0, success_rate(policy, VALID_SEEDS, valid_trials))]
    best = (history[0][1], {k: v.clone() for k, v in model.policy.state_dict().items()})
    log(f"  step 0: validation {history[0][1]:.1f} % (the shipped G-CIL)")
    train_s = [0.0, 0.0]  # collecting rollouts (validation included), validating

    class Every(BaseCallback):
        def _on_rollout_start(self) -> None:
            self._t = time.perf_counter()

        def _on_rollout_end(self) -> None:
            train_s[0] += time.perf_counter() - self._t

        def _on_step(self) -> bool:
            if self.num_timesteps // eval_every > (self.num_timesteps - venv.num_envs) // eval_every:
                t = time.perf_counter()
                ok = success_rate(policy, VALID_SEEDS, valid_trials)
                train_s[1] += time.perf_counter() - t
                history.append((self.num_timesteps, ok))
                log(f"  step {self.num_timesteps}: validation {ok:.1f} %")
                nonlocal best
                if ok > best[0]:
                    best = (ok, {k: v.clone() for k, v in model.policy.state_dict().items()})
            return True

    model.learn(total_timesteps=timesteps, callback=Every())
    venv.close()
    model.policy.load_state_dict(best[1])
    return model, best[0], history[0][1], model.num_timesteps / max(train_s[0] - train_s[1], 1e-9), history


def make():
    """A benchmark factory: ``PPO_RESIDUAL=model.zip python -m evaluation.benchmark --method
    examples/ppo_residual.py:make ...`` plays G-CIL with the saved residual (``--save``).
    Loading the .zip unpickles it: this is the user's code, named on the command line."""
    import os

    from stable_baselines3 import PPO
    path = os.environ.get("PPO_RESIDUAL")
    if not path or not Path(path).is_file():
        raise FileNotFoundError(f"set PPO_RESIDUAL to a model saved with --save (got {path!r})")
    return ResidualPolicy(PPO.load(path, device="cpu"))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python examples/ppo_residual.py", description=__doc__.splitlines()[0])
    ap.add_argument("--timesteps", type=int, default=60_000, help="PPO env steps (default: 60000)")
    ap.add_argument("--workers", type=int, default=2, help="env processes (default: 2)")
    ap.add_argument("--eval-every", type=int, default=10_000, help="validation every N steps (default: 10000)")
    ap.add_argument("--valid-trials", type=int, default=30, help="validation seeds (default: 30)")
    ap.add_argument("--trials", type=int, default=50, help="test seeds, before and after (default: 50)")
    ap.add_argument("--seed", type=int, default=0, help="PPO's and the training episodes' seed (default: 0)")
    ap.add_argument("--save", default=None, help="write the kept model here (an SB3 .zip) for make()")
    args = ap.parse_args(argv)
    if min(args.timesteps, args.workers, args.eval_every, args.valid_trials, args.trials) < 1 or args.seed < 0:
        print("error: --timesteps, --workers, --eval-every, --valid-trials and --trials must be at least 1, "
              "--seed non-negative", file=sys.stderr)
        return 2
    _sb3()
    t0 = time.perf_counter()
    model, best, start, sps, _ = fine_tune(args.timesteps, args.workers, args.eval_every, args.valid_trials,
                                           args.seed)
    t1 = time.perf_counter()
    if args.save:
        model.save(args.save)
    before = success_rate(base_policy(), TEST_SEEDS, args.trials)
    after = success_rate(ResidualPolicy(model), TEST_SEEDS, args.trials)
    print(f"PPO residual on G-CIL, {SCENE} of the reactive tier (training junction): {args.timesteps} steps with "
          f"{args.workers} workers in {t1 - t0:.1f} s ({sps:.0f} env steps/s while collecting); validation "
          f"{start:.1f} -> {best:.1f} %; success on {args.trials} test seeds: {before:.1f} % before, "
          f"{after:.1f} % after")
    return 0


if __name__ == "__main__":
    sys.exit(main())
