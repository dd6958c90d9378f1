"""Your own policy in the benchmark (--method module:factory or file.py:factory), and
watching a trial (python -m evaluation.watch). Real SUMO, real processes."""
import subprocess
import sys
import textwrap

import pandas as pd
import pytest
from PIL import Image

from helpers import REPO, bench

POLICY = textwrap.dedent("""
    from sumo_bridge.policies import BlindPolicy

    class MyBlind:  # the built-in blind driver, wrapped: a user policy with act()
        def __init__(self):
            self.inner = BlindPolicy()
            self.trial = None

        def reset(self, trial):
            self.trial = trial

        def act(self, obs, command):
            return self.inner.act(obs, command)

    def make():
        return MyBlind()

    def broken():
        raise RuntimeError("no weights here")

    def number():
        return 42
""")
ARGS = ["--density", "hard", "--command", "left", "right", "--trials", "3", "--workers", "2", "--quiet"]
KEY = ["density", "command", "trial"]


@pytest.fixture(scope="module")
def policy_file(tmp_path_factory):
    d = tmp_path_factory.mktemp("user")
    (d / "my_policies.py").write_text(POLICY)
    return d / "my_policies.py"


def _rows(out, method):
    t = pd.read_csv(out / "trials.csv", dtype=str).fillna("")
    t = t[t["method"] == method].sort_values(KEY).reset_index(drop=True)
    return t[KEY + ["seed", "outcome", "steps", "collision_kind", "sumo_collision_step"]]


def test_a_user_policy_meets_the_same_trials_as_the_built_in_it_wraps(policy_file, tmp_path):
    spec = f"{policy_file}:make"
    out = tmp_path / "run"
    res = bench(*ARGS, "--method", spec, "blind", "--out", str(out))
    assert res.returncode == 0, res.stderr
    mine, built_in = _rows(out, spec), _rows(out, "blind")
    assert len(mine) == 6
    pd.testing.assert_frame_equal(mine, built_in)
    summary = pd.read_csv(out / "summary.csv")
    assert set(summary["method"]) == {spec, "blind"}
    again = bench(*ARGS, "--method", spec, "blind", "--out", str(out), "--resume")
    assert again.returncode == 0, again.stderr
    pd.testing.assert_frame_equal(_rows(out, spec), mine)


def test_a_module_path_spec_imports_from_the_working_directory(policy_file, tmp_path):
    out = tmp_path / "run"
    res = subprocess.run([sys.executable, str(REPO / "evaluation" / "benchmark.py"), *ARGS[:4], "--trials", "1",
                          "--workers", "1", "--quiet", "--method", "my_policies:make", "--out", str(out)],
                         capture_output=True, text=True, timeout=300, cwd=policy_file.parent)
    assert res.returncode == 0, res.stderr
    assert set(pd.read_csv(out / "trials.csv")["method"]) == {"my_policies:make"}


@pytest.mark.parametrize("suffix,needle", [
    (":broken", "the factory raised RuntimeError: no weights here"),
    (":number", "returned int, which has no act"),
    (":nothere", "has no callable 'nothere'"),
    ("", None),
])
def test_bad_user_specs_are_one_line_exit_2(policy_file, tmp_path, suffix, needle):
    spec = f"{policy_file}{suffix}" if needle else "no_such_module_xyz:make"
    needle = needle or "cannot import 'no_such_module_xyz'"
    res = bench("--density", "easy", "--method", spec, "--trials", "1", "--out", str(tmp_path / "x"))
    assert res.returncode == 2
    assert needle in res.stderr and len(res.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "x").exists()


def test_missing_file_and_malformed_spec(tmp_path):
    for spec, needle in ((f"{tmp_path}/none.py:make", "no such file"), ("mod:", "module.path:factory")):
        res = bench("--density", "easy", "--method", spec, "--trials", "1", "--out", str(tmp_path / "x"))
        assert res.returncode == 2 and needle in res.stderr, res.stderr


def _watch(*args):
    return subprocess.run([sys.executable, "-m", "evaluation.watch", *args], capture_output=True, text=True,
                          timeout=300, cwd=REPO)


def test_watch_replays_a_trial_into_a_gif_and_checks_it_against_the_row(policy_file, tmp_path):
    out = tmp_path / "run"
    assert bench(*ARGS, "--method", "expert", "blind", "--out", str(out)).returncode == 0
    gif = tmp_path / "w.gif"
    res = _watch(str(out), "--scene", "hard-left", "--trial", "2", "--method", "blind", "--gif", str(gif),
                 "--every", "3", "--size", "120")
    assert res.returncode == 0, res.stderr
    assert "as in trials.csv" in res.stdout
    row = pd.read_csv(out / "trials.csv").query("method == 'blind' and command == 'left' and trial == 2").iloc[0]
    im = Image.open(gif)
    assert im.size == (120, 120)
    assert im.n_frames == row["steps"] // 3 + 1 + (1 if row["steps"] % 3 else 0)
    # the same frames as an MP4 (the video extra), at 10 / --every frames per second
    import imageio.v2 as iio
    mp4 = tmp_path / "w.mp4"
    res = _watch(str(out), "--scene", "hard-left", "--trial", "2", "--method", "blind", "--mp4", str(mp4),
                 "--every", "3", "--size", "120")
    assert res.returncode == 0, res.stderr
    reader = iio.get_reader(mp4)
    meta = reader.get_meta_data()
    assert meta["codec"] == "h264" and tuple(meta["size"]) == (120, 120) and abs(meta["fps"] - 10 / 3) < 0.01
    assert reader.count_frames() == im.n_frames
    reader.close()
    assert not list(tmp_path.glob("*.part*"))
    for args, needle in (((str(out), "--scene", "hard-left", "--mp4", "a.mp4", "--gif", "a.gif"), "give one of them"),
                         ((str(out), "--scene", "hard-left"), "choose one with --method"),
                         ((str(out), "--scene", "easy-left", "--method", "blind"), "no trial 0 of easy-left"),
                         ((str(out), "--scene", "hard-left", "--method", "gcil"), "no method 'gcil'"),
                         ((str(tmp_path), "--scene", "hard-left"), "not a benchmark results folder")):
        res = _watch(*args)
        assert res.returncode == 2 and needle in res.stderr, res.stderr
