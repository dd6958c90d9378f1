"""Collection and DAgger rollouts on several workers (local processes, Ray): the same
arrays as one process; a Ray worker killed mid-collection is retried, nothing lost or
duplicated; bad options are one line. Real SUMO, real Ray."""
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from gcil import dataset as D

REPO = Path(__file__).resolve().parent.parent
NETS = [str(REPO / "networks" / n / f"{n}.net.xml") for n in ("tee", "five")]
COLLECT = [sys.executable, "-m", "gcil.collect", "--episodes", "3", "--net", *NETS, "--random-scenes", "3",
           "--noise-prob", "0.5", "--quiet"]


def collect(out, *extra, **kw):
    return subprocess.run(COLLECT + ["--out", str(out), *extra], capture_output=True, text=True, timeout=300,
                          cwd=REPO, **kw)


def assert_same_arrays(a_path, b_path):
    a, b = D.load(a_path), D.load(b_path)
    assert a.arrays.keys() == b.arrays.keys() and a.num_episodes >= 10
    for k in a.arrays:
        np.testing.assert_array_equal(a[k], b[k], err_msg=k)


@pytest.fixture(scope="module")
def one_process(tmp_path_factory):
    out = tmp_path_factory.mktemp("collect") / "one.npz"
    res = collect(out)
    assert res.returncode == 0, res.stderr
    return out


def test_two_worker_processes_collect_the_same_arrays(one_process, tmp_path):
    res = collect(tmp_path / "two.npz", "--workers", "2")
    assert res.returncode == 0, res.stderr
    assert_same_arrays(one_process, tmp_path / "two.npz")
    assert "--workers 2" in D.load(tmp_path / "two.npz").meta["made_by"]


def test_ray_collects_the_same_arrays_and_retries_a_killed_worker(one_process, tmp_path):
    pytest.importorskip("ray")
    out = tmp_path / "ray.npz"
    proc = subprocess.Popen(COLLECT + ["--out", str(out), "--workers", "2", "--executor", "ray"], cwd=REPO,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    killed, deadline = [], time.time() + 90
    while not killed and time.time() < deadline and proc.poll() is None:
        pids = subprocess.run(["pgrep", "-f", "ray::_play_piece"], capture_output=True, text=True).stdout.split()
        for pid in pids[:1]:
            try:
                os.kill(int(pid), signal.SIGKILL)
                killed.append(pid)
            except ProcessLookupError:
                pass
        time.sleep(0.01)
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 0, err
    assert_same_arrays(one_process, out)  # the lost piece was played again, to the same rows
    if not killed:
        pytest.skip("the collection finished before a Ray worker could be killed (the arrays were equal)")


def test_dagger_rollouts_on_two_workers_equal_one(tmp_path):
    demos = tmp_path / "demos.npz"
    assert subprocess.run([sys.executable, "-m", "gcil.collect", "--out", str(demos), "--episodes", "2", "--quiet"],
                          capture_output=True, cwd=REPO, timeout=300).returncode == 0
    runs = []
    for workers in ("1", "2"):
        out = tmp_path / f"w{workers}"
        res = subprocess.run([sys.executable, "-m", "gcil.dagger", "--data", str(demos), "--net", NETS[0],
                              "--val-net", NETS[1], "--out", str(out), "--episodes", "1", "--random-scenes", "2",
                              "--train-iterations", "20", "--val-trials", "1", "--iterations", "1", "--quiet",
                              "--workers", workers], capture_output=True, text=True, timeout=600, cwd=REPO)
        assert res.returncode == 0, res.stderr
        runs.append(out / "data-1.npz")
    assert D.load(runs[0]).num_steps > D.load(demos).num_steps
    assert_same_arrays(runs[0], runs[1])
    # where the rollouts run may change on --resume; what they record does not
    res = subprocess.run([sys.executable, "-m", "gcil.dagger", "--data", str(demos), "--net", NETS[0],
                          "--val-net", NETS[1], "--out", str(tmp_path / "w2"), "--episodes", "1", "--random-scenes",
                          "2", "--train-iterations", "20", "--val-trials", "1", "--iterations", "1", "--quiet",
                          "--resume"], capture_output=True, text=True, timeout=600, cwd=REPO)
    assert res.returncode == 0, res.stderr


@pytest.mark.parametrize("args, needle", [
    (["--workers", "0"], "--workers must be at least 1"),
    (["--executor", "dask"], "unknown --executor 'dask'"),
])
def test_bad_parallel_options_are_one_line(tmp_path, args, needle):
    res = collect(tmp_path / "x.npz", *args)
    assert res.returncode == 2 and needle in res.stderr and len(res.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "x.npz").exists()


def test_collect_with_ray_missing_is_one_line(tmp_path):
    fake = tmp_path / "no_ray"
    fake.mkdir()
    (fake / "ray.py").write_text("raise ImportError(\"No module named 'ray'\")\n")
    env = {**os.environ, "PYTHONPATH": str(fake) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    res = collect(tmp_path / "x.npz", "--executor", "ray", env=env)
    assert res.returncode == 2 and "--executor ray needs Ray" in res.stderr
    assert len(res.stderr.strip().splitlines()) == 1


def test_collect_writes_nothing_when_no_episode_could_be_played(sim, tmp_path, capsys):
    """Here libsumo's one simulation is taken (the session's), so every episode fails: the
    command says so in one line and writes no empty dataset."""
    from gcil import collect as C
    sim.reset(0)  # started: this process's one libsumo simulation is in use
    assert C.main(["--out", str(tmp_path / "x.npz"), "--episodes", "1", "--quiet"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith("error: none of the 3 episodes could be played") and not (tmp_path / "x.npz").exists()
