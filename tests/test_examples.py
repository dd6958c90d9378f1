"""The README's example end to end: behaviour cloning through the env, then the benchmark
runs the cloned policy through --method file.py:factory."""
import os
import subprocess
import sys

import pandas as pd

from helpers import REPO, bench


def test_bc_example_trains_through_the_env_and_runs_in_the_benchmark(tmp_path):
    weights = tmp_path / "bc.pt"
    res = subprocess.run([sys.executable, str(REPO / "examples" / "bc_expert.py"), "--episodes", "2", "--epochs", "2",
                          "--out", str(weights)], capture_output=True, text=True, timeout=300, cwd=REPO)
    assert res.returncode == 0, res.stderr
    assert weights.is_file() and "expert steps from 2 episodes" in res.stdout
    os.environ["BC_POLICY"] = str(weights)
    try:
        out = tmp_path / "run"
        res = bench("--density", "hard", "--command", "left", "--method", "examples/bc_expert.py:make",
                    "--trials", "2", "--workers", "1", "--quiet", "--out", str(out))
    finally:
        del os.environ["BC_POLICY"]
    assert res.returncode == 0, res.stderr
    t = pd.read_csv(out / "trials.csv")
    assert len(t) == 2 and set(t["method"]) == {"examples/bc_expert.py:make"}
    assert set(t["outcome"]) <= {"success", "collision", "off_route", "timeout"}
