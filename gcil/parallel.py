"""Run independent pieces of work in parallel, results in their given order: local
processes or Ray (a local Ray or an existing cluster).

Used by ``gcil.collect`` and ``gcil.dagger`` for their episodes (each episode seeds its
own random streams, so where it runs does not change what it records) and by the
benchmark's Ray executor (:mod:`evaluation.ray_executor`) to start Ray.

``fn`` and every item must pickle (module-level functions and plain data). Each worker
process keeps its state between items (e.g. its SUMO, see :func:`worker_state`). A Ray
task whose worker dies is retried :data:`RETRIES` times (the work is deterministic, so a
retry gives what the lost attempt would have); past that the run stops with a one-line
error rather than return a result with a hole in it.
"""
from __future__ import annotations

from collections.abc import Callable, Iterable
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from multiprocessing import get_context

from sumo_bridge.errors import ConfigError, GcilError

EXECUTORS = ("process", "ray")
RETRIES = 3
"""Retries of a Ray task whose worker process died (Ray's ``max_retries``)."""

_STATE: dict = {}


def worker_state() -> dict:
    """A dict that lives as long as the worker process (one per process, also inline)."""
    return _STATE


def import_ray():
    """The ``ray`` module, or a one-line error saying how to install it."""
    try:
        import ray
    except ImportError:
        raise ConfigError("--executor ray needs Ray, which is not installed; pip install -e \".[ray]\" "
                          "(or use the default --executor process)") from None
    return ray


def start_ray(workers: int, address: str | None = None) -> bool:
    """Start a local Ray with ``workers`` CPUs, or join ``address``; True if started here
    (then the caller shuts it down). A Ray that will not start is a one-line error."""
    ray = import_ray()
    if ray.is_initialized():
        return False
    opts = dict(include_dashboard=False, log_to_driver=False, logging_level="ERROR", configure_logging=False)
    try:
        if address:
            ray.init(address=address, **opts)
        else:
            ray.init(num_cpus=workers, **opts)
    except Exception as exc:  # noqa: BLE001 - Ray's many start-up failures, one line each
        raise ConfigError(f"--executor ray: Ray did not start ({type(exc).__name__}: "
                          f"{str(exc).strip().splitlines()[0] if str(exc).strip() else ''})") from None
    return True


def check_address(address: str | None, timeout_s: float = 5.0) -> None:
    """One line, before any work, for a Ray ``--address`` that is not ``auto`` or ``ray://``
    and is not ``host:port`` with a head listening there (Ray itself would retry for
    minutes): a typo or a stopped cluster fails now, not after a run's first stage."""
    import socket
    if address is None or address == "auto" or address.startswith("ray://"):
        return
    host, sep, port = address.rpartition(":")
    if not sep or not host or not port.isdigit() or not 0 < int(port) < 65536 or ":" in host.strip("[]"):
        raise ConfigError(f"--address {address!r} is not host:port (e.g. 10.0.0.1:6379) or auto")
    try:
        socket.create_connection((host.strip("[]"), int(port)), timeout=timeout_s).close()
    except OSError as exc:
        raise ConfigError(f"--address {address}: no Ray head answers there ({exc.strerror or exc}); start it "
                          "with `ray start --head` or check the address") from None


def check_executor(executor: str, workers: int, address: str | None = None) -> None:
    if executor not in EXECUTORS:
        raise ConfigError(f"unknown --executor {executor!r}; known: {', '.join(EXECUTORS)}")
    if workers < 1:
        raise ConfigError("--workers must be at least 1")
    if address is not None and executor != "ray":
        raise ConfigError("--address is for --executor ray")
    if executor == "ray":
        import_ray()
        check_address(address)


def map_ordered(fn: Callable, items: Iterable, workers: int = 1, executor: str = "process",
                address: str | None = None, done: Callable | None = None) -> list:
    """``[fn(item) for item in items]``, computed by ``workers`` processes (inline for one
    worker and the process executor) or as Ray tasks; ``done(result)`` is called as each
    finishes (in completion order), the list is in item order."""
    items = list(items)
    check_executor(executor, workers)
    if executor == "process" and (workers == 1 or len(items) <= 1):
        out = []
        for item in items:
            out.append(fn(item))
            if done:
                done(out[-1])
        return out
    if executor == "ray":
        return _map_ray(fn, items, workers, address, done)
    out: list = [None] * len(items)
    try:
        with ProcessPoolExecutor(min(workers, len(items)), mp_context=get_context("spawn")) as pool:
            futures = {pool.submit(fn, item): k for k, item in enumerate(items)}
            for fut in as_completed(futures):
                out[futures[fut]] = fut.result()
                if done:
                    done(out[futures[fut]])
    except BrokenProcessPool:
        raise GcilError("a worker process died (killed, or a crash in SUMO or a policy); nothing was written: "
                        "run the command again, or with --workers 1 to see the crash") from None
    return out


def ray_each(fn, items, workers: int, address: str | None, on_result: Callable, on_lost: Callable) -> None:
    """``fn(item)`` for every item as Ray tasks, at most ``workers`` in flight (Ray started
    here, or joined at ``address``, and shut down again if started here); as each
    finishes, ``on_result(k, result)``, or ``on_lost(k, exc)`` once Ray has retried a lost
    worker :data:`RETRIES` times."""
    ray = import_ray()
    started_here = start_ray(workers, address)
    task = ray.remote(num_cpus=1, max_retries=RETRIES)(fn)
    try:
        queue, inflight = list(enumerate(items)), {}
        while queue or inflight:
            while queue and len(inflight) < workers:
                k, item = queue.pop(0)
                inflight[task.remote(item)] = k
            ready, _ = ray.wait(list(inflight), num_returns=1, timeout=1.0)
            for ref in ready:
                k = inflight.pop(ref)
                try:
                    result = ray.get(ref)
                except ray.exceptions.RayError as exc:
                    on_lost(k, exc)
                    continue
                on_result(k, result)
    finally:
        if started_here:
            ray.shutdown()


def _map_ray(fn, items, workers, address, done) -> list:
    out: list = [None] * len(items)

    def keep(k, result):
        out[k] = result
        if done:
            done(result)

    def lost(k, exc):
        raise GcilError(f"ray: a worker was lost {RETRIES + 1} times on piece {k} ({type(exc).__name__}); "
                        "nothing was written")
    ray_each(fn, items, workers, address, keep, lost)
    return out
