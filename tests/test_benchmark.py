"""The benchmark CLI end to end with real SUMO (subprocesses), resume, and bad input."""
import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from helpers import (FAULT_ARGS, REPO, assert_equal_runs, bench, children, left_behind, start,
                    wait_for_rows, without_wall_clock)


@pytest.fixture(scope="module")
def small_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("bench") / "a"
    res = bench("--density", "easy", "hard", "--command", "left", "--method", "gcil", "expert", "blind",
                "--trials", "2", "--workers", "2", "--out", str(out), "--quiet")
    assert res.returncode == 0, res.stderr
    return out, res


def test_cli_writes_the_documented_files(small_run):
    out, res = small_run
    trials = pd.read_csv(out / "trials.csv", dtype={"graph": str})
    trials["graph"] = trials["graph"].fillna("")
    assert len(trials) == 3 * 2 * 2
    for col in ("method", "graph", "density", "command", "trial", "seed", "outcome", "nav_time_s", "steps", "net"):
        assert col in trials.columns
    assert set(trials["outcome"]) <= {"success", "collision", "timeout", "off_route", "error"}
    assert (trials["net"] == "networks/test/test.net.xml").all()
    assert set(trials.loc[trials["method"] == "gcil", "graph"]) == {"n-close"}
    assert set(trials.loc[trials["method"] != "gcil", "graph"]) == {""}
    # the same traffic for every method: seeds depend on (density, command, trial) only
    seeds = trials.groupby(["density", "trial"])["seed"].nunique()
    assert (seeds == 1).all() and trials["seed"].nunique() == 4
    ok = trials[trials["outcome"] == "success"]
    assert (ok["nav_time_s"] > 0).all() and trials.loc[trials["outcome"] != "success", "nav_time_s"].isna().all()
    summary = pd.read_csv(out / "summary.csv")
    assert len(summary) == 6 and (summary["n"] == 2).all()
    for col in ("success_rate", "success_lo", "success_hi", "collision_rate", "collision_lo", "collision_hi",
                "nav_time_mean_s"):
        assert col in summary.columns
    assert ((summary["success_lo"] <= summary["success_rate"]) & (summary["success_rate"] <= summary["success_hi"])).all()
    run = json.loads((out / "run.json").read_text())
    assert run["config"]["seed"] == 0 and run["config"]["trials_per_scene"] == 2
    assert run["versions"]["torch"] and run["versions"]["eclipse-sumo"] and run["git_commit"]
    assert all(m["checkpoint_sha256"] for m in run["config"]["methods"] if m["method"] == "gcil")
    assert "SR F" in res.stdout and "expert" in res.stdout and "blind" in res.stdout


def test_same_command_twice_gives_identical_trials(small_run, tmp_path):
    out, _ = small_run
    res = bench("--density", "easy", "hard", "--command", "left", "--method", "gcil", "expert", "blind",
                "--trials", "2", "--workers", "1", "--out", str(tmp_path / "b"), "--quiet")
    assert res.returncode == 0, res.stderr
    pd.testing.assert_frame_equal(without_wall_clock(out / "trials.csv"), without_wall_clock(tmp_path / "b" / "trials.csv"))
    assert (out / "summary.csv").read_bytes() == (tmp_path / "b" / "summary.csv").read_bytes()
    assert (out / "traces.csv.gz").read_bytes() == (tmp_path / "b" / "traces.csv.gz").read_bytes()


def test_plots_are_written_from_the_result_files(small_run):
    out, _ = small_run
    res = subprocess.run([sys.executable, str(REPO / "evaluation" / "plots.py"), str(out)],
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    for name in ("rates.png", "control_curves.png", "topdown_hard-left_trial0.png"):
        assert (out / name).stat().st_size > 20_000


def test_resume_after_a_kill_equals_an_uninterrupted_run(full_run, tmp_path):
    part = tmp_path / "part"
    proc = start(part, start_new_session=True)
    wait_for_rows(part / "trials.csv", 5)
    os.killpg(proc.pid, signal.SIGKILL)  # the whole run, workers included
    proc.wait()
    n_before = len((part / "trials.csv").read_text().splitlines()) - 1
    assert 5 <= n_before < 24, "the kill came too late to test anything"
    again = bench(*FAULT_ARGS, "--out", str(part))
    assert again.returncode == 2 and "--resume" in again.stderr  # never overwrites a run silently
    res = bench(*FAULT_ARGS, "--out", str(part), "--resume")
    assert res.returncode == 0, res.stderr
    assert_equal_runs(full_run, part)
    assert json.loads((part / "run.json").read_text())["resumed"] == 1


def test_a_killed_worker_s_trials_are_retried_and_the_run_completes(full_run, tmp_path):
    """A worker killed mid-run: the trials it was playing run again in a new worker (the
    same rows, trials are deterministic), the run completes as if nothing happened."""
    part = tmp_path / "part"
    proc = start(part, stderr=subprocess.PIPE)
    wait_for_rows(part / "trials.csv", 3)
    kids = children(proc.pid)
    workers = [k for k in kids if "spawn_main" in Path(f"/proc/{k}/cmdline").read_text(errors="ignore")]
    assert workers, "no worker process found"
    os.kill(workers[0], signal.SIGKILL)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 0, err
    assert "Traceback" not in err
    left = left_behind(kids)
    assert not left, f"processes left behind after a worker was killed: {left}"
    assert not (part / ".inflight").exists()
    assert_equal_runs(full_run, part)


@pytest.mark.parametrize("args,needle", [
    (["--density", "extreme"], "unknown density 'extreme'"),
    (["--density", "hard", "--method", "gat"], "unknown method 'gat'"),
    (["--density", "hard", "--trials", "0"], "--trials must be 1-"),
    (["--density", "hard", "--checkpoint", "missing.pt"], "checkpoint missing.pt does not exist"),
    (["--density", "hard", "--net", "README.md"], "README.md is not well-formed XML"),
    (["--density", "hard", "--net", "pyproject.toml.missing"], "pyproject.toml.missing does not exist; pass a SUMO .net.xml"),
    (["--density", "hard", "--workers", "0"], "--workers must be at least 1"),
    (["--ablation", "--method", "expert"], "--ablation runs gcil only"),
])
def test_bad_input_is_one_line_exit_2(tmp_path, args, needle):
    res = bench(*args, "--out", str(tmp_path / "x"))
    assert res.returncode == 2, res.stderr
    assert needle in res.stderr and len(res.stderr.strip().splitlines()) == 1, res.stderr
    assert "Traceback" not in res.stderr


ERROR_SCRIPT = r'''
import json
from sumo_bridge import TEST_NET
from evaluation.methods import MethodSpec
from evaluation.runner import Job, _STATE, run_job, trial_seed

class Boom:
    def act(self, obs, command):
        if obs.step > 5:
            raise RuntimeError("policy exploded")
        return 0.0, 0.5

bad = MethodSpec("blind")
_STATE["policies"] = {bad: Boom()}
job = lambda spec, i: Job(spec, "hard", "right", i, trial_seed(0, "hard", "right", i), str(TEST_NET),
                          "test", None, False)
rows = [run_job(job(bad, 0))[0], run_job(job(MethodSpec("expert"), 1))[0]]
print(json.dumps(rows))
'''


def test_a_trial_that_raises_is_an_error_row_and_the_worker_goes_on():
    res = subprocess.run([sys.executable, "-c", ERROR_SCRIPT], capture_output=True, text=True, timeout=120, cwd=REPO)
    assert res.returncode == 0, res.stderr
    failed, after = json.loads(res.stdout.strip().splitlines()[-1])
    assert failed["outcome"] == "error" and "RuntimeError: policy exploded" in failed["error"]
    assert after["outcome"] == "success" and after["error"] == ""  # a fresh SUMO for the next trial


def test_benchmark_needs_junction_when_a_net_has_several(tmp_path):
    from sumolib import checkBinary
    nodes, edges = [], []
    for name, cx in (("P", 0), ("Q", 500)):
        nodes.append(f'<node id="{name}" x="{cx}" y="0" type="priority"/>')
        for k, (dx, dy) in enumerate([(80, 0), (0, 80), (-80, 0), (0, -80)]):
            nodes.append(f'<node id="{name}{k}" x="{cx + dx}" y="{dy}"/>')
            edges += [f'<edge id="{name}{k}i" from="{name}{k}" to="{name}"/>',
                      f'<edge id="{name}{k}o" from="{name}" to="{name}{k}"/>']
    (tmp_path / "n.nod.xml").write_text("<nodes>" + "".join(nodes) + "</nodes>")
    (tmp_path / "n.edg.xml").write_text("<edges>" + "".join(edges) + "</edges>")
    subprocess.run([checkBinary("netconvert"), "-n", str(tmp_path / "n.nod.xml"), "-e", str(tmp_path / "n.edg.xml"),
                    "-o", str(tmp_path / "n.net.xml"), "--no-warnings"], check=True, capture_output=True)
    res = bench("--density", "easy", "--net", str(tmp_path / "n.net.xml"), "--out", str(tmp_path / "r"))
    assert res.returncode == 2 and "choose one with --junction ID" in res.stderr
    res = bench("--density", "easy", "--command", "left", "--method", "expert", "--trials", "1", "--workers", "1",
                "--net", str(tmp_path / "n.net.xml"), "--junction", "Q", "--out", str(tmp_path / "r"), "--quiet")
    assert res.returncode == 0, res.stderr
    run = json.loads((tmp_path / "r" / "run.json").read_text())
    assert run["config"]["junction"] == "Q"
