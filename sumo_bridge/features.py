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
from dataclasses import dataclass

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


# --- feature sets ---------------------------------------------------------------------
CONFLICT_FEATURES = ("path_s", "path_lat", "zone_ego", "zone_agent", "t_ego", "t_agent", "has_zone")
"""Per-agent conflict features (``c_i``, 7-d), defined in :mod:`sumo_bridge.conflict`."""

CLASS_FEATURES = ("is_car", "is_van", "is_truck", "is_motorcycle", "is_bicycle", "is_pedestrian")
"""Per-agent class (``k_i``, 6-d one-hot) from SUMO's vehicle class: passenger, delivery,
truck, motorcycle, bicycle, pedestrian; a class not listed is all zeros."""
CLASS_OF_VCLASS = {"passenger": 0, "delivery": 1, "truck": 2, "motorcycle": 3, "bicycle": 4, "pedestrian": 5}


RULE_FEATURES = ("yields_to_ego", "ego_yields", "accel")
"""Per-agent rules of the road and what it is seen doing (``u_i``, 3-d): the share of the
movements it may take from where it is on which it must give way to the ego, the share on
which the ego must give way to it (from the junction's right of way, as the signs say;
in the agent modes where no agent yields to the ego, 0 and 1), and its acceleration
(m/s^2, clipped to +-:data:`RULE_ACCEL_CLIP`; negative when it brakes)."""
RULE_ACCEL_CLIP = 10.0


def rule_features(agents, plans: dict) -> np.ndarray:
    """(N, 3) :data:`RULE_FEATURES` of ``agents`` (:class:`~sumo_bridge.episode.AgentState`)
    given their plans (``Observation.plans``; an agent without one: no rule, 0 and 1) (pure)."""
    out = np.zeros((len(agents), len(RULE_FEATURES)))
    for i, a in enumerate(agents):
        plan = plans.get(a.id)
        if plan is not None and plan.right_of_way:
            n = plan.candidates
            out[i, 0], out[i, 1] = len(plan.gives_way) / n, len(plan.has_way) / n
        else:
            out[i, 1] = 1.0
        out[i, 2] = min(max(a.accel, -RULE_ACCEL_CLIP), RULE_ACCEL_CLIP)
    return out


def class_features(vclasses) -> np.ndarray:
    """(N, 6) :data:`CLASS_FEATURES` of agents of these SUMO classes (pure)."""
    out = np.zeros((len(vclasses), len(CLASS_FEATURES)))
    for i, vc in enumerate(vclasses):
        k = CLASS_OF_VCLASS.get(vc)
        if k is not None:
            out[i, k] = 1.0
    return out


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


@njit(cache=True)
def route_features_path(pts, sl, s_m, x, y, yaw, lateral_m, to_entry_m, to_exit_m, ahead_m, clip_m):
    """``r`` (10,) from the ego pose and its reference path (see :data:`ROUTE_FEATURES`), the
    path given as its points ``pts`` (n, 2) and arc lengths ``sl`` (n,), the look-ahead
    points found as ``Polyline.point_at`` finds them (compiled: the closed loop computes
    this every step; tested equal to the plain-Python oracle in the tests)."""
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

NO_EGO_EXTRA = np.zeros(0)
"""The ego's extra columns of a feature set without any."""
NO_AGENT_EXTRA = np.zeros((0, 0))
"""The agents' extra columns of a feature set without any (the kernels test ``shape[1]``)."""


@dataclass(frozen=True)
class FeatureBlock:
    """Columns a feature set appends to the ego's row or to every agent's row.

    ``key`` names both the dataset column that stores the block (``gcil.dataset``) and the
    :class:`~sumo_bridge.episode.Observation` method that computes it for one step (cached
    there, compiled where it runs every step): ``(len(columns),)`` for an ego block,
    ``(N, len(columns))`` for an agent block."""

    key: str
    columns: tuple[str, ...]

    def of(self, obs) -> np.ndarray:
        return getattr(obs, self.key)()


ROUTE = FeatureBlock("route_features", ROUTE_FEATURES)
CONFLICT = FeatureBlock("conflict_features", CONFLICT_FEATURES)
CLASS = FeatureBlock("class_features", CLASS_FEATURES)
RULE = FeatureBlock("rule_features", RULE_FEATURES)


@dataclass(frozen=True)
class FeatureSet:
    """What a model sees: ``x_ego`` then its ``ego_blocks``; per agent ``x_i`` then its
    ``agent_blocks``. The one place a feature set is defined; every tool asks it (widths,
    dataset columns, a step's rows, what a checkpoint records) instead of its name."""

    name: str
    ego_blocks: tuple[FeatureBlock, ...] = ()
    agent_blocks: tuple[FeatureBlock, ...] = ()
    doc: str = ""

    @property
    def blocks(self) -> tuple[FeatureBlock, ...]:
        return self.ego_blocks + self.agent_blocks

    @property
    def ego_extra_width(self) -> int:
        return sum(len(b.columns) for b in self.ego_blocks)

    @property
    def agent_extra_width(self) -> int:
        return sum(len(b.columns) for b in self.agent_blocks)

    @property
    def ego_width(self) -> int:
        """Width of the ego's row: ``x_ego`` (6) and the ego blocks (16 with the route features)."""
        return len(EGO_FEATURES) + self.ego_extra_width

    @property
    def agent_width(self) -> int:
        """Width of an agent's row: ``x_i`` (6) and the agent blocks (13 with the conflict features)."""
        return len(AGENT_FEATURES) + self.agent_extra_width

    # one step, from a bridge Observation
    def ego_extra(self, obs) -> np.ndarray:
        """The ego blocks of one step, (ego_extra_width,)."""
        if not self.ego_blocks:
            return NO_EGO_EXTRA
        if len(self.ego_blocks) == 1:
            return self.ego_blocks[0].of(obs)
        return np.concatenate([b.of(obs) for b in self.ego_blocks])

    def agent_extra(self, obs) -> np.ndarray:
        """The agent blocks of one step, (N, agent_extra_width), or (0, 0) without any."""
        if not self.agent_blocks:
            return NO_AGENT_EXTRA
        if len(self.agent_blocks) == 1:
            return self.agent_blocks[0].of(obs)
        return np.hstack([b.of(obs) for b in self.agent_blocks])

    def ego_row(self, obs) -> np.ndarray:
        x_ego = obs.features()[0]
        return np.concatenate([x_ego, self.ego_extra(obs)]) if self.ego_blocks else x_ego

    def agent_rows(self, obs) -> np.ndarray:
        x_agents = obs.features()[1]
        return np.hstack([x_agents, self.agent_extra(obs)]) if self.agent_blocks else x_agents

    # datasets (a mapping of column name -> array, gcil.dataset's schema)
    def missing(self, columns) -> list[str]:
        """The dataset columns this set needs that ``columns`` lacks."""
        return [b.key for b in self.blocks if b.key not in columns]

    def ego_inputs(self, arrays) -> np.ndarray:
        """(T, ego_width): every step's ego row from a dataset's columns."""
        return _columns(arrays, "ego_features", self.ego_blocks)

    def agent_inputs(self, arrays) -> np.ndarray:
        """(A, agent_width): every agent row from a dataset's columns."""
        return _columns(arrays, "agent_features", self.agent_blocks)

    # checkpoints
    def checkpoint_fields(self) -> dict:
        """What a checkpoint records of this set (the paper's set: nothing, as before sets existed)."""
        if not self.blocks:
            return {}
        return {"feature_set": self.name, **{b.key: list(b.columns) for b in self.blocks}}

    def matches(self, blob: dict) -> bool:
        """Whether a checkpoint's recorded columns are the ones this version computes."""
        return all(blob.get(b.key) == list(b.columns) for b in self.blocks)


def _columns(arrays, base: str, blocks: tuple[FeatureBlock, ...]) -> np.ndarray:
    """A dataset's ``base`` column with the blocks' columns appended (the column itself without blocks)."""
    if not blocks:
        return arrays[base]
    return np.concatenate([arrays[base]] + [arrays[b.key] for b in blocks], axis=1)


FEATURE_SETS: dict[str, FeatureSet] = {}
"""Registered feature sets by name (:func:`register_feature_set`)."""


def register_feature_set(fs: FeatureSet) -> FeatureSet:
    """Make ``fs`` known to every tool. Its extra widths must differ from every other set's:
    a model records them (``route_dim``, ``conflict_dim``) and is matched to its set by them."""
    if fs.name in FEATURE_SETS:
        raise ConfigError(f"feature set {fs.name!r} is registered twice")
    for other in FEATURE_SETS.values():
        if (other.ego_extra_width, other.agent_extra_width) == (fs.ego_extra_width, fs.agent_extra_width):
            raise ConfigError(f"feature set {fs.name!r} has the widths of {other.name!r}; give it other columns")
    FEATURE_SETS[fs.name] = fs
    return fs


def feature_set(name: "str | FeatureSet") -> FeatureSet:
    """The registered set called ``name`` (a set passes through); a one-line error naming them otherwise."""
    if isinstance(name, FeatureSet):
        return name
    fs = FEATURE_SETS.get(name) if isinstance(name, str) else None
    if fs is None:
        raise ConfigError(f"unknown feature set {name!r} (--features); known: {', '.join(FEATURE_SETS)}")
    return fs


def check_feature_set(name: str) -> str:
    """``name`` if it is a registered feature set; a one-line error naming them otherwise."""
    return feature_set(name).name


def by_widths(ego_extra: int, agent_extra: int) -> FeatureSet:
    """The registered set with these extra widths (a model's ``route_dim`` / ``conflict_dim``)."""
    for fs in FEATURE_SETS.values():
        if (fs.ego_extra_width, fs.agent_extra_width) == (ego_extra, agent_extra):
            return fs
    raise ConfigError(f"no feature set adds {ego_extra} ego and {agent_extra} agent columns; "
                      f"known: {', '.join(FEATURE_SETS)}")


def all_blocks() -> tuple[tuple[FeatureBlock, ...], tuple[FeatureBlock, ...]]:
    """(ego blocks, agent blocks) of every registered set, each once, in registration
    order: what the collector records so that one dataset trains any feature set."""
    ego = dict.fromkeys(b for fs in FEATURE_SETS.values() for b in fs.ego_blocks)
    agent = dict.fromkeys(b for fs in FEATURE_SETS.values() for b in fs.agent_blocks)
    return tuple(ego), tuple(agent)


PAPER = register_feature_set(FeatureSet("paper", doc="``x_ego`` and ``x_i`` as defined above (the paper's)."))
register_feature_set(FeatureSet("route", (ROUTE,), doc="``paper``, ``x_ego`` extended by :data:`ROUTE_FEATURES`."))
register_feature_set(FeatureSet(
    "conflict", (ROUTE,), (CONFLICT,),
    doc="``route``, each agent's ``x_i`` extended by :data:`CONFLICT_FEATURES` (where its possible "
        "paths meet the ego's: :mod:`sumo_bridge.conflict`)."))
register_feature_set(FeatureSet(
    "classed", (ROUTE,), (CONFLICT, CLASS),
    doc="``conflict``, each agent's row extended by its class (:data:`CLASS_FEATURES`: pedestrians "
        "among the nodes, told apart from vehicles, and vehicles from each other)."))
register_feature_set(FeatureSet(
    "rules", (ROUTE,), (CONFLICT, CLASS, RULE),
    doc="``classed``, each agent's row extended by the rules of the road between it and the ego and "
        "its acceleration (:data:`RULE_FEATURES`: who must give way, and whether it is seen braking)."))
