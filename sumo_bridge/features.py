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
from numba import njit

from .errors import ConfigError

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


# --- the route feature set ------------------------------------------------------------
FEATURE_SETS = ("paper", "route", "conflict")
"""``paper``: ``x_ego`` and ``x_i`` as above. ``route``: the same, plus :data:`ROUTE_FEATURES`.
``conflict``: ``route``, and each agent's ``x_i`` extended by :data:`CONFLICT_FEATURES`
(where its possible paths meet the ego's: :mod:`sumo_bridge.conflict`)."""
CONFLICT_FEATURES = ("path_s", "path_lat", "zone_ego", "zone_agent", "t_ego", "t_agent", "has_zone")
"""Per-agent conflict features (``c_i``, 7-d), defined in :mod:`sumo_bridge.conflict`."""


def agent_width(feature_set: str) -> int:
    """Width of an agent's row in ``feature_set``: ``x_i`` (6), with ``c_i`` (13) for ``conflict``."""
    return len(AGENT_FEATURES) + (len(CONFLICT_FEATURES) if feature_set == "conflict" else 0)


def uses_route(feature_set: str) -> bool:
    """Whether ``feature_set`` appends :data:`ROUTE_FEATURES` to ``x_ego``."""
    return feature_set in ("route", "conflict")


def check_feature_set(name: str) -> str:
    """``name`` if it is one of :data:`FEATURE_SETS`; a one-line error naming them otherwise."""
    if name not in FEATURE_SETS:
        raise ConfigError(f"unknown feature set {name!r} (--features); known: {', '.join(FEATURE_SETS)}")
    return name


LOOKAHEAD_M = (5.0, 10.0, 20.0)
"""Arc lengths ahead of the ego's projection at which the reference path is sampled (m)."""
ROUTE_CLIP_M = 50.0
"""Distances along the path to the junction are clipped to [-ROUTE_CLIP_M, ROUTE_CLIP_M] (m)."""
ROUTE_FEATURES = ("lateral", "heading_err") + tuple(f"ahead{int(d)}_{ax}" for d in LOOKAHEAD_M for ax in "xy") \
    + ("to_entry", "to_exit")
"""Where the lane and the junction are, in the ego frame (``r``, 10-d):

- ``lateral``: signed offset of the ego centre from the reference path (m, left of the
  path positive): how far it has drifted, which the goal alone cannot tell.
- ``heading_err``: ego yaw minus the path's heading at the projection (rad, wrapped):
  the steering error a driver corrects first.
- ``ahead{5,10,20}_{x,y}``: the reference path 5, 10 and 20 m ahead of the projection,
  in the ego frame (m): the curve to come, on any junction geometry.
- ``to_entry``, ``to_exit``: arc length from the ego centre to where the junction begins
  and ends on its path (m; negative once past; clipped to +-ROUTE_CLIP_M): where to
  wait and when it is through, which ``d_goal`` ties to one geometry.
"""


def route_features(x: float, y: float, yaw: float, lateral_m: float, path_heading: float,
                   ahead_xy, to_entry_m: float, to_exit_m: float) -> np.ndarray:
    """``r`` (10,) from the ego pose and its reference path (see :data:`ROUTE_FEATURES`).

    ``ahead_xy``: the world points of the path at :data:`LOOKAHEAD_M` ahead, (3, 2)."""
    c, s = math.cos(yaw), math.sin(yaw)
    out = np.empty(len(ROUTE_FEATURES))
    out[0] = lateral_m
    out[1] = math.atan2(math.sin(yaw - path_heading), math.cos(yaw - path_heading))
    for k, (px, py) in enumerate(ahead_xy):
        dx, dy = px - x, py - y
        out[2 + 2 * k] = c * dx + s * dy
        out[3 + 2 * k] = -s * dx + c * dy
    out[-2] = min(max(to_entry_m, -ROUTE_CLIP_M), ROUTE_CLIP_M)
    out[-1] = min(max(to_exit_m, -ROUTE_CLIP_M), ROUTE_CLIP_M)
    return out


@njit(cache=True)
def route_features_path(pts, sl, s_m, x, y, yaw, lateral_m, to_entry_m, to_exit_m, ahead_m, clip_m):
    """:func:`route_features` with the path given as its points ``pts`` (n, 2) and arc
    lengths ``sl`` (n,), the look-ahead points found as ``Polyline.point_at`` finds them
    (the same arithmetic, compiled: the closed loop computes this every step; tested
    equal to the Python path)."""
    n = sl.shape[0]
    m = ahead_m.shape[0]
    out = np.empty(2 * m + 4)
    c, s = math.cos(yaw), math.sin(yaw)
    heading = 0.0
    for k in range(m + 1):  # k = 0: the projection itself (its heading); then ``ahead_m``
        q = s_m if k == 0 else s_m + ahead_m[k - 1]
        q = min(max(q, 0.0), sl[n - 1])
        i = np.searchsorted(sl, q, side="right") - 1
        i = min(max(i, 0), n - 2)
        x0, y0, x1, y1 = pts[i, 0], pts[i, 1], pts[i + 1, 0], pts[i + 1, 1]
        u = (q - sl[i]) / (sl[i + 1] - sl[i])
        if k == 0:
            heading = math.atan2(y1 - y0, x1 - x0)
            continue
        dx, dy = x0 + u * (x1 - x0) - x, y0 + u * (y1 - y0) - y
        out[2 * k] = c * dx + s * dy
        out[2 * k + 1] = -s * dx + c * dy
    out[0] = lateral_m
    out[1] = math.atan2(math.sin(yaw - heading), math.cos(yaw - heading))
    out[2 * m + 2] = min(max(to_entry_m, -clip_m), clip_m)
    out[2 * m + 3] = min(max(to_exit_m, -clip_m), clip_m)
    return out


LOOKAHEAD_ARRAY = np.array(LOOKAHEAD_M)
