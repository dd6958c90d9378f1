"""Real-SUMO tests of the bridge (libsumo; TraCI where stated). No mocks."""
import math

import numpy as np
import pytest

from sumo_bridge import TEST_NET, TRAIN_NET
from sumo_bridge.episode import EGO_ID, Observation, read_agents, run_trial, spawn
from sumo_bridge.errors import SimulationError
from sumo_bridge.geometry import yaw_to_sumo_angle
from sumo_bridge.junction import Junction
from sumo_bridge.kinematics import EgoState
from sumo_bridge.policies import BlindPolicy
from sumo_bridge.scenes import TEST_SCENES, AgentSpec, ScenePreset, get_scene, make_trial
from sumo_bridge.sim import Simulation
from helpers import COUNTS

DT = 0.1


def _junction(preset):
    return Junction.from_net(TRAIN_NET if preset.net == "train" else TEST_NET)


def test_every_scene_spawns_its_agents_with_bicycles_in_test_scenes(sim):
    vclasses = set()
    for name, expected in COUNTS.items():
        preset = get_scene(name)
        spec = make_trial(preset, _junction(preset), 3)
        sim.reset(spec.seed, spec.net_file)
        spawn(sim, spec)
        ids = [v for v in sim.api.vehicle.getIDList() if v != EGO_ID]
        assert len(ids) == expected, name
        assert EGO_ID in sim.api.vehicle.getIDList()
        if name in TEST_SCENES:
            vclasses |= {sim.api.vehicle.getVehicleClass(v) for v in ids}
    assert "bicycle" in vclasses and len(vclasses) >= 4


def test_same_seed_identical_trajectories(sim):
    preset = get_scene("hard-right")
    spec = make_trial(preset, _junction(preset), 17)
    a = run_trial(sim, spec, BlindPolicy(), record_agents=True)
    b = run_trial(sim, spec, BlindPolicy(), record_agents=True)
    assert a.steps > 10
    assert np.array_equal(a.log, b.log) and a.agent_log == b.agent_log
    c = run_trial(sim, make_trial(preset, _junction(preset), 18), BlindPolicy(), record_agents=True)
    assert c.agent_log[5] != a.agent_log[5]


def test_agents_do_not_react_to_the_ego(sim):
    preset = get_scene("hard-forward")
    for seed in range(10):  # a trial where the blind ego drives into an agent
        spec = make_trial(preset, _junction(preset), seed)
        with_ego = run_trial(sim, spec, BlindPolicy(), record_agents=True)
        if with_ego.outcome == "collision":
            break
    assert with_ego.outcome == "collision"
    sim.reset(spec.seed, spec.net_file)
    spawn(sim, spec, with_ego=False)
    without = []
    for _ in range(with_ego.steps):
        sim.step()
        without.append(read_agents(sim.api, {}))
    assert without == with_ego.agent_log


class Scripted:
    """Ego straight on at constant speed; one agent moved by the test along a script."""

    def __init__(self, api, agent_id, length, pose_at_step):
        self.api, self.agent_id, self.length, self.pose = api, agent_id, length, pose_at_step

    def act(self, obs, command):
        x, y, yaw = self.pose(obs.step + 1)  # where the agent is after this step
        h = 0.5 * self.length
        self.api.vehicle.moveToXY(self.agent_id, "", 0, x + h * math.cos(yaw), y + h * math.sin(yaw),
                                  yaw_to_sumo_angle(yaw), 2, 5.0)
        return 0.0, 0.0


def _one_agent_trial(role, command):
    # where the agent starts hardly matters: the script moves it from the first step on
    start, cap = ((40.0, 40.0), 7.0) if role == "behind" else ((60.0, 60.0), None)
    preset = ScenePreset("constructed", "forward", "train", (AgentSpec(role, command, "car", start, cap),),
                         ego_start_m=(30.0, 30.0), ego_speed_mps=(6.0, 6.0), net="train")
    return make_trial(preset, Junction.from_net(TRAIN_NET), 0)


def _ego_centre(spec, k):
    x0, y0, yaw0 = spec.movement.path.point_at(spec.ego_start_s_m)
    assert abs(yaw0 - math.pi / 2) < 1e-9  # the training net's ego approach heads due north
    return x0, y0 + spec.ego_speed_mps * DT * k


def _first_overlap_axis_aligned(spec, agent_pose, agent_is_crossing, steps=200):
    """Independent reference: both boxes are axis-aligned here, so overlap is interval overlap."""
    ew, el, aw, al = 1.8, 4.5, 1.8, 4.5
    gaps = []
    for k in range(1, steps):
        ex, ey = _ego_centre(spec, k)
        ax, ay, _ = agent_pose(k)
        hx = 0.5 * ew + (0.5 * al if agent_is_crossing else 0.5 * aw)
        hy = 0.5 * el + (0.5 * aw if agent_is_crossing else 0.5 * al)
        gap = max(abs(ax - ex) - hx, abs(ay - ey) - hy)
        gaps.append(gap)
        if gap < 0:
            return k, gaps
    return None, gaps


def _run_scripted(sim, spec, pose):
    agent = spec.agents[0].vehicle_id
    return run_trial(sim, spec, Scripted(sim.api, agent, 4.5, pose))


def test_constructed_crossing_collision_on_the_right_step(sim):
    spec = _one_agent_trial("left", "forward")
    ex, _ = _ego_centre(spec, 0)
    cross_y = -1.75
    t_meet = (cross_y - _ego_centre(spec, 0)[1]) / spec.ego_speed_mps
    pose = lambda k: (ex - 8.0 * (t_meet - k * DT), cross_y, 0.0)  # eastbound at 8 m/s
    expected, _ = _first_overlap_axis_aligned(spec, pose, agent_is_crossing=True)
    res = _run_scripted(sim, spec, pose)
    assert res.outcome == "collision" and res.steps == expected
    assert res.collision_with == spec.agents[0].vehicle_id and res.collision_kind == "side"


def test_constructed_near_miss_is_not_a_collision(sim):
    spec = _one_agent_trial("left", "forward")
    ex, _ = _ego_centre(spec, 0)
    cross_y = -1.75
    t_meet = (cross_y - _ego_centre(spec, 0)[1]) / spec.ego_speed_mps
    # shift the agent's schedule ahead until the reference says it just clears the ego
    for lead in np.arange(0.0, 2.0, 0.01):
        pose = lambda k, lead=lead: (ex - 8.0 * (t_meet - lead - k * DT), cross_y, 0.0)
        first, gaps = _first_overlap_axis_aligned(spec, pose, agent_is_crossing=True)
        if first is None:
            break
    assert 0 <= min(gaps) < 0.3  # a genuine near miss: within 30 cm
    res = _run_scripted(sim, spec, pose)
    assert res.outcome == "success" and res.collision_with is None


@pytest.mark.parametrize("case", ["ego_rear_ends", "agent_rear_ends"])
def test_constructed_rear_end_on_the_right_step(sim, case):
    spec = _one_agent_trial("behind", "forward")
    ex, ey0 = _ego_centre(spec, 0)
    if case == "ego_rear_ends":
        pose = lambda k: (ex, ey0 + 12.0 + 2.0 * DT * k, math.pi / 2)   # slow car ahead
        kind = "rear_end_by_ego"
    else:
        pose = lambda k: (ex, ey0 - 12.0 + 10.0 * DT * k, math.pi / 2)  # fast car behind
        kind = "rear_end_by_agent"
    expected, _ = _first_overlap_axis_aligned(spec, pose, agent_is_crossing=False)
    res = _run_scripted(sim, spec, pose)
    assert res.outcome == "collision" and res.steps == expected and res.collision_kind == kind
    # SUMO's own check sees a same-lane rear-end too; it is recorded beside ours
    assert res.sumo_collision_step is not None


def test_features_of_a_hand_placed_state(sim):
    spec = _one_agent_trial("left", "forward")
    sim.reset(spec.seed, spec.net_file)
    spawn(sim, spec)
    api, agent = sim.api, spec.agents[0].vehicle_id
    # agent centre at (10, 5) heading north-west, front bumper 2.25 m ahead of it
    yaw = math.radians(135)
    api.vehicle.moveToXY(agent, "", 0, 10 + 2.25 * math.cos(yaw), 5 + 2.25 * math.sin(yaw),
                         yaw_to_sumo_angle(yaw), 2, 5.0)
    sim.step()
    api.vehicle.setPreviousSpeed(agent, 4.0)
    (a,) = read_agents(api, {})
    assert (a.x, a.y, a.yaw, a.speed) == pytest.approx((10.0, 5.0, yaw, 4.0), abs=1e-6)
    ego = EgoState(1.75, -20.0, math.pi / 2, 6.0)
    obs = Observation(0.0, 0, "forward", ego, (a,), (1.75, 20.0), spec.movement.path, 0.0, 0.0,
                      0.0, 8.0)
    x_ego, x_agents = obs.features()
    assert x_ego == pytest.approx([40.0, 40.0, 0.0, -2.0, 6.0, 0.0])
    # relative position (8.25, 25) -> forward 25, left -8.25; relative velocity
    # (-2.83, 2.83) - (0, 6) -> forward -3.17, left 2.83
    r = 4.0 / math.sqrt(2)
    assert x_agents[0] == pytest.approx([math.hypot(8.25, 25.0), 25.0, -8.25, -2.0, r - 6.0, r], abs=1e-6)
    assert obs.node_features().shape == (2, 12)


@pytest.mark.parametrize("net", ["train", "test"])
@pytest.mark.parametrize("command", ["forward", "left", "right"])
def test_blind_completes_an_empty_scene(sim, net, command):
    preset = ScenePreset("empty", command, "train", (), net=net)
    junction = Junction.from_net(TRAIN_NET if net == "train" else TEST_NET)
    res = run_trial(sim, make_trial(preset, junction, 1), BlindPolicy())
    assert res.outcome == "success", res
    assert 4.0 < res.nav_time_s < 20.0
    path = make_trial(preset, junction, 1).movement.path
    lateral = [abs(path.project(x, y).lateral_m) for x, y in res.log[:, 3:5]]
    assert max(lateral) < 1.0  # pure pursuit cuts corners a little


def test_traci_and_libsumo_give_identical_trajectories(sim):
    preset = get_scene("hard-left")
    spec = make_trial(preset, _junction(preset), 5)
    lib = run_trial(sim, spec, BlindPolicy(), record_agents=True)
    with Simulation(spec.net_file, backend="traci") as tsim:
        tra = run_trial(tsim, spec, BlindPolicy(), record_agents=True)
        tsim.close()  # a second close is harmless
    assert lib.steps == tra.steps and lib.outcome == tra.outcome
    assert np.array_equal(lib.log, tra.log) and lib.agent_log == tra.agent_log


def test_one_libsumo_simulation_per_process(sim):
    sim.reset(0, TRAIN_NET)
    other = Simulation(TRAIN_NET)
    with pytest.raises(SimulationError, match="one simulation per process"):
        other.reset(0)
    other.close()
