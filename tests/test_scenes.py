"""Scenes and junction reading (sumolib only, no simulation)."""
import math

import pytest

from sumo_bridge import TEST_NET, TRAIN_NET
from sumo_bridge.config import TrialConfig
from sumo_bridge.errors import NetworkError, SceneError
from sumo_bridge.junction import Junction
from sumo_bridge.scenes import (SCENES, TEST_SCENES, TRAIN_SCENES, VEHICLE_TYPES, get_scene,
                                make_trial)
from sumo_bridge.sim import sumo_command

from helpers import COUNTS



@pytest.mark.parametrize("junction_fixture", ["train_junction", "test_junction"])
def test_junction_read_from_net(request, junction_fixture):
    j = request.getfixturevalue(junction_fixture)
    assert len(j.approaches) == 4
    for a in j.approaches:
        assert a.commands == ("forward", "left", "right")
        for m in a.movements.values():
            # the path runs through internal lanes and ends on the exit lane
            assert any(lane.startswith(":") for lane in m.lanes)
            assert 0 < m.entry_s_m < m.exit_s_m < m.path.length
    ego = j.ego_approach()
    assert set(j.roles(ego)) == {"behind", "right", "opposite", "left"}


def test_nets_differ_in_geometry(train_junction, test_junction):
    b_train = sorted(a.bearing_deg for a in train_junction.approaches)
    b_test = sorted(a.bearing_deg for a in test_junction.approaches)
    assert max(abs(x - y) for x, y in zip(b_train, b_test)) > 5.0
    w_train = {round(w, 2) for k, w in train_junction.lane_widths.items() if not k.startswith(":")}
    w_test = {round(w, 2) for k, w in test_junction.lane_widths.items() if not k.startswith(":")}
    assert w_train != w_test


@pytest.mark.parametrize("name", list(COUNTS))
def test_scene_agent_counts_and_conflicts(name, train_junction, test_junction):
    preset = get_scene(name)
    j = train_junction if preset.net == "train" else test_junction
    spec = make_trial(preset, j, 11)
    assert len(spec.agents) == COUNTS[name]
    flags = [a.conflicts for a in spec.agents]
    if name in TRAIN_SCENES:
        assert all(flags), "every training agent must cross or share the ego's path"
    else:
        assert any(flags) and not all(flags), "test scenes hold conflicting and non-conflicting agents"


def test_test_scenes_have_bicycles_and_several_types():
    types = {a.vtype for n in TEST_SCENES for a in SCENES[n].agents}
    assert "bicycle" in types and len(types) >= 4
    assert all(t in VEHICLE_TYPES for t in types)


def test_same_seed_same_trial_different_seed_different_trial(test_junction):
    p = get_scene("hard-left")
    a, b, c = (make_trial(p, test_junction, s) for s in (5, 5, 6))
    assert a == b
    assert a.ego_depart_pos_m != c.ego_depart_pos_m


def test_start_positions_stay_in_range_and_apart(test_junction):
    p = get_scene("hard-forward")
    for seed in range(50):
        spec = make_trial(p, test_junction, seed)
        d = spec.movement.entry_s_m - spec.ego_depart_pos_m
        assert p.ego_start_m[0] <= d <= p.ego_start_m[1]
        lanes = {}
        for a in spec.agents:
            lanes.setdefault(a.movement.approach_lane, []).append((a.depart_pos_m, a.length_m))
        lanes.setdefault(spec.movement.approach_lane, []).append((spec.ego_depart_pos_m, 4.5))
        for occupants in lanes.values():
            occupants.sort(reverse=True)
            for (front, _), (back_front, _) in zip(occupants, occupants[1:]):
                length_front = next(l for f, l in occupants if f == front)
                assert back_front <= front - length_front - 2.5 + 1e-9


def test_goal_is_past_the_junction_on_the_exit(train_junction):
    spec = make_trial(get_scene("train-left"), train_junction, 0, TrialConfig(goal_past_junction_m=20))
    m = spec.movement
    assert spec.goal_s_m == pytest.approx(m.exit_s_m + 20)
    x, y, _ = m.path.point_at(spec.goal_s_m)
    assert math.hypot(x - spec.goal_xy[0], y - spec.goal_xy[1]) < 1e-9


def test_unknown_scene_and_bad_seed():
    with pytest.raises(SceneError, match="known:"):
        get_scene("rush-hour")
    with pytest.raises(SceneError, match="seed"):
        make_trial(get_scene("easy-left"), Junction.from_net(TEST_NET), -1)


def test_bad_networks_are_clear_errors(tmp_path):
    with pytest.raises(NetworkError, match="does not exist"):
        Junction.from_net(tmp_path / "missing.net.xml")
    notnet = tmp_path / "routes.xml"
    notnet.write_text("<routes/>")
    with pytest.raises(NetworkError, match="not a SUMO network"):
        Junction.from_net(notnet)
    broken = tmp_path / "broken.net.xml"
    broken.write_text("<net><edge")
    with pytest.raises(NetworkError, match="not well-formed"):
        Junction.from_net(broken)
    with pytest.raises(NetworkError, match="does not exist"):
        Junction.from_net(TRAIN_NET, junction_id="nowhere")


def test_sumo_command_has_explicit_seed_and_no_duplicates():
    cmd = sumo_command(TRAIN_NET, 42)
    assert cmd[cmd.index("--seed") + 1] == "42"
    opts = [c for c in cmd if c.startswith("--")]
    assert len(opts) == len(set(opts)) and "--random" not in opts
    assert "--lateral-resolution" in sumo_command(TRAIN_NET, 1, TrialConfig(lateral_resolution_m=0.8))


def _leader_preset(gap, cap, ego_speed=6.0, ego_start=30.0, command="forward"):
    from sumo_bridge.scenes import AgentSpec, ScenePreset
    return ScenePreset("leader", "forward", "train", (AgentSpec("ahead", command, "car", (gap, gap), cap),),
                       ego_start_m=(ego_start, ego_start), ego_speed_mps=(ego_speed, ego_speed), net="train")


def test_a_leader_starts_on_the_egos_lane_in_front_of_it_with_room_to_insert(train_junction):
    from sumo_bridge.scenes import LEADER_BRAKE_MPS2, LEADER_HEADWAY_S
    spec = make_trial(_leader_preset(12.0, 4.0), train_junction, 0)
    (a,) = spec.agents
    assert a.movement.approach_lane == spec.movement.approach_lane and a.max_speed_mps == 4.0
    # the drawn 12 m gap (rear of the leader to the ego's front) is more than the 1.5 s x 6 m/s
    # plus braking 6 -> 4 m/s (11.2 m) the rule asks for: kept as drawn
    room = LEADER_HEADWAY_S * 6.0 + (36.0 - 16.0) / (2 * LEADER_BRAKE_MPS2)
    assert room < 12.0 and a.depart_pos_m - a.length_m - spec.ego_depart_pos_m == pytest.approx(12.0)
    # a faster ego: the gap grows to the rule's room (1.5 x 8 + (64 - 16) / 9 = 17.33 m)
    spec = make_trial(_leader_preset(10.0, 4.0, ego_speed=8.0), train_junction, 0)
    assert spec.agents[0].depart_pos_m - spec.agents[0].length_m - spec.ego_depart_pos_m == \
        pytest.approx(12.0 + 48.0 / 9.0)
    # no room between the ego and the stop line: the leader is left out of the trial, not misplaced
    assert make_trial(_leader_preset(10.0, 4.0, ego_start=12.0), train_junction, 0).agents == ()
    # the leader's own movement need not be the ego's (one lane: every movement starts on it)
    spec = make_trial(_leader_preset(10.0, 4.0, command="left"), train_junction, 0)
    assert spec.agents[0].movement.to_edge != spec.movement.to_edge
