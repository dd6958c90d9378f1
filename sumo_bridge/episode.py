"""One trial, closed loop: observe -> act -> integrate the ego -> step SUMO -> judge.

:func:`run_trial` is the one main loop of the project. A policy is anything with
``act(observation, command) -> (steer, throttle)`` (and optionally ``reset(trial)``).
The :class:`Observation` holds plain data only (no live SUMO handle), including the
privileged state an expert needs, so any policy can be asked to act on any state later.

Outcomes (checked in this order after every step):
``collision`` (ego footprint overlaps an agent's footprint), ``success`` (ego centre
within ``goal_tolerance_m`` of the goal), ``off_route`` (ego centre farther than
``off_route_m`` from its reference path, or past the goal without reaching it),
``timeout`` (``timeout_s`` reached). ``nav_time_s`` is the simulated time of a success.
"""
from __future__ import annotations

import math
import time
from contextlib import contextmanager
from itertools import chain
from operator import attrgetter
from math import cos, sin
from dataclasses import dataclass, field
from typing import NamedTuple, Protocol, runtime_checkable

import numpy as np

from . import features as F
from .config import EgoConfig, TrialConfig
from .conflict import conflict_features
from .errors import PolicyError, SimulationError
from .geometry import Polyline, boxes_overlap, wrap_angle, yaw_to_sumo_angle
from .kinematics import EgoState, step as kin_step
from .scenes import EGO_TYPE, PERSON_TYPE, TrialSpec
from .sim import Simulation

EGO_ID = "ego"


class AgentState(NamedTuple):
    """An agent at one step: centre (m), yaw (rad, CCW from east), speed (m/s), footprint,
    class and acceleration (m/s^2, negative when braking: what a driver sees of another
    slowing down)."""

    id: str
    x: float
    y: float
    yaw: float
    speed: float
    length: float
    width: float
    vclass: str
    accel: float = 0.0


_XY_YAW_SPEED = attrgetter("x", "y", "yaw", "speed")
"""An agent's ``(x, y, yaw, speed)`` (an :class:`AgentState` or any object with those attributes)."""


@dataclass
class Observation:
    """Everything known at one step. Learned policies use :meth:`features`; rule-based
    ones may read the privileged fields (agent paths in ``plans``, the reference path)."""

    t_s: float
    step: int
    command: str
    ego: EgoState
    agents: tuple[AgentState, ...]
    goal_xy: tuple[float, float]
    path: Polyline
    path_s_m: float
    lateral_m: float
    goal_s_m: float
    preferred_speed_mps: float
    plans: dict = field(repr=False, default_factory=dict)
    """agent id -> :class:`~sumo_bridge.scenes.AgentPlan` (route, movement, type)."""
    movement: object = field(repr=False, default=None)
    """The ego's :class:`~sumo_bridge.junction.Movement` (``path`` is its path)."""

    def agent_array(self) -> np.ndarray:
        """(N, 4) ``[x, y, yaw, speed]`` of the agents (made once per observation; read-only)."""
        cached = self.__dict__.get("_agent_array")
        if cached is None:  # the same floats as np.array([(a.x, a.y, a.yaw, a.speed), ...]), in a third of the time
            agents = self.agents
            cached = self.__dict__["_agent_array"] = np.fromiter(
                chain.from_iterable(map(_XY_YAW_SPEED, agents)), float, 4 * len(agents)).reshape(-1, 4)
        return cached

    def ego_array(self) -> np.ndarray:
        """(8,) ``[x, y, yaw, speed, slip, goal_x, goal_y, v_pref]``: the raw ego state the
        compiled feature kernel (``gcil._fast.observe``) takes with :meth:`agent_array`."""
        e, (gx, gy) = self.ego, self.goal_xy
        return np.array((e.x, e.y, e.yaw, e.speed, e.slip, gx, gy, self.preferred_speed_mps))

    def features(self) -> tuple[np.ndarray, np.ndarray]:
        """``(x_ego (6,), x_agents (N, 6))`` as in :mod:`sumo_bridge.features`.

        Computed once per observation (the env, a recorder and a policy may all ask);
        the arrays are shared, so treat them as read-only."""
        cached = self.__dict__.get("_features")
        if cached is None:
            e = self.ego
            x_ego = F.ego_features(e.x, e.y, e.yaw, e.speed, e.slip, self.goal_xy, self.preferred_speed_mps)
            cached = self.__dict__["_features"] = (
                x_ego, F.agent_features(e.x, e.y, e.yaw, e.speed, e.slip, self.agent_array()))
        return cached

    def route_features(self) -> np.ndarray:
        """``r`` (10,): the ego's route in its own frame, :data:`sumo_bridge.features.ROUTE_FEATURES`
        (computed once per observation, like :meth:`features`)."""
        cached = self.__dict__.get("_route")
        if cached is None:
            e, path, s, move = self.ego, self.path, self.path_s_m, self.movement
            cached = self.__dict__["_route"] = F.route_features_path(
                path._pts, path._s, s, e.x, e.y, e.yaw, self.lateral_m, move.entry_s_m - s, move.exit_s_m - s,
                F.LOOKAHEAD_ARRAY, F.ROUTE_CLIP_M)
        return cached

    def conflict_features(self) -> np.ndarray:
        """``c_i`` (N, 7) of every agent, :data:`sumo_bridge.features.CONFLICT_FEATURES`
        (computed once per observation, like :meth:`features`)."""
        cached = self.__dict__.get("_conflict")
        if cached is None:
            cached = self.__dict__["_conflict"] = conflict_features(self)
        return cached

    def class_features(self) -> np.ndarray:
        """``k_i`` (N, 6) of every agent, :data:`sumo_bridge.features.CLASS_FEATURES` (computed
        once per observation, like :meth:`features`)."""
        cached = self.__dict__.get("_class")
        if cached is None:
            cached = self.__dict__["_class"] = F.class_features([a.vclass for a in self.agents])
        return cached

    def rule_features(self) -> np.ndarray:
        """``u_i`` (N, 3) of every agent, :data:`sumo_bridge.features.RULE_FEATURES` (computed
        once per observation, like :meth:`features`)."""
        cached = self.__dict__.get("_rule")
        if cached is None:
            cached = self.__dict__["_rule"] = F.rule_features(self.agents, self.plans)
        return cached

    def agent_inputs(self, feature_set) -> np.ndarray:
        """The agents' rows as a model with ``feature_set`` (a name or a
        :class:`~sumo_bridge.features.FeatureSet`) takes them: ``x_i`` (N, 6), or
        ``[x_i, c_i]`` (N, 13) for ``conflict``."""
        return F.feature_set(feature_set).agent_rows(self)

    def node_features(self) -> np.ndarray:
        return F.node_features(*self.features())

    def positions(self) -> np.ndarray:
        """(N + 1, 2) world centres, ego first, for graph building."""
        pts = [(self.ego.x, self.ego.y)] + [(a.x, a.y) for a in self.agents]
        return np.array(pts, dtype=float)


@runtime_checkable
class Policy(Protocol):
    def act(self, obs: Observation, command: str) -> tuple[float, float]: ...


@dataclass
class TrialResult:
    scene: str
    seed: int
    command: str
    outcome: str
    steps: int
    sim_time_s: float
    nav_time_s: float | None = None
    collision_with: str | None = None
    collision_vclass: str | None = None
    collision_kind: str | None = None
    sumo_collision_step: int | None = None
    """First step at which SUMO itself reported a collision involving the ego."""
    sumo_collision_with: str | None = None
    min_goal_distance_m: float = math.inf
    clamped_steps: int = 0
    """Steps whose action had a value outside [-1, 1] (applied clipped to the range)."""
    message: str = ""
    loop_wall_s: float = 0.0
    """Wall-clock time of the closed loop, excluding reset and spawn (s)."""
    log: np.ndarray | None = field(default=None, repr=False)
    """(T, 7): t_s, steer, throttle, x, y, yaw, speed per step (after the step)."""
    agent_log: list | None = field(default=None, repr=False)
    """Per step, the tuple of :class:`AgentState` seen after the step."""

    LOG_COLUMNS = ("t_s", "steer", "throttle", "x", "y", "yaw", "speed")


def collision_kind(ego: EgoState, agent: AgentState) -> str:
    """Classify a contact by relative heading and where the agent sits in the ego frame; a
    person hit is its own kind, ``pedestrian``."""
    if agent.vclass == "pedestrian":
        return "pedestrian"
    diff = abs(wrap_angle(agent.yaw - ego.yaw))
    if diff < math.radians(45):
        ahead = math.cos(ego.yaw) * (agent.x - ego.x) + math.sin(ego.yaw) * (agent.y - ego.y)
        return "rear_end_by_ego" if ahead > 0 else "rear_end_by_agent"
    if diff > math.radians(135):
        return "head_on"
    return "side"


def spawn(sim: Simulation, spec: TrialSpec, with_ego: bool = True, cfg: TrialConfig | None = None,
          ego_cfg: EgoConfig = EgoConfig()) -> tuple[float, float]:
    """Add routes and agents, step; then add the ego (optionally) and step again.

    Agents are inserted one step before the ego and told to ignore it (at the junction
    only, or everywhere in ``cfg.agent_mode == "paper"``) before it exists.
    Agents SUMO cannot insert (no room on a short, crowded arm) are left out of the trial.
    The ego is inserted at its start speed; where SUMO refuses it (it checks stopping for a
    node the arm crosses more strictly than the scene's cap) at half that, and so on, the
    last try standing, then standing a few metres further back. Returns the ego's start speed
    and front position (arc length on its path); raises :class:`SimulationError` if SUMO
    refuses every try.
    """
    api = sim.api
    place = _Placer(api)
    # Front-most first: a vehicle inserted ahead of one already on the lane could be
    # refused because the one behind could not brake for it.
    for a in sorted(spec.agents, key=lambda a: a.movement.entry_s_m - a.depart_pos_m):
        if a.depart_time_s > 0.0:
            continue  # a flow's vehicle: the trial inserts it when it comes (TrialLoop)
        if a.is_person:
            _add_person(api, a)
            continue
        rid, lane, pos = place(a.movement, a.depart_pos_m)
        api.vehicle.add(a.vehicle_id, rid, typeID=a.vtype, departLane=lane, departPos=pos, departSpeed="max")
        if a.max_speed_mps is not None:
            api.vehicle.setMaxSpeed(a.vehicle_id, a.max_speed_mps)
    sim.step()
    missing = _not_inserted(api, spec)  # SUMO found no room (a crowded short arm of a city): left out
    for vid in missing:
        if vid in api.simulation.getPendingVehicles():
            api.vehicle.remove(vid)
    mode = (cfg or sim.cfg).agent_mode
    paper = mode == "paper"
    for a in spec.agents:
        if a.vehicle_id not in missing and a.depart_time_s <= 0.0:
            _treat_ego(api, a, mode)  # set before the ego exists, so not even their insertion sees it
    if not with_ego:
        sim.step()  # the step the ego's insertion takes: a trial's agents move the same with or without it
        return spec.ego_speed_mps, spec.ego_depart_pos_m
    return _insert_ego(sim, spec, place, paper, ego_cfg)


def _add_person(api, a) -> None:
    """Start pedestrian ``a`` walking its movement: from its sidewalk over the crossing to
    the other (SUMO routes the walk through the walking areas)."""
    (start, pos), (goal, goal_pos) = a.movement.spans
    api.person.add(a.vehicle_id, start, pos)
    api.person.appendWalkingStage(a.vehicle_id, list(a.movement.edges), goal_pos)


def _treat_ego(api, a, mode: str) -> None:
    """Tell agent ``a`` how to treat the ego: agents never yield to it at the junction (but
    in right-of-way mode, where only violators do not); in the paper's mode they do not
    follow it either (docs/method.md, section 8)."""
    if a.is_person:
        return  # pedestrians have the way on the zebra crossings; they do not look at the ego
    if mode != "right-of-way" or a.violator:
        api.vehicle.setParameter(a.vehicle_id, "junctionModel.ignoreIDs", EGO_ID)
    if mode == "paper":
        api.vehicle.setParameter(a.vehicle_id, "carFollowModel.ignoreIDs", EGO_ID)


class _Placer:
    """(route id, lane index, position on the lane) of a vehicle on a movement at an arc
    length: its route holds every edge of the movement from the one it starts on."""

    def __init__(self, api, known: bool = False) -> None:
        """``known``: the routes already added to this simulation are reused."""
        self.api, self.routes = api, set(api.route.getIDList()) if known else set()

    def __call__(self, m, pos: float) -> tuple[str, str, str]:
        edge, index, lane_pos = m.locate(pos)
        edges = m.route_from(edge)
        rid = "r_" + "_".join(edges)
        if rid not in self.routes:
            self.api.route.add(rid, list(edges))
            self.routes.add(rid)
        return rid, str(index), repr(lane_pos)


def _insert_ego(sim: Simulation, spec: TrialSpec, place, paper: bool, ego_cfg: EgoConfig) -> tuple[float, float]:
    """Insert the ego (see :func:`spawn`); its start speed and front position (arc length).

    SUMO is asked for ``spec.ego_insert_speed_mps`` where set (its insertion check wants a
    stop before every node of a chained arm), then slower while it refuses; the ego's own
    model starts at the scene's ``spec.ego_speed_mps`` all the same: only SUMO's view of
    the ego at its insertion step is slower, and the next step writes the ego's speed."""
    api, s = sim.api, spec.ego_depart_pos_m
    speed = spec.ego_speed_mps if spec.ego_insert_speed_mps is None else spec.ego_insert_speed_mps
    move, length = spec.movement, EGO_TYPE[1]
    rid, lane, pos = place(move, s)
    for attempt in range(EGO_INSERT_TRIES + EGO_BACK_TRIES):
        if attempt >= EGO_INSERT_TRIES:  # refused even standing: a few metres further back, standing
            s = move.depart_s(s - EGO_BACK_STEP_M, -math.inf, length)
            if s < length:
                break
            rid, lane, pos = place(move, s)
        api.vehicle.add(EGO_ID, rid, typeID=EGO_TYPE[0], departLane=lane, departPos=pos, departSpeed=repr(speed))
        if not paper:
            # followers plan with their leader's deceleration: tell them how hard the ego brakes
            api.vehicle.setDecel(EGO_ID, ego_cfg.max_brake_mps2)
            api.vehicle.setEmergencyDecel(EGO_ID, ego_cfg.max_brake_mps2)
        sim.step()
        if EGO_ID in api.vehicle.getIDList():
            return spec.ego_speed_mps, s
        if EGO_ID in api.simulation.getPendingVehicles():
            api.vehicle.remove(EGO_ID)
        # refused at this speed (SUMO's insertion checks are stricter than the scene's cap
        # where an arm crosses a node it must yield at): try slower, the same way every run
        speed = 0.5 * speed if attempt < EGO_INSERT_TRIES - 2 else 0.0
    raise SimulationError(f"scene {spec.scene} seed {spec.seed}: SUMO could not insert the ego "
                          f"(on {spec.movement.locate(spec.ego_depart_pos_m)[0]}, even standing)")


EGO_INSERT_TRIES = 4
"""Insertions of the ego tried, each at half the speed of the one before, the last standing."""
EGO_BACK_TRIES = 4
EGO_BACK_STEP_M = 3.0
"""Refused even standing (seen next to a node on a generated city's short edges), the ego is
tried standing this much further back along its arm, this many times."""


def _not_inserted(api, spec: TrialSpec) -> set[str]:
    """Agents of ``spec`` there from the start that SUMO has not inserted (pending, or dropped with an error)."""
    present = set(api.vehicle.getIDList())
    return {a.vehicle_id for a in spec.agents if a.vehicle_id not in present and a.depart_time_s <= 0.0
            and not a.is_person}


MOVE_MATCH_THRESHOLD_M = 5.0
"""moveToXY lane-matching radius: the default 100 m costs ~25 us per call, 5 m ~4 us
(measured); with keepRoute=2 the ego is placed exactly wherever it is either way."""


def vehicle_getters(api) -> tuple:
    """(getIDList, getPosition, getAngle, getSpeed, getAcceleration) of the backend's vehicle
    domain: with libsumo its C functions themselves, skipping the Python wrappers (about
    0.3 us per call, four calls per agent and step); with TraCI the domain's methods."""
    raw = getattr(api, "_libsumo", None)
    if raw is not None and hasattr(raw, "vehicle_getPosition"):
        return (raw.vehicle_getIDList, raw.vehicle_getPosition, raw.vehicle_getAngle, raw.vehicle_getSpeed,
                raw.vehicle_getAcceleration)
    v = api.vehicle
    return v.getIDList, v.getPosition, v.getAngle, v.getSpeed, v.getAcceleration


def read_agents(api, sizes: dict, getters: tuple | None = None, persons=None) -> tuple[AgentState, ...]:
    """Agents present now (sorted by id), centres from SUMO's front-bumper positions.

    Plain getters: measured faster here than a context subscription, whose cost moves
    into every simulation step (libsumo getters are below 1 us each); variable
    subscriptions read no faster for a junction's few agents and make the step slower.
    """
    get_ids, get_pos, get_angle, get_speed, get_accel = getters or vehicle_getters(api)
    new, rad = tuple.__new__, _DEG
    out = []
    append = out.append
    for vid in sorted(get_ids()):
        if vid == EGO_ID:
            continue
        size = sizes.get(vid)
        if size is None:
            v = api.vehicle
            length = v.getLength(vid)
            size = sizes[vid] = (length, v.getWidth(vid), v.getVehicleClass(vid), 0.5 * length)
        fx, fy = get_pos(vid)
        deg = 90.0 - get_angle(vid)
        yaw = (deg + 360.0 if deg <= -180.0 else deg) * rad  # in (-pi, pi]; = math.radians
        half = size[3]
        append(new(AgentState, (vid, fx - half * cos(yaw), fy - half * sin(yaw), yaw,
                                get_speed(vid), size[0], size[1], size[2], get_accel(vid))))
    if persons is not None:
        out += _read_persons(persons, sizes)
    return tuple(out)


def _read_persons(persons, sizes: dict) -> list:
    """Pedestrians on the net now (sorted by id) as agents of class ``pedestrian``: the
    position SUMO gives is the person's centre, the footprint :data:`PERSON_TYPE`'s."""
    out = []
    for pid in sorted(persons.getIDList()):
        x, y = persons.getPosition(pid)
        deg = 90.0 - persons.getAngle(pid)
        yaw = (deg + 360.0 if deg <= -180.0 else deg) * _DEG
        sizes.setdefault(pid, (PERSON_TYPE[1], PERSON_TYPE[2], PERSON_TYPE[0], 0.5 * PERSON_TYPE[1]))
        out.append(AgentState(pid, x, y, yaw, persons.getSpeed(pid), PERSON_TYPE[1], PERSON_TYPE[2], PERSON_TYPE[0]))
    return out


_DEG = math.pi / 180.0
"""math.radians multiplies by this very constant (CPython's degToRad)."""


def as_action(out) -> tuple[float, float]:
    """A policy's output as ``(steer, throttle)``, two Python floats, converted once: a pair
    of real scalars (Python, numpy or torch) or a (2,) array or tensor. Anything else, or a
    NaN or infinite value, is a :class:`~sumo_bridge.errors.PolicyError` (the trial cannot
    be scored as driving); finite values outside [-1, 1] are clipped by the ego's model."""
    try:
        if type(out) is not tuple and type(out) is not list:
            if hasattr(out, "detach"):  # a torch tensor
                out = out.detach().cpu().numpy()
            out = np.asarray(out, dtype=float).reshape(-1)
        steer, throttle = out
        steer, throttle = float(steer), float(throttle)
    except (TypeError, ValueError, OverflowError, RuntimeError):
        raise PolicyError(f"an action is (steer, throttle), two finite numbers; got {_short(out)}") from None
    if not (math.isfinite(steer) and math.isfinite(throttle)):
        raise PolicyError(f"an action is (steer, throttle), two finite numbers; got ({steer}, {throttle})")
    return steer, throttle


def _short(value) -> str:
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def run_trial(sim: Simulation, spec: TrialSpec, policy, ego_cfg: EgoConfig = EgoConfig(),
              trial_cfg: TrialConfig | None = None, record: bool = True,
              record_agents: bool = False, wall_limit_s: float | None = None) -> TrialResult:
    """Play one trial of ``spec`` with ``policy`` in ``sim`` (reset to ``spec.seed``);
    ``wall_limit_s``: wall-clock seconds the loop may take, past which the trial stops with
    a :class:`~sumo_bridge.errors.PolicyError` naming the step (a policy that stalls)."""
    loop = TrialLoop(sim, spec, ego_cfg, trial_cfg, record, record_agents)
    reset = getattr(policy, "reset", None)
    if reset is not None:
        reset(spec)
    act, advance, command = policy.act, loop.advance, spec.command
    wall0 = time.perf_counter()
    deadline = math.inf if wall_limit_s is None else wall0 + wall_limit_s
    clock = time.perf_counter
    with loop.guard():
        obs = loop.observation
        while obs is not None:
            out = act(obs, command)
            try:
                steer, throttle = as_action(out)
            except PolicyError as exc:
                raise PolicyError(f"step {obs.step}: {exc}") from None
            if clock() > deadline:
                raise PolicyError(f"step {obs.step}: the trial took more than its {wall_limit_s:g} s of wall-clock "
                                  "time (--trial-wall-s); the policy is too slow or stalled")
            obs = advance(steer, throttle)
    return loop.result(time.perf_counter() - wall0)


class _JunctionBlindness:
    """Agents ignore the ego at the junction, car-following included (``follow`` mode; in
    ``right-of-way`` mode the violators only).

    While any part of the ego is inside the junction (between its path's entry and exit
    arc lengths), SUMO may map the moved ego onto a crossing agent's internal lane; an
    agent that followed it there would wait behind an ego that waits for it. So agents
    from the other arms ignore the ego in car-following while it is in the junction, and
    follow it again once it has left it (then they can only be behind it on its exit
    lane). Agents on the ego's own arm always follow it.
    """

    def __init__(self, api, spec: TrialSpec, half_len_m: float, violators_only: bool = False) -> None:
        self.set_param = api.vehicle.setParameter
        self.lo = spec.movement.entry_s_m - half_len_m
        self.hi = spec.movement.exit_s_m + half_len_m
        self.others = [a.vehicle_id for a in spec.agents if a.movement.from_edge != spec.movement.from_edge
                       and (a.violator or not violators_only) and not a.is_person]
        self.inside = False

    def update(self, s_m: float, agents) -> None:
        inside = self.lo < s_m < self.hi
        if inside != self.inside:
            self.inside = inside
            value = EGO_ID if inside else ""
            present = {a.id for a in agents}  # agents that have left the net are gone
            for vid in self.others:
                if vid in present:
                    self.set_param(vid, "carFollowModel.ignoreIDs", value)


class _Contact:
    """First agent whose footprint overlaps the ego's, with a cheap distance pre-check."""

    def __init__(self, ego_cfg: EgoConfig, sizes: dict) -> None:
        self.length, self.width = ego_cfg.length_m, ego_cfg.width_m
        self.half_diag = 0.5 * math.hypot(ego_cfg.length_m, ego_cfg.width_m)
        self.sizes, self.n_sizes, self.reach2 = sizes, -1, 0.0

    def first_hit(self, ego: EgoState, agents) -> AgentState | None:
        if len(self.sizes) != self.n_sizes:  # a new agent type may be larger: widen the pre-check
            self.n_sizes = len(self.sizes)
            reach = self.half_diag + max((0.5 * math.hypot(sz[0], sz[1]) for sz in self.sizes.values()), default=0.0)
            self.reach2 = reach * reach
        ex, ey, reach2 = ego.x, ego.y, self.reach2
        box = (ex, ey, ego.yaw, self.length, self.width)
        for a in agents:
            dx, dy = a.x - ex, a.y - ey
            if dx * dx + dy * dy < reach2 and boxes_overlap(box, (a.x, a.y, a.yaw, a.length, a.width)):
                return a
        return None


def _note_sumo_collision(result: TrialResult, collisions, k: int) -> None:
    """Record the first step SUMO itself reports a collision involving the ego (cross-check)."""
    for col in collisions:
        if EGO_ID in (col.collider, col.victim):
            result.sumo_collision_step = k
            result.sumo_collision_with = col.victim if col.collider == EGO_ID else col.collider
            return


def _judge(result: TrialResult, ego: EgoState, hit, d_goal: float, proj, t: float, spec: TrialSpec,
           cfg: TrialConfig) -> str | None:
    """The outcome after a step (collision, success, off_route) or None to go on."""
    if hit is not None:
        result.collision_with, result.collision_vclass = hit.id, hit.vclass
        result.collision_kind = collision_kind(ego, hit)
        return "collision"
    if d_goal <= cfg.goal_tolerance_m:
        result.nav_time_s = t
        return "success"
    if abs(proj.lateral_m) > cfg.off_route_m or proj.s_m > spec.goal_s_m + cfg.goal_tolerance_m:
        return "off_route"
    return None


class TrialLoop:
    """One trial as a stepper: :func:`run_trial` and the Gymnasium environment both drive it.

    Built, it resets ``sim`` to ``spec.seed`` and spawns the scene; :attr:`observation`
    is the first :class:`Observation`. Each :meth:`advance` applies one action (bicycle
    model, ego placed in SUMO, one SUMO step), judges the step and returns the next
    observation, or None once the trial has ended (:attr:`outcome`). :meth:`result`
    gives the :class:`TrialResult`. Run SUMO calls inside :meth:`guard`.
    """

    def __init__(self, sim: Simulation, spec: TrialSpec, ego_cfg: EgoConfig = EgoConfig(),
                 trial_cfg: TrialConfig | None = None, record: bool = True, record_agents: bool = False) -> None:
        self.sim, self.spec, self.ego_cfg = sim, spec, ego_cfg
        self.cfg = cfg = trial_cfg or sim.cfg
        self.dt, self.max_steps = cfg.step_length_s, cfg.max_steps
        sim.reset(spec.seed, spec.net_file)
        self.api = api = sim.api
        with self.guard():
            v0, front0 = spawn(sim, spec, cfg=cfg, ego_cfg=ego_cfg)
        path = spec.movement.path
        x0, y0, yaw0 = path.point_at(front0 - 0.5 * EGO_TYPE[1])  # spec.ego_start_s_m unless SUMO refused it
        self.ego = EgoState(x0, y0, yaw0, v0)
        self.half_len = 0.5 * ego_cfg.length_m
        self.sizes: dict = {}
        self.plans = {a.vehicle_id: a for a in spec.agents}
        self._getters = vehicle_getters(api)
        self._persons = api.person if any(a.is_person for a in spec.agents) else None
        self.agents = read_agents(api, self.sizes, self._getters, self._persons)
        self.proj = path.project(self.ego.x, self.ego.y)
        self.k = 0
        self.outcome: str | None = None
        self.log = [] if record else None
        self.agent_log = [] if record_agents else None
        self.res = TrialResult(spec.scene, spec.seed, spec.command, "timeout", 0, 0.0)
        self.min_goal = math.hypot(spec.goal_xy[0] - self.ego.x, spec.goal_xy[1] - self.ego.y)
        self.contact = _Contact(ego_cfg, self.sizes)
        # follow mode: every agent from another arm is blind to the ego on the junction;
        # right-of-way: the violators (they drive on as if it were not there); paper: none
        self.blind = None
        if cfg.agent_mode == "follow" or any(a.violator for a in spec.agents):
            self.blind = _JunctionBlindness(api, spec, self.half_len, violators_only=cfg.agent_mode != "follow")
        self._move, self._set_speed = api.vehicle.moveToXY, api.vehicle.setPreviousSpeed
        self._vstep, self._collisions = api.simulationStep, api.simulation.getCollisions
        self._arrivals = [a for a in spec.agents if a.depart_time_s > 0.0]  # in order of arrival
        self._place = _Placer(api, known=True) if self._arrivals else None
        self.last = self._observe()
        """The observation of the latest step, also once the trial has ended."""
        self.observation: Observation | None = self.last

    @contextmanager
    def guard(self):
        """SUMO errors become :class:`SimulationError`; a pending move is settled first."""
        try:
            yield
        except BaseException as exc:
            # a pending moveToXY followed by load/close can crash libsumo: settle it first
            try:
                self.sim.step()
            except Exception:
                pass
            if isinstance(exc, Exception) and type(exc).__module__.startswith(("libsumo", "traci")):
                raise SimulationError(f"SUMO error in scene {self.spec.scene} seed {self.spec.seed}: {exc}") from None
            raise

    def _observe(self) -> Observation:
        spec, proj = self.spec, self.proj
        return Observation(self.k * self.dt, self.k, spec.command, self.ego, self.agents,
                           spec.goal_xy, spec.movement.path, proj.s_m, proj.lateral_m, spec.goal_s_m,
                           self.ego_cfg.preferred_speed_mps, self.plans, spec.movement)

    def advance(self, steer: float, throttle: float) -> Observation | None:
        """Apply one action and step; the next observation, or None when the trial ended."""
        if self.outcome is not None:
            raise SimulationError(f"trial {self.spec.scene} seed {self.spec.seed} has ended ({self.outcome})")
        if steer > 1.0 or steer < -1.0 or throttle > 1.0 or throttle < -1.0:
            self.res.clamped_steps += 1  # the bicycle model clips it: counted, never silent
        ego = self.ego = kin_step(self.ego, steer, throttle, self.ego_cfg, self.dt)
        half = self.half_len
        self._move(EGO_ID, "", 0, ego.x + half * math.cos(ego.yaw), ego.y + half * math.sin(ego.yaw),
                   yaw_to_sumo_angle(ego.yaw), 2, MOVE_MATCH_THRESHOLD_M)
        self._set_speed(EGO_ID, ego.speed)
        if self._arrivals and self._arrivals[0].depart_time_s <= (self.k + 1) * self.dt:
            self._insert_arrivals((self.k + 1) * self.dt)
        self._vstep()
        self.k = k = self.k + 1
        agents = self.agents = read_agents(self.api, self.sizes, self._getters, self._persons)
        t = k * self.dt
        if self.log is not None:
            self.log.append((t, steer, throttle, ego.x, ego.y, ego.yaw, ego.speed))
        if self.agent_log is not None:
            self.agent_log.append(agents)
        res, spec = self.res, self.spec
        if res.sumo_collision_step is None:
            _note_sumo_collision(res, self._collisions(), k)
        hit = self.contact.first_hit(ego, agents)
        proj = self.proj = spec.movement.path.project(ego.x, ego.y, self.proj.index)
        if self.blind is not None:
            self.blind.update(proj.s_m, agents)
        d_goal = math.hypot(spec.goal_xy[0] - ego.x, spec.goal_xy[1] - ego.y)
        self.min_goal = min(self.min_goal, d_goal)
        outcome = _judge(res, ego, hit, d_goal, proj, t, spec, self.cfg)
        if outcome is None and k >= self.max_steps:
            outcome = "timeout"
        self.outcome = outcome
        self.last = self._observe()
        self.observation = None if outcome is not None else self.last
        return self.observation

    def _insert_arrivals(self, t: float) -> None:
        """Add the flow vehicles due by ``t``; SUMO inserts each at the start of its arm as
        soon as there is room (until then it waits, as a queue off the net would)."""
        api, mode = self.api, self.cfg.agent_mode
        while self._arrivals and self._arrivals[0].depart_time_s <= t:
            a = self._arrivals.pop(0)
            if a.is_person:
                _add_person(api, a)
                continue
            rid, lane, pos = self._place(a.movement, a.depart_pos_m)
            api.vehicle.add(a.vehicle_id, rid, typeID=a.vtype, departLane=lane, departPos=pos, departSpeed="max")
            if a.max_speed_mps is not None:
                api.vehicle.setMaxSpeed(a.vehicle_id, a.max_speed_mps)
            _treat_ego(api, a, mode)

    def result(self, loop_wall_s: float = 0.0) -> TrialResult:
        """The trial's result so far (steps, outcome, logs); ``timeout`` while it runs."""
        res = self.res
        res.outcome = self.outcome or "timeout"
        res.loop_wall_s = loop_wall_s
        res.steps, res.sim_time_s = self.k, self.k * self.dt
        res.min_goal_distance_m = self.min_goal
        if self.log is not None:
            res.log = np.array(self.log, dtype=float).reshape(-1, 7)
        res.agent_log = self.agent_log
        return res
