"""evaluation/failures.py: a benchmark folder's failures replayed with the expert asked along.
The kinds' rules on hand-made step traces (pure); the replay on a real run (real SUMO)."""
from __future__ import annotations

import csv
import shutil
import subprocess
import sys

import numpy as np
import pytest

from evaluation import failures as F
from helpers import REPO, bench, one_line_exit_2

DT = 0.1


def _shadow(speed, driver, expert):
    n = max(len(np.atleast_1d(x)) for x in (speed, driver, expert))
    return F.Shadow(*(np.broadcast_to(np.asarray(x, dtype=float), (n,)).copy() for x in (speed, driver, expert)), DT)


def test_a_timeout_standing_where_the_expert_goes_is_the_drivers_deadlock():
    # 10 s rolling up, then 30 s standing: the expert asked pulls away in 20 of the 30 s
    speed = np.r_[np.full(100, 5.0), np.zeros(300)]
    expert = np.r_[np.full(100, 0.3), np.zeros(100), np.ones(200)]
    row = F.classify("timeout", _shadow(speed, np.zeros(400), expert))
    assert row["kind"] == "stood where the expert goes"
    assert row["stand_s"] == pytest.approx(30.0) and row["stand_expert_goes_s"] == pytest.approx(20.0)
    # the same standing with the expert going only 10 of the 30 s: it waits with the driver
    expert = np.r_[np.full(100, 0.3), np.zeros(200), np.ones(100)]
    assert F.classify("timeout", _shadow(speed, np.zeros(400), expert))["kind"] == "waited with the expert"


def test_collision_kinds_read_the_last_three_seconds():
    # crawling at 0.3 m/s into contact, the expert asking full throttle throughout: in the way
    row = F.classify("collision", _shadow(np.full(200, 0.3), np.zeros(200), np.ones(200)))
    assert row["kind"] == "hesitated in the way" and row["contact_speed_mps"] == pytest.approx(0.3)
    # at 4 m/s, holding back (throttle 0.2 against the expert's 1.0) for 1 s of the last 3: hesitated too
    driver = np.full(200, 0.9)
    driver[-15:-5] = 0.2
    row = F.classify("collision", _shadow(np.full(200, 4.0), driver, np.ones(200)))
    assert row["kind"] == "hesitated in the way" and row["slower_s"] == pytest.approx(1.0)
    # 0.9 s of it at that speed is not
    driver[-15] = 0.9
    assert F.classify("collision", _shadow(np.full(200, 4.0), driver, np.ones(200)))["kind"] == "other collision"
    # the same, but the expert braked once 2.9 s before contact: no longer "in the way"
    expert = np.ones(200)
    expert[-29] = -0.5
    assert F.classify("collision", _shadow(np.full(200, 0.3), np.zeros(200), expert))["kind"] == "other collision"
    # the driver accelerating while the expert brakes for 0.5 s of the last 3 s: it went where the expert holds
    expert, driver = np.ones(200), np.ones(200)
    expert[-5:] = -1.0
    row = F.classify("collision", _shadow(np.full(200, 6.0), driver, expert))
    assert row["kind"] == "went where the expert holds"
    assert row["override_s"] == pytest.approx(0.5) and row["expert_brake_s"] == pytest.approx(0.5)
    # 0.4 s of it is not enough; braking before the last 3 s is not looked at
    expert = np.ones(200)
    expert[-4:] = -1.0
    expert[:150] = -1.0
    assert F.classify("collision", _shadow(np.full(200, 6.0), driver, expert))["kind"] == "other collision"
    # both braking at speed: other
    assert F.classify("collision", _shadow(np.full(200, 6.0), -np.ones(200), -np.ones(200)))["kind"] == \
        "other collision"


def test_left_expert_at_is_the_start_of_the_first_full_second_apart():
    driver, expert = np.zeros(100), np.zeros(100)
    expert[20:28] = 1.0  # 0.8 s apart: not yet
    expert[40:60] = 1.0  # 2 s apart from 4.0 s
    assert F.left_expert_at(_shadow(np.zeros(100), driver, expert)) == pytest.approx(4.0)
    assert F.left_expert_at(_shadow(np.zeros(100), driver, driver)) is None


def _rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def _failures(*args):
    return subprocess.run([sys.executable, "-m", "evaluation.failures", *args], capture_output=True, text=True,
                          timeout=300, cwd=REPO)


@pytest.fixture(scope="module")
def blind_run(tmp_path_factory):
    """The blind driver and the expert on the test junction's hard scenes, one trial per approach."""
    out = tmp_path_factory.mktemp("failures") / "run"
    assert bench("--density", "hard", "--method", "blind", "expert", "--trials", "1", "--workers", "1", "--quiet",
                 "--no-traces", "--out", str(out)).returncode == 0
    return out


def test_every_failure_of_a_real_run_is_replayed_as_played_and_a_rerun_adds_nothing(blind_run, tmp_path):
    out = tmp_path / "run"
    shutil.copytree(blind_run, out)
    trials = _rows(out / "trials.csv")
    failed = [r for r in trials if r["method"] == "blind" and r["outcome"] in ("collision", "timeout")]
    assert failed  # the blind driver fails some of the hard scenes on the test junction
    res = _failures(str(out), "--method", "blind", "--quiet")
    assert res.returncode == 0, res.stderr
    rows = _rows(out / "failures.csv")
    assert len(rows) == len(failed)
    key = ("density", "command", "trial", "approach", "seed", "outcome")
    assert {tuple(r[k] for k in key) for r in failed} == {tuple(r[k] for k in key) for r in rows}
    assert all(r["replay_matches"] == "True" for r in rows), rows
    assert all(r["kind"] in F.KINDS and r["expert_intent"] == "known" for r in rows)
    # a blind driver hits traffic it does not look at: the expert, asked along, brakes before most contacts
    assert sum(r["kind"] == "went where the expert holds" for r in rows) >= len(rows) / 2, rows
    assert "blind" in res.stdout and "went where the expert holds" in res.stdout
    res = _failures(str(out), "--method", "blind", "--quiet")
    assert res.returncode == 0 and len(_rows(out / "failures.csv")) == len(failed)
    # the other expert is another table's worth of rows, the first ones kept
    res = _failures(str(out), "--method", "blind", "--expert-intent", "any", "--limit", "1", "--quiet")
    assert res.returncode == 0, res.stderr
    both = _rows(out / "failures.csv")
    assert len(both) == len(failed) + 1 and both[:len(failed)] == rows and both[-1]["expert_intent"] == "any"


@pytest.mark.parametrize("extra,needle", [
    ([], "holds no learned method; name the methods with --method"),
    (["--method", "gcil"], "no method 'gcil'"),
    (["--method", "blind", "--limit", "0"], "--limit must be at least 1"),
    (["--method", "blind", "--out", "FOREIGN"], "is not a table evaluation.failures wrote"),
])
def test_bad_requests_are_one_line(blind_run, tmp_path, extra, needle):
    out = tmp_path / "run"
    shutil.copytree(blind_run, out)
    foreign = tmp_path / "foreign.csv"
    foreign.write_text("a,b\n1,2\n")
    one_line_exit_2(_failures(str(out), *[str(foreign) if a == "FOREIGN" else a for a in extra]), needle)
