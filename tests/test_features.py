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
    from sumo_bridge.features import ROUTE_CLIP_M, ROUTE_FEATURES, route_features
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
