"""Gymnasium env step rate against the benchmark's loop, same policy, same trials, one run.

    python -m evaluation.envbench [--scene hard-left] [--trials 10] [--policy gcil] [--json]

For each trial seed the scene is played three times in this process's one SUMO: by
:func:`~sumo_bridge.episode.run_trial` with the policy, then through
:class:`gcil.env.JunctionEnv` with the same policy acting on ``env.unwrapped.observation``,
once without and once with the expert's action in ``info``. Every env step builds the
``Dict`` observation (features, padding, the graph's adjacency), which the loop does not.
Resets are excluded; each trial is played ``--repeat`` times per variant, interleaved,
and its fastest play counts (the work is deterministic, the machine's noise is not);
rates are medians over trials of steps / wall time, ratios are env / loop. The three plays take the same steps (deterministic trials), which is checked.
highway-env's intersection is timed beside them when it is installed (random actions,
its default config), also per simulated second, since its step is a longer decision.
"""
from __future__ import annotations

import argparse
import json
import statistics
import sys
import time

from sumo_bridge.cli import guarded
from sumo_bridge.errors import ConfigError

from .methods import METHODS, make_policy


def _env_rate(env, seed: int, policy, command: str) -> tuple[float, int]:
    env.reset(seed=seed)
    u = env.unwrapped
    steps, t0 = 0, time.perf_counter()
    while True:
        _, _, term, trunc, _ = env.step(policy.act(u.observation, command))
        steps += 1
        if term or trunc:
            return steps / (time.perf_counter() - t0), steps


def _highway_rate(steps: int = 300) -> tuple[float, float, str] | None:
    """(steps/s, simulated seconds per step, env id) of highway-env's newest intersection,
    random actions."""
    try:
        import gymnasium as gym
        import highway_env  # noqa: F401
    except ImportError:
        return None
    newest = max((k for k in gym.registry if k.startswith("intersection-v")), key=lambda k: int(k.rsplit("v", 1)[1]))
    env = gym.make(newest)
    env.reset(seed=0)
    per_step_s = 1.0 / float(env.unwrapped.config["policy_frequency"])
    t0, n = time.perf_counter(), 0
    for _ in range(steps):
        _, _, term, trunc, _ = env.step(env.action_space.sample())
        n += 1
        if term or trunc:
            env.reset()
    env.close()
    return n / (time.perf_counter() - t0), per_step_s, newest


def measure(scene: str = "hard-left", trials: int = 10, seed: int = 0, policy: str = "gcil", repeat: int = 3) -> dict:
    from gcil.env import JunctionEnv
    from sumo_bridge.episode import run_trial
    from sumo_bridge.scenes import trial_seed

    density, _, command = scene.partition("-")
    plain = JunctionEnv(density=density, command=command, expert=False)
    labelled = JunctionEnv(density=density, command=command, expert=True)
    pol = make_policy(policy)
    loop, env_rates, env_expert = [], [], []
    for i in range(trials):
        s = trial_seed(seed, density, command, i)
        best = [0.0, 0.0, 0.0]
        for _ in range(repeat):  # the three plays interleaved, best of `repeat` each
            plain.reset(seed=s)
            res = run_trial(plain._sim, plain.spec_trial, pol, trial_cfg=plain.trial_cfg, record=False)
            r1, n1 = _env_rate(plain, s, pol, command)
            r2, n2 = _env_rate(labelled, s, pol, command)
            if not res.steps == n1 == n2:
                raise ConfigError(f"trial seed {s}: the loop took {res.steps} steps, the env {n1} and {n2}")
            best = [max(best[0], res.steps / res.loop_wall_s), max(best[1], r1), max(best[2], r2)]
        loop.append(best[0])
        env_rates.append(best[1])
        env_expert.append(best[2])
    plain.close()
    labelled.close()
    lo, pe, le = (statistics.median(x) for x in (loop, env_rates, env_expert))
    hw = _highway_rate()
    return {"scene": scene, "trials": trials, "seed": seed, "policy": policy, "repeat": repeat,
            "loop_steps_per_s": round(lo, 1), "env_steps_per_s": round(pe, 1),
            "env_with_expert_steps_per_s": round(le, 1), "ratio_env_to_loop": round(pe / lo, 3),
            "ratio_env_with_expert_to_loop": round(le / lo, 3),
            "step_s": plain.trial_cfg.step_length_s,
            "highway_env_intersection_steps_per_s": None if hw is None else round(hw[0], 1),
            "highway_env_intersection_step_s": None if hw is None else hw[1],
            "highway_env_id": None if hw is None else hw[2]}


def format_table(r: dict) -> str:
    lines = [f"scene {r['scene']}, {r['trials']} trials (benchmark seeds of run seed {r['seed']}), "
             f"policy {r['policy']}, best of {r['repeat']} interleaved plays each",
             f"{'':40s}{'steps/s':>10s}{'ratio':>8s}",
             f"{'run_trial (the benchmark loop)':40s}{r['loop_steps_per_s']:>10.0f}{1.0:>8.2f}",
             f"{'env.step, no expert in info':40s}{r['env_steps_per_s']:>10.0f}{r['ratio_env_to_loop']:>8.2f}",
             f"{'env.step, expert action in info':40s}{r['env_with_expert_steps_per_s']:>10.0f}"
             f"{r['ratio_env_with_expert_to_loop']:>8.2f}"]
    hw = r["highway_env_intersection_steps_per_s"]
    lines.append(f"one env step is {r['step_s']} s of driving: {r['env_steps_per_s'] * r['step_s']:.0f} "
                 "simulated s per s without the expert")
    if hw:
        hs = r["highway_env_intersection_step_s"]
        lines.append(f"highway-env {r['highway_env_id']} (default config, one step = {hs:g} s of driving): "
                     f"{hw:.0f} steps/s, {hw * hs:.0f} simulated s per s")
    else:
        lines.append("highway-env intersection: not installed (pip install highway-env to compare)")
    return "\n".join(lines)


@guarded
def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m evaluation.envbench", description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default="hard-left", help="a test scene, density-command (default: hard-left)")
    ap.add_argument("--trials", type=int, default=10, help="trials (default: 10)")
    ap.add_argument("--seed", type=int, default=0, help="run seed of the benchmark trial seeds (default: 0)")
    ap.add_argument("--policy", default="gcil", help=f"policy (default: gcil; known: {', '.join(METHODS)})")
    ap.add_argument("--repeat", type=int, default=3, help="plays of each trial per variant, interleaved; "
                    "the fastest counts (default: 3)")
    ap.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    args = ap.parse_args(argv)
    if args.trials < 1 or args.repeat < 1 or args.seed < 0:
        raise ConfigError("--trials and --repeat must be at least 1, --seed non-negative")
    r = measure(args.scene, args.trials, args.seed, args.policy, args.repeat)
    print(json.dumps(r) if args.json else format_table(r))
    return 0


if __name__ == "__main__":
    sys.exit(main())
