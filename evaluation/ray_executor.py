"""Benchmark trials as Ray tasks: a local Ray on this machine or an existing cluster.

    python evaluation/benchmark.py --density all --executor ray --workers 8
    python evaluation/benchmark.py --density all --executor ray --address ray://head:10001

Each trial is one task (one CPU); Ray keeps its worker processes, so each process keeps
one SUMO across the trials it runs, as the process executor's workers do. Trials meet
the same seeds and rows are written as they finish, so ``trials.csv`` equals the
process executor's and ``--resume`` works the same. A worker lost mid-trial (killed, a
node gone) has its trial retried by Ray (``RETRIES`` times; trials are deterministic, so
a retry gives the row the lost attempt would have); past that the trial becomes an
``error`` row naming the failure. Never dropped.

Ray is an optional extra (``pip install -e ".[ray]"``). On a cluster every node needs
the project installed (same commit) and the nets and checkpoints at the same paths;
``--address`` is passed to ``ray.init`` (``auto`` joins the cluster this machine is in).
"""
from __future__ import annotations

from gcil.parallel import RETRIES, import_ray, start_ray

__all__ = ["RETRIES", "import_ray", "run_ray"]


def _task(job):
    """One trial in a Ray worker process (which keeps its SUMO for the next trial)."""
    from evaluation import runner
    if not runner._STATE.get("ray_init"):
        runner._init_worker()
        runner._STATE["ray_init"] = True
    return runner.run_job(job)


def _error_row(job, exc: BaseException) -> tuple[dict, list]:
    from evaluation.runner import base_row
    row = {**base_row(job), "outcome": "error", "steps": 0, "wall_s": 0.0, "worker": "",
           "error": f"ray: the trial's worker was lost {RETRIES + 1} times: {type(exc).__name__}"[:300]}
    return row, []


def run_ray(pending, record, workers: int, address: str | None = None) -> bool:
    """Run ``pending`` jobs as Ray tasks, at most ``workers`` at a time; ``record(row,
    traces)`` for each as it finishes. Returns True (a lost trial becomes an error row)."""
    ray = import_ray()
    started_here = start_ray(workers, address)
    task = ray.remote(num_cpus=1, max_retries=RETRIES)(_task)
    try:
        queue = list(pending)
        inflight: dict = {}
        while queue or inflight:
            while queue and len(inflight) < workers:
                job = queue.pop(0)
                inflight[task.remote(job)] = job
            ready, _ = ray.wait(list(inflight), num_returns=1, timeout=1.0)
            for ref in ready:
                job = inflight.pop(ref)
                try:
                    row, traces = ray.get(ref)
                except ray.exceptions.RayError as exc:  # the worker died RETRIES + 1 times
                    row, traces = _error_row(job, exc)
                record(row, traces)
    finally:
        if started_here:
            ray.shutdown()
    return True
