"""City networks (real netconvert / netgenerate nets, real SUMO): arms chained over several
edges, lane permissions, the start-speed cap, every approach as the ego's, the coverage
table, and check and benchmark agreeing on every junction of a generated city."""
import csv
import subprocess
import sys

import pytest

from sumo_bridge.config import TrialConfig
from sumo_bridge.episode import run_trial
from sumo_bridge.expert import ExpertPolicy
from sumo_bridge.junction import ARM_CHAIN_M, Junction, junction_ids
from sumo_bridge.scenes import get_scene, make_trial, scene_fit

from helpers import AUTHOR, REPO, bench, netconvert, one_line_exit_2


def _edge(eid, a, b, speed="13.89"):
    return f'<edge id="{eid}" from="{a}" to="{b}" numLanes="1" speed="{speed}"/>'


@pytest.fixture(scope="module")
def chained(tmp_path_factory):
    """A four-arm priority junction C whose south arm is three edges (nodes G1, G2 are
    geometry nodes 20 m apart, 60 m in all), whose east arm is a slow street (3 m/s) and
    whose west arm has a bus-only lane beside a lane bicycles may not use."""
    nodes = ['<node id="C" x="0" y="0" type="priority"/>', '<node id="G2" x="0" y="-20" type="priority"/>',
             '<node id="G1" x="0" y="-40" type="priority"/>', '<node id="S" x="0" y="-60"/>',
             '<node id="N" x="0" y="100"/>', '<node id="E" x="100" y="0"/>', '<node id="W" x="-100" y="0"/>']
    edges = [_edge("s3", "S", "G1"), _edge("s2", "G1", "G2"), _edge("s1", "G2", "C"),
             _edge("-s1", "C", "G2"), _edge("-s2", "G2", "G1"), _edge("-s3", "G1", "S"),
             _edge("nin", "N", "C"), _edge("nout", "C", "N"),
             _edge("ein", "E", "C", speed="3.0"), _edge("eout", "C", "E", speed="3.0"),
             '<edge id="win" from="W" to="C" numLanes="2" speed="13.89"><lane index="0" allow="bus"/>'
             '<lane index="1" disallow="bicycle"/></edge>', _edge("wout", "C", "W")]
    return netconvert(tmp_path_factory.mktemp("chained"), "<nodes>" + "".join(nodes) + "</nodes>",
                      "<edges>" + "".join(edges) + "</edges>")


def test_an_arm_chains_its_edges_and_vehicles_start_anywhere_on_it(chained, sim):
    j = Junction.from_net(chained, "C")
    south = j.approach("s1")
    assert south.lane_length_m < 20.0 < 45.0 < south.length_m < ARM_CHAIN_M  # one edge is short, the arm is not
    move = south.movements["left"]
    assert move.edges[:3] == ("s3", "s2", "s1") and move.from_edge == "s1" and move.approach_lane == "s1_0"
    assert move.entry_s_m == pytest.approx(south.length_m)
    # what ends it short of ARM_CHAIN_M, by name (check's refusals say it); the exit north is long enough
    assert move.arm_end.startswith("dead end S (") and move.exit_end == ""
    # the ego starts 25-32 m before the stop line: on s2 or s3, not on the 15 m approach edge
    spec = make_trial(get_scene("easy-left"), j, 3, ego="s1")
    edge, _, pos = move.locate(spec.ego_depart_pos_m)
    assert edge in ("s2", "s3") and pos >= 0.0
    res = run_trial(sim, spec, ExpertPolicy(), trial_cfg=TrialConfig())
    assert res.outcome == "success", res  # SUMO took the chained route and the goal lies on the exit
    # the goal and the off-route rule follow the exit: the exit north is one 100 m edge
    assert spec.movement.edges[-1] in ("wout",) and spec.goal_s_m > spec.movement.exit_s_m


def test_movements_use_only_lanes_their_class_may_use(chained):
    j = Junction.from_net(chained, "C")
    west = j.approach("win")
    assert all(m.approach_lane == "win_1" for m in west.movements.values())  # lane 0 is bus-only
    assert j.allows(west.movements["forward"], "passenger") and not j.allows(west.movements["forward"], "bicycle")
    # the opposite arm of an ego from the east is the west: its bicycle (hard-left agent 4) is not placed
    fit = scene_fit(get_scene("hard-left"), j, "ein")
    kinds = [a.vtype for a, ok in zip(get_scene("hard-left").agents, fit.placed) if a.role == "opposite" and ok]
    assert "bicycle" not in kinds and kinds  # the cars and the van still come from there
    for seed in range(10):
        spec = make_trial(get_scene("hard-left"), j, seed, ego="ein")
        for a in spec.agents:
            assert j.allows(a.movement, {"bicycle": "bicycle", "car": "passenger", "van": "delivery",
                                         "truck": "truck", "motorcycle": "motorcycle"}[a.vtype])


def test_the_ego_starts_no_faster_than_its_street_allows(chained):
    j = Junction.from_net(chained, "C")
    speeds = [make_trial(get_scene("easy-right"), j, seed, ego="ein").ego_speed_mps for seed in range(20)]
    assert max(speeds) <= 3.0 + 1e-9 and min(speeds) > 0.0
    fast = [make_trial(get_scene("easy-right"), j, seed, ego="nin").ego_speed_mps for seed in range(20)]
    assert max(fast) > 5.0  # the preset's 5-8 m/s where the street allows it


def test_a_node_of_the_arm_just_ahead_slows_only_sumos_insertion_not_the_egos_start(chained, sim):
    """The south arm crosses geometry nodes G2 (20 m before C) and G1: an ego drawn to
    start on a node is moved to just before it, where SUMO's insertion check wants a speed
    it could stop from before the node. That speed is SUMO's alone: the ego's own model
    starts at the scene's speed (before, every such trial started nearly standing, 35 m
    out, and a learned driver seen so never started)."""
    from sumo_bridge.episode import TrialLoop
    j = Junction.from_net(chained, "C")
    move = j.ego_approach("s1").movements["left"]
    specs = [make_trial(get_scene("easy-left"), j, seed, ego="s1") for seed in range(30)]
    held = [s for s in specs if s.ego_insert_speed_mps is not None]
    assert len(held) >= 20  # 25-32 m before C: G2 is 5-12 m ahead
    for spec in held:
        assert spec.ego_insert_speed_mps < spec.ego_speed_mps and 5.0 <= spec.ego_speed_mps <= 8.0  # the preset's
        assert spec.ego_insert_speed_mps == pytest.approx(j.start_speed_cap(move, spec.ego_depart_pos_m))
    north = [make_trial(get_scene("easy-left"), j, seed, ego="nin") for seed in range(10)]
    assert all(s.ego_insert_speed_mps is None for s in north)  # a one-edge arm: no node before the junction
    spec = held[0]
    loop = TrialLoop(sim, spec, trial_cfg=TrialConfig())
    assert loop.ego.speed == spec.ego_speed_mps  # inserted slower by SUMO, started at the scene's speed
    assert run_trial(sim, spec, ExpertPolicy(), trial_cfg=TrialConfig()).outcome == "success"


def test_every_approach_takes_the_ego_role_and_the_others_follow(chained):
    j = Junction.from_net(chained, "C")
    for a in j.approaches:
        roles = j.roles(j.ego_approach(a.edge_id))
        assert roles["behind"] is a
        assert {r.edge_id for r in roles.values()} == {b.edge_id for b in j.approaches}  # four arms: all used
    roles = j.roles(j.ego_approach("s1"))
    assert (roles["right"].edge_id, roles["opposite"].edge_id, roles["left"].edge_id) == ("ein", "nin", "win")


@pytest.fixture(scope="module")
def city(tmp_path_factory):
    """A small random city from netgenerate (seeded): short uneven edges, lane counts and
    priorities drawn at random."""
    from sumolib import checkBinary
    out = tmp_path_factory.mktemp("city") / "city.net.xml"
    subprocess.run([checkBinary("netgenerate"), "--rand", "--rand.iterations", "14", "--seed", "7",
                    "--default-junction-type", "priority", "--no-turnarounds", "true", "--rand.min-distance", "20",
                    "--rand.max-distance", "80", "--rand.random-lanenumber", "true", "--rand.random-priority", "true",
                    "--geometry.remove", "false", "-o", str(out), "--no-warnings"], check=True, capture_output=True)
    return out


def test_check_and_benchmark_agree_on_every_junction_of_a_generated_city(city, tmp_path):
    table = tmp_path / "cov.csv"
    res = subprocess.run(AUTHOR + ["check", str(city), "--all", "--csv", str(table)], capture_output=True,
                         text=True, timeout=120, cwd=REPO)
    assert res.returncode == 0, res.stderr
    total = res.stdout.strip().splitlines()[-2]
    assert total.startswith("total: ") and "can be played" in total
    rows = list(csv.DictReader(open(table)))
    assert {r["junction"] for r in rows} == set(junction_ids(city)) and len(junction_ids(city)) >= 4
    assert all(r["reason"] for r in rows if r["status"] == "cannot")  # every refusal says why
    playable = {(r["junction"], r["approach"], r["scene"]) for r in rows
                if r["status"] in ("fits", "scaled") and r["scene"].startswith("easy-")}
    assert len(playable) >= 10
    out = tmp_path / "b"
    res = bench("--net", str(city), "--junction", "all", "--ego-approach", "all", "--density", "easy",
                "--method", "expert", "--trials", "1", "--out", str(out), "--quiet", timeout=600)
    assert res.returncode == 0, res.stderr[-500:]
    played = list(csv.DictReader(open(out / "trials.csv")))
    assert {(r["junction"], r["approach"], r["scene"]) for r in played} == playable
    assert not [r for r in played if r["outcome"] == "error"]
    assert sum(r["outcome"] == "success" for r in played) >= 0.9 * len(played)
    by_junction = list(csv.DictReader(open(out / "summary_by_junction.csv")))
    assert {r["junction"] for r in by_junction} == {r["junction"] for r in played}
    assert all(r["junction_type"] and int(r["arms"]) >= 3 for r in by_junction)
    assert "junction kind" in res.stdout


@pytest.mark.parametrize("argv, needle", [
    (["--junction", "nosuch", "alsonot"], "are not candidate junctions"),
    (["--junction", "all", "--sample", "0"], "--sample must be at least 1"),
    (["--junction", "all", "--ego-approach", "nosuch"], "--ego-approach EDGE names one junction"),
])
def test_bad_site_options_are_one_line(city, tmp_path, argv, needle):
    one_line_exit_2(bench("--net", str(city), "--density", "easy", "--method", "blind", "--out",
                          str(tmp_path / "o"), *argv), needle)
    assert not (tmp_path / "o").exists()


def test_an_unknown_approach_is_one_line_in_benchmark_and_check(chained, tmp_path):
    one_line_exit_2(bench("--net", str(chained), "--junction", "C", "--ego-approach", "nosuch", "--density", "easy",
                          "--method", "blind", "--out", str(tmp_path / "o")), "is not an approach of junction")
    res = subprocess.run(AUTHOR + ["check", str(chained), "--junction", "C", "--ego-approach", "nosuch"],
                         capture_output=True, text=True, timeout=60, cwd=REPO)
    one_line_exit_2(res, "is not an approach of junction")


def test_collect_and_the_env_play_any_junction_and_approach(city, tmp_path):
    import numpy as np

    from gcil.env import JunctionEnv
    from sumo_bridge.junction import Junction
    out = tmp_path / "d.npz"
    res = subprocess.run([sys.executable, "-m", "gcil.collect", "--net", str(city), "--junction", "all", "--sample",
                          "2", "--ego-approach", "all", "--scenes", "easy-left", "--episodes", "1", "--out", str(out),
                          "--quiet"], capture_output=True, text=True, timeout=300, cwd=REPO)
    assert res.returncode == 0, res.stderr[-400:]
    data = np.load(out)
    import json
    meta = json.loads(str(data["meta"]))
    assert len(meta["sites"]) >= 4 and {s[1] for s in meta["sites"]} and all(s[2] for s in meta["sites"])
    jid = junction_ids(city)[0]
    edge = Junction.from_net(city, jid).approaches[-1].edge_id
    env = JunctionEnv(net=city, junction=jid, scene="random", ego_approach=edge, expert=False)
    try:
        env.reset(seed=3)
        assert env.spec_trial.movement.from_edge == edge
    finally:
        env.close()


def test_a_start_moved_off_a_node_ends_outside_every_node():
    """Random arms of short edges and nodes (pure, no SUMO): the start rule always ends, and
    a front never stays inside a node nor within the clearance before it."""
    import random

    import numpy as np

    from sumo_bridge.geometry import Polyline
    from sumo_bridge.junction import NODE_CLEARANCE_M, Movement
    rng = random.Random(0)
    for _ in range(500):
        spans, s = [], 0.0
        for k in range(rng.randint(1, 6)):
            for lane, size, normal in ((f"e{k}_0", rng.uniform(0.1, 15), True), (f":n{k}_0", rng.uniform(0.5, 20), False)):
                spans.append((lane, s, s + size, normal))
                s += size
        spans.append(("a_0", s, s + rng.uniform(0.1, 15), True))
        entry = spans[-1][2]
        m = Movement("forward", "a", "x", tuple(x[0] for x in spans), Polyline(np.array([[0.0, 0.0], [entry, 0.0]])),
                     entry, entry + 10.0, (), len(spans) - 1, tuple(spans))
        for _ in range(5):
            front = m.depart_s(rng.uniform(0.0, entry), rng.choice([0.0, 4.5, -np.inf]), rng.choice([0.0, 4.5, 7.5]))
            assert not any(a - NODE_CLEARANCE_M < front < b for _, a, b, normal in spans if not normal)


def test_an_agent_too_close_in_front_of_the_ego_is_left_out_not_the_scene(chained):
    from sumo_bridge.scenes import MIN_START_GAP_M, AgentPlan, _separate
    m = Junction.from_net(chained).ego_approach("s1").movements["forward"]
    ego = m.entry_s_m - 25.0
    close = AgentPlan("agent0", "car", m, ego + 2.0, None, False)  # overlaps the ego
    far = AgentPlan("agent1", "car", m, ego + 4.5 + MIN_START_GAP_M + 5.0, None, False)
    behind = AgentPlan("agent2", "car", m, ego - 1.0, None, False)  # pushed back behind the ego
    kept = {a.vehicle_id: a for a in _separate([close, far, behind], m.approach_lane, ego)}
    assert set(kept) == {"agent1", "agent2"}
    assert kept["agent1"].depart_pos_m == far.depart_pos_m
    assert 4.5 <= kept["agent2"].depart_pos_m <= ego - 4.5 - MIN_START_GAP_M + 1e-9


def test_validate_plays_every_approach_of_a_city_junction_that_check_says_fits(city, tmp_path):
    from gcil.shipped import shipped_checkpoint
    from sumo_bridge.scenes import coverage
    jid = junction_ids(city)[0]
    playable = [r for r in coverage(city, [jid], "all") if r["status"] in ("fits", "scaled")]
    out = tmp_path / "val.csv"
    res = subprocess.run([sys.executable, "-m", "gcil.validate", str(shipped_checkpoint("gcil")), "--val-net", str(city),
                          "--junction", jid, "--ego-approach", "all", "--trials", "1", "--csv", str(out)],
                         capture_output=True, text=True, timeout=300, cwd=REPO)
    assert res.returncode == 0, res.stderr[-400:]
    row = next(csv.DictReader(out.open()))
    assert playable and int(row["val_trials"]) == len(playable)


@pytest.mark.parametrize("east_m, west_m", [(100, 100), (6, 100), (6, 6)])
def test_a_short_street_fed_by_turns_only_chains_through_the_right_turn(tmp_path, east_m, west_m):
    """C's south arm is a 15 m street from X, where a through road (W-X-E) crosses: no
    straight-on road leads into it, so it continues through the right turn in (from E),
    through the left turn in (from W) where E is a stub shorter than TURN_FEEDER_M, and
    ends at X where both are."""
    from sumo_bridge.junction import SHORT_ARM_M, TURN_FEEDER_M
    nodes = ['<node id="C" x="0" y="0" type="priority"/>', '<node id="X" x="0" y="-15" type="priority"/>',
             f'<node id="W" x="{-west_m}" y="-15"/>', f'<node id="E" x="{east_m}" y="-15"/>',
             '<node id="N" x="0" y="100"/>', '<node id="CE" x="100" y="0"/>', '<node id="CW" x="-100" y="0"/>']
    edges = [_edge("we", "W", "X"), _edge("ew", "E", "X"), _edge("xw", "X", "W"), _edge("xe", "X", "E"),
             _edge("xc", "X", "C"), _edge("cx", "C", "X"), _edge("nin", "N", "C"), _edge("nout", "C", "N"),
             _edge("ein", "CE", "C"), _edge("eout", "C", "CE"), _edge("win", "CW", "C"), _edge("wout", "C", "CW")]
    net = netconvert(tmp_path, "<nodes>" + "".join(nodes) + "</nodes>", "<edges>" + "".join(edges) + "</edges>")
    j = Junction.from_net(net, "C")
    south = j.ego_approach("xc").movements["forward"]
    assert SHORT_ARM_M > 15.0 and 6 < TURN_FEEDER_M < 100
    if east_m == 100:
        assert south.edges[:2] == ("ew", "xc") and south.entry_s_m > 100.0  # through the right turn from E
        assert south.route_from("ew")[:2] == ("ew", "xc")
    elif west_m == 100:
        assert south.edges[:2] == ("we", "xc") and south.entry_s_m > 100.0  # E is a stub: the left turn from W
    else:
        assert south.edges[0] == "xc" and south.entry_s_m < 16.0  # both are stubs: the arm ends at X
        assert south.arm_end == "node X, which feeds it by turns only, none from a road that will do"
        reason = scene_fit(get_scene("easy-forward"), j, "xc").reason
        assert "is too short for its start" in reason and reason.endswith("; its arm begins at " + south.arm_end)


@pytest.mark.parametrize("north", ["tee", "dead-end"])
def test_an_exit_too_short_for_the_goal_turns_at_a_tee_and_is_refused_at_a_dead_end(tmp_path, north, sim):
    """C's north exit is a street of a few metres that ends at X: where a road crosses
    there (a T just past the junction) the exit follows the right turn, so the ego's goal
    lies 25 m past C as on any junction; where X is the network's edge there is no room for
    a goal past the junction (before, it lay on the junction itself) and check, the scene
    builder and the benchmark refuse the ego's scenes that leave north, naming the exit."""
    from sumo_bridge.errors import SceneError
    from sumo_bridge.junction import GOAL_END_MARGIN_M, MIN_GOAL_PAST_M
    from sumo_bridge.scenes import EGO_TYPE
    assert MIN_GOAL_PAST_M == EGO_TYPE[1] / 2 + TrialConfig().goal_tolerance_m  # the whole ego off the junction
    nodes = ['<node id="C" x="0" y="0" type="priority"/>', '<node id="X" x="0" y="10" type="priority"/>',
             '<node id="S" x="0" y="-100"/>', '<node id="E" x="100" y="0"/>', '<node id="W" x="-100" y="0"/>']
    edges = [_edge("sin", "S", "C"), _edge("sout", "C", "S"), _edge("ein", "E", "C"), _edge("eout", "C", "E"),
             _edge("win", "W", "C"), _edge("wout", "C", "W"), _edge("nout", "C", "X")]
    if north == "tee":
        nodes += ['<node id="XE" x="100" y="10"/>', '<node id="XW" x="-100" y="10"/>']
        edges += [_edge("xe", "X", "XE"), _edge("xw", "X", "XW"), _edge("exx", "XE", "X"), _edge("wxx", "XW", "X")]
    net = netconvert(tmp_path, "<nodes>" + "".join(nodes) + "</nodes>", "<edges>" + "".join(edges) + "</edges>")
    j = Junction.from_net(net, "C")
    move = j.ego_approach("sin").movements["forward"]
    room = move.path.length - GOAL_END_MARGIN_M - move.exit_s_m
    preset = get_scene("easy-forward")
    if north == "tee":
        assert move.edges[-2:] == ("nout", "xe") and room > TrialConfig().goal_past_junction_m  # the right turn at X
        spec = make_trial(preset, j, 3, ego="sin")
        assert spec.goal_s_m == pytest.approx(move.exit_s_m + TrialConfig().goal_past_junction_m)
        assert run_trial(sim, spec, ExpertPolicy(), trial_cfg=TrialConfig()).outcome == "success"
        assert not scene_fit(preset, j, "sin").reason
        return
    assert move.edges[-1] == "nout" and 0.0 < room < MIN_GOAL_PAST_M
    reason = scene_fit(preset, j, "sin").reason
    assert "the ego's exit 'nout' ends" in reason and "too soon for its goal" in reason
    assert "at dead end X (nothing leads on" in reason  # what ends the exit, by name
    with pytest.raises(SceneError, match="the ego's exit 'nout'"):
        make_trial(preset, j, 3, ego="sin")
    assert not scene_fit(get_scene("easy-left"), j, "sin").reason  # the west exit is long: its scenes still play
    table = tmp_path / "cov.csv"
    res = subprocess.run(AUTHOR + ["check", str(net), "--all", "--csv", str(table)], capture_output=True,
                         text=True, timeout=120, cwd=REPO)
    assert res.returncode == 0, res.stderr
    lines = res.stdout.strip().splitlines()
    assert "the ego's exit too short: " in next(ln for ln in lines if ln.startswith("total:"))
    ends = next(ln for ln in lines if ln.startswith("what ends the arms and exits too short"))
    rows = {(r["approach"], r["scene"]): r for r in csv.DictReader(open(table))}
    north = [r for r in rows.values() if r["status"] == "cannot"]
    assert north and all("exit 'nout'" in r["reason"] for r in north)  # every approach's scenes that leave north
    assert ends.endswith(f": a dead end: {len(north)}")
    assert rows[("sin", "easy-forward")]["status"] == "cannot" and rows[("sin", "easy-left")]["status"] != "cannot"
    # one junction named: the scene is refused before any trial, one line; over every junction it is left out
    res = bench("--net", str(net), "--junction", "C", "--ego-approach", "sin", "--density", "easy",
                "--method", "expert", "--trials", "1", "--out", str(tmp_path / "one"), "--quiet", timeout=300)
    assert res.returncode == 2 and len(res.stderr.strip().splitlines()) == 1 and "the ego's exit 'nout'" in res.stderr
    out = tmp_path / "b"
    res = bench("--net", str(net), "--junction", "all", "--ego-approach", "sin", "--density", "easy",
                "--method", "expert", "--trials", "1", "--out", str(out), "--quiet", timeout=300)
    assert res.returncode == 0, res.stderr[-500:]
    played = {r["scene"]: r["outcome"] for r in csv.DictReader(open(out / "trials.csv"))}
    assert "easy-forward" not in played and played.get("easy-left") == "success", played


@pytest.mark.parametrize("g_y, s_y", [(-14, -22), (-40, -80)])
def test_an_arm_with_no_room_for_the_ego_between_its_nodes_is_refused_not_played_on_the_junction(tmp_path, g_y, s_y):
    """C's south arm is two edges with a crossroads G between them: where both are shorter
    than the ego (a city's junction cluster) every start moved off G's node would stand on
    C itself (each trial an error row, seen on a real city); check and the scene builder
    refuse the scene before any trial. Where the edges are long it plays."""
    def e(i, a, b):
        return _edge(i, a, b)
    nodes = ['<node id="C" x="0" y="0" type="priority"/>', f'<node id="G" x="0" y="{g_y}" type="priority"/>',
             f'<node id="S" x="0" y="{s_y}"/>', f'<node id="GE" x="60" y="{g_y}"/>', f'<node id="GW" x="-60" y="{g_y}"/>',
             '<node id="N" x="0" y="100"/>', '<node id="E" x="100" y="0"/>', '<node id="W" x="-100" y="0"/>']
    edges = [e("sg", "S", "G"), e("gs", "G", "S"), e("gc", "G", "C"), e("cg", "C", "G"), e("ge", "G", "GE"),
             e("eg", "GE", "G"), e("gw", "G", "GW"), e("wg", "GW", "G"), e("nin", "N", "C"), e("nout", "C", "N"),
             e("ein", "E", "C"), e("eout", "C", "E"), e("win", "W", "C"), e("wout", "C", "W")]
    net = netconvert(tmp_path, "<nodes>" + "".join(nodes) + "</nodes>", "<edges>" + "".join(edges) + "</edges>")
    j = Junction.from_net(net, "C")
    move = j.ego_approach("gc").movements["forward"]
    assert move.edges[:2] == ("sg", "gc")  # the arm chains through G
    reason = scene_fit(get_scene("easy-forward"), j, "gc").reason
    out = tmp_path / "b"
    res = bench("--net", str(net), "--junction", "C", "--ego-approach", "gc", "--density", "easy", "--command",
                "forward", "right", "--method", "expert", "--trials", "2", "--out", str(out), "--quiet", timeout=300)
    played = list(csv.DictReader(open(out / "trials.csv"))) if (out / "trials.csv").exists() else []
    assert not [r for r in played if r["outcome"] == "error"], played
    if g_y == -14:
        assert "the ego's approach 'gc' has no room for the ego before the junction" in reason
        from sumo_bridge.errors import SceneError
        with pytest.raises(SceneError, match="no room for the ego"):
            make_trial(get_scene("easy-forward"), j, 0, ego="gc")
        # one junction named: refused before any trial, in one line naming the reason
        assert res.returncode == 2 and len(res.stderr.strip().splitlines()) == 1 and "no room for the ego" in res.stderr
    else:
        assert not reason and res.returncode == 0 and len(played) == 4
        for seed in range(20):
            spec = make_trial(get_scene("easy-forward"), j, seed, ego="gc")
            assert spec.ego_depart_pos_m <= move.entry_s_m - 1.0
        assert all(r["outcome"] == "success" for r in played)


def test_an_agent_left_out_of_a_short_arm_is_told_the_length_it_needs(tmp_path):
    """check names, for every agent it leaves out, the approach length the agent would need
    (its shortest start and its own length) and the length the arm has: the first is never
    the smaller (it once named the shortest start alone: "needs 14 m ..., which is 14.8 m")."""
    import re
    nodes = ['<node id="C" x="0" y="0" type="priority"/>', '<node id="S" x="0" y="-100"/>',
             '<node id="N" x="0" y="22"/>', '<node id="E" x="100" y="0"/>', '<node id="W" x="-100" y="0"/>']
    edges = [_edge(i, a, b) for i, a, b in (("sin", "S", "C"), ("sout", "C", "S"), ("nin", "N", "C"),
                                            ("nout", "C", "N"), ("ein", "E", "C"), ("eout", "C", "E"),
                                            ("win", "W", "C"), ("wout", "C", "W"))]
    net = netconvert(tmp_path, "<nodes>" + "".join(nodes) + "</nodes>", "<edges>" + "".join(edges) + "</edges>")
    j = Junction.from_net(net, "C")
    notes = [n for name in ("easy-left", "middle-left", "hard-left", "hard-forward")
             for n in scene_fit(get_scene(name), j, "sin").left_out if "approach 'nin'" in n]
    assert notes
    for note in notes:
        need, have = map(float, re.search(r"needs ([\d.]+) m of approach 'nin', which is ([\d.]+) m", note).groups())
        assert need >= have == pytest.approx(j.approach("nin").length_m, abs=0.05)  # (both rounded to 0.1 m)
