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

from gcil.parallel import RETRIES, import_ray, ray_each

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
    jobs = list(pending)
    ray_each(_task, jobs, workers, address, lambda k, result: record(*result),
             lambda k, exc: record(*_error_row(jobs[k], exc)))
    return True
