"""Per-step features (docs/method.md, section 2) in the ego heading frame (pure numpy).

Frame: origin at the ego centre, x forward along the ego's heading, y to its left;
metres and m/s. Definitions (N agents):

- ``x_ego = [d_goal, dx_goal, dy_goal, v_err, vx, vy]``: distance to the goal, the goal
  in the ego frame, ``v_err = v - v_pref``, and the ego's velocity in its own frame
  (``vy`` is the side-slip component of the bicycle model, 0 when driving straight).
- ``x_i = [d_i, dx_i, dy_i, v_rel_i, vx_rel_i, vy_rel_i]``: distance to agent i's
  centre, its position in the ego frame, the speed difference ``|v_i| - |v_ego|``, and
  the relative velocity ``v_i - v_ego`` (world vectors) expressed in the ego frame.
- node features ``s_i = [x_ego, x_i]`` (12-d); the ego node is ``[x_ego, 0]``.

Shapes: ``agents`` is (N, 4) ``[x, y, yaw, speed]`` with world centres; results are
``x_ego`` (6,), ``x_agents`` (N, 6), nodes (N + 1, 12). N may be 0.
"""
from __future__ import annotations

import math

import numpy as np

EGO_FEATURES = ("d_goal", "dx_goal", "dy_goal", "v_err", "vx", "vy")
AGENT_FEATURES = ("d", "dx", "dy", "v_rel", "vx_rel", "vy_rel")
NODE_FEATURES = tuple(f"ego_{n}" for n in EGO_FEATURES) + tuple(f"agent_{n}" for n in AGENT_FEATURES)


def ego_features(x: float, y: float, yaw: float, speed: float, slip: float,
                 goal_xy: tuple[float, float], preferred_speed: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    gx, gy = goal_xy[0] - x, goal_xy[1] - y
    return np.array([math.hypot(gx, gy), c * gx + s * gy, -s * gx + c * gy,
                     speed - preferred_speed, speed * math.cos(slip), speed * math.sin(slip)])


def agent_features(x: float, y: float, yaw: float, speed: float, slip: float,
                   agents: np.ndarray) -> np.ndarray:
    agents = np.asarray(agents, dtype=float).reshape(-1, 4)
    c, s = math.cos(yaw), math.sin(yaw)
    rx, ry = agents[:, 0] - x, agents[:, 1] - y
    ux = agents[:, 3] * np.cos(agents[:, 2]) - speed * math.cos(yaw + slip)
    uy = agents[:, 3] * np.sin(agents[:, 2]) - speed * math.sin(yaw + slip)
    out = np.empty((len(agents), 6))
    out[:, 0] = np.hypot(rx, ry)
    out[:, 1] = c * rx + s * ry
    out[:, 2] = -s * rx + c * ry
    out[:, 3] = agents[:, 3] - speed
    out[:, 4] = c * ux + s * uy
    out[:, 5] = -s * ux + c * uy
    return out


def node_features(x_ego: np.ndarray, x_agents: np.ndarray) -> np.ndarray:
    """Stack ``[x_ego, x_i]`` per node; node 0 is the ego with ``x_0 = 0``."""
    n = len(x_agents)
    nodes = np.zeros((n + 1, 12))
    nodes[:, :6] = x_ego
    nodes[1:, 6:] = x_agents
    return nodes
