"""Hostile and careless input, run as a user runs the commands (real SUMO, real processes):
files handed around never run code, NaN never scores as driving, numpy and torch actions
play, a run never replaces what it reads."""
import json
import os
import shutil
import subprocess
import sys
import textwrap

import pandas as pd
import pytest
import torch

from helpers import BENCH as BENCH_CMD
from helpers import REPO, bench, one_line_exit_2

POLICIES = textwrap.dedent("""
    import math
    import threading
    import time

    import numpy as np
    import torch

    from sumo_bridge.policies import BlindPolicy

    class Wrapped:
        def __init__(self, convert):
            self.inner, self.convert = BlindPolicy(), convert

        def act(self, obs, command):
            return self.convert(self.inner.act(obs, command))

    def nan():
        return Wrapped(lambda a: (math.nan, a[1]))

    def inf():
        return Wrapped(lambda a: (a[0], math.inf))

    def huge():
        return Wrapped(lambda a: (10 ** 400, a[1]))

    def float32():
        return Wrapped(lambda a: (np.float32(a[0]), np.float32(a[1])))

    def array():
        return Wrapped(lambda a: np.array(a, dtype=np.float32))

    def tensor():
        return Wrapped(lambda a: torch.tensor(a))

    def blind():
        return Wrapped(lambda a: a)

    def loud():
        return Wrapped(lambda a: (a[0], 2.0))  # finite, out of range: applied clipped, counted

    def exits():
        raise SystemExit(0)

    def exits_in_act():
        def leave(a):
            raise SystemExit(0)
        return Wrapped(leave)


    class Stuck:
        def __init__(self, how):
            self.inner, self.how = BlindPolicy(), how

        def act(self, obs, command):
            if obs.step == 3:
                if self.how == "sleep":
                    time.sleep(3600)  # inside one call: the check between steps never comes
                while True:  # pure Python
                    pass
            return self.inner.act(obs, command)

    def sleeps():
        return Stuck("sleep")

    def spins():
        return Stuck("spin")

    def threaded():
        threading.Thread(target=time.sleep, args=(3600,), name="policy-helper").start()  # not a daemon
        return BlindPolicy()
""")
ONE = ["--density", "easy", "--command", "left", "--trials", "2", "--workers", "1", "--quiet"]


@pytest.fixture(scope="module")
def policies(tmp_path_factory):
    path = tmp_path_factory.mktemp("pol") / "pols.py"
    path.write_text(POLICIES)
    return path


def test_a_non_finite_action_is_an_error_row_naming_the_step(policies, tmp_path):
    out = tmp_path / "run"
    res = bench(*ONE, "--method", *(f"{policies}:{f}" for f in ("nan", "inf", "huge")), "--out", str(out))
    assert res.returncode == 3, res.stderr  # a run with error rows
    t = pd.read_csv(out / "trials.csv")
    assert len(t) == 6 and (t["outcome"] == "error").all(), t
    assert t["error"].str.contains("step 0: an action is").all(), t["error"]


def test_numpy_and_torch_actions_play_as_floats(policies, tmp_path):
    out = tmp_path / "run"
    res = bench(*ONE, "--method", *(f"{policies}:{f}" for f in ("float32", "array", "tensor", "blind", "loud")),
                "--out", str(out))
    assert res.returncode == 0, res.stderr
    t = pd.read_csv(out / "trials.csv")
    assert len(t) == 10 and (t["outcome"] != "error").all(), t["error"]
    # the same trials for every form of the action (float32 rounding may change a trajectory, never the loop)
    assert len({tuple(s) for s in t.groupby("method")["seed"].apply(list)}) == 1
    loud = t["method"].str.endswith(":loud")
    assert (t.loc[loud, "clamped_steps"] == t.loc[loud, "steps"]).all() and (t.loc[loud, "steps"] > 0).all()
    assert (t.loc[~loud, "clamped_steps"] == 0).all()
    note = [ln for ln in res.stderr.splitlines() if "outside [-1, 1]" in ln]
    assert len(note) == 1 and ":loud: " in note[0] and "in 2 trial(s)" in note[0], res.stderr


def test_a_trials_file_from_before_the_clamped_column_reads_it_as_empty(tmp_path):
    from evaluation.report import TRIAL_FIELDS, read_trials, write_csv
    row = {k: "" for k in TRIAL_FIELDS} | {"method": "blind", "density": "easy", "command": "left", "trial": "0",
                                           "seed": "7", "outcome": "success", "steps": "12", "clamped_steps": "3"}
    old = [k for k in TRIAL_FIELDS if k not in ("clamped_steps", "junction", "approach")]
    write_csv(tmp_path / "old.csv", old, [row])
    write_csv(tmp_path / "new.csv", TRIAL_FIELDS, [row])
    assert [r["clamped_steps"] for r in read_trials(tmp_path / "old.csv")] == [""]
    assert [r["clamped_steps"] for r in read_trials(tmp_path / "new.csv")] == ["3"]


def _nan_checkpoint(tmp_path, what):
    blob = torch.load(REPO / "gcil" / "checkpoints" / "paper" / "set-cil.pt", weights_only=True)
    if what == "weight":
        k = next(k for k in blob["state_dict"] if k.endswith("weight"))
        blob["state_dict"][k] = blob["state_dict"][k].clone().fill_(float("nan"))
    elif what == "scale":
        blob["state_dict"]["agent_scale"] = torch.zeros_like(blob["state_dict"]["agent_scale"])
    elif what == "graph":
        blob["graph"] = "bogus"
    else:
        blob["hparams"]["mlp_scale"] = float("nan")
    path = tmp_path / f"bad-{what}.pt"
    torch.save(blob, path)
    return path


@pytest.mark.parametrize("what,needle", [("weight", "NaN or infinite"), ("scale", "zero or negative feature scale"),
                                         ("graph", "with graph 'bogus'; it builds no graph"),
                                         ("hparam", "hyper-parameter mlp_scale is nan")])
def test_a_checkpoint_that_cannot_drive_is_refused_before_any_trial(tmp_path, what, needle):
    out = tmp_path / "run"
    res = bench(*ONE, "--method", "set-cil", "--checkpoint", str(_nan_checkpoint(tmp_path, what)), "--out", str(out))
    one_line_exit_2(res, needle)
    assert not (out / "trials.csv").exists()


def test_a_pickle_payload_in_a_bc_policy_file_never_runs(tmp_path):
    marker = tmp_path / "ran"

    class Payload:
        def __reduce__(self):
            return (open, (str(marker), "w"))
    evil = tmp_path / "evil.pt"
    torch.save({"n_in": 3, "payload": Payload()}, evil)
    env = {**os.environ, "BC_POLICY": str(evil)}
    res = subprocess.run([sys.executable, str(REPO / "evaluation" / "benchmark.py"), *ONE, "--method",
                          "examples/bc_expert.py:make", "--out", str(tmp_path / "run")],
                         capture_output=True, text=True, timeout=300, cwd=REPO, env=env)
    one_line_exit_2(res, "is not a policy written by examples/bc_expert.py")
    assert not marker.exists()


def test_a_factory_or_policy_that_exits_is_one_line_or_an_error_row(policies, tmp_path):
    one_line_exit_2(bench(*ONE, "--method", f"{policies}:exits", "--out", str(tmp_path / "a")),
                    "the factory raised SystemExit")
    one_line_exit_2(bench(*ONE, "--method", "sys:exit", "--out", str(tmp_path / "b")), "the factory raised SystemExit")
    res = bench(*ONE, "--method", f"{policies}:exits_in_act", "--out", str(tmp_path / "c"))
    assert res.returncode == 3, res.stderr
    t = pd.read_csv(tmp_path / "c" / "trials.csv")
    assert len(t) == 2 and (t["outcome"] == "error").all() and t["error"].str.startswith("SystemExit").all()


def test_watch_never_runs_code_a_results_folder_names(policies, tmp_path):
    out = tmp_path / "run"
    assert bench(*ONE, "--method", f"{policies}:blind", "--out", str(out)).returncode == 0
    shutil.copy(policies, tmp_path / "evil.py")
    marker = tmp_path / "ran"
    (tmp_path / "evil.py").write_text(f"open({str(marker)!r}, 'w')\n" + POLICIES)
    run = json.loads((out / "run.json").read_text())
    run["config"]["methods"][0]["method"] = f"{tmp_path / 'evil.py'}:blind"
    (out / "run.json").write_text(json.dumps(run))
    t = pd.read_csv(out / "trials.csv")
    t["method"] = f"{tmp_path / 'evil.py'}:blind"
    t.to_csv(out / "trials.csv", index=False)
    res = subprocess.run([sys.executable, "-m", "evaluation.watch", str(out), "--scene", "easy-left"],
                         capture_output=True, text=True, timeout=300, cwd=REPO)
    one_line_exit_2(res, "is a user's own policy (code); name it with --method")
    assert not marker.exists()


def test_watch_refuses_a_checkpoint_replaced_since_the_run(tmp_path):
    ck = tmp_path / "set-cil.pt"
    shutil.copy(REPO / "gcil" / "checkpoints" / "family" / "set-cil.pt", ck)
    out = tmp_path / "run"
    assert bench(*ONE, "--method", "set-cil", "--checkpoint", str(ck), "--no-traces", "--out", str(out)).returncode == 0
    shutil.copy(REPO / "gcil" / "checkpoints" / "paper" / "set-cil.pt", ck)
    res = subprocess.run([sys.executable, "-m", "evaluation.watch", str(out), "--scene", "easy-left"],
                         capture_output=True, text=True, timeout=300, cwd=REPO)
    one_line_exit_2(res, "has changed since the run")


@pytest.mark.parametrize("argv,needle", [
    (["-m", "gcil.train", "--data", "DATA", "--model", "gcil", "--out", "DATA"], "is the --data input"),
    (["-m", "evaluation.benchmark", "--density", "easy", "--out", ""], "--out is empty"),
])
def test_an_output_that_would_replace_an_input_is_refused(tmp_path, argv, needle):
    data = tmp_path / "demo.npz"
    data.write_bytes(b"precious")
    res = subprocess.run([sys.executable] + [str(data) if a == "DATA" else a for a in argv],
                         capture_output=True, text=True, timeout=300, cwd=tmp_path)
    one_line_exit_2(res, needle)
    assert data.read_bytes() == b"precious"
    assert not (tmp_path / "results").exists()


def test_tables_mark_an_unfinished_run(policies, tmp_path):
    out = tmp_path / "run"
    assert bench(*ONE, "--method", f"{policies}:blind", "--out", str(out)).returncode == 0
    run = json.loads((out / "run.json").read_text())
    run["finished"] = None
    (out / "run.json").write_text(json.dumps(run))
    res = subprocess.run([sys.executable, "-m", "evaluation.tables", str(out)], capture_output=True, text=True,
                         timeout=120, cwd=REPO)
    assert res.returncode == 0, res.stderr
    assert "run (unfinished)" in res.stdout and "did not complete" in res.stdout


CRASHER = textwrap.dedent("""
    import os
    import signal

    from sumo_bridge.policies import BlindPolicy

    class Crasher:  # segfaults its process on one trial seed, drives blind on the others
        def __init__(self):
            self.inner = BlindPolicy()

        def reset(self, trial):
            self.seed = trial.seed

        def act(self, obs, command):
            if self.seed == int(os.environ["CRASH_SEED"]):
                os.kill(os.getpid(), signal.SIGSEGV)
            return self.inner.act(obs, command)

    def make():
        return Crasher()
""")
THREE = ["--density", "easy", "--command", "left", "--trials", "3", "--quiet", "--no-traces"]


def _crash_env(tmp_path):
    from evaluation.runner import trial_seed
    (tmp_path / "crasher.py").write_text(CRASHER)
    return {**os.environ, "CRASH_SEED": str(trial_seed(0, "easy", "left", 1))}, f"{tmp_path / 'crasher.py'}:make"


def _bench_env(env, *args):
    return subprocess.run([sys.executable, str(REPO / "evaluation" / "benchmark.py"), *args], capture_output=True,
                          text=True, timeout=600, cwd=REPO, env=env)


def test_a_trial_whose_worker_dies_is_retried_then_an_error_row(tmp_path):
    env, method = _crash_env(tmp_path)
    out = tmp_path / "run"
    res = _bench_env(env, *THREE, "--workers", "2", "--method", method, "--out", str(out))
    assert res.returncode == 3, res.stderr  # finished, with one error row
    t = pd.read_csv(out / "trials.csv").set_index("trial")
    assert t.loc[1, "outcome"] == "error" and "worker process died playing this trial (4 times" in t.loc[1, "error"]
    assert (t.drop(index=1)["outcome"] != "error").all()
    assert not (out / ".inflight").exists()


def test_a_crash_of_the_main_process_is_not_repeated_on_resume(tmp_path):
    env, method = _crash_env(tmp_path)
    out = tmp_path / "run"
    first = _bench_env(env, *THREE, "--workers", "1", "--method", method, "--out", str(out))
    assert first.returncode < 0 or first.returncode > 128  # the process itself died (SIGSEGV)
    res = _bench_env(env, *THREE, "--workers", "1", "--method", method, "--out", str(out), "--resume")
    assert res.returncode == 3, res.stderr
    assert "were being played when an earlier process of this run died" in res.stderr
    t = pd.read_csv(out / "trials.csv").set_index("trial")
    assert t.loc[1, "outcome"] == "error" and "worker process died" in t.loc[1, "error"]
    assert len(t) == 3 and (t.drop(index=1)["outcome"] != "error").all()


def _bad_run_json(tmp_path, content):
    d = tmp_path / "folder"
    d.mkdir(exist_ok=True)
    (d / "run.json").write_text(content)
    (d / "trials.csv").write_text("method\n")
    return str(d)


@pytest.mark.parametrize("argv,needle", [
    (["-m", "gcil.train", "--data", "x.npz", "--model", "gcil", "--out", "y.pt", "--lr", "inf"], "--lr must be"),
    (["-m", "gcil.dagger", "--data", "x.npz", "--net", "networks/tee/tee.net.xml", "--val-net",
      "networks/five/five.net.xml", "--out", "TMP/none", "--resume"], "holds no DAgger run"),
    (["-m", "gcil.bench", "--agents", "100000"], "--agents must be 0-1000"),
    (["-m", "evaluation.envbench", "--seed", "-1"], "--seed non-negative"),
    (["-m", "evaluation.protocolbench", "--out", "TMP/file"], "is a file"),
    (["-m", "evaluation.watch", "RUNJSON:[]", "--scene", "easy-left"], "not a benchmark run record"),
    (["-m", "evaluation.watch", 'RUNJSON:{"config": {}}', "--scene", "easy-left"], "names no methods"),
    (["-m", "evaluation.watch", 'RUNJSON:{"config": "x"}', "--scene", "easy-left"], "no configuration"),
    (["-m", "evaluation.watch", "RUNJSON:\xff", "--scene", "easy-left"], "not a readable benchmark run record"),
    (["-m", "evaluation.watch", "RUNJSON:{}", "--scene", "easy-left", "--size", "100000"], "--size from 64"),
    (["-m", "evaluation.tables", "RUNJSON:[1, 2]"], "not a benchmark run record"),
    (["-m", "evaluation.plots", "TMP/traces"], "not a readable traces file"),
    (["-m", "gcil.validate", "gcil/checkpoints/family/set-cil.pt", "--val-net", "networks/tee/tee.net.xml",
      "--csv", "TMP"], "cannot write it"),
    (["-m", "gcil.ship", "--set", "paper", "--out", "TMP/prov"], "not readable JSON"),
    (["-m", "networks.family", "--count", "1", "--out", "/proc/nowhere"], "--out /proc/nowhere cannot be created"),
    (["-m", "gcil.collect", "--out", "/proc/demo.npz"], "cannot write in /proc"),
    (["-m", "gcil.dagger", "--data", "x.npz", "--net", "networks/tee/tee.net.xml", "--val-net",
      "networks/five/five.net.xml", "--out", "TMP/file"], "is a file"),
])
def test_bad_files_and_options_are_one_line(tmp_path, argv, needle, capfd, monkeypatch):
    """Each tool's own main(argv), in this process (the command minus the interpreter's start)."""
    (tmp_path / "file").write_text("x")
    (tmp_path / "prov").mkdir()
    (tmp_path / "prov" / "PROVENANCE.json").write_text("{")
    (tmp_path / "traces").mkdir()
    for name in ("trials.csv", "summary.csv", "run.json"):  # a real folder, its traces cut short
        shutil.copy(REPO / "results" / "ablation" / name, tmp_path / "traces" / name)
    (tmp_path / "traces" / "traces.csv.gz").write_bytes((REPO / "results" / "ablation" / "traces.csv.gz").read_bytes()[:500])
    args = []
    for a in argv:
        if a.startswith("RUNJSON:"):
            a = _bad_run_json(tmp_path, a[len("RUNJSON:"):])
        args.append(a.replace("TMP", str(tmp_path)))
    import importlib
    from types import SimpleNamespace
    monkeypatch.chdir(REPO)
    capfd.readouterr()
    try:
        rc = importlib.import_module(args[1]).main(args[2:])
    except SystemExit as exc:
        rc = exc.code
    res = SimpleNamespace(returncode=rc, stderr=capfd.readouterr().err)
    one_line_exit_2(res, needle)


def test_demonstrations_a_model_cannot_learn_from_are_refused(tmp_path):
    from gcil import dataset as D
    data = tmp_path / "demo.npz"
    res = subprocess.run([sys.executable, "-m", "gcil.collect", "--out", str(data), "--episodes", "1",
                          "--scenes", "train-right", "--quiet"], capture_output=True, text=True, timeout=300, cwd=REPO)
    assert res.returncode == 0, res.stderr
    ds = D.load(data)
    for name, change, needle in (("cmd", ("command", 7), "command indices must be"),
                                 ("nan", ("action", float("nan")), "action holds"),
                                 ("inf", ("ego_features", float("inf")), "ego_features holds")):
        arrays = {k: v.copy() for k, v in ds.arrays.items()}
        arrays[change[0]][0] = change[1]
        bad = tmp_path / f"{name}.npz"
        D.save(bad, arrays, ds.meta)
        res = subprocess.run([sys.executable, "-m", "gcil.train", "--data", str(bad), "--model", "set-cil", "--out",
                              str(tmp_path / f"{name}.pt"), "--iterations", "5", "--quiet"],
                             capture_output=True, text=True, timeout=300, cwd=REPO)
        one_line_exit_2(res, needle)
        assert not (tmp_path / f"{name}.pt").exists()


def test_a_failed_write_leaves_no_half_file_and_keeps_the_old_one(tmp_path):
    from sumo_bridge.cli import partial_file
    target = tmp_path / "data.npz"
    target.write_bytes(b"the good one")
    with pytest.raises(OSError):
        with partial_file(target) as tmp:
            tmp.write_bytes(b"half")
            raise OSError(28, "No space left on device")
    assert target.read_bytes() == b"the good one" and list(tmp_path.iterdir()) == [target]
    with partial_file(target) as tmp:
        tmp.write_bytes(b"new")
    assert target.read_bytes() == b"new" and list(tmp_path.iterdir()) == [target]


@pytest.mark.parametrize("argv,needle", [
    (["--density", "easy", "--executor", "ray", "--address", "bad:::", "--out", "TMP/run"], "is not host:port"),
    (["--density", "easy", "--executor", "ray", "--address", "127.0.0.1:1", "--out", "TMP/run"], "no Ray head"),
    (["--density", "easy", "--trials", "20000000", "--out", "TMP/run"], "--trials must be 1-100000"),
])
def test_a_bad_ray_address_or_plan_writes_nothing(tmp_path, argv, needle):
    res = bench(*[a.replace("TMP", str(tmp_path)) for a in argv])
    one_line_exit_2(res, needle)
    assert not (tmp_path / "run").exists()


def test_sigterm_is_one_line_and_exit_143(tmp_path):
    import signal
    import time
    proc = subprocess.Popen([sys.executable, str(REPO / "evaluation" / "benchmark.py"), "--density", "easy",
                             "--command", "left", "--method", "blind", "--trials", "100000", "--workers", "1",
                             "--quiet", "--no-traces", "--out", str(tmp_path / "run")],
                            cwd=REPO, stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True)
    time.sleep(4.0)  # a 100,000-trial plan: while it is built or its first trials play
    proc.send_signal(signal.SIGTERM)
    err = proc.communicate(timeout=120)[1]
    assert proc.returncode == 143, err
    assert "Traceback" not in err and "interrupted" in err


@pytest.mark.parametrize("edit,needle", [
    (lambda s: s.replace('id="A0_in_0" index="0" speed="13.89" length="90.80"',
                         'id="A0_in_0" index="0" speed="13.89" length="0.00"'), "has a lane of length 0.0 m"),
    (lambda s: s.replace('shape="100.00,1.60 9.20,1.60"', 'shape="9.20,1.60 9.20,1.60"'), "collapses to one point"),
])
def test_a_malformed_junction_is_one_line_in_check_and_benchmark(tmp_path, edit, needle):
    net = tmp_path / "bad.net.xml"
    net.write_text(edit((REPO / "networks" / "tee" / "tee.net.xml").read_text()))
    check = subprocess.run([sys.executable, "-m", "networks.author", "check", str(net)], capture_output=True,
                           text=True, timeout=120, cwd=REPO)
    one_line_exit_2(check, needle)
    one_line_exit_2(bench(*ONE, "--net", str(net), "--out", str(tmp_path / "run")), needle)


SLOW = textwrap.dedent("""
    import time

    from sumo_bridge.policies import BlindPolicy

    class Slow:
        def __init__(self):
            self.inner = BlindPolicy()

        def act(self, obs, command):
            time.sleep(0.2)
            return self.inner.act(obs, command)

    def make():
        return Slow()
""")


def test_a_trial_past_its_wall_clock_limit_is_an_error_row(tmp_path):
    (tmp_path / "slow.py").write_text(SLOW)
    out = tmp_path / "run"
    res = bench(*ONE, "--method", f"{tmp_path / 'slow.py'}:make", "--trial-wall-s", "1", "--out", str(out))
    assert res.returncode == 3, res.stderr
    t = pd.read_csv(out / "trials.csv")
    assert (t["outcome"] == "error").all() and t["error"].str.contains("more than its 1 s of wall-clock").all()
    assert json.loads((out / "run.json").read_text())["config"]["trial_wall_s"] == 1.0


def test_a_worker_stuck_inside_one_call_is_ended_and_its_trial_an_error_row(policies, tmp_path):
    out = tmp_path / "run"
    res = bench("--density", "easy", "--command", "left", "--trials", "2", "--workers", "2", "--quiet",
                "--method", f"{policies}:sleeps", "blind", "--trial-wall-s", "1", "--out", str(out), timeout=240)
    assert res.returncode == 3, res.stderr
    t = pd.read_csv(out / "trials.csv", keep_default_na=False)
    stuck = t[t["method"].str.endswith(":sleeps")]
    assert len(stuck) == 2 and (stuck["outcome"] == "error").all(), stuck
    assert stuck["error"].str.contains("inside one call of the policy or SUMO; its worker was ended").all()
    assert (t.loc[t["method"] == "blind", "outcome"] != "error").all() and len(t) == 4


def test_sigterm_ends_workers_stuck_in_pure_python(policies, tmp_path):
    import signal
    import time
    from helpers import children, left_behind
    proc = subprocess.Popen(BENCH_CMD + ["--density", "easy", "--command", "left", "--trials", "4", "--workers", "2",
                                         "--quiet", "--method", f"{policies}:spins", "--out", str(tmp_path / "run")],
                            cwd=REPO, stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True)
    deadline, inflight = time.time() + 60, tmp_path / "run" / ".inflight"
    while time.time() < deadline and len(list(inflight.glob("*"))) < 2:
        time.sleep(0.2)  # until both workers are inside their trials
    time.sleep(1.0)
    kids = children(proc.pid)
    proc.send_signal(signal.SIGTERM)
    err = proc.communicate(timeout=60)[1]
    assert proc.returncode == 143 and "Traceback" not in err, err
    assert kids and not left_behind(kids)


@pytest.mark.parametrize("workers", ["1", "2"])
def test_a_policy_thread_does_not_keep_the_run_alive(policies, tmp_path, workers):
    out = tmp_path / "run"
    res = bench(*ONE[:-3], "--workers", workers, "--quiet", "--method", f"{policies}:threaded", "--out", str(out),
                timeout=120)
    assert res.returncode == 0, res.stderr
    assert len(pd.read_csv(out / "trials.csv")) == 2
    if workers == "1":  # in this process: said; in workers: they are ended with the pool
        assert "thread(s) still running (policy-helper" in res.stderr


def test_a_folder_from_before_the_wall_clock_limit_resumes(policies, tmp_path):
    out = tmp_path / "run"
    assert bench(*ONE, "--method", f"{policies}:blind", "--out", str(out)).returncode == 0
    run = json.loads((out / "run.json").read_text())
    del run["config"]["trial_wall_s"]  # as an earlier version wrote it
    (out / "run.json").write_text(json.dumps(run))
    res = bench(*ONE, "--method", f"{policies}:blind", "--out", str(out), "--resume")
    assert res.returncode == 0, res.stderr
    res = bench(*ONE, "--method", f"{policies}:blind", "--out", str(out), "--resume", "--trial-wall-s", "5")
    one_line_exit_2(res, "another configuration")
