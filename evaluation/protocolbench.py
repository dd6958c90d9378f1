"""The full protocol's wall time beside bare SUMO stepping the same trials, in one run.

    python -m evaluation.protocolbench [--workers 2] [--out DIR] [--json]

Runs the benchmark's full protocol (``--density all`` with the five methods of the
reference results, then
``--ablation``) into DIR (a fresh temporary folder by default), then plays every trial
again bare on the same number of worker processes: the same net, seed and vehicles
(reset + spawn), stepped by SUMO for the trial's own number of steps with the ego left
to SUMO and nothing read. Prints both wall times and their ratio; the bare time is also
given without the resets (load + spawn). The machine is noisy: compare ratios.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

from sumo_bridge.cli import add_parallel_options, guarded
from sumo_bridge.errors import ConfigError

REPO = Path(__file__).resolve().parent.parent
PROTOCOL_METHODS = ("gcil", "nn-cil", "set-cil", "expert", "blind")
"""The reference protocol's methods (results/benchmark): 3,150 trials with the ablation's 140."""


def _bare_trial(args) -> tuple[float, float]:
    """(reset + spawn s, stepping s) of one trial played bare in this worker's SUMO."""
    net, junction_id, agent_mode, scene, seed, steps = args
    from evaluation import runner
    from sumo_bridge.episode import spawn
    spec, cfg = runner.benchmark_trial(net, junction_id, agent_mode, scene, seed)
    sim = runner._sim(net, cfg)
    t0 = time.perf_counter()
    sim.reset(seed, net)
    spawn(sim, spec, cfg=cfg)
    t1 = time.perf_counter()
    step = sim.api.simulationStep
    for _ in range(steps):
        step()
    return t1 - t0, time.perf_counter() - t1


def _bare(folders: list[Path], workers: int) -> dict:
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor

    from evaluation.runner import _init_worker, net_path, trial_config_of
    from evaluation.report import open_run
    jobs = []
    for d in folders:
        run = open_run(d)
        config = run.config
        net = net_path(config["net"])
        jobs += [(net, config["junction"], trial_config_of(config, r["density"]), r["scene"], int(r["seed"]),
                  int(r["steps"]))
                 for r in run.trials if r["outcome"] != "error"]
    t0 = time.perf_counter()
    with ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("spawn"), initializer=_init_worker) as ex:
        parts = list(ex.map(_bare_trial, jobs, chunksize=16))
    wall = time.perf_counter() - t0
    reset_s, step_s = sum(p[0] for p in parts), sum(p[1] for p in parts)
    return {"trials": len(jobs), "steps": sum(j[-1] for j in jobs), "wall_s": round(wall, 2),
            "wall_s_without_resets": round(wall * step_s / max(reset_s + step_s, 1e-9), 2)}


def _protocol(out: Path, workers: int, trials: int | None) -> tuple[list[Path], float]:
    import subprocess
    bench = [sys.executable, str(REPO / "evaluation" / "benchmark.py"), "--workers", str(workers), "--quiet",
             "--no-traces"] + ([] if trials is None else ["--trials", str(trials)])
    runs = [(["--density", "all", "--method", *PROTOCOL_METHODS], out / "protocol"), (["--ablation"], out / "ablation")]
    t0 = time.perf_counter()
    for extra, d in runs:
        res = subprocess.run(bench + extra + ["--out", str(d)], capture_output=True, text=True)
        if res.returncode != 0:
            raise ConfigError(f"the benchmark failed: {res.stderr.strip().splitlines()[-1] if res.stderr else ''}")
    return [d for _, d in runs], time.perf_counter() - t0


@guarded
def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m evaluation.protocolbench", description=__doc__.splitlines()[0])
    add_parallel_options(ap, "protocol's trials", os.cpu_count() or 1, executors=False)
    ap.add_argument("--out", default=None, help="folder for the protocol's results (default: a temporary one)")
    ap.add_argument("--trials", type=int, default=None,
                    help="trials per scene in both runs (default: the protocol's 70 and the ablation's 35)")
    ap.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    args = ap.parse_args(argv)
    if args.workers < 1:
        raise ConfigError("--workers must be at least 1")
    if args.trials is not None and args.trials < 1:
        raise ConfigError("--trials must be at least 1")
    if args.out and Path(args.out).exists() and not Path(args.out).is_dir():
        raise ConfigError(f"--out {args.out} is a file; give a new folder")
    with tempfile.TemporaryDirectory(prefix="protocolbench-") as tmp:
        out = Path(args.out) if args.out else Path(tmp)
        if args.out and out.exists() and any(out.iterdir()):
            raise ConfigError(f"--out {out} is not empty; give a new folder")
        folders, wall = _protocol(out, args.workers, args.trials)
        bare = _bare(folders, args.workers)
    r = {"workers": args.workers, "protocol_wall_s": round(wall, 2), "bare": bare,
         "ratio_protocol_to_bare": round(wall / bare["wall_s"], 2),
         "ratio_protocol_to_bare_stepping": round(wall / bare["wall_s_without_resets"], 2)}
    if args.json:
        print(json.dumps(r))
    else:
        print(f"full protocol (--density all, five methods) + ablation on {args.workers} workers: "
              f"{bare['trials']} trials, {bare['steps']} steps\n"
              f"  benchmark wall time                 {wall:8.1f} s\n"
              f"  bare SUMO, same trials and steps    {bare['wall_s']:8.1f} s  (ratio {r['ratio_protocol_to_bare']:.2f})\n"
              f"  bare SUMO stepping, resets excluded {bare['wall_s_without_resets']:8.1f} s  "
              f"(ratio {r['ratio_protocol_to_bare_stepping']:.2f})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
