"""What several test modules share (test modules never import each other): the repository,
the commands as a user runs them, the scenes' agent counts, the one-line error check, and
the fault-injection helpers (start a real benchmark, interrupt it, check what is left and
compare with a clean run). Fixtures are in conftest.py."""
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd

REPO = Path(__file__).resolve().parent.parent
BENCH = [sys.executable, str(REPO / "evaluation" / "benchmark.py")]
AUTHOR = [sys.executable, str(REPO / "networks" / "author.py")]
COUNTS = {"train-forward": 5, "train-left": 3, "train-right": 3,
          **{f"{d}-{c}": n for d, n in (("easy", 3), ("middle", 5), ("hard", 7))
             for c in ("forward", "left", "right")}}
"""Agents per scene preset."""


def one_line_exit_2(res, needle):
    """A user mistake: exit 2, one line on stderr naming ``needle``, no traceback."""
    assert res.returncode == 2, (res.returncode, res.stderr)
    assert len(res.stderr.strip().splitlines()) == 1 and "Traceback" not in res.stderr, res.stderr
    assert needle in res.stderr, res.stderr
FAULT_ARGS = ["--density", "hard", "--method", "expert", "blind", "--trials", "4", "--workers", "2", "--quiet"]
"""24 trials on two workers: long enough to interrupt, short enough to rerun."""


def bench(*args, timeout=300):
    return subprocess.run(BENCH + list(args), capture_output=True, text=True, timeout=timeout, cwd=REPO)


def start(out: Path, stderr=subprocess.DEVNULL, **kw) -> subprocess.Popen:
    """The fault run in the background, writing to ``out``."""
    return subprocess.Popen(BENCH + FAULT_ARGS + ["--out", str(out)], cwd=REPO, stdout=subprocess.DEVNULL,
                            stderr=stderr, text=True, **kw)


def wait_for_rows(trials: Path, n: int, deadline_s: float = 120) -> None:
    deadline = time.time() + deadline_s
    while time.time() < deadline:
        if trials.exists() and len(trials.read_text().splitlines()) >= n + 1:
            return
        time.sleep(0.05)


def children(pid: int) -> list[int]:
    out = subprocess.run(["pgrep", "-P", str(pid)], capture_output=True, text=True).stdout.split()
    return [int(p) for p in out]


def left_behind(pids, settle_s: float = 1.5) -> list[int]:
    """Those of ``pids`` still running (not zombies) after ``settle_s``."""
    time.sleep(settle_s)
    return [k for k in pids if Path(f"/proc/{k}").exists() and "zombie" not in
            Path(f"/proc/{k}/status").read_text(errors="ignore").lower()]


def without_wall_clock(path: Path) -> pd.DataFrame:
    return pd.read_csv(path, dtype=str, keep_default_na=False).drop(columns=["wall_s"])


def assert_equal_runs(a: Path, b: Path) -> None:
    """``b`` (interrupted and resumed) equals ``a`` (uninterrupted): rows, summary, traces."""
    errors = [(r["method"], r["command"], r["trial"], r["error"]) for _, r in
              pd.read_csv(b / "trials.csv", dtype=str, keep_default_na=False).iterrows() if r["outcome"] == "error"]
    assert not errors, f"error rows after resume: {errors[:3]}"
    pd.testing.assert_frame_equal(without_wall_clock(a / "trials.csv"), without_wall_clock(b / "trials.csv"))
    assert (a / "summary.csv").read_bytes() == (b / "summary.csv").read_bytes()
    assert (a / "traces.csv.gz").read_bytes() == (b / "traces.csv.gz").read_bytes()
    assert not (b / "traces.part.csv").exists()


def netconvert(folder: Path, nodes: str, edges: str) -> Path:
    """A net built by SUMO's netconvert from plain-XML ``nodes`` and ``edges`` in ``folder``."""
    from sumolib import checkBinary
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "n.nod.xml").write_text(nodes)
    (folder / "n.edg.xml").write_text(edges)
    out = folder / "n.net.xml"
    subprocess.run([checkBinary("netconvert"), "-n", str(folder / "n.nod.xml"), "-e", str(folder / "n.edg.xml"),
                    "-o", str(out), "--no-warnings"], check=True, capture_output=True)
    return out


def drive_comparing_expert(loop, expert) -> tuple[int, int, int]:
    """Drive ``loop`` with ``expert``, checking at every state that the compiled decision
    (target speed, stop distance, follower flag) equals the plain-Python reference in
    ``oracles`` (to rounding); (stops, goes, follower-close states) seen."""
    import math

    import numpy as np

    import oracles as O
    stops = goes = close = 0
    obs = loop.observation
    while obs is not None:
        got, want = expert.target_speed(obs), O.target_speed_reference(expert, obs)
        assert got[2] == want[2] and (got[1] == math.inf) == (want[1] == math.inf)
        np.testing.assert_allclose(got[:2], want[:2], rtol=1e-12, atol=1e-12)
        stops += want[1] < math.inf
        goes += want[1] == math.inf
        close += want[2]
        obs = loop.advance(*expert.act(obs, loop.spec.command))
    return stops, goes, close
