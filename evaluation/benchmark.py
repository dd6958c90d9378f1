"""The evaluation protocol (SPEC section 8): every method on the test scenes, with intervals.

    python evaluation/benchmark.py --density hard
    python evaluation/benchmark.py --density all --method gcil nn-cil set-cil expert blind
    python evaluation/benchmark.py --ablation
    python evaluation/benchmark.py --density hard --out results/my-run --resume

Trial ``i`` of a (density, command) cell uses a seed derived from ``--seed`` alone, so
every method meets the same traffic. Trials run in ``--workers`` processes (one SUMO
each). Written as it goes in ``--out``: ``trials.csv`` (a row per finished trial),
``traces.part.csv``; at the end ``trials.csv`` is put in canonical order and
``summary.csv``, ``traces.csv.gz`` and ``run.json`` are written, and the table printed.
``--resume`` continues an interrupted run (killed, Ctrl-C, a crashed worker) from its
``trials.csv``; the finished files equal those of an uninterrupted run.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import time
from datetime import datetime, timezone
from pathlib import Path

if __package__ in (None, ""):  # run as a script: make the repository importable
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from evaluation import methods as M  # noqa: E402
from evaluation import report as R  # noqa: E402
from evaluation.metrics import summarise  # noqa: E402
from sumo_bridge.errors import ConfigError, GcilError  # noqa: E402

REPO = Path(__file__).resolve().parent.parent
DENSITY_CHOICES = ("easy", "middle", "hard", "all", "train")
TEST_DENSITIES = ("easy", "middle", "hard")
ABLATION_GRAPHS = ("n-close", "fully-connected", "star", "unweighted")


def _git_commit() -> str:
    try:
        res = subprocess.run(["git", "rev-parse", "HEAD"], cwd=REPO, capture_output=True, text=True, timeout=10)
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=REPO,
                               capture_output=True, text=True, timeout=10).stdout.strip()
        return res.stdout.strip() + ("-dirty" if dirty else "") if res.returncode == 0 else "unknown"
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def _versions() -> dict:
    from importlib.metadata import PackageNotFoundError, version
    out = {"python": platform.python_version()}
    for pkg in ("gcil-sumo", "eclipse-sumo", "libsumo", "sumolib", "torch", "numpy"):
        try:
            out[pkg] = version(pkg)
        except PackageNotFoundError:
            out[pkg] = None
    return out


def _label(path: Path) -> str:
    try:
        return str(path.resolve().relative_to(REPO))
    except ValueError:
        return str(path.resolve())


def parse(argv: list[str]) -> argparse.Namespace:
    ap = argparse.ArgumentParser(prog="python evaluation/benchmark.py", description=__doc__.splitlines()[0])
    ap.add_argument("--density", nargs="+", default=None,
                    help="easy, middle, hard or all (several allowed); train: the training scenes on the training junction")
    ap.add_argument("--method", nargs="+", default=None,
                    help=f"methods (known: {', '.join(M.METHODS)}; default: {' '.join(M.DEFAULT_METHODS)})")
    ap.add_argument("--command", nargs="+", default=None, help="forward, left, right (default: all three)")
    ap.add_argument("--trials", type=int, default=None, help="trials per scene (default: 70; ablation: 35)")
    ap.add_argument("--seed", type=int, default=0, help="run seed; every trial seed derives from it (default: 0)")
    ap.add_argument("--net", help="run on this .net.xml instead of the shipped test junction")
    ap.add_argument("--junction", help="junction id in --net when it has several candidates")
    ap.add_argument("--checkpoint", nargs="+", default=None,
                    help="checkpoint files replacing the shipped ones of their model kind (and graph)")
    ap.add_argument("--workers", type=int, default=None, help=f"processes (default: {os.cpu_count()}, the cores)")
    ap.add_argument("--out", help="results folder (default: results/benchmark-<density>-seed<S>)")
    ap.add_argument("--resume", action="store_true", help="continue the interrupted run in --out")
    ap.add_argument("--ablation", action="store_true",
                    help="graph ablation: hard / forward, 35 trials, G-CIL with each of the four strategies")
    ap.add_argument("--quiet", action="store_true", help="no progress bar")
    return ap.parse_args(argv)


def plan(args) -> dict:
    """Validate the options into a run configuration (raises GcilError on bad input)."""
    from sumo_bridge import TEST_NET, TRAIN_NET
    from sumo_bridge.junction import Junction

    if args.ablation:
        if args.method not in (None, ["gcil"]):
            raise ConfigError("--ablation runs gcil only; drop --method")
        densities, commands, names = ["hard"], ["forward"], ["gcil"]
        if args.density not in (None, ["hard"]) or args.command not in (None, ["forward"]):
            raise ConfigError("--ablation is hard / forward; drop --density and --command")
        trials = 35 if args.trials is None else args.trials
        graphs = ABLATION_GRAPHS
    else:
        if args.density is None:
            raise ConfigError("--density is required: easy, middle, hard or all (or use --ablation)")
        for d in args.density:
            if d not in DENSITY_CHOICES:
                raise ConfigError(f"unknown density {d!r}; known: {', '.join(DENSITY_CHOICES)}")
        densities = list(TEST_DENSITIES) if "all" in args.density else list(dict.fromkeys(args.density))
        if "train" in densities and len(densities) > 1:
            raise ConfigError("--density train plays the training junction; run it apart from the test densities")
        commands = list(dict.fromkeys(args.command or R.COMMANDS))
        for c in commands:
            if c not in R.COMMANDS:
                raise ConfigError(f"unknown command {c!r}; known: {', '.join(R.COMMANDS)}")
        names = M.check_methods(args.method or list(M.DEFAULT_METHODS))
        trials = 70 if args.trials is None else args.trials
        graphs = None
    if trials < 1:
        raise ConfigError("--trials must be at least 1")
    if args.seed < 0:
        raise ConfigError("--seed must be a non-negative integer")
    workers = (os.cpu_count() or 1) if args.workers is None else args.workers
    if workers < 1:
        raise ConfigError("--workers must be at least 1")
    net = Path(args.net) if args.net else (TRAIN_NET if densities == ["train"] else TEST_NET)
    junction = Junction.from_net(net, args.junction)  # not a network / no junction: fails here
    available = junction.ego_approach().commands
    skipped = [c for c in commands if c not in available]
    if skipped:
        print(f"note: junction {junction.junction_id!r} of {_label(net)} has no {' or '.join(skipped)} movement "
              f"from the ego's approach; skipping {', '.join(skipped)}", file=sys.stderr)
        commands = [c for c in commands if c in available]
        if not commands:
            raise ConfigError(f"none of the requested commands exists at junction {junction.junction_id!r}; "
                              f"it has: {', '.join(available)}")
    specs = M.resolve(names, args.checkpoint, graphs)
    if args.out:
        out = Path(args.out)
    else:
        tag = "ablation" if args.ablation else "-".join(densities)
        out = REPO / "results" / f"benchmark-{tag}-seed{args.seed}"
    return {"densities": densities, "commands": commands, "specs": specs, "trials": trials, "seed": args.seed,
            "workers": workers, "net": net.resolve(), "net_label": _label(net), "junction": junction.junction_id,
            "out": out, "ablation": bool(args.ablation)}


def jobs_for(cfg: dict) -> list:
    from evaluation.runner import Job, trial_seed
    jobs = []
    for spec in cfg["specs"]:
        for d in cfg["densities"]:
            for c in cfg["commands"]:
                for i in range(cfg["trials"]):
                    jobs.append(Job(spec, d, c, i, trial_seed(cfg["seed"], d, c, i), str(cfg["net"]),
                                    cfg["net_label"], cfg["junction"], traces=(c == "left" or i == 0)))
    return jobs


def run_config(cfg: dict, argv: list[str]) -> dict:
    import hashlib
    spec_json = [{"method": s.name, "graph": s.graph, "checkpoint": _label(Path(s.checkpoint)) if s.checkpoint else "",
                  "checkpoint_sha256": hashlib.sha256(Path(s.checkpoint).read_bytes()).hexdigest()
                  if s.checkpoint else ""} for s in cfg["specs"]]
    from dataclasses import asdict

    from sumo_bridge.config import EgoConfig, TrialConfig
    from sumo_bridge.expert import ExpertConfig
    return {"densities": cfg["densities"], "commands": cfg["commands"], "methods": spec_json,
            "trials_per_scene": cfg["trials"], "seed": cfg["seed"], "net": cfg["net_label"],
            "junction": cfg["junction"], "ablation": cfg["ablation"],
            "trial_seeds": "evaluation.runner.trial_seed(seed, density, command, trial): "
                           "SeedSequence([seed, density index, command index, trial])",
            "ego_config": asdict(EgoConfig()), "trial_config": asdict(TrialConfig()),
            "expert_config": asdict(ExpertConfig())}


def execute(cfg: dict, argv: list[str], resume: bool, progress: bool) -> int:
    from tqdm import tqdm

    from evaluation.runner import run_job

    out: Path = cfg["out"]
    trials_path, run_path = out / "trials.csv", out / "run.json"
    config = run_config(cfg, argv)
    previous = json.loads(run_path.read_text()) if run_path.exists() else {}
    if out.exists() and (trials_path.exists() or run_path.exists()):
        if not resume:
            raise ConfigError(f"{out} already holds a run; add --resume to continue it or choose another --out")
        if previous:
            old = previous.get("config")
            if old is not None and old != config:
                raise ConfigError(f"--resume: {out} holds a run with another configuration; "
                                  "repeat its options or choose another --out")
    elif resume and not out.exists():
        raise ConfigError(f"--resume: {out} does not exist; drop --resume to start the run")
    out.mkdir(parents=True, exist_ok=True)
    started = datetime.now(timezone.utc).isoformat(timespec="seconds")
    meta = {"made_by": "python evaluation/benchmark.py " + " ".join(argv), "config": config,
            "workers": cfg["workers"], "started": started, "finished": None, "git_commit": _git_commit(),
            "versions": _versions(), "platform": platform.platform(), "cpus": os.cpu_count()}
    if previous:
        meta["started"] = previous.get("started", started)
        meta["resumed"] = previous.get("resumed", 0) + 1
    run_path.write_text(json.dumps(meta, indent=2) + "\n")

    jobs = jobs_for(cfg)
    done = {R.key_of(r): r for r in R.read_trials(trials_path)}
    wanted = {j.key for j in jobs}
    if trials_path.exists():  # drop a torn line and anything foreign before appending
        R.write_csv(trials_path, R.TRIAL_FIELDS, [r for k, r in done.items() if k in wanted])
    pending = [j for j in jobs if j.key not in done]
    writer, tracer = R.TrialWriter(trials_path), R.TraceWriter(out / "traces.part.csv")
    bar = tqdm(total=len(jobs), initial=len(jobs) - len(pending), unit="trial", disable=not progress,
               desc="benchmark", dynamic_ncols=True)
    t0 = time.perf_counter()
    status = 0

    def record(row, traces):
        tracer.write(traces)  # the trace first: a row on disk always has its trace
        writer.write(row)
        done[R.key_of({k: str(v) for k, v in row.items()})] = row
        bar.update()
        bar.set_postfix(last=f"{row['method']} {row['density']}-{row['command']} {row['outcome']}", refresh=False)

    try:
        if cfg["workers"] == 1 or len(pending) <= 1:
            from evaluation.runner import _init_worker, close_worker
            _init_worker()
            try:
                for j in pending:
                    record(*run_job(j))
            finally:
                close_worker()
        else:
            import multiprocessing as mp
            from concurrent.futures import ProcessPoolExecutor, as_completed
            from concurrent.futures.process import BrokenProcessPool

            from evaluation.runner import _init_worker
            ex = ProcessPoolExecutor(max_workers=min(cfg["workers"], len(pending)),
                                     mp_context=mp.get_context("spawn"), initializer=_init_worker)
            try:
                futures = [ex.submit(run_job, j) for j in pending]
                for f in as_completed(futures):
                    record(*f.result())
            except BrokenProcessPool:
                print(f"\nerror: a worker process died; {len(done)} of {len(jobs)} trials are saved in "
                      f"{trials_path}; continue with --resume", file=sys.stderr)
                status = 1
            finally:
                ex.shutdown(wait=status == 0, cancel_futures=True)
    except KeyboardInterrupt:
        print(f"\ninterrupted: {len(done)} of {len(jobs)} trials are saved in {trials_path}; "
              "continue with the same command and --resume", file=sys.stderr)
        status = 130
    finally:
        writer.close()
        tracer.close()
        bar.close()
    if status:
        return status

    order = [(s.name, s.graph) for s in cfg["specs"]]
    rows = sorted((r for k, r in done.items() if k in wanted), key=lambda r: R.sort_key(r, order))
    R.write_csv(trials_path, R.TRIAL_FIELDS, rows)
    R.fold_traces(out, wanted, order)
    summary = summarise(R.read_trials(trials_path))
    R.write_summary(out / "summary.csv", summary)
    meta["finished"] = datetime.now(timezone.utc).isoformat(timespec="seconds")
    meta["wall_s_last_session"] = round(time.perf_counter() - t0, 1)
    meta["outcomes"] = {o: sum(1 for r in rows if r["outcome"] == o) for o in sorted({r["outcome"] for r in rows})}
    run_path.write_text(json.dumps(meta, indent=2) + "\n")
    print(R.format_table2(summary) if cfg["ablation"] else R.format_table1(summary))
    errors = meta["outcomes"].get("error", 0)
    print(f"{len(rows)} trials in {meta['wall_s_last_session']} s with {cfg['workers']} workers"
          + (f"; {errors} errors (see the error column)" if errors else "") + f"; results in {_label(out)}")
    return 0


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    args = parse(argv)
    try:
        cfg = plan(args)
        return execute(cfg, argv, args.resume, progress=not args.quiet)
    except GcilError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # output piped into `head`: the results are already written
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0


if __name__ == "__main__":
    sys.exit(main())
