"""Scene presets and their sampling into concrete, seeded trials (pure; no SUMO calls).

A :class:`ScenePreset` names the ego's command and a list of :class:`AgentSpec` given by
*role* (the arm relative to the ego) and *command*, never by edge id, so a preset plays
on any junction :class:`~sumo_bridge.junction.Junction` accepts. :func:`make_trial`
turns a preset, a junction and one integer seed into a :class:`TrialSpec`: start
positions are drawn uniformly from each agent's range with ``numpy.random.default_rng(seed)``
and the same seed is SUMO's ``--seed``, so the seed fixes the trial completely.

Distances: ``start_m`` of an agent is its front bumper's distance before the end of its
approach lane (the stop line). For role ``behind`` it is the gap behind the ego's front
bumper instead, so a follower never starts inside the ego; for role ``ahead`` (a leader
on the ego's own arm) the gap between the ego's front bumper and the leader's rear.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from .config import TrialConfig
from .errors import SceneError
from .junction import GOAL_END_MARGIN_M, MIN_GOAL_PAST_M, NODE_CLEARANCE_M, ROLES, Junction, Movement
from .vocabulary import COMMANDS, DENSITIES, TEST_DENSITIES

AGENT_ROLES = ROLES + ("ahead",)
"""Roles an :class:`AgentSpec` may take: the junction's (:data:`ROLES`) and ``ahead``, a
leader on the ego's own approach that starts between the ego and the stop line."""


def _approach_of(roles: dict, role: str):
    """The approach an agent of ``role`` starts on (a leader: the ego's, like a follower)."""
    return roles.get("behind" if role == "ahead" else role)


VEHICLE_TYPES = {
    # id: (vClass, length_m, width_m), as in data/vtypes.add.xml
    "car": ("passenger", 4.5, 1.8),
    "van": ("delivery", 5.5, 2.0),
    "truck": ("truck", 7.5, 2.4),
    "motorcycle": ("motorcycle", 2.2, 0.9),
    "bicycle": ("bicycle", 1.7, 0.65),
}
EGO_TYPE = ("ego", 4.5, 1.8)
PERSON_TYPE = ("pedestrian", 0.3, 0.5)
"""(vClass, length_m, width_m) of a pedestrian (``TrialConfig.pedestrians_ph``): SUMO's
default pedestrian is 0.215 m by 0.478 m; its footprint is what the collision check uses."""


@dataclass(frozen=True)
class AgentSpec:
    role: str
    """Arm relative to the ego: behind (the ego's own arm), right, opposite, left; or
    ahead (the ego's own arm, in front of it)."""
    command: str
    """forward, left or right, from the agent's own point of view."""
    vtype: str
    """One of :data:`VEHICLE_TYPES`."""
    start_m: tuple[float, float]
    """Range of the start distance (m), see the module docstring."""
    max_speed_mps: float | None = None
    """Cap on this agent's speed (m/s); None keeps its type's and the road's limit."""

    def __post_init__(self) -> None:
        if self.role not in AGENT_ROLES:
            raise SceneError(f"AgentSpec.role must be one of {AGENT_ROLES}, got {self.role!r}")
        if self.command not in COMMANDS:
            raise SceneError(f"AgentSpec.command must be one of {COMMANDS}, got {self.command!r}")
        if self.vtype not in VEHICLE_TYPES:
            raise SceneError(f"AgentSpec.vtype must be one of {sorted(VEHICLE_TYPES)}, got {self.vtype!r}")
        lo, hi = self.start_m
        if not 0 <= lo <= hi:
            raise SceneError(f"AgentSpec.start_m must be 0 <= lo <= hi, got {self.start_m}")


@dataclass(frozen=True)
class ScenePreset:
    name: str
    command: str
    density: str
    agents: tuple[AgentSpec, ...]
    ego_start_m: tuple[float, float] = (25.0, 32.0)
    """Range of the ego front bumper's distance before the stop line (m)."""
    ego_speed_mps: tuple[float, float] = (5.0, 8.0)
    """Range of the ego's initial speed (m/s)."""
    net: str = "test"
    """Shipped net the preset belongs to (``train`` or ``test``); any net can be used."""


def _a(role, command, vtype, lo, hi, vmax=None):
    return AgentSpec(role, command, vtype, (float(lo), float(hi)), vmax)


# Followers on the ego's arm start 40-52 m behind it and are capped well below the
# ego's preferred speed (8 m/s): an ego that drives on is never caught; in the paper's
# agent mode one that waits in their way for more than ~10 s is. (Followers 28-40 m
# behind at 7 m/s hit the expert in most trials where it had to wait in that mode: the
# scenes were changed, not the bar.)
_FOLLOW = 5.0
_BEHIND = (40, 52)

SCENES: dict[str, ScenePreset] = {}


def _register(p: ScenePreset) -> None:
    SCENES[p.name] = p


# --- training scenes (training junction): every agent's path overlaps the ego's ------
_register(ScenePreset("train-forward", "forward", "train", (
    _a("left", "forward", "car", 50, 68),
    _a("right", "forward", "car", 45, 65),
    _a("opposite", "left", "car", 30, 45),
    _a("left", "left", "car", 20, 30),
    _a("behind", "forward", "car", *_BEHIND, _FOLLOW),
), net="train"))
_register(ScenePreset("train-left", "left", "train", (
    _a("opposite", "forward", "car", 30, 48),
    _a("left", "forward", "car", 48, 68),
    _a("behind", "left", "car", *_BEHIND, _FOLLOW),
), net="train"))
_register(ScenePreset("train-right", "right", "train", (
    _a("left", "forward", "car", 45, 65),
    _a("opposite", "left", "car", 28, 45),
    _a("behind", "right", "car", *_BEHIND, _FOLLOW),
), net="train"))

# --- test scenes (test junction): 3 / 5 / 7 agents, bicycles, several types, and some
# agents that never cross the ego's path ----------------------------------------------
_TEST = {
    ("forward", "easy"): (
        _a("left", "forward", "car", 48, 66),
        _a("right", "forward", "bicycle", 12, 22),
        _a("opposite", "forward", "motorcycle", 30, 45),          # no conflict
    ),
    ("forward", "middle"): (
        _a("left", "forward", "car", 48, 66),
        _a("right", "forward", "van", 42, 60),
        _a("opposite", "left", "car", 28, 42),
        _a("left", "right", "car", 20, 35),                       # no conflict
        _a("behind", "forward", "bicycle", *_BEHIND, _FOLLOW),
    ),
    ("forward", "hard"): (
        _a("left", "forward", "truck", 40, 55),
        _a("left", "forward", "car", 62, 78),
        _a("right", "forward", "car", 45, 62),
        _a("right", "right", "bicycle", 10, 18),
        _a("opposite", "left", "motorcycle", 28, 42),
        _a("opposite", "forward", "car", 50, 65),                 # no conflict
        _a("behind", "forward", "car", *_BEHIND, _FOLLOW),
    ),
    ("left", "easy"): (
        _a("opposite", "forward", "car", 30, 46),
        _a("left", "forward", "bicycle", 14, 24),
        _a("right", "right", "car", 40, 60),                      # no conflict
    ),
    ("left", "middle"): (
        _a("opposite", "forward", "car", 28, 42),
        _a("opposite", "forward", "motorcycle", 50, 62),
        _a("left", "forward", "car", 48, 66),
        _a("right", "forward", "bicycle", 14, 24),
        _a("left", "right", "van", 25, 40),                       # no conflict
    ),
    ("left", "hard"): (
        _a("opposite", "forward", "car", 28, 40),
        _a("opposite", "forward", "van", 50, 62),
        _a("left", "forward", "car", 48, 66),
        _a("right", "forward", "truck", 35, 50),
        _a("opposite", "right", "bicycle", 66, 76),               # behind the oncoming cars
        _a("behind", "left", "car", *_BEHIND, _FOLLOW),
        _a("right", "right", "motorcycle", 55, 70),               # no conflict
    ),
    ("right", "easy"): (
        _a("left", "forward", "car", 45, 62),
        _a("opposite", "left", "bicycle", 10, 18),
        _a("right", "forward", "car", 35, 55),                    # no conflict
    ),
    ("right", "middle"): (
        _a("left", "forward", "car", 45, 62),
        _a("left", "forward", "bicycle", 12, 20),
        _a("opposite", "left", "car", 28, 42),
        _a("right", "forward", "van", 35, 55),                    # no conflict
        _a("behind", "right", "motorcycle", *_BEHIND, _FOLLOW),
    ),
    ("right", "hard"): (
        _a("left", "forward", "car", 45, 60),
        _a("left", "forward", "truck", 66, 80),
        _a("opposite", "left", "car", 28, 40),
        _a("opposite", "left", "motorcycle", 48, 60),
        _a("behind", "right", "car", *_BEHIND, _FOLLOW),
        _a("right", "forward", "car", 35, 55),                    # no conflict
        _a("opposite", "forward", "bicycle", 10, 20),             # no conflict
    ),
}
for (_cmd, _dens), _agents in _TEST.items():
    _register(ScenePreset(f"{_dens}-{_cmd}", _cmd, _dens, _agents, net="test"))

TRAIN_SCENES = ("train-forward", "train-left", "train-right")
TEST_SCENES = tuple(f"{d}-{c}" for d in TEST_DENSITIES for c in COMMANDS)


def get_scene(name: str) -> ScenePreset:
    try:
        return SCENES[name]
    except KeyError:
        raise SceneError(f"unknown scene {name!r}; known: {', '.join(SCENES)}") from None


def scene_name(density: str, command: str) -> str:
    return f"{density}-{command}"


@dataclass(frozen=True)
class AgentPlan:
    """One agent of a concrete trial."""

    vehicle_id: str
    vtype: str
    movement: Movement
    depart_pos_m: float
    """Front bumper position at insertion: arc length on the movement's path (m from the
    start of its arm; on a one-edge arm, from the start of the approach lane)."""
    max_speed_mps: float | None
    conflicts: bool
    """Whether this agent's path comes within touching distance of the ego's path."""
    alternatives: tuple = ()
    """The other lane-level movements between the same edges (multi-lane roads): SUMO's
    lane changing may take the agent through any of them."""
    possible: tuple = ()
    """The movements to the agent's other exits from its approach (each with its lane-level
    alternatives): what an expert that does not know intentions allows for
    (``ExpertConfig.intent="any"``)."""
    violator: bool = False
    """In agent mode ``right-of-way``: this agent ignores the ego at the junction (it does
    not yield to it where it should; ``TrialConfig.violators``)."""
    gives_way: frozenset = frozenset()
    """In agent mode ``right-of-way``: the ``lanes`` of those of its candidate movements
    (its own, ``alternatives``, ``possible``) on which it must yield to the ego by the
    junction's right of way (:meth:`~sumo_bridge.junction.Junction.has_priority`); empty in
    the other modes, where no agent yields to the ego. What the expert may know (the
    rules of the road); who is a violator it may not."""
    right_of_way: bool = False
    """The trial plays the junction's right of way between this agent and the ego (agent
    mode ``right-of-way``): where the agent has it, the expert waits at the stop line."""
    depart_time_s: float = 0.0
    """When it enters (s): 0 for the scene's agents, the arrival time for a flow's
    vehicles (``TrialConfig.flow_vph``), which the trial inserts as they come."""
    has_way: frozenset = frozenset()
    """In agent mode ``right-of-way``: the ``lanes`` of those of its candidate movements on
    which the ego must yield to it (the counterpart of :attr:`gives_way`; a pedestrian's
    walk over a zebra crossing); empty in the other modes."""

    @property
    def candidates(self) -> int:
        """How many movements it may take from where it is (its own, ``alternatives``,
        ``possible``): what an observer that does not know its intent allows for."""
        return 1 + len(self.alternatives) + len(self.possible)

    @property
    def is_person(self) -> bool:
        """A pedestrian (inserted as a SUMO person walking ``movement``'s ends)."""
        return self.vtype == PERSON_TYPE[0]

    @property
    def length_m(self) -> float:
        return (PERSON_TYPE if self.is_person else VEHICLE_TYPES[self.vtype])[1]

    @property
    def width_m(self) -> float:
        return (PERSON_TYPE if self.is_person else VEHICLE_TYPES[self.vtype])[2]


@dataclass(frozen=True)
class TrialSpec:
    """A fully determined trial: the preset, the seed and everything drawn from it."""

    scene: str
    seed: int
    command: str
    net_file: str
    movement: Movement
    ego_depart_pos_m: float
    ego_speed_mps: float
    goal_xy: tuple[float, float]
    goal_s_m: float
    agents: tuple[AgentPlan, ...] = field(default=())
    ego_insert_speed_mps: float | None = None
    """The speed SUMO is first asked to insert the ego at, where its insertion check wants
    less than ``ego_speed_mps`` (a node of a chained arm just ahead); None: the same. The
    ego's own kinematic model starts at ``ego_speed_mps`` either way."""

    @property
    def ego_start_s_m(self) -> float:
        """Arc length of the ego's centre at the start, on ``movement.path``."""
        return self.ego_depart_pos_m - EGO_TYPE[1] / 2.0


@lru_cache(maxsize=4096)
def _paths_conflict(ego: Movement, agent: Movement, ego_w: float, agent_w: float) -> bool:
    """Do the two movements' paths come within touching distance (junction and exits)?"""
    ego_part = _clip(ego.path, ego.entry_s_m - 10.0, ego.path.length)
    agent_part = _clip(agent.path, agent.entry_s_m - 10.0, agent.path.length)
    return ego_part.min_distance_to(agent_part) < 0.5 * (ego_w + agent_w) + 0.2 \
        or agent.from_edge == ego.from_edge


def _clip(path, s0: float, s1: float):
    from .geometry import Polyline
    n = max(2, int((s1 - s0) / 1.0) + 1)
    return Polyline(np.array([path.point_at(float(s))[:2] for s in np.linspace(s0, s1, n)]))


MIN_START_GAP_M = 2.5
"""Bumper-to-bumper gap kept between vehicles that start on the same lane (m)."""
MIN_RANGE_SCALE = 0.3
"""A start range may shrink to this fraction of the preset's, no further: below it the
scene is not the same scene any more and cannot be played on that junction."""
FOLLOWER_ROOM_M = 12.0
"""Room kept behind the ego's start for a follower of the preset, beyond its length (m)."""
LEADER_HEADWAY_S = 1.5
LEADER_BRAKE_MPS2 = 4.5
"""A leader (role ``ahead``) starts at least ``LEADER_HEADWAY_S`` of the ego's start speed
plus the ego's braking distance down to the leader's cap (at ``LEADER_BRAKE_MPS2``) in
front of it, bumper to bumper: closer, SUMO refuses to insert the ego behind it."""
LEADER_LINE_GAP_M = 1.0
"""A leader (role ``ahead``) starts with its front at least this far before the stop line,
or not at all (m)."""
MIN_FOLLOWER_GAP_M = 15.0
"""A follower starts at least this far (bumper to bumper) behind the ego, or not at all:
closer, SUMO refuses to insert the ego in front of it (m)."""


def _leader_room(ego_v: float, cap: float | None) -> float:
    """The least bumper-to-bumper gap a leader capped at ``cap`` keeps ahead of an ego
    starting at ``ego_v`` (see :data:`LEADER_HEADWAY_S`)."""
    v_lead = ego_v if cap is None else min(cap, ego_v)
    return LEADER_HEADWAY_S * ego_v + (ego_v * ego_v - v_lead * v_lead) / (2.0 * LEADER_BRAKE_MPS2)


@dataclass(frozen=True)
class SceneFit:
    """How a preset's start ranges adapt to one junction (see :func:`scene_fit`)."""

    scene: str
    reason: str
    """Why the scene cannot be played on the junction; empty when it can."""
    ego_scale: float
    """Factor on the ego's start range."""
    scales: tuple[float | None, ...]
    """Per agent of the preset: the factor on its start range; None for a follower
    (role behind, scaled per trial from the ego's start) or an agent the junction lacks."""
    placed: tuple[bool, ...]
    """Per agent: whether the agent plays (the junction has its arm and a movement its class
    may use, and the room it needs)."""
    left_out: tuple[str, ...] = ()
    """Why agents that the junction has an arm for are left out (no room for a follower,
    an arm too short for an agent's start), one note each."""

    @property
    def adapted(self) -> bool:
        return self.ego_scale < 1.0 or any(s is not None and s < 1.0 for s in self.scales) or bool(self.left_out)


def _fit_factor(space_m: float, hi_m: float) -> float:
    return 1.0 if hi_m <= 0.0 or space_m >= hi_m else max(space_m, 0.0) / hi_m


def _agent_movement(junction: Junction, app, spec: AgentSpec):
    """The movement an agent of ``spec`` takes from approach ``app``: the arm's movement
    for its command, or a lane-level alternative its class may use; None if it has none."""
    if app is None or spec.command not in app.movements:
        return None
    m = app.movements[spec.command]
    vclass = VEHICLE_TYPES[spec.vtype][0]
    if junction.allows(m, vclass):
        return m
    return next((a for a in junction.alternatives(m) if junction.allows(a, vclass)), None)


def _scene_fit(preset: ScenePreset, junction: Junction, ego) -> SceneFit:
    ego_app = junction.ego_approach(ego)
    if preset.command not in ego_app.movements:
        return SceneFit(preset.name, f"junction {junction.junction_id!r} has no {preset.command} movement "
                        f"from the ego's approach {ego_app.edge_id!r} (it has: {', '.join(ego_app.commands)})",
                        1.0, (), ())
    roles = junction.roles(ego_app)
    move = ego_app.movements[preset.command]
    lane_len = move.entry_s_m
    behind = [VEHICLE_TYPES[s.vtype][1] for s in preset.agents if s.role == "behind"
              and roles.get("behind") is not None and s.command in roles["behind"].movements]
    room = max(behind, default=-FOLLOWER_ROOM_M) + FOLLOWER_ROOM_M
    ego_scale = _fit_factor(lane_len - EGO_TYPE[1] - room, preset.ego_start_m[1])
    no_follower = False
    if ego_scale < MIN_RANGE_SCALE and behind:
        # no room for a follower: the scene plays without it if the ego's start fits alone
        alone = _fit_factor(lane_len - EGO_TYPE[1], preset.ego_start_m[1])
        if alone >= MIN_RANGE_SCALE:
            ego_scale, no_follower, behind = alone, True, []
    reasons, left_out = [], []
    if no_follower:
        left_out.append(f"followers (the ego's approach {ego_app.edge_id!r}, {lane_len:.1f} m, has no room behind it)")
    if ego_scale < MIN_RANGE_SCALE:
        reasons.append(f"the ego's approach {ego_app.edge_id!r} ({lane_len:.1f} m) is too short for its start "
                       f"{preset.ego_start_m[1]:.0f} m before the junction" + (" and a follower" if behind else "")
                       + (f"; its arm begins at {move.arm_end}" if move.arm_end else ""))
    if ego_scale >= MIN_RANGE_SCALE and _ego_start_passes_entry(move, preset.ego_start_m, ego_scale):
        reasons.append(f"the ego's approach {ego_app.edge_id!r} has no room for the ego before the junction "
                       f"(its edges between the nodes its arm crosses are shorter than the ego)")
    goal_room = move.path.length - GOAL_END_MARGIN_M - move.exit_s_m
    if goal_room < MIN_GOAL_PAST_M:
        reasons.append(f"the ego's exit {move.to_edge!r} ends {move.path.length - move.exit_s_m:.1f} m past the "
                       f"junction, at {move.exit_end or 'a node where its road does not go on'}: too soon for its "
                       f"goal, which needs {MIN_GOAL_PAST_M:.2f} m")
    scales, placed = [], []
    for k, spec in enumerate(preset.agents):
        app = _approach_of(roles, spec.role)
        am = _agent_movement(junction, app, spec)
        ok = am is not None and not (no_follower and spec.role == "behind")
        if not ok or spec.role in ("behind", "ahead"):
            placed.append(ok)
            scales.append(None)
            continue
        s = _fit_factor(am.entry_s_m - VEHICLE_TYPES[spec.vtype][1], spec.start_m[1])
        if s < MIN_RANGE_SCALE:  # this agent's start does not fit its arm: it is left out
            need = spec.start_m[1] * MIN_RANGE_SCALE + VEHICLE_TYPES[spec.vtype][1]  # its shortest start and length
            left_out.append(f"agent {k} ({spec.vtype}, {spec.role}: needs {need:.1f} m "
                            f"of approach {app.edge_id!r}, which is {am.entry_s_m:.1f} m)")
            placed.append(False)
            scales.append(None)
            continue
        placed.append(True)
        scales.append(s)
    if preset.agents and not any(placed) and left_out and not reasons:
        reasons.append("no agent of the scene fits the junction's arms (" + "; ".join(left_out) + ")")
    reason = f"scene {preset.name} cannot be played: " + "; ".join(reasons) if reasons else ""
    return SceneFit(preset.name, reason, ego_scale, tuple(scales), tuple(placed), tuple(left_out))


START_GRID_M = 0.25
"""Spacing (m) at which :func:`scene_fit` tries the ego's start range for a start that
:meth:`~sumo_bridge.junction.Movement.depart_s` would move onto the junction (nodes and
their clearances are metres long, so no draw falls between two tries)."""


def _ego_start_passes_entry(move: Movement, start_m: tuple[float, float], scale: float) -> bool:
    """Whether some start in the ego's range, moved off the nodes of its arm, would stand
    less than NODE_CLEARANCE_M before the junction or on it: an arm whose edges between
    nodes are all shorter than the ego (seen on a real city: every trial an error row)."""
    lo, hi = start_m[0] * scale, start_m[1] * scale
    if not move.upstream_nodes:
        return lo < NODE_CLEARANCE_M  # no node before the junction: starts stay where they are drawn
    tries = np.linspace(lo, hi, max(2, int(math.ceil((hi - lo) / START_GRID_M)) + 1))
    return any(_ego_front(move, float(d))[1] for d in tries)


def _ego_front(move: Movement, d: float) -> tuple[float, bool]:
    """The ego's front for a start drawn ``d`` m before the junction, moved off the nodes of
    its arm (:meth:`~sumo_bridge.junction.Movement.depart_s`), and whether it would then stand
    less than NODE_CLEARANCE_M before the junction or on it."""
    pos = move.depart_s(move.entry_s_m - d, EGO_TYPE[1], EGO_TYPE[1])
    return pos, pos > move.entry_s_m - NODE_CLEARANCE_M + 1e-9


def scene_fit(preset: ScenePreset, junction: Junction, ego: str | float | None = None) -> SceneFit:
    """The start-range rule: how ``preset`` adapts to ``junction``'s approach lengths.

    The presets' ranges are written for arms of about 100 m. On a shorter approach lane a
    range ``[lo, hi]`` (metres before the stop line) is scaled by one factor
    ``k = (lane length - vehicle length) / hi`` (``k = 1`` where it fits), so the agent's
    rear never starts before the lane does and the agents' order of arrival is kept; the
    draw is the same, only scaled, so a junction where everything fits plays exactly the
    preset. Lengths are those of the arms, edges upstream of the junction included
    (:data:`sumo_bridge.junction.ARM_CHAIN_M`). An agent is placed only where its class may
    use every lane of its movement (or of a lane-level alternative). The ego's range keeps ``FOLLOWER_ROOM_M`` plus a follower's length free
    behind it; a follower (role ``behind``) scales its gap to the ego per trial so it
    starts on the lane, and is left out of a trial where that gap would be below
    ``MIN_FOLLOWER_GAP_M``; where the ego's arm has no room for a follower at all, the scene
    plays without its followers (the ego's range then keeps no room behind it), and an agent
    whose range would have to shrink below ``MIN_RANGE_SCALE`` on its arm is left out
    (``left_out`` says which and why; a scene left with no agent cannot be played). Agents that the separation rule (``MIN_START_GAP_M``) would push
    off the lane start are left out of that trial. A scene whose ranges would have to
    shrink below ``MIN_RANGE_SCALE`` cannot be played (``reason`` says why).
    """
    ego = ego if isinstance(ego, str) or ego is None else float(ego)
    key = (preset, junction.net_file, junction.junction_id, ego)
    fit = _FITS.get(key)
    if fit is None:
        fit = _FITS[key] = _scene_fit(preset, junction, ego)
    return fit


_FITS: dict[tuple, SceneFit] = {}
VIOLATOR_STREAM = 1
"""Second word of the seed sequence that draws which agents are violators."""
FLOW_STREAM = 2
"""Second word of the seed sequence that draws a trial's flows (``TrialConfig.flow_vph``)."""
PED_STREAM = 3
"""Second word of the seed sequence that draws a trial's pedestrians (``TrialConfig.pedestrians_ph``)."""
FLOW_TYPES = ("car", "van", "truck", "motorcycle", "bicycle")
FLOW_TYPE_WEIGHTS = (0.55, 0.1, 0.05, 0.15, 0.15)
"""The type mix of flow vehicles."""
FLOW_START_GAP_M = 1.0
"""A flow vehicle enters with its rear this far past the start of its arm (m)."""
FLOW_WARM_MPS = 10.0
"""The speed at which the vehicles of a flow that arrived before the trial have come along
their arm by its start (m/s)."""
FLOW_WARM_CLEAR_M = 15.0
"""A flow vehicle that would be closer than this to its stop line at the start is left out (m)."""


def make_trial(preset: ScenePreset, junction: Junction, seed: int,
               trial_cfg: TrialConfig = TrialConfig(), ego: str | float | None = None) -> TrialSpec:
    """Sample the concrete trial of ``preset`` on ``junction`` for ``seed``.

    ``ego`` names the ego's approach (:meth:`~sumo_bridge.junction.Junction.ego_approach`:
    an edge id, a bearing, or None for the arm nearest south). Start ranges follow
    :func:`scene_fit`; the ego's start speed is capped by its lane's speed limit and
    what it can brake for ahead, the junction included
    (:meth:`~sumo_bridge.junction.Junction.start_speed_cap`; SUMO's insertion, which also
    wants a stop before every node of a chained arm, may take it slower: that speed is
    ``ego_insert_speed_mps``, and the ego's own model still starts at the scene's); a
    start that falls inside a node upstream of the junction moves back to the lane before
    it (SUMO inserts on normal lanes only). Raises :class:`SceneError` if the scene cannot
    be played on the junction (no such ego command, the ego's approach or exit far too
    short: :func:`scene_fit`'s reasons); agents
    whose role or command the junction lacks are left out.
    """
    if not isinstance(seed, (int, np.integer)) or seed < 0:
        raise SceneError(f"a trial seed must be a non-negative integer, got {seed!r}")
    fit = scene_fit(preset, junction, ego)
    if fit.reason:
        raise SceneError(fit.reason)
    rng = np.random.default_rng(int(seed))
    ego_app = junction.ego_approach(ego)
    move = ego_app.movements[preset.command]
    ego_pos, ego_v, insert_v = _ego_start(preset, junction, move, fit.ego_scale, rng, seed)
    goal_s = min(move.exit_s_m + trial_cfg.goal_past_junction_m, move.path.length - GOAL_END_MARGIN_M)
    gx, gy, _ = move.path.point_at(goal_s)

    roles = junction.roles(ego_app)
    agents = []
    # violators from a stream of their own: the same positions with any share of them
    violators = np.random.default_rng([int(seed), VIOLATOR_STREAM]).random(len(preset.agents)) < trial_cfg.violators
    for k, spec in enumerate(preset.agents):
        draw = float(rng.uniform(*spec.start_m))  # drawn even when skipped: seeds stay aligned
        if not fit.placed[k]:
            continue
        app = _approach_of(roles, spec.role)
        am = _agent_movement(junction, app, spec)
        length = VEHICLE_TYPES[spec.vtype][1]
        if spec.role == "ahead":
            pos = ego_pos + max(draw, MIN_START_GAP_M, _leader_room(ego_v, spec.max_speed_mps)) + length
            if pos > am.entry_s_m - LEADER_LINE_GAP_M or am.approach_lane != move.approach_lane:
                continue  # no room between the ego and the stop line, or not on the ego's lane
        elif spec.role == "behind":
            gap = draw * _fit_factor(ego_pos - length, spec.start_m[1])
            if gap - EGO_TYPE[1] < MIN_FOLLOWER_GAP_M:
                continue  # no room for this follower in this trial
            pos = ego_pos - gap
        else:
            pos = am.entry_s_m - draw * fit.scales[k]
        pos = am.depart_s(pos, -math.inf, length)  # off a node: back only (forward could close on the ego)
        if pos < length or pos > am.entry_s_m:
            continue  # no room for it where its arm begins
        agents.append(_plan(f"agent{k}", spec.vtype, app, spec.command, am, pos, spec.max_speed_mps, junction, move,
                            trial_cfg, bool(violators[k])))
    agents = _with_traffic(agents, junction, move, seed, trial_cfg, ego_pos, ego_v)
    return TrialSpec(preset.name, int(seed), preset.command, str(junction.net_file), move,
                     ego_pos, ego_v, (gx, gy), goal_s, tuple(agents), insert_v if insert_v < ego_v else None)


def _ego_start(preset: ScenePreset, junction: Junction, move: Movement, scale: float, rng,
               seed: int) -> tuple[float, float, float]:
    """The ego's front position (moved off the nodes of its arm), its start speed (capped by
    its lanes and the junction) and the speed SUMO's insertion is asked for (also capped by
    the nodes of its arm), drawn from ``rng`` (see :func:`make_trial`)."""
    ego_d = float(rng.uniform(*preset.ego_start_m)) * scale
    ego_v = float(rng.uniform(*preset.ego_speed_mps))
    ego_pos, on_junction = _ego_front(move, ego_d)
    if on_junction:  # scene_fit tries the range on a fine grid
        raise SceneError(f"scene {preset.name} seed {seed}: the ego's start moved off the nodes of its arm "
                         f"would stand on the junction")
    ego_v = min(ego_v, junction.start_speed_cap(move, ego_pos, upstream_nodes=False))
    return ego_pos, ego_v, min(ego_v, junction.start_speed_cap(move, ego_pos))


def _plan(vid: str, vtype: str, app, command: str, am: Movement, pos: float, max_speed: float | None,
          junction: Junction, ego_move: Movement, trial_cfg: TrialConfig, violator: bool,
          depart_time_s: float = 0.0) -> AgentPlan:
    """The :class:`AgentPlan` of a vehicle taking ``command`` from approach ``app`` on
    movement ``am``, its front at arc length ``pos``: whether it meets the ego's path, the
    lane-level alternatives, the movements to its arm's other exits and, with the right of
    way played, where it must give way to the ego."""
    alternatives = junction.alternatives(am)
    possible = tuple(x for c, m in app.movements.items() if c != command for x in (m,) + junction.alternatives(m))
    gives_way, has_way = _ways(junction, ego_move, (am,) + alternatives + possible, trial_cfg)
    return AgentPlan(vid, vtype, am, pos, max_speed, _paths_conflict(ego_move, am, EGO_TYPE[2], VEHICLE_TYPES[vtype][2]),
                     alternatives, possible, violator, gives_way, trial_cfg.agent_mode == "right-of-way", depart_time_s,
                     has_way)


def _with_traffic(agents: list, junction: Junction, move: Movement, seed: int, trial_cfg: TrialConfig,
                  ego_pos: float, ego_v: float) -> list:
    """The scene's agents with the flows' vehicles, the contest's (:func:`_contest`) and the
    pedestrians of ``trial_cfg``: those already on their arms start with the scene (kept
    apart from it on a lane like its own agents), the rest, and the pedestrians, come
    later."""
    later = []
    if trial_cfg.flow_vph > 0.0:
        flows = _flows(junction, move, seed, trial_cfg)
        agents = agents + [a for a in flows if a.depart_time_s <= 0.0 and _clear_of_ego(a, move, ego_pos, ego_v)]
        later = [a for a in flows if a.depart_time_s > 0.0]
    contest = _contest(junction, move, seed, trial_cfg, ego_pos, ego_v, agents) if trial_cfg.contest else None
    if contest is not None:
        if contest.depart_time_s > 0.0:
            later.append(contest)
        else:
            agents = agents + [contest]
    if trial_cfg.pedestrians_ph > 0.0 and junction.crossings:
        later += _pedestrians(junction, move, seed, trial_cfg)  # those that start with the trial have time 0
    # in order of arrival, flows and pedestrians merged: the trial loop inserts the next one due
    return list(_separate(agents, move.approach_lane, ego_pos)) + sorted(later, key=lambda a: a.depart_time_s)


def _flows(junction: Junction, ego_move: Movement, seed: int, trial_cfg: TrialConfig) -> list[AgentPlan]:
    """The vehicles of ``trial_cfg.flow_vph`` on every arm (:attr:`TrialConfig.flow_vph`), in
    order of arrival; drawn from a stream of their own, so the scene's agents are the same
    with and without flows. Arms are taken in the junction's order (by bearing), each with
    its own arrivals; a vehicle whose class may not use its movement's lanes is a car.

    The flow has been running before the trial: arrivals start as long before it as a
    vehicle takes to drive the arm at :data:`FLOW_WARM_MPS`, and one that arrived ``tau``
    seconds before the start is on its arm at the start, that speed times ``tau`` from
    where it entered (``depart_time_s`` 0; one that would be within
    :data:`FLOW_WARM_CLEAR_M` of the stop line has gone through already and is left out).
    So the junction is as busy when the ego arrives as later on."""
    rng = np.random.default_rng([int(seed), FLOW_STREAM])
    mean_gap = 3600.0 / trial_cfg.flow_vph
    out = []
    for app in junction.approaches:
        warm = max((m.entry_s_m for m in app.movements.values()), default=0.0) / FLOW_WARM_MPS
        t = -warm + float(rng.exponential(mean_gap))
        while t < trial_cfg.timeout_s:
            vtype = str(rng.choice(FLOW_TYPES, p=FLOW_TYPE_WEIGHTS))
            command = str(rng.choice(app.commands)) if app.commands else None
            violator = bool(rng.random() < trial_cfg.violators)
            arrival, t = t, t + float(rng.exponential(mean_gap))
            if command is None:
                continue
            am = app.movements[command]
            if not junction.allows(am, VEHICLE_TYPES[vtype][0]):
                vtype = "car"  # a lane the class may not use (a bus lane, a cycle ban): a car instead
            length = VEHICLE_TYPES[vtype][1]
            pos = length + FLOW_START_GAP_M + FLOW_WARM_MPS * max(-arrival, 0.0)
            if arrival < 0.0 and pos > am.entry_s_m - FLOW_WARM_CLEAR_M:
                continue  # through the junction before the trial began
            pos = am.depart_s(pos, length, length)
            if pos > am.entry_s_m - 1.0:
                continue  # an arm too short to enter on
            out.append(_plan(f"flow{len(out)}", vtype, app, command, am, pos, None, junction, ego_move, trial_cfg,
                             violator, max(arrival, 0.0)))
    return sorted(out, key=lambda a: (a.depart_time_s, a.vehicle_id))


CONTEST_STREAM = 4
"""Second word of the seed sequence that draws a trial's contest (``TrialConfig.contest``)."""
CONTEST_JITTER_S = 0.6
"""The contest's vehicle is timed to reach the middle of its conflict zone with the ego
this much before or after the blind ego would (uniform; s)."""
CONTEST_SPEED_MPS = (6.0, 9.0)
"""Range of the contest vehicle's speed (m/s); capped at :data:`CONTEST_LANE_SPEED_FRAC`
of the slowest lane of its movement (turns included), so it can keep it."""
CONTEST_LANE_SPEED_FRAC = 0.8
CONTEST_MEET_M = 2.5
"""Where the two paths join (a merge: one long zone) the contest aims this far into it (m)."""
CONTEST_LINE_M = 6.0
"""The contest vehicle starts at least this far before its stop line (m)."""
CONTEST_TYPE = "car"


def blind_arrival_s(s_from_m: float, s_to_m: float, v0_mps: float, dt_s: float = 0.1) -> float:
    """When the blind driver (:class:`~sumo_bridge.policies.BlindPolicy`: the preferred speed
    under the proportional speed controller, whatever is around) starting at ``v0_mps``
    brings its centre from arc length ``s_from_m`` to ``s_to_m`` (s): the kinematic model
    stepped along a straight line with the blind driver's throttle."""
    from .config import EgoConfig
    from .kinematics import EgoState, step
    from .pursuit import PursuitConfig, speed_throttle
    ego, gain = EgoConfig(), PursuitConfig()
    state, t = EgoState(s_from_m, 0.0, 0.0, v0_mps), 0.0
    while state.x < s_to_m and t < 120.0:
        state, t = step(state, 0.0, speed_throttle(state.speed, ego.preferred_speed_mps, gain), ego, dt_s), t + dt_s
    return t


_FOES: dict[tuple, tuple] = {}


def contest_foes(junction: Junction, move: Movement) -> tuple:
    """``(yields, approach, command, movement, zone, slowest)`` of every movement from another
    arm that a car may take and whose path meets the ego's on ``move`` at the junction or
    past it (``slowest``: the speed limit of its slowest lane up to its exit, turns included):
    ``yields`` counts the movements of the third arms it gives way to by the junction's
    right of way (the ego's arm not counted; a major road's straight-on, or an opposite
    left turn across a major-road ego, has none, so the scene's other traffic does not
    hold it up); ``zone`` is the first conflict zone
    (:func:`sumo_bridge.expert.conflict_zones`, the expert's clearance), ``(e0, e1, a0,
    a1)`` arc lengths on the two paths."""
    key = (junction.net_file, junction.junction_id, move.lanes)
    foes = _FOES.get(key)
    if foes is None:
        from .expert import ExpertConfig, conflict_zones
        width, margin, out = VEHICLE_TYPES[CONTEST_TYPE][2], ExpertConfig().zone_margin_m, []
        for app in junction.approaches:
            if app.edge_id == move.from_edge:
                continue
            for command in app.commands:
                am = app.movements[command]
                if not junction.allows(am, VEHICLE_TYPES[CONTEST_TYPE][0]):
                    continue
                zones = [(z.e0, z.e1, z.a0, z.a1) for z in conflict_zones(move, am, EGO_TYPE[2], width, margin)
                         if z.e0 >= move.entry_s_m - 2.0 and z.a0 >= am.entry_s_m - 2.0]
                if zones:
                    third = (o for o in junction.approaches if o.edge_id not in (move.from_edge, app.edge_id))
                    yields = sum(1 for o in third for m in o.movements.values() if junction.gives_way(am, m))
                    slowest = min((junction.lane_speeds.get(ln, math.inf) for ln, a, _, _ in am.spans
                                   if a < am.exit_s_m), default=math.inf)
                    out.append((yields, app, command, am, min(zones), slowest))
        foes = _FOES[key] = tuple(out)
    return foes


def _contest(junction: Junction, move: Movement, seed: int, trial_cfg: TrialConfig, ego_pos: float,
             ego_v: float, others: list) -> AgentPlan | None:
    """The contest of a trial (``TrialConfig.contest``): one car on a movement whose path
    crosses or joins the ego's (:func:`contest_foes`: the least held up first, ties and the
    rest in an order drawn from the seed; the first whose lane has nobody of ``others`` in
    front of the car, one starting just behind it being moved back by the separation rule
    as the scene's own agents are), timed to reach its conflict zone with the ego within
    :data:`CONTEST_JITTER_S` of the moment the blind driver would (:func:`blind_arrival_s`;
    the zone's middle, at most :data:`CONTEST_MEET_M` into it where the two paths join), at
    a constant speed it can keep. It starts at least :data:`CONTEST_LINE_M` before its stop
    line (where the ego starts that close it comes later than timed), or enters later at the
    start of its arm where the timed start lies before it.

    It never gives way to the ego: a violator, it ignores the ego at the junction (and in
    car-following while the ego is on it). Where it has the way, the ego must let it pass,
    and it does not brake for an ego that enters in front of it (SUMO's drivers otherwise
    do); where the ego has the way, it drives on. So a driver that keeps going meets it in
    most trials, whoever has the way. None where no movement meets the ego's or none fits.
    Drawn from a stream of its own (:data:`CONTEST_STREAM`): the scene's agents, flows and
    pedestrians are the same with and without it, but for one just behind it on its lane,
    moved back."""
    foes = contest_foes(junction, move)
    rng = np.random.default_rng([int(seed), CONTEST_STREAM])
    draw, jitter, speed = rng.random(max(len(foes), 1)), rng.uniform(-CONTEST_JITTER_S, CONTEST_JITTER_S), \
        rng.uniform(*CONTEST_SPEED_MPS)
    length = VEHICLE_TYPES[CONTEST_TYPE][1]
    for k in sorted(range(len(foes)), key=lambda i: (foes[i][0], draw[i])):  # the least held up first, at random
        _, app, command, am, (e0, e1, a0, a1), slowest = foes[k]
        v = min(float(speed), CONTEST_LANE_SPEED_FRAC * slowest)
        t_meet = blind_arrival_s(ego_pos - EGO_TYPE[1] / 2.0, e0 + min(0.5 * (e1 - e0), CONTEST_MEET_M), ego_v)
        t_meet += float(jitter)
        front = a0 + min(0.5 * (a1 - a0), CONTEST_MEET_M) - v * t_meet + length / 2.0  # its front at the start
        depart_time, start = 0.0, length + FLOW_START_GAP_M
        if front < start:  # further back than its arm: it enters later, at the start of its arm
            depart_time, front = (start - front) / v, start
        front = am.depart_s(min(front, am.entry_s_m - CONTEST_LINE_M), length, length)
        if front < length:
            continue  # an arm too short to hold it
        lane = am.approach_lane
        if any(o.movement.approach_lane == lane and o.depart_pos_m >= front for o in others):
            continue  # someone in front of it would hold it up
        return _plan("contest", CONTEST_TYPE, app, command, am, front, v, junction, move, trial_cfg, True,
                     depart_time)
    return None


def _pedestrians(junction: Junction, ego_move: Movement, seed: int, trial_cfg: TrialConfig) -> list[AgentPlan]:
    """The pedestrians of ``trial_cfg.pedestrians_ph`` at every crossing, in order of arrival
    (their own seed stream): Poisson arrivals through the trial, each walking one of the
    crossing's two ways (:attr:`~sumo_bridge.junction.Crossing.walks`), the direction
    drawn; the first ones may start with the trial."""
    rng = np.random.default_rng([int(seed), PED_STREAM])
    mean_gap = 3600.0 / trial_cfg.pedestrians_ph
    out = []
    for crossing in junction.crossings:
        t = float(rng.exponential(mean_gap)) - PED_WARM_S
        while t < trial_cfg.timeout_s:
            walk = crossing.walks[int(rng.integers(0, len(crossing.walks)))]
            arrival, t = max(t, 0.0), t + float(rng.exponential(mean_gap))
            conflicts = _paths_conflict(ego_move, walk, EGO_TYPE[2], PERSON_TYPE[2])
            rules = trial_cfg.agent_mode == "right-of-way"  # walkers have the way on the zebra
            out.append(AgentPlan(f"ped{len(out)}", PERSON_TYPE[0], walk, 0.0, None, conflicts, (), (), False,
                                 frozenset(), rules, arrival, frozenset({walk.lanes}) if rules else frozenset()))
    return sorted(out, key=lambda a: (a.depart_time_s, a.vehicle_id))


PED_WARM_S = 4.0
"""Pedestrian arrivals are drawn from this long before the trial on: those that came before
it start with it, so a crossing may be busy when the ego arrives (s)."""


def _clear_of_ego(a: AgentPlan, ego_move: Movement, ego_pos: float, ego_v: float) -> bool:
    """Whether a flow's vehicle already on its arm at the start leaves the ego room to be
    inserted: on the ego's arm, only in front of it, a leader's room (:func:`_leader_room`)
    ahead. (Behind it, coming at the road's speed, SUMO refused the ego even standing 40 m
    ahead of a van; the flow's later vehicles enter behind it at the start of the arm.)"""
    if a.movement.from_edge != ego_move.from_edge:
        return True
    return a.depart_pos_m > ego_pos and a.depart_pos_m - a.length_m - ego_pos >= _leader_room(ego_v, None)


def _ways(junction: Junction, ego_move: Movement, moves, trial_cfg: TrialConfig) -> tuple[frozenset, frozenset]:
    """(:attr:`AgentPlan.gives_way`, :attr:`AgentPlan.has_way`) of an agent whose candidate
    movements are ``moves``: both empty unless the trial plays the right of way."""
    if trial_cfg.agent_mode != "right-of-way":
        return frozenset(), frozenset()
    return (frozenset(m.lanes for m in moves if junction.has_priority(ego_move, m)),
            frozenset(m.lanes for m in moves if junction.has_priority(m, ego_move)))


def _separate(agents: list[AgentPlan], ego_lane: str, ego_pos: float) -> tuple[AgentPlan, ...]:
    """Push agents back along their lane until no two start closer than MIN_START_GAP_M;
    an agent pushed past the start of its lane is left out of the trial, and so is one
    that would start closer than that in front of the ego (the ego is never moved).

    Ranges of agents on one arm may overlap for long vehicles; moving the farther one
    back is deterministic, so the seed still fixes the trial.
    """
    from dataclasses import replace
    by_lane: dict[str, list[int]] = {}
    for i, a in enumerate(agents):
        by_lane.setdefault(a.movement.approach_lane, []).append(i)
    out: list[AgentPlan | None] = list(agents)
    for lane, idx in by_lane.items():
        # (front position, length, index) of everything on this lane, nearest the junction first
        occupants = [(agents[i].depart_pos_m, agents[i].length_m, i) for i in idx]
        if lane == ego_lane:
            occupants.append((ego_pos, EGO_TYPE[1], -1))
        occupants.sort(key=lambda o: -o[0])
        kept: list[tuple[float, float, int]] = []  # placed so far, nearest the junction first
        for pos, length, i in occupants:
            limit = kept[-1][0] - kept[-1][1] - MIN_START_GAP_M if kept else None
            if limit is not None and pos > limit:
                if i == -1:  # the ego does not move: agents starting too close in front of it are left out
                    while kept and pos > kept[-1][0] - kept[-1][1] - MIN_START_GAP_M:
                        out[kept.pop()[2]] = None
                    kept.append((pos, length, i))
                    continue
                pos = agents[i].movement.depart_s(limit, -math.inf, agents[i].length_m)
                if pos < length:
                    out[i] = None  # no room left on this lane
                    continue
                out[i] = replace(agents[i], depart_pos_m=pos)
            kept.append((pos, length, i))
    return tuple(a for a in out if a is not None)


# --- coverage of a network ---------------------------------------------------------------
def coverage(net, junctions: list[str] | None, ego_approach: str | None) -> list[dict]:
    """Every (junction, approach, test scene) of the net: ``status`` fits / scaled (start
    ranges shrunk or agents left out) / cannot / no-command, with the reason; a junction
    that cannot be read is one row with status ``cannot``."""
    from .errors import NetworkError
    from .junction import ego_approaches, select_junctions
    rows = []
    for jid in select_junctions(net, junctions):
        try:
            j = Junction.from_net(net, jid)
        except NetworkError as exc:
            rows.append({"junction": jid, "type": "", "arms": "", "approach": "", "scene": "", "status": "cannot",
                         "reason": str(exc).split(": ", 1)[-1]})
            continue
        for a in ego_approaches(j, ego_approach):
            for name in TEST_SCENES:
                preset = get_scene(name)
                row = {"junction": jid, "type": j.junction_type, "arms": len(j.approaches), "approach": a.edge_id,
                       "scene": name}
                status, reason = scene_status(preset, j, a)
                rows.append({**row, "status": status, "reason": reason})
    return rows


def scene_status(preset: ScenePreset, junction: Junction, approach) -> tuple[str, str]:
    """``(status, reason)`` of ``preset`` with the ego on ``approach`` (an
    :class:`~sumo_bridge.junction.Approach`): ``no-command``, ``cannot`` (why), ``scaled``
    (start ranges shrunk or agents left out: which) or ``fits``; what ``check --all`` tables
    and what the benchmark plays (every scene but ``no-command`` and ``cannot``)."""
    if preset.command not in approach.movements:
        return "no-command", f"no {preset.command} movement"
    fit = scene_fit(preset, junction, approach.edge_id)
    if fit.reason:
        return "cannot", fit.reason.split(": ", 1)[1]
    if fit.adapted:
        return "scaled", "; ".join(([f"ego x{fit.ego_scale:.2f}"] if fit.ego_scale < 1 else []) + list(fit.left_out))
    return "fits", ""


# --- randomised traffic -----------------------------------------------------------------
SAMPLER_TYPES = ("car", "van", "truck", "motorcycle", "bicycle")
SAMPLER_TYPE_WEIGHTS = (0.45, 0.15, 0.1, 0.15, 0.15)
SAMPLER_MAX_AGENTS = 8
SAMPLER_LEADER_SPEED_MPS = (3.0, 7.0)
"""Range of a sampled leader's speed cap (m/s): slower than the ego's preferred 8 m/s."""


def sample_scene(rng: np.random.Generator, junction: Junction, name: str = "random",
                 ego: str | float | None = None, leader_prob: float = 0.0) -> ScenePreset:
    """A random scene preset for ``junction`` (training traffic beside the paper's scenes).

    The ego's command is uniform over those its approach has; 0-8 agents
    (``SAMPLER_MAX_AGENTS``), each with a role uniform over the junction's arms (its own
    arm included: followers), a command uniform over that arm's movements, a type from
    ``SAMPLER_TYPES`` (cars most often, bicycles included) and a 12 m wide start range
    5-75 m before its stop line (followers: 22-54 m behind the ego, capped at 4-7 m/s).
    Some agents cross the ego's path, some do not; :func:`scene_fit` fits the ranges to
    the junction like any preset's. With probability ``leader_prob`` one more agent is a
    leader (role ``ahead``): on the ego's lane 6-24 m in front of it (a 6 m range), any
    command, capped at ``SAMPLER_LEADER_SPEED_MPS``, so the ego must follow a slower
    vehicle up to and through the junction; it is drawn after the others, so the rest of
    the scene is the one ``leader_prob=0`` draws. Deterministic for the generator's state.
    """
    ego_app = junction.ego_approach(ego)
    command = str(rng.choice(ego_app.commands))
    roles = junction.roles(ego_app)
    role_names = [r for r in ROLES if r in roles]
    agents = []
    for _ in range(int(rng.integers(0, SAMPLER_MAX_AGENTS + 1))):
        role = str(rng.choice(role_names))
        cmd = str(rng.choice(roles[role].commands))
        vtype = str(rng.choice(SAMPLER_TYPES, p=SAMPLER_TYPE_WEIGHTS))
        if role == "behind":
            lo = float(rng.uniform(22.0, 42.0))
            agents.append(AgentSpec(role, cmd, vtype, (lo, lo + 12.0), float(rng.uniform(4.0, 7.0))))
        else:
            lo = float(rng.uniform(5.0, 63.0))
            agents.append(AgentSpec(role, cmd, vtype, (lo, lo + 12.0)))
    if leader_prob > 0.0 and rng.random() < leader_prob:
        cmd = str(rng.choice(ego_app.commands))
        vtype = str(rng.choice(SAMPLER_TYPES, p=SAMPLER_TYPE_WEIGHTS))
        lo = float(rng.uniform(6.0, 18.0))
        agents.append(AgentSpec("ahead", cmd, vtype, (lo, lo + 6.0), float(rng.uniform(*SAMPLER_LEADER_SPEED_MPS))))
    return ScenePreset(name, command, "random", tuple(agents),
                       ego_start_m=(20.0, 35.0), ego_speed_mps=(3.0, 8.0), net="test")


def trial_seed(run_seed: int, density: str, command: str, trial: int) -> int:
    """The SUMO / scene seed of a trial: the same for every method, so methods meet the same traffic."""
    ss = np.random.SeedSequence([run_seed, DENSITIES.index(density), COMMANDS.index(command), trial])
    return int(ss.generate_state(1, dtype=np.uint32)[0] & 0x7FFFFFFF)
