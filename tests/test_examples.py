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


def test_imitation_bc_example_clones_the_expert_on_an_easy_scene():
    """examples/bc_imitation.py with the imitation library (the imitation extra, on
    gymnasium 0.29: .ci/run's second venv): 50 noisy expert episodes, 30 epochs, then at
    least 90 % on easy-right of the training junction in the benchmark's loop, where the
    untrained policy has 0 %. Without the library: one line, exit 2."""
    import re

    import pytest
    cmd = [sys.executable, str(REPO / "examples" / "bc_imitation.py"), "--trials", "10"]
    try:
        import imitation  # noqa: F401
    except ImportError:
        res = subprocess.run(cmd, capture_output=True, text=True, timeout=120, cwd=REPO)
        assert res.returncode == 2 and "needs the imitation extra" in res.stderr, res.stderr
        pytest.skip("the imitation extra is not installed here (.ci/run's gymnasium-0.29 venv has it)")
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=600, cwd=REPO)
    assert res.returncode == 0, res.stderr
    after, before = map(float, re.search(r"seeds\): ([\d.]+) % \(untrained: ([\d.]+) %\)", res.stdout).groups())
    assert after >= 90.0 and before < 50.0, res.stdout


def test_imitation_dagger_example_learns_from_its_own_mistakes():
    """examples/dagger_imitation.py: imitation's SimpleDAggerTrainer with the env's expert
    as its expert policy (the kept info["expert_action"]), 2,000 env steps over rounds
    where beta falls to 0 after 3, then at least 90 % on easy-right of the training
    junction in the benchmark's loop, the untrained policy below 50 %."""
    import re

    import pytest
    cmd = [sys.executable, str(REPO / "examples" / "dagger_imitation.py"), "--trials", "10", "--timesteps", "2000",
           "--rounds", "3"]
    try:
        import imitation  # noqa: F401
    except ImportError:
        res = subprocess.run(cmd, capture_output=True, text=True, timeout=120, cwd=REPO)
        assert res.returncode == 2 and "needs the imitation extra" in res.stderr, res.stderr
        pytest.skip("the imitation extra is not installed here (.ci/run's gymnasium-0.29 venv has it)")
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=600, cwd=REPO)
    assert res.returncode == 0, res.stderr
    rounds, after, before = re.search(r"DAgger: (\d+) rounds.*seeds\): ([\d.]+) % \(untrained: ([\d.]+) %\)",
                                      res.stdout).groups()
    assert int(rounds) >= 3 and float(after) >= 90.0 and float(before) < 50.0, res.stdout
