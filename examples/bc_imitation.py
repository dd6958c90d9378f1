"""Behaviour cloning with the imitation library on the env's flat observation (an example).

    pip install -e ".[imitation]"
    python examples/bc_imitation.py --episodes 50 --epochs 20 --trials 30

The expert drives the env (``observation="flat"``; its action comes in
``info["expert_action"]``) with stretches of steering noise added to what is executed,
while the labels stay the expert's (as CIL collects: without them the clone never sees
itself off the path and drove off it in 9 of 10 trials); the transitions become
imitation's ``Transitions``, and ``imitation.algorithms.bc.BC`` trains an SB3 policy
(two layers of 256) on them. The policy is then played
by the benchmark's own trial loop through :func:`gcil.env.sb3_policy` on fresh seeds,
and the success rate is printed with the untrained policy's beside it. Scene
``easy-right`` on the training junction only: the benchmark's test junction stays held
out. Without the extra: one line saying so, exit 2.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

TRAIN_NET = str(Path(__file__).resolve().parent.parent / "networks" / "train" / "train.net.xml")
FEATURES = "conflict"  # a set the shipped checkpoints give flat scales for
ENV_KW = dict(net=TRAIN_NET, scene="easy-right", features=FEATURES, observation="flat")
NOISE_RATE, NOISE_STEER, NOISE_DECAY = 0.05, 0.4, 0.9
"""Per step, the chance a steering push starts; its size (uniform); its decay per step."""


def _imitation():
    try:
        from imitation.algorithms import bc
        from imitation.data.types import Transitions
    except ImportError:
        print('error: this example needs the imitation extra: pip install -e ".[imitation]"', file=sys.stderr)
        sys.exit(2)
    return bc, Transitions


def collect(episodes: int, seed: int):
    """imitation ``Transitions`` of ``episodes`` expert episodes (seeds ``seed``...)."""
    import gymnasium as gym

    import gcil.env as E
    _, Transitions = _imitation()
    env = gym.make(E.ENV_ID, **ENV_KW)
    obs_l, act_l, next_l, done_l = [], [], [], []
    rng = np.random.default_rng(seed)
    for i in range(episodes):
        obs, info = env.reset(seed=seed + i)
        done, push = False, 0.0
        while not done:
            action = np.asarray(info["expert_action"], dtype=np.float32)
            if rng.random() < NOISE_RATE:  # a perturbation stretch starts: the labels stay the expert's
                push = float(rng.uniform(-NOISE_STEER, NOISE_STEER))
            push *= NOISE_DECAY
            nxt, _, term, trunc, info = env.step(np.clip(action + np.float32([push, 0.0]), -1.0, 1.0))
            done = term or trunc
            obs_l.append(obs), act_l.append(action), next_l.append(nxt), done_l.append(done)
            obs = nxt
    env.close()
    return Transitions(obs=np.array(obs_l), acts=np.array(act_l), infos=np.array([{}] * len(obs_l)),
                       next_obs=np.array(next_l), dones=np.array(done_l))


def quiet_logger():
    """An imitation logger writing to a temporary folder (removed at exit), not to stdout."""
    import atexit
    import tempfile

    from imitation.util.logger import configure
    folder = tempfile.TemporaryDirectory(prefix="gcil-imitation-")
    atexit.register(folder.cleanup)
    return configure(folder.name, format_strs=["log"])


def train(transitions, epochs: int, seed: int, logger=None):
    """imitation's BC on the transitions; the trainer (its ``policy`` is an SB3 policy).
    ``logger``: imitation's (default: :func:`quiet_logger`)."""
    import gymnasium as gym
    import torch

    from stable_baselines3.common.policies import ActorCriticPolicy

    import gcil.env as E
    bc, _ = _imitation()
    torch.manual_seed(seed)
    env = gym.make(E.ENV_ID, **ENV_KW)
    policy = ActorCriticPolicy(env.observation_space, env.action_space, lambda _: 1e-3, net_arch=[256, 256])
    trainer = bc.BC(observation_space=env.observation_space, action_space=env.action_space, policy=policy,
                    demonstrations=transitions, rng=np.random.default_rng(seed), batch_size=64, device="cpu",
                    ent_weight=0.0, l2_weight=0.0, custom_logger=logger or quiet_logger())
    env.close()
    if epochs:
        trainer.train(n_epochs=epochs, progress_bar=False, log_interval=10**9)
    return trainer


def success_rate(policy, trials: int, first_seed: int) -> float:
    """Success (%) of an SB3 policy over ``trials`` seeds, played by the benchmark's loop."""
    from gcil.env import sb3_policy
    from sumo_bridge.config import TrialConfig
    from sumo_bridge.episode import run_trial
    from sumo_bridge.junction import Junction
    from sumo_bridge.scenes import get_scene, make_trial
    from sumo_bridge.sim import Simulation, running_libsumo
    junction, cfg = Junction.from_net(TRAIN_NET), TrialConfig()
    play = sb3_policy(policy, FEATURES)
    sim = running_libsumo() or Simulation(TRAIN_NET, cfg)
    wins = sum(run_trial(sim, make_trial(get_scene("easy-right"), junction, first_seed + k, cfg), play,
                         trial_cfg=cfg, record=False).outcome == "success" for k in range(trials))
    return 100.0 * wins / trials


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python examples/bc_imitation.py", description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=50, help="expert episodes (default: 50)")
    ap.add_argument("--epochs", type=int, default=30, help="BC epochs over them (default: 30)")
    ap.add_argument("--trials", type=int, default=30, help="evaluation trials on fresh seeds (default: 30)")
    ap.add_argument("--seed", type=int, default=0, help="first episode seed; evaluation starts at 10,000 (default: 0)")
    args = ap.parse_args(argv)
    if args.episodes < 1 or args.epochs < 1 or args.trials < 1 or args.seed < 0:
        print("error: --episodes, --epochs and --trials must be at least 1, --seed non-negative", file=sys.stderr)
        return 2
    _imitation()
    t0 = time.perf_counter()
    data = collect(args.episodes, args.seed)
    t1 = time.perf_counter()
    trainer = train(data, args.epochs, args.seed)
    t2 = time.perf_counter()
    after = success_rate(trainer.policy, args.trials, 10_000 + args.seed)
    before = success_rate(train(data, 0, args.seed).policy, args.trials, 10_000 + args.seed)
    print(f"{len(data.obs)} expert transitions from {args.episodes} episodes in {t1 - t0:.1f} s; BC {args.epochs} "
          f"epochs in {t2 - t1:.1f} s; success on easy-right (training junction, {args.trials} fresh seeds): "
          f"{after:.1f} % (untrained: {before:.1f} %)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
