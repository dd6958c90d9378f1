import math

import numpy as np
import pytest

from sumo_bridge import features as F


def test_ego_features_hand_computed():
    # ego at (10, 5) heading north (yaw 90 deg), 6 m/s, goal at (7, 9)
    x = F.ego_features(10.0, 5.0, math.pi / 2, 6.0, 0.0, (7.0, 9.0), 8.0)
    # goal offset (-3, 4): forward (north) 4, left (west) 3
    assert x == pytest.approx([5.0, 4.0, 3.0, -2.0, 6.0, 0.0])


def test_ego_velocity_includes_slip():
    x = F.ego_features(0.0, 0.0, 0.0, 2.0, math.radians(30), (1.0, 0.0), 2.0)
    assert x[4:] == pytest.approx([2.0 * math.cos(math.radians(30)), 1.0])


def test_agent_features_hand_computed():
    # ego at origin heading east at 4 m/s; agent at (3, 4) heading north at 5 m/s
    agents = np.array([[3.0, 4.0, math.pi / 2, 5.0],
                       [-2.0, 0.0, 0.0, 4.0]])        # follower, same velocity
    x = F.agent_features(0.0, 0.0, 0.0, 4.0, 0.0, agents)
    assert x[0] == pytest.approx([5.0, 3.0, 4.0, 1.0, -4.0, 5.0])
    assert x[1] == pytest.approx([2.0, -2.0, 0.0, 0.0, 0.0, 0.0])


def test_agent_features_rotate_into_ego_frame():
    # ego heading north: an agent due east is on the ego's right (dy < 0)
    x = F.agent_features(0.0, 0.0, math.pi / 2, 0.0, 0.0, np.array([[5.0, 0.0, math.pi, 3.0]]))
    # agent moving west = towards +y... in ego frame: velocity (-3, 0) world -> forward 0, left +3
    assert x[0] == pytest.approx([5.0, 0.0, -5.0, 3.0, 0.0, 3.0])


def test_node_features_layout_and_zero_agents():
    x_ego = np.arange(6.0)
    nodes = F.node_features(x_ego, np.ones((2, 6)))
    assert nodes.shape == (3, 12)
    assert np.all(nodes[:, :6] == x_ego) and np.all(nodes[0, 6:] == 0) and np.all(nodes[1:, 6:] == 1)
    empty = F.agent_features(0, 0, 0, 1.0, 0.0, np.zeros((0, 4)))
    assert empty.shape == (0, 6)
    assert F.node_features(x_ego, empty).shape == (1, 12)
    assert len(F.NODE_FEATURES) == 12


def test_route_features_by_hand_on_a_constructed_pose_and_path():
    from oracles import route_features
    from sumo_bridge.features import ROUTE_CLIP_M, ROUTE_FEATURES
    # the ego at (1, 2) facing north-east (yaw 45 deg), 0.5 m left of a path heading north
    yaw = math.pi / 4
    ahead = [(0.5, 7.0), (0.5, 12.0), (0.5, 22.0)]  # path points 5, 10, 20 m ahead (world)
    r = route_features(1.0, 2.0, yaw, 0.5, math.pi / 2, ahead, 30.0, -80.0)
    assert len(r) == len(ROUTE_FEATURES) == 10
    assert r[0] == 0.5
    assert math.isclose(r[1], -math.pi / 4)  # heading error: 45 deg right of the path
    c = s = math.sqrt(0.5)
    for k, (px, py) in enumerate(ahead):
        dx, dy = px - 1.0, py - 2.0
        assert math.isclose(r[2 + 2 * k], c * dx + s * dy) and math.isclose(r[3 + 2 * k], -s * dx + c * dy)
    assert math.isclose(r[2], (-0.5 + 5.0) * c) and math.isclose(r[3], (0.5 + 5.0) * c)  # ahead-left
    assert r[8] == 30.0 and r[9] == -ROUTE_CLIP_M  # past the exit by 80 m: clipped
    wrapped = route_features(0.0, 0.0, math.radians(179), 0.0, math.radians(-179), ahead, 0.0, 0.0)
    assert math.isclose(wrapped[1], math.radians(-2))  # heading error wraps across +-pi


def test_conflict_features_by_hand_on_constructed_paths():
    """The ego 20 m along a path due east (0,0)-(100,0) at 4 m/s. Agent A (approaching
    from the south at 5 m/s, 15 m right of the ego path) may take two movements: the
    listed-first one meets the ego path in a zone it reaches in 5 s, the other in 2.6 s:
    the earlier is chosen. B has no plan (map features only); C is past its zone; D
    stands still (its time counts at the 1 m/s floor)."""
    from sumo_bridge.conflict import CLIP_M, LAT_CLIP_M, T_CLIP_S, _conflict_kernel
    ep, es = np.array([[0.0, 0.0], [100.0, 0.0]]), np.array([0.0, 100.0])
    north = np.array([[50.0, -50.0], [50.0, 50.0]])
    cpts = np.vstack([north, north])  # two candidate movements on the same line
    csl = np.array([0.0, 100.0, 0.0, 100.0])
    # per candidate: first point, points, junction entry, first zone, zones
    cinfo = np.array([[0, 2, 40.0, 0, 1], [2, 2, 40.0, 1, 1]], dtype=float)
    zall = np.array([[70.0, 75.0, 60.0, 65.0], [48.0, 52.0, 48.0, 52.0]])
    sizes = np.array([[4.0, 1.8, 14.0]])
    cand_of = np.array([[0, 2]], dtype=np.int64)
    agents = np.array([[50.0, -15.0, math.pi / 2, 5.0],   # A
                       [10.0, 3.0, 0.0, 2.0],             # B: no plan
                       [50.0, 53.0, math.pi / 2, 5.0],    # C: beyond its path's end, past both zones
                       [50.0, 40.0 - 50.0 + 1.0, math.pi / 2, 0.0]])  # D: stopped 9 m south of the line
    idx = np.array([0, -1, 0, 0], dtype=np.int64)
    out = _conflict_kernel(agents, idx, ep, es, sizes, cand_of, cpts, csl, cinfo, zall, 20.0, 4.0, 2.5, 2.0)
    assert out.shape == (4, len(F.CONFLICT_FEATURES)) == (4, 7)
    # A: on the ego path at s 50 (30 m ahead), 15 m right; zone 2: ego 28 m (7 s), agent 13 m (2.6 s)
    np.testing.assert_allclose(out[0], [30.0, -15.0, 28.0, 13.0, 7.0, 2.6, 1.0], rtol=1e-12)
    np.testing.assert_allclose(out[1], [-10.0, 3.0, CLIP_M, CLIP_M, T_CLIP_S, T_CLIP_S, 0.0], rtol=1e-12)
    np.testing.assert_allclose(out[2], [30.0, LAT_CLIP_M, CLIP_M, CLIP_M, T_CLIP_S, T_CLIP_S, 0.0], rtol=1e-12)
    # D at s_a 41 on its path: zone 2 is 7 m ahead of it, at the 1 m/s floor 7 s
    np.testing.assert_allclose(out[3], [30.0, -9.0, 28.0, 7.0, 7.0, 7.0, 1.0], rtol=1e-12)
    # the ego past zone 2 (its rear beyond e1 = 52): only zone 1 is left for A
    late = _conflict_kernel(agents[:1], idx[:1], ep, es, sizes, cand_of, cpts, csl, cinfo, zall, 55.0, 4.0, 2.5, 2.0)
    np.testing.assert_allclose(late[0], [-5.0, -15.0, 15.0, 25.0, 3.75, 5.0, 1.0], rtol=1e-12)
