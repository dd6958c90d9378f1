"""Run policies over scenes and seeds and tabulate outcomes per scene.

    python -m evaluation.survey --policy blind --scenes hard-forward hard-left --seeds 70 [--csv OUT]

A quick look at a rule-based policy (the full protocol with intervals, parallel workers
and resumable reports is ``evaluation/benchmark.py``). Trial seeds are ``seed + i``;
the same seeds for every policy, so all policies meet the same traffic.
"""
from __future__ import annotations

import argparse
import csv
import math
import sys

from sumo_bridge import shipped_net
from sumo_bridge.cli import guarded
from sumo_bridge.errors import GcilError
from sumo_bridge.metrics import summarise_group
from sumo_bridge.scenes import SCENES, TEST_SCENES, TRAIN_SCENES, get_scene

from .methods import METHODS, check_methods, make_policy

FIELDS = ("policy", "scene", "seed", "outcome", "steps", "nav_time_s", "collision_with",
          "collision_vclass", "collision_kind", "sumo_collision_step")


def survey(policies, scenes, seeds: int, first_seed: int = 0, progress: bool = True, agent_mode: str = "follow"):
    """Yield one row dict per trial."""
    from tqdm import tqdm

    from sumo_bridge.config import TrialConfig
    from sumo_bridge.episode import run_trial
    from sumo_bridge.junction import Junction
    from sumo_bridge.scenes import make_trial
    from sumo_bridge.sim import Simulation

    built = {name: make_policy(name) for name in policies}
    presets = [get_scene(s) for s in scenes]
    bar = tqdm(total=len(built) * len(presets) * seeds, disable=not progress, unit="trial")
    cfg = TrialConfig(agent_mode=agent_mode)
    sim = Simulation(shipped_net(presets[0].net), cfg)
    try:
        for preset in presets:
            junction = Junction.from_net(shipped_net(preset.net))
            for i in range(seeds):
                spec = make_trial(preset, junction, first_seed + i, cfg)
                for name, pol in built.items():
                    r = run_trial(sim, spec, pol, trial_cfg=cfg, record=False)
                    bar.update()
                    yield {"policy": name, "scene": preset.name, "seed": spec.seed, "outcome": r.outcome,
                           "steps": r.steps, "nav_time_s": r.nav_time_s, "collision_with": r.collision_with,
                           "collision_vclass": r.collision_vclass, "collision_kind": r.collision_kind,
                           "sumo_collision_step": r.sumo_collision_step}
    finally:
        sim.close()
        bar.close()


def summarise(rows: list[dict]) -> list[dict]:
    """Per (policy, scene): trials, success with its 95 % Wilson interval, collision,
    timeout and off-route rates (%) and the mean navigation time of successes
    (:func:`sumo_bridge.metrics.summarise_group`, as the benchmark's summary)."""
    groups: dict[tuple, list[dict]] = {}
    for r in rows:
        groups.setdefault((r["policy"], r["scene"]), []).append(r)
    out = []
    for (policy, scene), rs in groups.items():
        m = summarise_group([r["outcome"] for r in rs],
                            [r["nav_time_s"] if r["nav_time_s"] is not None else math.nan for r in rs])
        out.append({"policy": policy, "scene": scene, "n": m["n"], "success_pct": m["success_rate"],
                    "success_lo": m["success_lo"], "success_hi": m["success_hi"],
                    "collision_pct": m["collision_rate"], "timeout_pct": m["timeout_rate"],
                    "off_route_pct": m["off_route_rate"],
                    "nav_time_mean_s": m["nav_time_mean_s"] if not math.isnan(m["nav_time_mean_s"]) else None})
    return out


def format_summary(summary: list[dict]) -> str:
    lines = [f"{'policy':8s} {'scene':15s} {'n':>4s} {'SR %':>6s} {'95 % CI':>13s} {'CR %':>6s} {'TO %':>6s} "
             f"{'OR %':>6s} {'nav s':>6s}"]
    for s in summary:
        nav = f"{s['nav_time_mean_s']:.2f}" if s["nav_time_mean_s"] is not None else "-"
        ci = f"[{s['success_lo']:.1f}-{s['success_hi']:.1f}]"
        lines.append(f"{s['policy']:8s} {s['scene']:15s} {s['n']:>4d} {s['success_pct']:>6.1f} {ci:>13s} "
                     f"{s['collision_pct']:>6.1f} {s['timeout_pct']:>6.1f} {s['off_route_pct']:>6.1f} {nav:>6s}")
    return "\n".join(lines)


def _write_csv(path: str, header: str, fieldnames, rows) -> None:
    try:
        with open(path, "w", newline="") as fh:
            fh.write(header)
            w = csv.DictWriter(fh, fieldnames=list(fieldnames))
            w.writeheader()
            for row in rows:
                w.writerow(row)
                fh.flush()  # a row per finished trial: an interrupted survey keeps its rows
    except OSError as exc:
        raise GcilError(f"cannot write {path}: {exc.strerror or exc}") from None


@guarded
def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m evaluation.survey", description=__doc__.splitlines()[0])
    ap.add_argument("--policy", nargs="+", default=["blind"], help=f"known: {', '.join(METHODS)}")
    ap.add_argument("--scenes", nargs="+", default=list(TEST_SCENES + TRAIN_SCENES),
                    help=f"scene presets (default: all 12; known: {', '.join(SCENES)})")
    ap.add_argument("--seeds", type=int, default=70, help="trials per scene (default: 70)")
    ap.add_argument("--seed", type=int, default=0, help="first trial seed (default: 0)")
    ap.add_argument("--csv", help="write one row per trial to this CSV file")
    ap.add_argument("--summary-csv", help="write the per-scene summary to this CSV file")
    ap.add_argument("--agent-mode", default="follow", help="follow (default) or paper: how agents treat the ego")
    args = ap.parse_args(argv)
    from sumo_bridge.config import check_agent_mode
    check_agent_mode(args.agent_mode)
    if args.seeds < 1:
        raise GcilError("--seeds must be at least 1")
    check_methods(args.policy)
    for s in args.scenes:
        get_scene(s)
    header = f"# made by: python -m evaluation.survey {' '.join(argv or sys.argv[1:])}\n"
    rows: list[dict] = []

    def trials():
        for row in survey(args.policy, args.scenes, args.seeds, args.seed, agent_mode=args.agent_mode):
            rows.append(row)
            yield row
    if args.csv:
        _write_csv(args.csv, header, FIELDS, trials())
    else:
        for _ in trials():
            pass
    summary = summarise(rows)
    print(format_summary(summary))
    if args.summary_csv:
        _write_csv(args.summary_csv, header, summary[0], summary)
    return 0


if __name__ == "__main__":
    sys.exit(main())
