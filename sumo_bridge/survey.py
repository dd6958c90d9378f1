"""Run policies over scenes and seeds and tabulate outcomes per scene.

    python -m sumo_bridge.survey --policy blind --scenes hard-forward hard-left --seeds 70 [--csv OUT]

A quick look at a rule-based policy (the full protocol with intervals, parallel workers
and resumable reports is ``evaluation/benchmark.py``). Trial seeds are ``seed + i``;
the same seeds for every policy, so all policies meet the same traffic.
"""
from __future__ import annotations

import argparse
import csv
import sys
from collections import Counter

from . import shipped_net
from .errors import GcilError
from .policies import POLICIES, make_policy
from .scenes import SCENES, TEST_SCENES, TRAIN_SCENES, get_scene

FIELDS = ("policy", "scene", "seed", "outcome", "steps", "nav_time_s", "collision_with",
          "collision_vclass", "collision_kind", "sumo_collision_step")


def survey(policies, scenes, seeds: int, first_seed: int = 0, progress: bool = True):
    """Yield one row dict per trial."""
    from tqdm import tqdm

    from .episode import run_trial
    from .junction import Junction
    from .scenes import make_trial
    from .sim import Simulation

    built = {name: make_policy(name) for name in policies}
    presets = [get_scene(s) for s in scenes]
    bar = tqdm(total=len(built) * len(presets) * seeds, disable=not progress, unit="trial")
    sim = Simulation(shipped_net(presets[0].net))
    try:
        for preset in presets:
            junction = Junction.from_net(shipped_net(preset.net))
            for i in range(seeds):
                spec = make_trial(preset, junction, first_seed + i)
                for name, pol in built.items():
                    r = run_trial(sim, spec, pol, record=False)
                    bar.update()
                    yield {"policy": name, "scene": preset.name, "seed": spec.seed, "outcome": r.outcome,
                           "steps": r.steps, "nav_time_s": r.nav_time_s, "collision_with": r.collision_with,
                           "collision_vclass": r.collision_vclass, "collision_kind": r.collision_kind,
                           "sumo_collision_step": r.sumo_collision_step}
    finally:
        sim.close()
        bar.close()


def summarise(rows) -> list[dict]:
    groups: dict[tuple, list[dict]] = {}
    for r in rows:
        groups.setdefault((r["policy"], r["scene"]), []).append(r)
    out = []
    for (policy, scene), rs in groups.items():
        c = Counter(r["outcome"] for r in rs)
        nav = [r["nav_time_s"] for r in rs if r["outcome"] == "success"]
        n = len(rs)
        out.append({"policy": policy, "scene": scene, "n": n,
                    "success_pct": 100.0 * c["success"] / n, "collision_pct": 100.0 * c["collision"] / n,
                    "timeout_pct": 100.0 * c["timeout"] / n, "off_route_pct": 100.0 * c["off_route"] / n,
                    "nav_time_mean_s": sum(nav) / len(nav) if nav else None})
    return out


def format_summary(summary: list[dict]) -> str:
    lines = [f"{'policy':8s} {'scene':15s} {'n':>4s} {'SR %':>6s} {'CR %':>6s} {'TO %':>6s} {'OR %':>6s} {'nav s':>6s}"]
    for s in summary:
        nav = f"{s['nav_time_mean_s']:.2f}" if s["nav_time_mean_s"] is not None else "-"
        lines.append(f"{s['policy']:8s} {s['scene']:15s} {s['n']:>4d} {s['success_pct']:>6.1f} "
                     f"{s['collision_pct']:>6.1f} {s['timeout_pct']:>6.1f} {s['off_route_pct']:>6.1f} {nav:>6s}")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m sumo_bridge.survey", description=__doc__.splitlines()[0])
    ap.add_argument("--policy", nargs="+", default=["blind"], help=f"known: {', '.join(sorted(POLICIES))}")
    ap.add_argument("--scenes", nargs="+", default=list(TEST_SCENES + TRAIN_SCENES),
                    help=f"scene presets (default: all 12; known: {', '.join(SCENES)})")
    ap.add_argument("--seeds", type=int, default=70, help="trials per scene (default: 70)")
    ap.add_argument("--seed", type=int, default=0, help="first trial seed (default: 0)")
    ap.add_argument("--csv", help="write one row per trial to this CSV file")
    ap.add_argument("--summary-csv", help="write the per-scene summary to this CSV file")
    args = ap.parse_args(argv)
    try:
        if args.seeds < 1:
            raise GcilError("--seeds must be at least 1")
        for name in args.policy:
            if name not in POLICIES:
                raise GcilError(f"unknown policy {name!r}; known: {', '.join(sorted(POLICIES))}")
        for s in args.scenes:
            get_scene(s)
        rows = []
        writer = None
        fh = open(args.csv, "w", newline="") if args.csv else None
        try:
            for row in survey(args.policy, args.scenes, args.seeds, args.seed):
                rows.append(row)
                if fh:
                    if writer is None:
                        writer = csv.DictWriter(fh, fieldnames=FIELDS)
                        fh.write(f"# made by: python -m sumo_bridge.survey {' '.join(argv or sys.argv[1:])}\n")
                        writer.writeheader()
                    writer.writerow(row)
                    fh.flush()
        finally:
            if fh:
                fh.close()
    except (GcilError, OSError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    summary = summarise(rows)
    print(format_summary(summary))
    if args.summary_csv:
        with open(args.summary_csv, "w", newline="") as fh:
            fh.write(f"# made by: python -m sumo_bridge.survey {' '.join(argv or sys.argv[1:])}\n")
            w = csv.DictWriter(fh, fieldnames=list(summary[0]))
            w.writeheader()
            w.writerows(summary)
    return 0


if __name__ == "__main__":
    sys.exit(main())
