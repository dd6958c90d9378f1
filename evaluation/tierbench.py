"""Per-step cost of a traffic tier against the paper's, in one run.

    python -m evaluation.tierbench [--scene hard-forward] [--trials 20] [--policy expert gcil]
                                   [--tier paper reactive] [--net NET] [--approach S_in] [--json]

For each trial seed and policy the scene is played once per tier in the same SUMO process,
the tiers interleaved seed by seed (the machine's noise falls on all of them alike), each
through :func:`~sumo_bridge.episode.run_trial` as the benchmark plays it: the reactive
tier's flows (vehicles inserted as they come), right of way, violators and, on a net with
zebra crossings (``--net networks/zebra/zebra.net.xml``), pedestrians included.
Figures are medians over trials of the loop's wall time per step (observe, act, step,
read agents, judge), with the agents on the net per step and the steps per trial; the
ratio is to the first tier's median. Compare ratios of one run: the machine is noisy.
"""
from __future__ import annotations

import argparse
import json
import statistics
import sys

from sumo_bridge.cli import guarded
from sumo_bridge.errors import ConfigError

from .methods import METHODS, make_policy


class _Counting:
    """A policy that counts the agents it sees (the loop's work grows with them)."""

    def __init__(self, policy) -> None:
        self.policy, self.agents, self.steps = policy, 0, 0

    def reset(self, spec) -> None:
        if hasattr(self.policy, "reset"):
            self.policy.reset(spec)

    def act(self, obs, command):
        self.agents += len(obs.agents)
        self.steps += 1
        return self.policy.act(obs, command)


def measure(scene: str, trials: int, seed: int, policies: list[str], tiers: list[str], approach: str | None,
            net: str | None = None) -> list[dict]:
    from sumo_bridge import TEST_NET
    from sumo_bridge.config import TIERS
    from sumo_bridge.episode import run_trial
    from sumo_bridge.junction import Junction
    from sumo_bridge.scenes import get_scene, make_trial
    from sumo_bridge.sim import Simulation
    preset = get_scene(scene)
    net = str(net or TEST_NET)
    junction = Junction.from_net(net)
    configs = {t: TIERS[t].trial_config(preset.density) for t in tiers}
    built = {p: make_policy(p) for p in policies}
    per: dict[tuple, list] = {}
    with Simulation(net) as sim:
        for k in range(trials):
            for p in policies:
                for t in tiers:
                    cfg = configs[t]
                    spec = make_trial(preset, junction, seed + k, cfg, ego=approach)
                    counting = _Counting(built[p])
                    res = run_trial(sim, spec, counting, trial_cfg=cfg, record=False)
                    if res.steps:
                        per.setdefault((t, p), []).append(
                            (res.loop_wall_s / res.steps * 1e6, counting.agents / max(counting.steps, 1), res.steps,
                             res.outcome))
    rows = []
    for p in policies:
        base = None
        for t in tiers:
            got = per.get((t, p), [])
            if not got:
                continue
            us = statistics.median(g[0] for g in got)
            base = us if base is None else base
            rows.append({"tier": t, "policy": p, "trials": len(got), "us_per_step": round(us, 1),
                         "ratio": round(us / base, 2), "agents_per_step": round(statistics.median(g[1] for g in got), 1),
                         "steps": int(statistics.median(g[2] for g in got)),
                         "success": round(100.0 * sum(g[3] == "success" for g in got) / len(got), 1)})
    return rows


@guarded
def main(argv: list[str] | None = None) -> int:
    from sumo_bridge.config import check_tier
    from sumo_bridge.scenes import get_scene
    ap = argparse.ArgumentParser(prog="python -m evaluation.tierbench", description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default="hard-forward", help="scene preset (default: hard-forward)")
    ap.add_argument("--trials", type=int, default=20, help="trial seeds per tier and policy (default: 20)")
    ap.add_argument("--seed", type=int, default=0, help="first trial seed (default: 0)")
    ap.add_argument("--policy", nargs="+", default=["expert", "gcil"], help="methods to drive (default: expert gcil)")
    ap.add_argument("--tier", nargs="+", default=["paper", "reactive"],
                    help="tiers to compare; ratios are to the first (default: paper reactive)")
    ap.add_argument("--net", default=None, help="a .net.xml with one junction (default: the test junction)")
    ap.add_argument("--approach", default=None, help="the ego's approach edge (default: the arm nearest south)")
    ap.add_argument("--json", action="store_true", help="print one JSON list instead of a table")
    args = ap.parse_args(argv)
    if not 1 <= args.trials <= 10_000:
        raise ConfigError("--trials must be 1-10000")
    if args.seed < 0:
        raise ConfigError("--seed must be a non-negative integer")
    for t in args.tier:
        check_tier(t)
    for p in args.policy:
        if p not in METHODS:
            raise ConfigError(f"unknown --policy {p!r}; known: {', '.join(METHODS)}")
    if get_scene(args.scene).density not in ("easy", "middle", "hard"):
        raise ConfigError(f"--scene {args.scene} is not a test scene (easy, middle or hard); its density has no flow")
    if args.net is not None:
        from sumo_bridge.junction import Junction
        Junction.from_net(args.net)  # a missing or unplayable net: one line
    rows = measure(args.scene, args.trials, args.seed, args.policy, args.tier, args.approach, args.net)
    if args.json:
        print(json.dumps(rows))
        return 0
    head = f"{'tier':10s} {'policy':10s} {'trials':>6s} {'us/step':>9s} {'ratio':>6s} {'agents':>7s} {'steps':>6s} {'SR %':>6s}"
    print(head + "\n" + "-" * len(head))
    for r in rows:
        print(f"{r['tier']:10s} {r['policy']:10s} {r['trials']:6d} {r['us_per_step']:9.1f} {r['ratio']:6.2f} "
              f"{r['agents_per_step']:7.1f} {r['steps']:6d} {r['success']:6.1f}")
    print(f"median over trials of {args.scene}; us/step: loop wall time per step; ratio: to the {args.tier[0]} tier; "
          "agents: on the net per step")
    return 0


if __name__ == "__main__":
    sys.exit(main())
