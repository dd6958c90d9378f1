"""Authoring junctions and running on them (real netconvert, real SUMO in subprocesses)."""
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from helpers import AUTHOR, REPO, netconvert
BENCH = [sys.executable, str(REPO / "evaluation" / "benchmark.py")]

CASES = {
    "skew": ["--arms", "10", "70", "185", "250", "--lengths", "90", "110", "100", "120", "--radius", "7"],
    "tee": ["--arms", "0", "180", "270", "--lane-width", "3.5"],
    "twolane": ["--arms", "0", "90", "180", "270", "--lanes", "2", "--type", "right_before_left"],
}


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, timeout=300, cwd=REPO, **kw)


@pytest.fixture(scope="module")
def nets(tmp_path_factory):
    root = tmp_path_factory.mktemp("nets")
    out = {}
    for name, args in CASES.items():
        res = run(AUTHOR + ["new", "--name", name, "--out", str(root / name)] + args)
        assert res.returncode == 0, res.stderr
        out[name] = (root / name / f"{name}.net.xml", res.stdout)
    return out


def test_new_writes_plain_xml_params_and_a_net(nets):
    import json
    net, _ = nets["skew"]
    folder = net.parent
    for suffix in (".nod.xml", ".edg.xml", ".params.json"):
        assert (folder / f"skew{suffix}").exists()
    params = json.loads((folder / "skew.params.json").read_text())
    assert params["arms"] == [10.0, 70.0, 185.0, 250.0] and params["lengths"] == [90.0, 110.0, 100.0, 120.0]
    assert params["major"] == [10.0, 185.0]  # most nearly opposite without the ego's arm (250)
    from sumo_bridge.junction import Junction
    j = Junction.from_net(net)
    assert j.junction_type == "priority" and len(j.approaches) == 4


def test_check_reports_approaches_commands_and_densities(nets):
    _, out = nets["skew"]
    assert "4 approaches" in out and "<- ego" in out
    assert out.count("fits (") == 9
    _, tee = nets["tee"]
    assert "3 approaches" in tee
    assert tee.count("skipped: no forward movement") == 3  # the ego comes up the stem of the T
    assert "does not fit" not in out


def test_check_shows_how_start_ranges_adapt_to_a_short_arm(tmp_path):
    res = run(AUTHOR + ["new", "--name", "short", "--out", str(tmp_path), "--arms", "0", "90", "180", "270",
                        "--lengths", "100", "100", "100", "60"])
    assert res.returncode == 0, res.stderr
    lines = {ln.split()[0]: ln for ln in res.stdout.splitlines() if ln.split() and "-" in ln.split()[0]}
    # the ego's arm is short: its start range shrinks to leave room for its follower, which
    # is left out of the trials where it would start less than 15 m behind the ego
    status = lines["hard-forward"].split(None, 1)[1]
    assert status.startswith("fits (6-7 of 7 agents; up to 1 left out for room") and "ego x0." in status
    assert "fits (3 agents)" in lines["easy-forward"]  # no follower in easy scenes: nothing to shrink


def test_two_lanes_per_direction_are_reported(nets):
    _, two = nets["twolane"]
    assert "right_before_left" in two
    ego_line = next(line for line in two.splitlines() if "<- ego" in line)
    assert ego_line.split()[2] == "2"  # lanes on the ego's approach


@pytest.mark.parametrize("name", list(CASES))
def test_benchmark_runs_expert_and_gcil_on_an_authored_net(nets, tmp_path, name):
    net, _ = nets[name]
    res = run(BENCH + ["--density", "hard", "--net", str(net), "--method", "expert", "gcil", "--trials", "2",
                       "--workers", "2", "--out", str(tmp_path / "r"), "--quiet"])
    assert res.returncode == 0, res.stderr
    trials = pd.read_csv(tmp_path / "r" / "trials.csv")
    commands = {"skew": {"forward", "left", "right"}, "tee": {"left", "right"},
                "twolane": {"forward", "left", "right"}}[name]
    assert set(trials["command"]) == commands
    assert len(trials) == 2 * 2 * len(commands)
    assert (trials["outcome"] != "error").all(), trials["error"].tolist()
    assert str(net) in set(trials["net"])
    if name == "tee":
        assert "skipping forward" in res.stderr
    expert = trials[trials["method"] == "expert"]
    assert (expert["outcome"] == "success").mean() >= 0.5  # the scenes are drivable on this geometry
    plots = run([sys.executable, str(REPO / "evaluation" / "plots.py"), str(tmp_path / "r")])
    assert plots.returncode == 0, plots.stderr
    assert (tmp_path / "r" / "topdown_hard-left_trial0.png").exists()


def _cross(prefix: str, cx: float, node_type: str, arm: float = 60) -> tuple[list[str], list[str]]:
    nodes = [f'<node id="{prefix}" x="{cx}" y="0" type="{node_type}"/>']
    edges = []
    for k, (dx, dy) in enumerate([(arm, 0), (0, arm), (-arm, 0), (0, -arm)]):
        nodes.append(f'<node id="{prefix}{k}" x="{cx + dx}" y="{dy}"/>')
        edges += [f'<edge id="{prefix}{k}i" from="{prefix}{k}" to="{prefix}"/>',
                  f'<edge id="{prefix}{k}o" from="{prefix}" to="{prefix}{k}"/>']
    return nodes, edges


@pytest.fixture(scope="module")
def bad_nets(tmp_path_factory):
    root = tmp_path_factory.mktemp("bad")
    (root / "sig").mkdir()
    (root / "two").mkdir()
    n, e = _cross("C", 0, "traffic_light")
    signalled = netconvert(root / "sig", "<nodes>" + "".join(n) + "</nodes>", "<edges>" + "".join(e) + "</edges>")
    n1, e1 = _cross("P", 0, "priority")
    n2, e2 = _cross("Q", 500, "priority")
    several = netconvert(root / "two", "<nodes>" + "".join(n1 + n2) + "</nodes>",
                          "<edges>" + "".join(e1 + e2) + "</edges>")
    (root / "malformed.net.xml").write_text('<net version="1.20"><edge id="a"')
    (root / "routes.xml").write_text("<routes/>")
    return {"signalled": signalled, "several": several, "malformed": root / "malformed.net.xml",
            "notnet": root / "routes.xml"}


@pytest.mark.parametrize("case,extra,needle", [
    ("notnet", [], "is not a SUMO network"),
    ("malformed", [], "is not well-formed XML"),
    ("signalled", [], "has no unsignalled junction"),
    ("several", [], "several candidate junctions (P, Q); choose one with --junction"),
    ("several", ["--junction", "Z"], "junction 'Z' does not exist"),
])
def test_check_rejects_bad_networks_in_one_line(bad_nets, case, extra, needle):
    res = run(AUTHOR + ["check", str(bad_nets[case])] + extra)
    assert res.returncode == 2
    assert needle in res.stderr and len(res.stderr.strip().splitlines()) == 1, res.stderr


def test_check_accepts_a_chosen_junction_of_several(bad_nets):
    res = run(AUTHOR + ["check", str(bad_nets["several"]), "--junction", "Q"])
    assert res.returncode == 0, res.stderr
    assert "junction 'Q'" in res.stdout


@pytest.mark.parametrize("args,needle", [
    (["--arms", "0", "90"], "3 to 6 bearings"),
    (["--arms", "0", "10", "180"], "at least 30 degrees apart"),
    (["--arms", "0", "90", "180", "--type", "traffic_light"], "not an unsignalled junction type"),
    (["--arms", "0", "90", "180", "--lengths", "50", "60"], "one value or one per arm"),
    (["--arms", "0", "90", "180", "270", "--major", "45", "270"], "--major 45 is not one of the --arms bearings"),
])
def test_new_rejects_bad_parameters(tmp_path, args, needle):
    res = run(AUTHOR + ["new", "--name", "x", "--out", str(tmp_path / "x")] + args)
    assert res.returncode == 2
    assert needle in res.stderr and len(res.stderr.strip().splitlines()) == 1, res.stderr
