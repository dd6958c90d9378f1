"""Results that survive faults and misuse (real benchmark processes, small runs)."""
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from evaluation.report import format_table1
from sumo_bridge.metrics import summarise

from helpers import (AUTHOR, BENCH, FAULT_ARGS, REPO, assert_equal_runs, bench, children, left_behind,
                     one_line_exit_2, start, wait_for_rows)
SMALL = ["--density", "easy", "--command", "left", "--method", "blind", "--trials", "3", "--workers", "1", "--quiet"]


@pytest.fixture()
def done_run(tmp_path):
    out = tmp_path / "run"
    res = bench(*SMALL, "--out", str(out))
    assert res.returncode == 0, res.stderr
    return out


def test_resume_refuses_a_run_whose_run_json_is_gone_or_garbage(done_run):
    rows = (done_run / "trials.csv").read_bytes()
    (done_run / "run.json").unlink()
    one_line_exit_2(bench(*SMALL[:-3], "--trials", "2", "--workers", "1", "--quiet", "--out", str(done_run),
                          "--resume"), "cannot be matched")
    (done_run / "run.json").write_text("{not json")
    one_line_exit_2(bench(*SMALL, "--seed", "6", "--out", str(done_run), "--resume"), "not readable JSON")
    assert (done_run / "trials.csv").read_bytes() == rows  # nothing was deleted


def test_resume_refuses_rows_another_configuration_decided(done_run):
    trials = pd.read_csv(done_run / "trials.csv", dtype=str, keep_default_na=False)
    trials.loc[0, "seed"] = "12345"
    trials.to_csv(done_run / "trials.csv", index=False)
    one_line_exit_2(bench(*SMALL, "--out", str(done_run), "--resume"), "has seed 12345")


def test_a_second_run_on_the_same_folder_is_refused_and_a_stale_lock_taken_over(tmp_path):
    out = tmp_path / "locked"
    out.mkdir()
    (out / ".lock").write_text(f"{os.getpid()}\n")  # a live process holds it
    one_line_exit_2(bench(*SMALL, "--out", str(out)), f"pid {os.getpid()}")
    dead = subprocess.Popen(["true"])
    dead.wait()
    (out / ".lock").write_text(f"{dead.pid}\n")
    res = bench(*SMALL, "--out", str(out))
    assert res.returncode == 0, res.stderr
    assert not (out / ".lock").exists()


SLOW_POLICY = """
import time
from sumo_bridge.expert import ExpertPolicy

class Slow(ExpertPolicy):  # the expert, 2 ms per step slower: a run that lasts seconds
    def act(self, obs, command):
        time.sleep(0.002)
        return super().act(obs, command)

def make():
    return Slow()
"""


def test_two_concurrent_runs_never_both_write(tmp_path):
    out = tmp_path / "both"
    (tmp_path / "slow.py").write_text(SLOW_POLICY)
    # slow enough (about 2 ms per step, 30 trials, one worker) that the second starts while the first runs
    args = ["--density", "hard", "--method", f"{tmp_path / 'slow.py'}:make", "--trials", "10", "--workers", "1",
            "--quiet", "--out", str(out)]
    a = subprocess.Popen(BENCH + args, cwd=REPO, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 60
    while not (out / ".lock").exists() and time.time() < deadline:
        time.sleep(0.02)
    b = bench(*args)
    still_running = a.poll() is None
    _, a_err = a.communicate(timeout=300)
    assert a.returncode == 0, a_err
    assert still_running, "the first run ended before the second was refused; the test did not race them"
    one_line_exit_2(b, "another benchmark run")
    trials = pd.read_csv(out / "trials.csv")
    assert len(trials) == 30 and not trials.duplicated(["method", "density", "command", "trial"]).any()


def test_sigterm_keeps_the_rows_ends_the_workers_and_resume_completes_the_run(full_run, tmp_path):
    part = tmp_path / "part"
    proc = start(part, stderr=subprocess.PIPE)
    wait_for_rows(part / "trials.csv", 3)
    kids = children(proc.pid)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    if proc.returncode == 0:
        pytest.skip("the run finished before the signal")
    assert proc.returncode == 128 + signal.SIGTERM and "--resume" in err and "Traceback" not in err
    assert kids and not left_behind(kids)
    res = bench(*FAULT_ARGS, "--out", str(part), "--resume")
    assert res.returncode == 0, res.stderr
    assert_equal_runs(full_run, part)


def test_workers_are_capped_at_the_cores_with_a_note(tmp_path):
    res = bench(*SMALL[:-3], "--trials", "1", "--workers", "1000", "--quiet", "--out", str(tmp_path / "w"))
    assert res.returncode == 0, res.stderr
    assert f"capped at the machine's {os.cpu_count()} cores" in res.stderr
    assert json.loads((tmp_path / "w" / "run.json").read_text())["workers"] == os.cpu_count()


@pytest.mark.parametrize("args,needle", [
    (["--density", "all", "train"], "run it apart"),
    (["--density", "easy", "--agent-mode", "polite"], "--agent-mode"),
])
def test_mixed_or_unknown_options_are_refused(args, needle, tmp_path):
    one_line_exit_2(bench(*args, "--out", str(tmp_path / "x")), needle)


def test_out_that_is_a_file_is_one_line(tmp_path):
    f = tmp_path / "file"
    f.write_text("x")
    one_line_exit_2(bench(*SMALL, "--out", str(f)), "is a file")


def test_error_rows_show_in_the_table_and_never_count_as_failures():
    rows = [{"method": "blind", "graph": "", "density": "hard", "command": c, "outcome": o, "nav_time_s": ""}
            for c, o in (("forward", "error"), ("forward", "error"), ("left", "success"), ("left", "error"),
                         ("right", "collision"))]
    summary = summarise(rows)
    table = format_table1(summary)
    line = next(ln for ln in table.splitlines() if ln.startswith("hard"))
    assert line.split("|")[1].split()[0] == "-"  # forward: nothing was measured, not 0 %
    assert "100.0" in line.split("|")[1]  # left: 1 of 1 played trials succeeded
    assert "not played" in table and "forward 100 %" in table and "left 50 %" in table




@pytest.mark.parametrize("cmd,needle", [
    (AUTHOR + ["new", "--name", "x", "--arms", "0", "90", "nan", "270"], "finite"),
    (AUTHOR + ["new", "--name", "x", "--arms", "0", "90", "180", "270", "--lengths", "inf"], "finite"),
    (BENCH + ["--density", "easy", "--junction", "nowhere"], "candidates: "),
    (BENCH + ["--density", "easy", "--checkpoint", str(REPO / "gcil" / "checkpoints")], "is a folder"),
    (BENCH + ["--density", "easy", "--checkpoint", str(REPO / "README.md")], "not a torch checkpoint file"),
])
def test_more_bad_input_is_one_line(cmd, needle, tmp_path):
    res = subprocess.run(cmd + (["--out", str(tmp_path / "o")] if cmd[:2] == AUTHOR[:2] else []),
                         capture_output=True, text=True, timeout=120, cwd=REPO)
    one_line_exit_2(res, needle)
    assert not list(tmp_path.glob("o/*.nod.xml"))  # nothing left behind by a rejected junction


def test_author_new_onto_a_file_is_one_line(tmp_path):
    f = tmp_path / "taken"
    f.write_text("x")
    res = subprocess.run(AUTHOR + ["new", "--name", "x", "--arms", "0", "90", "180", "270", "--out", str(f)],
                         capture_output=True, text=True, timeout=120, cwd=REPO)
    one_line_exit_2(res, "is a file")


def test_rebuilding_a_net_gives_the_same_bytes(tmp_path):
    from networks.build import run_netconvert
    for suffix in (".nod.xml", ".edg.xml"):
        (tmp_path / f"tee{suffix}").write_bytes((REPO / "networks" / "tee" / f"tee{suffix}").read_bytes())
    first = run_netconvert(tmp_path, "tee").read_bytes()
    time.sleep(1.1)
    assert run_netconvert(tmp_path, "tee").read_bytes() == first
    assert str(tmp_path).encode() not in first  # no machine's paths in the header


def test_wilson_bounds_at_the_ends_are_exact():
    from sumo_bridge.metrics import wilson
    assert wilson(0, 70)[0] == 0.0 and wilson(70, 70)[1] == 1.0


def test_plots_refuse_a_truncated_or_garbage_summary(tmp_path):
    import shutil
    src = REPO / "results" / "benchmark"
    for name, damage in (("cut", lambda t: "\n".join(t.splitlines()[:3]) + "\n"), ("junk", lambda t: "\x00\x01garbage,,\n\"")):
        d = tmp_path / name
        shutil.copytree(src, d, ignore=shutil.ignore_patterns("*.png"))
        (d / "summary.csv").write_text(damage((d / "summary.csv").read_text()))
        res = subprocess.run([sys.executable, str(REPO / "evaluation" / "plots.py"), str(d)],
                             capture_output=True, text=True, timeout=120, cwd=REPO)
        one_line_exit_2(res, "summary.csv" if name == "cut" else "not a benchmark table")
        assert not list(d.glob("*.png"))



def _small_tmpfs(path: Path, size: str):
    path.mkdir()
    res = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(path)], capture_output=True)
    return res.returncode == 0


def test_a_full_disk_mid_run_keeps_the_rows_and_resume_completes_the_run(full_run, tmp_path):
    import shutil
    disk = tmp_path / "disk"
    if not _small_tmpfs(disk, "160k"):
        pytest.skip("cannot mount a small tmpfs here (needs root and mount permission)")
    try:
        res = bench(*FAULT_ARGS, "--out", str(disk / "run"))
        assert res.returncode == 2, (res.returncode, res.stderr)
        assert len(res.stderr.strip().splitlines()) == 1 and "--resume" in res.stderr and "Traceback" not in res.stderr
        kept = pd.read_csv(disk / "run" / "trials.csv")
        assert 0 < len(kept) < 24  # the disk filled mid-run; what was saved is readable
        shutil.copytree(disk / "run", tmp_path / "moved")
    finally:
        subprocess.run(["umount", str(disk)], capture_output=True)
    assert bench(*FAULT_ARGS, "--out", str(tmp_path / "moved"), "--resume").returncode == 0
    assert_equal_runs(full_run, tmp_path / "moved")


def test_sigkill_of_the_parent_alone_leaves_no_worker_and_resume_completes_the_run(full_run, tmp_path):
    part = tmp_path / "part"
    proc = start(part)
    wait_for_rows(part / "trials.csv", 3)
    kids = children(proc.pid)
    proc.kill()  # the parent only: its workers must not outlive it
    proc.wait()
    if len((part / "trials.csv").read_text().splitlines()) - 1 >= 24:
        pytest.skip("the run finished before the kill")
    assert kids and not left_behind(kids)
    res = bench(*FAULT_ARGS, "--out", str(part), "--resume")  # the dead run's lock is taken over
    assert res.returncode == 0, res.stderr
    assert_equal_runs(full_run, part)


@pytest.mark.parametrize("damage", ["random bytes", "non-numeric nav_time_s"])
def test_resume_over_damaged_rows_replays_them_and_equals_a_clean_run(done_run, damage, tmp_path):
    clean = pd.read_csv(done_run / "trials.csv").drop(columns=["wall_s"])
    path = done_run / "trials.csv"
    if damage == "random bytes":
        path.write_bytes(np.random.default_rng(0).bytes(4000))
    else:
        t = pd.read_csv(path, dtype=str, keep_default_na=False)
        t.loc[t["outcome"] == "success", "nav_time_s"] = "fast"
        t.to_csv(path, index=False)
    res = bench(*SMALL, "--out", str(done_run), "--resume")
    assert res.returncode == 0 and "Traceback" not in res.stderr, res.stderr
    pd.testing.assert_frame_equal(pd.read_csv(path).drop(columns=["wall_s"]), clean)


@pytest.fixture(scope="module")
def read_only_fs(tmp_path_factory):
    """A tmpfs holding a finished benchmark folder and a tiny dataset, remounted read-only."""
    import shutil
    root = tmp_path_factory.mktemp("rofs")
    data = root / "tiny.npz"
    res = subprocess.run([sys.executable, "-m", "gcil.collect", "--out", str(data), "--episodes", "2", "--quiet"],
                         capture_output=True, text=True, timeout=120, cwd=REPO)
    assert res.returncode == 0, res.stderr
    ro = root / "ro"
    ro.mkdir()
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=2m", "tmpfs", str(ro)], capture_output=True).returncode:
        pytest.skip("cannot mount a tmpfs here (needs root and mount permission)")
    shutil.copytree(REPO / "results" / "ablation", ro / "ablation", ignore=shutil.ignore_patterns("*.png"))
    subprocess.run(["mount", "-o", "remount,ro", str(ro)], check=True, capture_output=True)
    yield ro, data
    subprocess.run(["umount", str(ro)], capture_output=True)


@pytest.mark.parametrize("tool", ["benchmark", "train", "plots", "author"])
def test_a_read_only_filesystem_is_one_line(tool, read_only_fs):
    ro, data = read_only_fs
    cmd = {"benchmark": BENCH + SMALL + ["--out", str(ro / "run")],
           "train": [sys.executable, "-m", "gcil.train", "--data", str(data), "--model", "gcil", "--iterations", "2",
                     "--out", str(ro / "m.pt"), "--quiet"],
           "plots": [sys.executable, str(REPO / "evaluation" / "plots.py"), str(ro / "ablation")],
           "author": AUTHOR + ["new", "--name", "x", "--arms", "0", "90", "180", "270", "--out", str(ro / "x")]}[tool]
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=120, cwd=REPO)
    one_line_exit_2(res, "Read-only file system")
