"""The one way every command-line tool of the project ends on a user's mistake.

A tool's ``main(argv)`` is wrapped by :func:`guarded`: an error raised on purpose
(:class:`~sumo_bridge.errors.GcilError`) becomes one line ``error: ...`` on stderr and
exit status 2, never a traceback; output piped into ``head`` ends quietly.
"""
from __future__ import annotations

import functools
import os
import sys
from typing import Callable

from .errors import GcilError


def guarded(main: Callable[..., int]) -> Callable[..., int]:
    """Wrap a ``main(argv=None) -> int``: GcilError -> one line and exit 2."""
    @functools.wraps(main)
    def run(argv: list[str] | None = None) -> int:
        try:
            return main(argv)
        except GcilError as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 2
        except BrokenPipeError:  # piped into `head`: whatever was to be written is written
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
            return 0
    return run


def leave(status: int, wait_s: float = 2.0) -> None:
    """Exit with ``status`` once the work is done, even when a thread a user's policy
    started (not a daemon) would keep the interpreter alive: such threads get ``wait_s``,
    then the process ends without them (files are closed by then; a note says so)."""
    import threading
    stray = [t for t in threading.enumerate() if t is not threading.main_thread() and not t.daemon]
    if stray:
        import time
        deadline = time.monotonic() + wait_s
        for t in stray:
            t.join(max(0.0, deadline - time.monotonic()))
        alive = [t.name for t in stray if t.is_alive()]
        if alive:
            print(f"note: ended with {len(alive)} thread(s) still running ({', '.join(alive[:3])}), started by "
                  "the policy", file=sys.stderr)
            import atexit
            atexit._run_exitfuncs()  # what a normal exit runs (a local Ray's shutdown, ...)
            sys.stdout.flush()
            sys.stderr.flush()
            os._exit(status)
    sys.exit(status)


def add_parallel_options(ap, what: str, default_workers: int | None, executors: bool = True) -> None:
    """``--workers`` (and with ``executors`` ``--executor`` / ``--address``), declared once for
    every tool that plays trials in parallel: the benchmark, the collector, DAgger's rollouts,
    the protocol bench. ``what``: what the workers play ("trials", "episodes", ...);
    ``default_workers`` None: the cores. The result never depends on the count."""
    cores = os.cpu_count() or 1
    default = "the cores" if default_workers is None else str(default_workers)
    extra = "; with --executor ray and --address: how many at a time, default 2 x the cores" if executors else ""
    ap.add_argument("--workers", type=int, default=default_workers,
                    help=f"processes playing the {what} (default: {default}, here {cores} cores{extra}; "
                         "the results are the same for any count)")
    if executors:
        ap.add_argument("--executor", default="process",
                        help=f"process (default: local worker processes) or ray (the {what} as Ray tasks; "
                             "pip install -e \".[ray]\")")
        ap.add_argument("--address", default=None,
                        help="with --executor ray: the cluster to join (ray.init address; default: start a local Ray)")


def refuse_output_over_input(out, inputs: dict) -> None:
    """One line when the output path ``out`` is one of the ``inputs`` (option -> path or
    paths), or inside an input folder's place: a run must never replace what it reads."""
    from pathlib import Path

    from .errors import ConfigError
    if out is None:
        return
    target = Path(out).resolve()
    for option, paths in inputs.items():
        for p in ([paths] if isinstance(paths, (str, Path)) else list(paths or [])):
            if p is not None and Path(p).resolve() == target:
                raise ConfigError(f"--out {out} is the {option} input; writing it would replace what the run "
                                  "reads: choose another --out")


def check_writable(folder, option: str = "--out") -> None:
    """One line, before any work, when ``folder`` (where an output goes) cannot take a file."""
    import tempfile

    from .errors import ConfigError
    try:
        with tempfile.NamedTemporaryFile(dir=folder, prefix=".write-check-"):
            pass
    except OSError as exc:
        raise ConfigError(f"{option}: cannot write in {folder} ({exc.strerror or exc}); choose another folder "
                          "before the run starts") from None


class partial_file:
    """``with partial_file(path) as tmp:`` write ``tmp`` (``<path>.part``); on success it
    replaces ``path`` in one step, on any failure (a full disk included) it is removed, so
    a failed write never leaves a half file, nor replaces a good one."""

    def __init__(self, path) -> None:
        from pathlib import Path
        self.path = Path(path)
        self.tmp = self.path.with_name(self.path.name + ".part")

    def __enter__(self):
        return self.tmp

    def __exit__(self, exc_type, exc, tb) -> bool:
        if exc_type is None:
            os.replace(self.tmp, self.path)
        else:
            try:
                self.tmp.unlink()
            except OSError:
                pass
        return False


def check_output_file(out, inputs: dict, example: str):
    """The output file ``--out`` as a Path, checked before any work: not one of the
    ``inputs`` (:func:`refuse_output_over_input`), in a folder that exists and takes a file,
    not itself a folder (``example``: a file name to suggest in it)."""
    from pathlib import Path

    from .errors import ConfigError
    out = Path(out)
    refuse_output_over_input(out, inputs)
    if not out.parent.is_dir():
        raise ConfigError(f"output folder {out.parent} does not exist; create it or choose another --out")
    if out.is_dir():
        raise ConfigError(f"--out {out} is a folder; give a file name such as {out / example}")
    check_writable(out.parent)
    return out
