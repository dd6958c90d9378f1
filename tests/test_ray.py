"""--executor ray: the same trials.csv as the process executor, a killed Ray worker loses
and duplicates nothing, and a missing Ray is one line. Real Ray (local), real SUMO."""
import os
import signal
import subprocess
import time

import pandas as pd
import pytest

from helpers import BENCH, FAULT_ARGS, REPO, assert_equal_runs, bench, wait_for_rows

KEY = ["method", "graph", "density", "command", "trial"]


def _ray_tasks() -> list[int]:
    """Ray worker processes running a trial now (Ray titles them ray::_task)."""
    out = subprocess.run(["pgrep", "-f", "ray::_task"], capture_output=True, text=True).stdout.split()
    return [int(p) for p in out]


def test_a_ray_run_equals_the_process_executor(full_run, tmp_path):
    pytest.importorskip("ray")
    out = tmp_path / "ray"
    res = bench(*FAULT_ARGS, "--executor", "ray", "--out", str(out))
    assert res.returncode == 0, res.stderr
    assert_equal_runs(full_run, out)
    # resume works the same: a finished ray run resumed by the process executor plays nothing new
    again = bench(*FAULT_ARGS, "--out", str(out), "--resume")
    assert again.returncode == 0, again.stderr
    assert_equal_runs(full_run, out)


def test_a_killed_ray_worker_loses_and_duplicates_no_trial(full_run, tmp_path):
    pytest.importorskip("ray")
    out = tmp_path / "ray-kill"
    proc = subprocess.Popen(BENCH + FAULT_ARGS + ["--executor", "ray", "--out", str(out)], cwd=REPO,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    wait_for_rows(out / "trials.csv", 2)
    killed = []
    deadline = time.time() + 60
    while not killed and time.time() < deadline and proc.poll() is None:
        for pid in _ray_tasks():
            try:
                os.kill(pid, signal.SIGKILL)
                killed.append(pid)
            except ProcessLookupError:
                pass
            break
        time.sleep(0.01)
    _, err = proc.communicate(timeout=300)
    if not killed:
        pytest.skip("the run finished before a Ray worker could be killed")
    assert proc.returncode == 0, err
    rows = pd.read_csv(out / "trials.csv", dtype=str, keep_default_na=False)
    assert not rows.duplicated(KEY).any() and len(rows) == 24
    assert_equal_runs(full_run, out)  # the lost trial was retried, to the same row


def test_executor_ray_without_ray_is_one_line(tmp_path):
    fake = tmp_path / "no_ray"
    fake.mkdir()
    (fake / "ray.py").write_text("raise ImportError(\"No module named 'ray'\")\n")
    env = {**os.environ, "PYTHONPATH": str(fake) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    res = subprocess.run(BENCH + ["--density", "easy", "--executor", "ray", "--out", str(tmp_path / "x")],
                         capture_output=True, text=True, timeout=120, cwd=REPO, env=env)
    assert res.returncode == 2 and len(res.stderr.strip().splitlines()) == 1
    assert "--executor ray needs Ray" in res.stderr and 'pip install -e ".[ray]"' in res.stderr
    assert not (tmp_path / "x").exists()


@pytest.mark.parametrize("args,needle", [
    (["--executor", "dask"], "unknown --executor 'dask'"),
    (["--address", "auto"], "--address is for --executor ray"),
])
def test_bad_executor_options(tmp_path, args, needle):
    res = bench("--density", "easy", *args, "--out", str(tmp_path / "x"))
    assert res.returncode == 2 and needle in res.stderr, res.stderr
