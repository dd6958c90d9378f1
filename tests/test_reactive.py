"""The reactive traffic (agent mode ``right-of-way``, violators, flows, ``--tier reactive``):
real SUMO through libsumo on junctions the tests build with ``author.py new``."""
import json
import math
import subprocess

import numpy as np
import pytest

from helpers import AUTHOR, REPO, bench, drive_comparing_expert, one_line_exit_2


@pytest.fixture(scope="module")
def major_net(tmp_path_factory):
    """A four-arm priority junction whose major road runs north-south: the ego (from the
    south by default) is on it, agents from east and west must yield to it."""
    out = tmp_path_factory.mktemp("major")
    res = subprocess.run(AUTHOR + ["new", "--name", "major", "--arms", "0", "90", "180", "270", "--major", "90", "270",
                                   "--out", str(out)], capture_output=True, text=True, cwd=REPO)
    assert res.returncode == 0, res.stderr
    return out / "major.net.xml"


def _crossing_scene():
    """The ego forward on the major road, one car from its right going straight across,
    timed to reach the junction with the ego (a violator hits it in 7 of 8 seeds here)."""
    from sumo_bridge.scenes import AgentSpec, ScenePreset
    return ScenePreset("cross", "forward", "easy", (AgentSpec("right", "forward", "car", (44.0, 48.0)),),
                       ego_start_m=(28.0, 30.0), ego_speed_mps=(7.5, 8.0))


def _drive(sim, net, cfg, seed, policy):
    """Play the crossing scene in ``sim`` (the session's libsumo: one per process); (outcome,
    the agent's lowest speed before its stop line, the ego's lowest speed)."""
    from sumo_bridge.episode import TrialLoop
    from sumo_bridge.junction import Junction
    from sumo_bridge.scenes import make_trial
    spec = make_trial(_crossing_scene(), Junction.from_net(net), seed, cfg)
    (agent,) = spec.agents
    loop = TrialLoop(sim, spec, trial_cfg=cfg)
    obs, agent_min, ego_min = loop.observation, math.inf, math.inf
    while obs is not None:
        for a in obs.agents:
            if agent.movement.path.project(a.x, a.y).s_m < agent.movement.entry_s_m:
                agent_min = min(agent_min, a.speed)
        obs = loop.advance(*policy.act(obs, "forward"))
        ego_min = min(ego_min, loop.last.ego.speed)
    return loop.result().outcome, agent_min, ego_min


def test_the_junction_gives_the_major_road_the_way(major_net):
    from sumo_bridge.junction import Junction
    j = Junction.from_net(major_net)
    ego = j.ego_approach()
    roles = j.roles(ego)
    fwd = ego.movements["forward"]
    assert j.has_priority(fwd, roles["right"].movements["forward"])
    assert j.has_priority(fwd, roles["left"].movements["forward"])
    assert j.has_priority(fwd, roles["opposite"].movements["left"])  # oncoming left turns yield
    assert j.has_priority(roles["opposite"].movements["forward"], ego.movements["left"])  # and ours to them
    assert not j.gives_way(fwd, roles["right"].movements["forward"])


def test_a_minor_road_agent_waits_for_the_major_road_ego_and_a_violator_does_not(sim, major_net):
    """The blind driver keeps its speed on the major road: in right-of-way mode the car
    from the minor road stops for it every time; a violator drives on, and the ego is hit."""
    from sumo_bridge.config import TrialConfig
    from sumo_bridge.policies import BlindPolicy
    polite, rude = TrialConfig(agent_mode="right-of-way"), TrialConfig(agent_mode="right-of-way", violators=1.0)
    seeds = range(8)
    waited = [_drive(sim, major_net, polite, s, BlindPolicy()) for s in seeds]
    assert all(out == "success" for out, _, _ in waited), waited
    ignored = [_drive(sim, major_net, rude, s, BlindPolicy()) for s in seeds]
    assert sum(out == "collision" for out, _, _ in ignored) >= 6, ignored
    # the violator slows only as any car does for the junction (to about 6 m/s); the polite
    # one brakes well below that to let the ego by
    assert all(low > 5.5 for _, low, _ in ignored), ignored
    assert all(w[1] < i[1] - 1.5 for w, i in zip(waited, ignored)), (waited, ignored)


def test_the_expert_goes_where_it_has_the_way_and_still_avoids_a_violator(sim, major_net):
    """In right-of-way mode the expert on the major road does not stop for the yielding car
    (in follow mode, where no agent yields to it, it must); a violator it does not hit."""
    from sumo_bridge.config import TrialConfig
    from sumo_bridge.expert import ExpertPolicy
    for s in range(4):
        out, _, ego_min = _drive(sim, major_net, TrialConfig(agent_mode="right-of-way"), s, ExpertPolicy())
        assert out == "success" and ego_min > 2.0, (s, out, ego_min)
    follow = [_drive(sim, major_net, TrialConfig(), s, ExpertPolicy()) for s in range(4)]
    assert all(out == "success" for out, _, _ in follow) and min(e for _, _, e in follow) < 1.0, follow
    rude = [_drive(sim, major_net, TrialConfig(agent_mode="right-of-way", violators=1.0), s, ExpertPolicy())
            for s in range(4)]
    assert all(out == "success" for out, _, _ in rude), rude


def test_violators_and_flows_are_drawn_from_the_trial_seed(test_junction):
    """Same seed, same trial (violators, flow arrivals, types, movements); the scene's agents
    are the same with and without flows and violators; another seed draws other flows."""
    from sumo_bridge.config import TrialConfig
    from sumo_bridge.scenes import get_scene, make_trial
    cfg = TrialConfig(agent_mode="right-of-way", violators=0.5, flow_vph=600.0)
    scene = get_scene("hard-left")
    a, b = make_trial(scene, test_junction, 11, cfg), make_trial(scene, test_junction, 11, cfg)
    assert a == b
    flows = [p for p in a.agents if p.vehicle_id.startswith("flow")]
    assert len(flows) > 20 and any(p.violator for p in a.agents) and not all(p.violator for p in a.agents)
    times = [p.depart_time_s for p in flows]
    assert times == sorted(times) and times[0] == 0.0 and times[-1] > 20.0  # some on their arms at the start
    assert {p.vtype for p in flows} >= {"car", "bicycle", "motorcycle"}
    assert {p.movement.from_edge for p in flows} == {app.edge_id for app in test_junction.approaches}
    plain = make_trial(scene, test_junction, 11, TrialConfig(agent_mode="right-of-way"))
    scene_agents = {p.vehicle_id: (p.movement, p.depart_pos_m) for p in a.agents if p.vehicle_id.startswith("agent")}
    assert scene_agents == {p.vehicle_id: (p.movement, p.depart_pos_m) for p in plain.agents}
    other = make_trial(scene, test_junction, 12, cfg)
    assert [p.depart_time_s for p in other.agents if p.vehicle_id.startswith("flow")] != times


def test_flow_vehicles_enter_when_they_come_and_the_same_seed_inserts_the_same(sim, test_junction):
    """A trial with flows: a flow vehicle due later is not on the net at the start, every one
    due by the end has been added to SUMO, and two runs insert the same vehicles at the
    same steps."""
    from sumo_bridge.config import TrialConfig
    from sumo_bridge.episode import TrialLoop
    from sumo_bridge.expert import ExpertPolicy
    from sumo_bridge.scenes import get_scene, make_trial
    cfg = TrialConfig(agent_mode="right-of-way", violators=0.3, flow_vph=500.0, timeout_s=15.0)
    spec = make_trial(get_scene("middle-forward"), test_junction, 3, cfg)
    later = [p.vehicle_id for p in spec.agents if p.depart_time_s > 0.0]
    assert later

    def first_seen():
        loop = TrialLoop(sim, spec, trial_cfg=cfg)
        seen = {a.id: 0 for a in loop.observation.agents}
        assert not seen.keys() & set(later)
        obs, expert = loop.observation, ExpertPolicy()
        while obs is not None:
            obs = loop.advance(*expert.act(obs, spec.command))
            for a in loop.last.agents:
                seen.setdefault(a.id, loop.k)
        due = [p.vehicle_id for p in spec.agents if 0.0 < p.depart_time_s <= loop.k * cfg.step_length_s - 1.0]
        known = set(sim.api.vehicle.getIDList()) | set(sim.api.simulation.getPendingVehicles()) | seen.keys() \
            | set(sim.api.simulation.getArrivedIDList())
        assert set(due) <= known
        return seen, loop.result().outcome

    one, two = first_seen(), first_seen()
    assert one == two
    plans = {p.vehicle_id: p for p in spec.agents}
    for vid, k in one[0].items():
        if vid in later:
            assert k * cfg.step_length_s >= plans[vid].depart_time_s - 1e-9


def test_the_compiled_expert_equals_the_reference_with_the_right_of_way(sim, test_junction):
    """Every state of expert-driven reactive trials (right of way, violators, flows): the
    compiled decision equals the oracle, and the states include trusted yielders, stops
    at the line and goes."""
    from sumo_bridge.config import TrialConfig
    from sumo_bridge.episode import TrialLoop
    from sumo_bridge.expert import ExpertPolicy
    from sumo_bridge.scenes import get_scene, make_trial
    expert = ExpertPolicy()
    cfg = TrialConfig(agent_mode="right-of-way", violators=0.3, flow_vph=300.0, timeout_s=25.0)
    stops = goes = 0
    for scene, approach in (("hard-left", None), ("hard-forward", "E_in")):
        loop = TrialLoop(sim, make_trial(get_scene(scene), test_junction, 7, cfg, ego=approach), trial_cfg=cfg,
                         record=False)
        s, g, _ = drive_comparing_expert(loop, expert)
        stops, goes = stops + s, goes + g
    assert stops > 20 and goes > 50


def test_the_reactive_tier_is_recorded_and_a_resume_must_repeat_it(tmp_path):
    out = tmp_path / "r"
    args = ["--density", "easy", "--command", "right", "--method", "expert", "--trials", "2", "--workers", "1",
            "--ego-approach", "S_in",
            "--quiet", "--no-traces", "--out", str(out)]
    res = bench(*args, "--tier", "reactive")
    assert res.returncode == 0, res.stderr
    config = json.loads((out / "run.json").read_text())["config"]
    assert config["tier"] == "reactive" and config["agent_mode"] == "right-of-way"
    assert config["violators"] == 0.3 and config["flow_vph"] == {"easy": 100.0}
    assert config["trial_config"]["violators"] == 0.3 and "yield_trust_frac" in config["expert_config"]
    assert config["trial_config"]["timeout_s"] == 60.0 and config["pedestrians_ph"] == {"easy": 40.0}
    one_line_exit_2(bench(*args, "--tier", "reactive", "--violators", "0.1", "--resume"), "another configuration")
    assert bench(*args, "--tier", "reactive", "--resume").returncode == 0


@pytest.mark.parametrize("extra, needle", [
    (["--tier", "rush"], "unknown --tier 'rush'"),
    (["--violators", "0.2"], "--violators needs --agent-mode right-of-way"),
    (["--tier", "reactive", "--violators", "1.5"], "--violators must be a probability"),
    (["--flow", "-5"], "--flow must be 0-3600"),
    (["--agent-mode", "polite"], "unknown --agent-mode 'polite'"),
])
def test_bad_traffic_options_are_one_line_and_exit_2(tmp_path, extra, needle):
    one_line_exit_2(bench("--density", "easy", "--method", "blind", "--trials", "1", "--quiet",
                          "--out", str(tmp_path / "x"), *extra), needle)


def test_trial_config_refuses_bad_traffic():
    from sumo_bridge.config import TrialConfig
    from sumo_bridge.errors import ConfigError
    for kwargs in ({"violators": 0.3}, {"agent_mode": "right-of-way", "violators": -0.1},
                   {"agent_mode": "right-of-way", "violators": True}, {"flow_vph": 1e9}, {"flow_vph": float("nan")}):
        with pytest.raises(ConfigError):
            TrialConfig(**kwargs)


def test_the_env_plays_the_reactive_traffic_as_the_benchmark_does():
    """``JunctionEnv(agent_mode="right-of-way", violators=..., flow_vph=...)``: an episode
    driven by the expert's labels equals run_trial with the expert on the same seed (flows
    inserted as they come), and more vehicles than the scene's appear."""
    import gcil.env as E
    from sumo_bridge.config import TrialConfig
    from sumo_bridge.episode import run_trial
    from sumo_bridge.expert import ExpertPolicy
    env = E.JunctionEnv(scene="middle-left", agent_mode="right-of-way", violators=0.3, flow_vph=400.0,
                        timeout_s=20.0)
    try:
        obs, info = env.reset(seed=5)
        ids, steps, done = set(), 0, False
        while not done:
            obs, _, term, trunc, info = env.step(info["expert_action"])
            last = env.unwrapped.observation
            ids |= {a.id for a in last.agents} if last is not None else set()
            steps, done = steps + 1, term or trunc
        outcome, spec = info["outcome"], env.unwrapped.spec_trial
        cfg = TrialConfig(agent_mode="right-of-way", violators=0.3, flow_vph=400.0, timeout_s=20.0)
        assert env.unwrapped.trial_cfg == cfg
        res = run_trial(env.unwrapped._sim, spec, ExpertPolicy(), trial_cfg=cfg, record=False)
    finally:
        env.close()
    assert any(i.startswith("flow") for i in ids)
    assert (res.outcome, res.steps) == (outcome, steps)


def test_the_collector_takes_the_reactive_traffic_and_records_it(tmp_path):
    import sys
    from gcil.dataset import load
    out = tmp_path / "r.npz"
    res = subprocess.run([sys.executable, "-m", "gcil.collect", "--out", str(out), "--episodes", "2", "--quiet",
                          "--scenes", "easy-left", "--agent-mode", "right-of-way", "--violators", "0.3", "--flow",
                          "300"], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    data = load(out)
    cfg = data.meta["trial_config"]
    assert (cfg["agent_mode"], cfg["violators"], cfg["flow_vph"]) == ("right-of-way", 0.3, 300.0)
    k = data["class_features"]  # every dataset records the classes, so any feature set trains from it
    assert k.shape == (len(data["agent_features"]), 6) and set(k.sum(axis=1)) == {1.0}
    bad = subprocess.run([sys.executable, "-m", "gcil.collect", "--out", str(tmp_path / "x.npz"), "--violators",
                          "0.3"], cwd=tmp_path, capture_output=True, text=True, timeout=60)
    one_line_exit_2(bad, "--violators needs --agent-mode right-of-way")


def test_tierbench_compares_the_tiers_in_one_run():
    """The cost benchmark plays both tiers per seed: the reactive one has more vehicles on
    the net (flows) and the same number of trials; figures, not timed assertions."""
    import sys
    res = subprocess.run([sys.executable, "-m", "evaluation.tierbench", "--trials", "2", "--policy", "blind",
                          "--scene", "middle-left", "--json"], capture_output=True, text=True, cwd=REPO, timeout=120)
    assert res.returncode == 0, res.stderr
    rows = {r["tier"]: r for r in json.loads(res.stdout)}
    assert set(rows) == {"paper", "reactive"} and rows["paper"]["ratio"] == 1.0
    assert rows["reactive"]["agents_per_step"] > rows["paper"]["agents_per_step"]
    assert rows["paper"]["trials"] == rows["reactive"]["trials"] == 2 and rows["reactive"]["us_per_step"] > 0
    one_line_exit_2(subprocess.run([sys.executable, "-m", "evaluation.tierbench", "--tier", "rush"],
                                   capture_output=True, text=True, cwd=REPO, timeout=60), "unknown --tier 'rush'")


@pytest.fixture(scope="module")
def zebra_net(tmp_path_factory):
    """A four-arm junction with sidewalks and a zebra crossing over every arm."""
    out = tmp_path_factory.mktemp("zebra")
    res = subprocess.run(AUTHOR + ["new", "--name", "zebra", "--arms", "0", "90", "180", "270", "--crossings",
                                   "--out", str(out)], capture_output=True, text=True, cwd=REPO)
    assert res.returncode == 0, res.stderr
    return out / "zebra.net.xml"


def test_author_builds_zebra_crossings_and_the_junction_reads_their_walks(zebra_net):
    from sumo_bridge.junction import Junction
    j = Junction.from_net(zebra_net)
    assert len(j.crossings) == 4 and {a.edge_id for a in j.approaches} == {"A0_in", "A1_in", "A2_in", "A3_in"}
    for c in j.crossings:
        assert len(c.walks) == 2 and c.width_m > 0
        for w in c.walks:
            start, area, crossing, area2, goal = w.edges
            assert crossing == c.crossing_id and area.startswith(":C_w") and area2.startswith(":C_w")
            assert {start, goal} == set(c.crossed)  # the street beside the junction, sidewalk to sidewalk
            assert 0.0 < w.entry_s_m < w.exit_s_m < w.path.length
    assert all(a.num_lanes == 1 for a in j.approaches)  # the sidewalk is not a lane scenes drive on


def _ped_trial(sim, net, walk_index, policy):
    """The ego forward from 72 m at 7 m/s, one pedestrian starting on the crossing of the
    ego's own arm at the trial's start, walking it one way (then the ego meets it there
    for one of the two ways). (outcome, collision kind, the ego's lowest speed)."""
    from dataclasses import replace
    from sumo_bridge.config import TrialConfig
    from sumo_bridge.episode import TrialLoop
    from sumo_bridge.junction import Junction
    from sumo_bridge.scenes import AgentPlan, ScenePreset, make_trial
    j = Junction.from_net(net)
    ego = j.ego_approach()
    crossing = next(c for c in j.crossings if ego.edge_id in c.crossed)
    preset = ScenePreset("ped", "forward", "easy", (), ego_start_m=(72.0, 72.0), ego_speed_mps=(7.0, 7.0))
    spec = make_trial(preset, j, 1, TrialConfig())
    spec = replace(spec, agents=(AgentPlan("ped0", "pedestrian", crossing.walks[walk_index], 0.0, None, True),))
    loop = TrialLoop(sim, spec)
    obs, low = loop.observation, math.inf
    while obs is not None:
        obs = loop.advance(*policy.act(obs, "forward"))
        low = min(low, loop.last.ego.speed)
    res = loop.result()
    return res.outcome, res.collision_kind, low


def test_a_pedestrian_on_the_crossing_stops_the_expert_and_hitting_one_is_its_own_kind(sim, zebra_net):
    from sumo_bridge.expert import ExpertPolicy
    from sumo_bridge.policies import BlindPolicy
    blind = [_ped_trial(sim, zebra_net, k, BlindPolicy()) for k in (0, 1)]
    expert = [_ped_trial(sim, zebra_net, k, ExpertPolicy()) for k in (0, 1)]
    hit = [k for k in (0, 1) if blind[k][0] == "collision"]
    assert hit and all(blind[k][1] == "pedestrian" for k in hit), blind
    assert all(out == "success" for out, _, _ in expert), expert
    assert all(expert[k][2] < 2.5 for k in hit), expert  # it slowed (from 7 m/s) or stopped for that person


def test_pedestrians_are_drawn_from_the_trial_seed_and_walk_their_crossing(sim, zebra_net):
    """Same seed, same pedestrians; each is a SUMO person once its time comes, on the
    sidewalks, walking areas and crossing of its route."""
    from sumo_bridge.config import TrialConfig
    from sumo_bridge.episode import TrialLoop
    from sumo_bridge.expert import ExpertPolicy
    from sumo_bridge.junction import Junction
    from sumo_bridge.scenes import get_scene, make_trial
    j = Junction.from_net(zebra_net)
    cfg = TrialConfig(agent_mode="right-of-way", pedestrians_ph=600.0, timeout_s=20.0)
    a, b = make_trial(get_scene("easy-left"), j, 4, cfg), make_trial(get_scene("easy-left"), j, 4, cfg)
    assert a == b
    peds = [p for p in a.agents if p.is_person]
    assert len(peds) >= 8 and {p.movement.lanes[0] for p in peds} <= {c.walks[0].lanes[0] for c in j.crossings}
    loop = TrialLoop(sim, a, trial_cfg=cfg)
    obs, expert, where = loop.observation, ExpertPolicy(), {}
    while obs is not None:
        obs = loop.advance(*expert.act(obs, a.command))
        for pid in sim.api.person.getIDList():
            where.setdefault(pid, set()).add(sim.api.person.getRoadID(pid))
        for agent in loop.last.agents:
            if agent.vclass == "pedestrian":
                assert agent.id.startswith("ped") and agent.width == 0.5
    plans = {p.vehicle_id: p for p in peds}
    assert where and all(roads <= set(plans[pid].movement.edges) for pid, roads in where.items())
    assert any(plans[pid].movement.lanes[0].rsplit("_", 1)[0] in roads for pid, roads in where.items())
    assert loop.result().outcome != "collision"


def test_flow_vehicles_and_pedestrians_enter_when_due_not_after_each_other(sim, zebra_net):
    """With flows and pedestrians together every later arrival is in SUMO by the step after
    its time (a pedestrian is not held back behind a flow vehicle that comes later: the
    arrivals were once queued flows first)."""
    import math

    from sumo_bridge.config import TrialConfig
    from sumo_bridge.episode import TrialLoop
    from sumo_bridge.expert import ExpertPolicy
    from sumo_bridge.junction import Junction
    from sumo_bridge.scenes import get_scene, make_trial
    j = Junction.from_net(zebra_net)
    cfg = TrialConfig(agent_mode="right-of-way", flow_vph=300.0, pedestrians_ph=600.0, timeout_s=15.0)
    spec = make_trial(get_scene("easy-right"), j, 11, cfg)
    later = [a for a in spec.agents if a.depart_time_s > 0.0]
    assert [a.depart_time_s for a in later] == sorted(a.depart_time_s for a in later)
    peds = [a for a in later if a.is_person]
    assert peds and any(not a.is_person for a in later)
    # a pedestrian due before the last flow vehicle that comes ahead of it in the old order
    flows_after = [p for p in peds if any(not a.is_person and a.depart_time_s > p.depart_time_s for a in later)]
    assert flows_after
    loop = TrialLoop(sim, spec, trial_cfg=cfg)
    obs, expert, seen = loop.observation, ExpertPolicy(), {}
    while obs is not None:
        obs = loop.advance(*expert.act(obs, spec.command))
        for pid in sim.api.person.getIDList():
            seen.setdefault(pid, loop.k * cfg.step_length_s)
    for p in flows_after:
        if p.depart_time_s < loop.k * cfg.step_length_s - 1.0:
            assert p.vehicle_id in seen and seen[p.vehicle_id] <= math.ceil(p.depart_time_s * 10) / 10 + 0.2, \
                (p.vehicle_id, p.depart_time_s, seen.get(p.vehicle_id))


def test_the_classed_feature_set_tells_pedestrians_and_vehicle_classes_apart(sim, zebra_net):
    """``classed``: each agent row ends with its one-hot class (pedestrians included); the
    rest of the row is the ``conflict`` set's."""
    from sumo_bridge import features as F
    from sumo_bridge.config import TrialConfig
    from sumo_bridge.episode import TrialLoop
    from sumo_bridge.expert import ExpertPolicy
    from sumo_bridge.junction import Junction
    from sumo_bridge.scenes import get_scene, make_trial
    cfg = TrialConfig(agent_mode="right-of-way", pedestrians_ph=900.0, flow_vph=300.0, timeout_s=15.0)
    spec = make_trial(get_scene("hard-forward"), Junction.from_net(zebra_net), 2, cfg)
    loop = TrialLoop(sim, spec, trial_cfg=cfg)
    classed, conflict = F.feature_set("classed"), F.feature_set("conflict")
    assert classed.agent_width == conflict.agent_width + len(F.CLASS_FEATURES)
    obs, expert, seen = loop.observation, ExpertPolicy(), set()
    while obs is not None:
        rows = classed.agent_rows(obs)
        np.testing.assert_array_equal(rows[:, :conflict.agent_width], conflict.agent_rows(obs))
        for a, k in zip(obs.agents, rows[:, conflict.agent_width:]):
            assert k.sum() == 1.0 and F.CLASS_FEATURES[int(np.argmax(k))] == {
                "passenger": "is_car", "delivery": "is_van", "truck": "is_truck", "motorcycle": "is_motorcycle",
                "bicycle": "is_bicycle", "pedestrian": "is_pedestrian"}[a.vclass]
            seen.add(a.vclass)
        obs = loop.advance(*expert.act(obs, spec.command))
    assert {"pedestrian", "passenger", "bicycle"} <= seen


def test_the_rules_feature_set_says_who_must_give_way_and_who_brakes(sim, major_net, zebra_net):
    """``rules``: the ``classed`` row, then per agent the share of its possible movements on
    which it must give way to the ego, the share on which the ego must give way to it, and
    its acceleration. On the major road the car from the minor road must give way (1, 0),
    and it is seen braking for the ego; in follow mode no agent yields to the ego (0, 1);
    on the zebra the walkers have the way (0, 1) and from its minor road the ego must give
    way to the major road's cars."""
    from sumo_bridge import features as F
    from sumo_bridge.config import TrialConfig
    from sumo_bridge.episode import TrialLoop
    from sumo_bridge.expert import ExpertPolicy
    from sumo_bridge.junction import Junction
    from sumo_bridge.policies import BlindPolicy
    from sumo_bridge.scenes import get_scene, make_trial
    rules, classed = F.feature_set("rules"), F.feature_set("classed")
    assert rules.agent_width == classed.agent_width + len(F.RULE_FEATURES)
    u0 = classed.agent_width  # where the rule columns start

    def rows_of(net, scene, cfg, policy, seed=0, ego=None):
        spec = make_trial(scene, Junction.from_net(net), seed, cfg, ego=ego)
        loop = TrialLoop(sim, spec, trial_cfg=cfg)
        obs, out = loop.observation, []
        while obs is not None:
            r = rules.agent_rows(obs)
            np.testing.assert_array_equal(r[:, :u0], classed.agent_rows(obs))
            for a, u in zip(obs.agents, r[:, u0:]):
                assert u[2] == max(min(a.accel, F.RULE_ACCEL_CLIP), -F.RULE_ACCEL_CLIP)
                out.append((a.id, a.vclass, *u))
            obs = loop.advance(*policy.act(obs, spec.command))
        return out

    polite = rows_of(major_net, _crossing_scene(), TrialConfig(agent_mode="right-of-way"), BlindPolicy())
    assert {(y, e) for _, _, y, e, _ in polite} == {(1.0, 0.0)}  # its every movement crosses the ego's way
    assert min(acc for *_, acc in polite) < -2.0  # braking for the ego, and seen to
    follow = rows_of(major_net, _crossing_scene(), TrialConfig(), ExpertPolicy())
    assert {(y, e) for _, _, y, e, _ in follow} == {(0.0, 1.0)}
    cfg = TrialConfig(agent_mode="right-of-way", pedestrians_ph=900.0, timeout_s=15.0)
    j = Junction.from_net(zebra_net)
    minor = next(a.edge_id for a in j.approaches if j.road_of(a) == "minor")
    zebra = rows_of(zebra_net, get_scene("easy-forward"), cfg, ExpertPolicy(), 3, minor)
    walkers = {(y, e) for _, vc, y, e, _ in zebra if vc == "pedestrian"}
    assert walkers == {(0.0, 1.0)}
    assert any(e > 0.0 and y == 0.0 for _, vc, y, e, _ in zebra if vc != "pedestrian")  # the major road's cars


def test_the_overshoot_draws_are_a_seeded_share_on_a_grid():
    """``gcil.collect --overshoot-prob``: per episode, whether its driver stops further on
    and by how much, from the episode's key alone (any worker, any order)."""
    from gcil.collect import OVERSHOOT_STEP_M, NoiseFactory
    keys = [[100, c, i, 977] for c in range(3) for i in range(200)]
    off = NoiseFactory(100, 0.3, 0.3, 0.1, None, None)
    assert {off.overshoot_m(k) for k in keys} == {0.0}
    half = NoiseFactory(100, 0.3, 0.3, 0.1, None, None, 0.5, 2.5)
    draws = [half.overshoot_m(k) for k in keys]
    assert draws == [half.overshoot_m(k) for k in keys]
    assert 0.4 < np.mean([d > 0 for d in draws]) < 0.6
    moved = [d for d in draws if d > 0]
    assert max(moved) <= 2.5 and len(set(moved)) > 5
    assert all(abs(d / OVERSHOOT_STEP_M - round(d / OVERSHOOT_STEP_M)) < 1e-9 for d in moved)


def test_an_overshoot_driver_stops_past_the_experts_stop_and_the_labels_stay_the_experts(sim, test_junction):
    """The ego on the test junction's minor road yields at the line to the major road's
    traffic (reactive tier, easy): driven by an expert told to stop 2 m further on, it stops
    more than a metre past where the expert stops, and the recorded labels are the
    expert's own actions at the states visited (it would have braked earlier)."""
    from gcil.collect import NoisyExpert
    from sumo_bridge.config import TIERS
    from sumo_bridge.episode import run_trial
    from sumo_bridge.expert import ExpertConfig, ExpertPolicy
    from sumo_bridge.scenes import get_scene, make_trial
    cfg = TIERS["reactive"].trial_config("easy")
    spec = make_trial(get_scene("easy-forward"), test_junction, 821328062, cfg, ego="N_in")
    expert = ExpertPolicy(cfg=ExpertConfig(intent="any"))
    driver = ExpertPolicy(cfg=ExpertConfig(intent="any", stop_line_gap_m=0.5 - 2.0))

    def first_stop(res):
        k = int(np.argmax(res.log[:, 6] < 0.3))
        assert res.log[k, 6] < 0.3, "the ego never stopped"
        return spec.movement.path.project(*res.log[k, 3:5]).s_m

    plain = run_trial(sim, spec, expert, trial_cfg=cfg)
    rec = NoisyExpert(expert, np.random.default_rng(0), 0.0, 0.0, 0.1, driver)
    pushed = run_trial(sim, spec, rec, trial_cfg=cfg)
    assert first_stop(pushed) > first_stop(plain) + 1.0
    labels = np.array([r[5] for r in rec.rows])
    executed = np.array([r[6] for r in rec.rows])
    flagged = np.array([r[7] for r in rec.rows])
    assert flagged.any() and np.array_equal(flagged, np.any(labels != executed, axis=1))
    # where the driver went on, the expert braked: more throttle executed than labelled
    assert (executed[flagged, 1] > labels[flagged, 1]).mean() > 0.5


def test_overshoot_needs_the_right_of_way_mode_and_a_share(tmp_path):
    import sys
    for extra, needle in ((["--overshoot-prob", "0.5"], "--overshoot-prob needs --agent-mode right-of-way"),
                          (["--overshoot-prob", "1.5", "--agent-mode", "right-of-way"], "--overshoot-prob must be")):
        bad = subprocess.run([sys.executable, "-m", "gcil.collect", "--out", str(tmp_path / "x.npz"), *extra],
                             cwd=tmp_path, capture_output=True, text=True, timeout=60)
        one_line_exit_2(bad, needle)
