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
