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
