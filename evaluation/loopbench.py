"""Simulation throughput: bare SUMO stepping against the closed loop, in one run.

    python -m evaluation.loopbench [--scene hard-forward] [--trials 20] [--policy blind gcil] [--json]

For each trial seed the scene is spawned twice in the same SUMO process: once driven
by each policy through :func:`~sumo_bridge.episode.run_trial` (observe, act, bicycle
model, moveToXY, step, read agents, collision check), once stepped bare (the same
vehicles, the ego left to SUMO, nothing read) for the same number of
steps. Resets are timed separately and excluded from both step rates. Figures are
medians over trials; the ratio is loop / bare. The machine is noisy: compare ratios.
"""
from __future__ import annotations

import argparse
import json
import statistics
import sys
import time

from sumo_bridge import shipped_net
from sumo_bridge.cli import guarded
from sumo_bridge.errors import ConfigError

from .methods import METHODS, make_policy


def measure(scene: str = "hard-forward", trials: int = 20, seed: int = 0,
            policies: tuple[str, ...] = ("blind",), backend: str = "libsumo", net: str | None = None) -> dict:
    from sumo_bridge.episode import run_trial, spawn
    from sumo_bridge.junction import Junction
    from sumo_bridge.scenes import get_scene, make_trial
    from sumo_bridge.sim import Simulation

    preset = get_scene(scene)
    net_file = net or shipped_net(preset.net)
    junction = Junction.from_net(net_file)
    built = {name: make_policy(name) for name in policies}
    bare_rates, resets = [], []
    loop_rates: dict[str, list[float]] = {name: [] for name in policies}
    steps_per_trial = []
    with Simulation(net_file, backend=backend) as sim:
        for i in range(trials):
            spec = make_trial(preset, junction, seed + i)
            n_steps = None
            for name, pol in built.items():
                res = run_trial(sim, spec, pol, record=False)
                loop_rates[name].append(res.steps / res.loop_wall_s)
                n_steps = n_steps or res.steps
            t0 = time.perf_counter()
            sim.reset(spec.seed)
            spawn(sim, spec)
            t1 = time.perf_counter()
            for _ in range(n_steps):
                sim.api.simulationStep()
            t2 = time.perf_counter()
            resets.append(t1 - t0)
            bare_rates.append(n_steps / (t2 - t1))
            steps_per_trial.append(n_steps)
    bare = statistics.median(bare_rates)
    loop = {name: statistics.median(r) for name, r in loop_rates.items()}
    return {
        "scene": scene, "net": str(net_file), "backend": backend, "trials": trials, "seed": seed,
        "agents": len(preset.agents), "median_steps_per_trial": statistics.median(steps_per_trial),
        "bare_steps_per_s": round(bare, 1),
        "loop_steps_per_s": {k: round(v, 1) for k, v in loop.items()},
        "ratio_loop_to_bare": {k: round(v / bare, 3) for k, v in loop.items()},
        "reset_ms_median": round(1e3 * statistics.median(resets), 2),
    }


def format_table(r: dict) -> str:
    lines = [f"scene {r['scene']} ({r['agents']} agents), {r['trials']} trials from seed {r['seed']}, "
             f"backend {r['backend']}, median {r['median_steps_per_trial']:.0f} steps per trial",
             f"{'':24s}{'steps/s':>10s}{'ratio':>8s}",
             f"{'bare SUMO stepping':24s}{r['bare_steps_per_s']:>10.0f}{1.0:>8.2f}"]
    for name, v in r["loop_steps_per_s"].items():
        lines.append(f"{'closed loop: ' + name:24s}{v:>10.0f}{r['ratio_loop_to_bare'][name]:>8.2f}")
    lines.append(f"reset (load + spawn): {r['reset_ms_median']:.2f} ms median, excluded above")
    return "\n".join(lines)


@guarded
def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m evaluation.loopbench", description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default="hard-forward", help="scene preset (default: hard-forward)")
    ap.add_argument("--trials", type=int, default=20, help="trial seeds to measure (default: 20)")
    ap.add_argument("--seed", type=int, default=0, help="first trial seed (default: 0)")
    ap.add_argument("--policy", nargs="+", default=["blind", "gcil"],
                    help=f"policies in the loop (default: blind gcil; known: {', '.join(METHODS)})")
    ap.add_argument("--backend", default="libsumo", choices=["libsumo", "traci"])
    ap.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    args = ap.parse_args(argv)
    if args.trials < 1:
        raise ConfigError("--trials must be at least 1")
    r = measure(args.scene, args.trials, args.seed, tuple(args.policy), args.backend)
    print(json.dumps(r) if args.json else format_table(r))
    return 0


if __name__ == "__main__":
    sys.exit(main())
