"""The rule-based expert: privileged state in, the same (steer, throttle) out as any policy.

Steering: pure pursuit on the command's reference path (from the net's lane and
internal-lane shapes, so any junction the bridge accepts).

Throttle: a target speed from predicted conflicts, then a braking-distance controller.
For each agent the conflict zones between its path and the ego's are computed once per
pair of movements (stretches where the two centrelines come closer than half the sum of
the widths plus a margin). Each step, for every zone ahead of the ego:

- the agent's occupancy window: earliest entry if it accelerates towards its top speed,
  latest exit at its current speed (a stopped agent in or at a zone blocks it);
- the ego's window if it goes now (accelerating to the preferred speed);
- gap acceptance: the ego goes if it clears the zone ``margin_s`` before the agent can
  enter, or reaches it ``margin_s`` after the agent has left; otherwise it yields by
  stopping ``stop_buffer_m`` before the zone, and re-evaluates every step (so it goes
  again as soon as the gap opens). Once its front is inside a zone it is committed.
- agents ahead of the ego on a shared stretch are followed (keeping ``min_gap_m`` and a
  time headway); agents behind it on a shared stretch are *followers*: the ego does not
  yield in front of a follower that would reach it within ``follower_horizon_s`` unless
  it must (a conflict it cannot clear), and prefers to drive on ahead of it.

The action is a function of the current :class:`~sumo_bridge.episode.Observation` only
(caches hold geometry, never state), so the expert can label any state another policy
drives into (DAgger).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from operator import attrgetter

import numpy as np
from numba import njit

from .config import EgoConfig
from .errors import ConfigError
from .kinematics import clip_unit
from .geometry import _point_xy, _scan
from .pursuit import PursuitConfig, pursuit_steer

_VCLASS_TOP_SPEED = {"bicycle": 6.0, "pedestrian": 2.0}
_VCLASS_DECEL = {"passenger": 4.5, "delivery": 4.0, "truck": 4.0, "motorcycle": 6.0, "bicycle": 3.0}
"""How hard an agent of a class brakes (m/s^2; the scenes' vehicle types): whether one that
must give way to the ego can still stop for it (agent mode ``right-of-way``). Other
classes: SUMO's default 4.5."""
_VCLASS_ACCEL = {"motorcycle": 3.5}
"""Acceleration assumed for a stopped agent's earliest arrival where its class pulls away
much harder than ``ExpertConfig.agent_accel_mps2`` (m/s^2; the motorcycle's own maximum).
On a wide junction (a two-lane major road crossed from one-lane minor arms, networks/asym)
the ego's crossing takes long enough that a motorcycle waiting to turn left from the
opposite arm, pulling away at 3.5 m/s^2, arrived before the 2.0 the expert assumed: 13 of
100 hard-forward trials were head-on collisions, none with this. Not while a follower
presses the ego (it then waits as little as it can: with the class's value throughout,
hard-forward in the paper's agent mode fell from 100 to 47 % on the test junction)."""


def agent_accel(vclass: str, cfg: "ExpertConfig") -> float:
    """The acceleration the expert assumes for an agent of ``vclass`` (m/s^2)."""
    return _VCLASS_ACCEL.get(vclass, cfg.agent_accel_mps2)


PED_CORRIDOR_M = 1.0
"""Width (m) the expert allows a pedestrian's walk in its conflict zones: the sidewalk's,
since SUMO's walkers keep to any stripe of it and cut across the walking areas (one
walking the curb at a corner was clipped by a right-turning ego with the person's own
0.5 m)."""


def zone_width(a) -> float:
    """The width an agent's path is given in its conflict zones: its own, a pedestrian's
    corridor (:data:`PED_CORRIDOR_M`)."""
    return PED_CORRIDOR_M if a.vclass == "pedestrian" else a.width


def agent_decel(vclass: str) -> float:
    """The deceleration the expert assumes an agent of ``vclass`` can brake at (m/s^2)."""
    return _VCLASS_DECEL.get(vclass, 4.5)


@dataclass(frozen=True)
class ExpertConfig:
    """Parameters of the expert's speed choice (units in the names)."""

    margin_s: float = 1.2
    """Time gap kept between the ego's and an agent's occupancy of a conflict zone (s)."""
    zone_margin_m: float = 0.8
    """Extra clearance added to half the summed widths when finding conflict zones (m)."""
    stop_buffer_m: float = 1.5
    """Where a yielding ego stops: this far before the conflict zone (m)."""
    comfort_brake_mps2: float = 3.5
    """Deceleration used to plan stops (m/s^2); harder braking is used if needed."""
    agent_accel_mps2: float = 2.0
    """Acceleration assumed for an agent when predicting its earliest arrival (m/s^2).
    (Each type's own maximum, 1.2-3.5, was tried: more waiting, and in the paper's agent
    mode, where waiting is punished, hard-forward on the test junction fell to 47 %.)"""
    agent_top_speed_mps: float = 14.0
    """Top speed assumed for motor vehicles' earliest arrival (m/s); bicycles: 6."""
    min_gap_m: float = 3.0
    """Bumper gap kept to a leader (m)."""
    headway_s: float = 1.0
    """Time headway kept to a leader (s)."""
    follower_horizon_s: float = 4.0
    """A follower that would reach a stopped ego within this time makes the ego drive on (s)."""
    merge_clear_m: float = 6.0
    """Where two paths merge, the agent has cleared the zone this far past the merge point (m)."""
    startup_delay_s: float = 1.0
    """A stopped agent before a zone is assumed to wait this long before it moves off (s)."""
    stopped_mps: float = 0.5
    """Below this speed an agent counts as stopped (startup delay applies)."""
    committed_mps: float = 1.0
    """An ego whose front is inside a zone's clearance band (by less than
    ``zone_margin_m``) is committed to it only when faster than this; slower, it holds
    there rather than drive into an agent's path (m/s)."""
    pressed_margin_s: float = 0.4
    """Time gap accepted when a follower is about to reach the ego (s)."""
    speed_gain_per_mps: float = 0.8
    """Throttle per m/s of speed error."""
    lane_match_m: float = 2.0
    """On a multi-lane road, an agent within this distance of a lane's path may be on
    that lane (changing into it or out of it) (m)."""
    intent: str = "known"
    """``known``: each agent's planned movement is known (privileged; the upper bound the
    benchmark's expert is). ``any``: an agent may take any movement from its approach
    until its position tells them apart (inside the junction, as for lane changes: the
    nearest path and any within ``lane_match_m``) - what a driver who cannot read
    intentions, such as a learned policy, must allow for; a labeller it can imitate."""

    yield_trust_frac: float = 0.5
    """Agent mode ``right-of-way``: an agent that must give way to the ego is taken to do so
    (its conflict zones do not stop the ego) while it could still stop before the zone at
    this fraction of its class's deceleration without accelerating harder than
    ``yield_go_mps2``, or while it brakes (next field) and can still stop at its full
    deceleration. Otherwise, a violator or one pulling out, it is timed like any agent.
    SUMO's yielding drivers brake late, at 3.5-4.5 m/s^2 (measured), so the trust rests on
    seeing them slow down; a violator that keeps its speed loses it about 2 s out."""
    yield_braking_mps2: float = 1.5
    """An agent braking at least this hard (m/s^2) is slowing down for the ego (see
    ``yield_trust_frac``); above Krauss's dawdling, which slows a car by up to 1.3."""
    priority_margin_s: float = 1.5
    """Agent mode ``right-of-way``: the time gap kept to an agent that has the right of way
    over the ego (instead of ``margin_s``): SUMO's drivers brake hard for a vehicle in
    their way on the junction, so a gap that is only just enough stops them inside it (s)."""
    stop_line_gap_m: float = 0.5
    """Agent mode ``right-of-way``: yielding, the ego stops with its front this far before the
    stop line, not inside the junction in front of the conflict zone (there it would block
    the agents, which see it, and be stuck when they stop for it); where it cannot stop
    there any more, before the zone as in the other modes (m)."""
    yield_go_mps2: float = 0.5
    """An agent accelerating harder than this (m/s^2) is taken to go: trusted to yield only if
    it could stop at ``yield_trust_frac`` of its deceleration a second from now."""

    def __post_init__(self) -> None:
        if self.intent not in INTENTS:
            raise ConfigError(f"unknown expert intent {self.intent!r}; known: {', '.join(INTENTS)}")


INTENTS = ("known", "any")


@dataclass(frozen=True)
class Zone:
    """A conflict zone: ego arc lengths [e0, e1] and agent arc lengths [a0, a1] (m)."""

    e0: float
    e1: float
    a0: float
    a1: float


@lru_cache(maxsize=4096)
def conflict_zones(ego_move, agent_move, ego_width: float, agent_width: float,
                   margin: float, step_m: float = 0.5) -> tuple[Zone, ...]:
    """Stretches where the two movements' centrelines are closer than the clearance: the
    ego path sampled every ``step_m``, each sample projected onto the agent's path, in one
    compiled call (:func:`_zone_runs`; tested equal to the plain-Python scan in the
    tests' oracles)."""
    ego, agent = ego_move.path, agent_move.path
    clearance = 0.5 * (ego_width + agent_width) + margin
    runs = _zone_runs(ego._pts, ego._s, agent._pts, agent._s, np.arange(0.0, ego.length, step_m), clearance)
    return tuple(Zone(*r) for r in runs.tolist())


@njit(cache=True)
def _zone_runs(ep, es, ap, asl, samples, clearance):
    """(k, 4) ``e0, e1, a0, a1`` of every run of ``samples`` (ego arc lengths) whose point
    lies within ``clearance`` of the agent's path (its projection's point, as
    ``Polyline.project`` and ``point_at`` find them)."""
    out = np.empty((samples.shape[0], 4))
    k, inside = 0, False
    m = ap.shape[0] - 1
    for s in samples:
        x, y = _point_xy(ep, es, s)
        s_a = _scan(ap, asl, x, y, 0, m)[0]
        ax, ay = _point_xy(ap, asl, s_a)
        if math.hypot(ax - x, ay - y) < clearance:
            if not inside:
                out[k, 0], out[k, 2], out[k, 3], inside = s, s_a, s_a, True
            out[k, 1] = s
            out[k, 2] = min(out[k, 2], s_a)
            out[k, 3] = max(out[k, 3], s_a)
        elif inside:
            k, inside = k + 1, False
    return out[:k + 1] if inside else out[:k]


PARAMS = (("expert", "margin_s"), ("expert", "pressed_margin_s"), ("expert", "zone_margin_m"),
          ("expert", "stop_buffer_m"), ("expert", "merge_clear_m"), ("expert", "startup_delay_s"),
          ("expert", "stopped_mps"), ("expert", "committed_mps"), ("expert", "min_gap_m"), ("ego", "max_accel_mps2"),
          ("ego", "length_m"), ("expert", "comfort_brake_mps2"), ("ego", "width_m"), ("expert", "headway_s"),
          ("expert", "follower_horizon_s"), ("expert", "lane_match_m"), ("expert", "agent_accel_mps2"),
          ("expert", "yield_trust_frac"), ("expert", "yield_braking_mps2"), ("expert", "yield_go_mps2"),
          ("expert", "stop_line_gap_m"), ("ego", "max_brake_mps2"), ("expert", "priority_margin_s"))
"""The parameter record the compiled decision reads (``p``): (config, field) of
:class:`ExpertConfig` (``expert``) and :class:`~sumo_bridge.config.EgoConfig` (``ego``), in
order; the kernels index it by the names below (compile-time constants), never by a
bare position. A flat float array rather than a named tuple: numba unboxes an array
argument in one step, a tuple field by field, and the decision runs every step."""
(MARGIN_S, PRESSED_MARGIN_S, ZONE_MARGIN_M, STOP_BUFFER_M, MERGE_CLEAR_M, STARTUP_DELAY_S, STOPPED_MPS, COMMITTED_MPS, MIN_GAP_M, EGO_ACCEL_MPS2, EGO_LENGTH_M, COMFORT_BRAKE_MPS2, EGO_WIDTH_M, HEADWAY_S, FOLLOWER_HORIZON_S, LANE_MATCH_M, AGENT_ACCEL_MPS2, YIELD_TRUST_FRAC, YIELD_BRAKING_MPS2, YIELD_GO_MPS2, STOP_LINE_GAP_M, EGO_BRAKE_MPS2, PRIORITY_MARGIN_S) = range(len(PARAMS))


@njit(cache=True)
def _back_off_z(zones, must: float, s_e: float, half_e: float, ego_len: float, stop_buffer: float) -> float:
    """Never stop with the front inside another zone: the stop distance backed off before
    it (the oracle's ``_back_off``; the zones' spans sorted by start, then end)."""
    m = zones.shape[0]
    order = np.arange(m)
    for i in range(1, m):
        j = i
        while j > 0 and (zones[order[j - 1], 0] > zones[order[j], 0] or (
                zones[order[j - 1], 0] == zones[order[j], 0] and zones[order[j - 1], 1] > zones[order[j], 1])):
            order[j - 1], order[j] = order[j], order[j - 1]
            j -= 1
    moved = True
    while moved:
        moved = False
        front = s_e + must + half_e
        for i in range(m):
            e0, e1 = zones[order[i], 0], zones[order[i], 1]
            if e0 < front <= e1 + ego_len and e0 - half_e - s_e - stop_buffer > -half_e:
                new = e0 - half_e - s_e - stop_buffer
                if new < must - 1e-6:
                    must, moved = new, True
    return must


@njit(cache=True)
def _rules_margin(a0: float, row, to_line: float, margin: float, p) -> float:
    """With the right of way played: the time gap to keep to the agent of ``row`` (a
    :func:`_decide` row) at a zone starting at its arc length ``a0``, or -1.0 where it does
    not stop the ego: the ego is on the junction (its front ``to_line`` < 0 past the line)
    and the agent, stopped, has not reached into its path (the zone's clearance band); it
    waits for the ego, as SUMO's drivers do. An agent that has the way gets
    ``priority_margin_s``."""
    if to_line < 0.0 and row[1] < p[STOPPED_MPS] and row[7] <= p[YIELD_GO_MPS2] \
            and a0 - 0.5 * row[2] - row[0] > -p[ZONE_MARGIN_M]:
        return -1.0
    if row[6] == 0.0:
        return margin if margin > p[PRIORITY_MARGIN_S] else p[PRIORITY_MARGIN_S]
    return margin


@njit(cache=True)
def _line_stop(d_zone: float, to_line: float, ego_speed: float, p) -> float:
    """Where a yielding ego stops (distance of its centre) when the agent has the right of
    way: ``ExpertConfig.stop_line_gap_m`` before the line (its front ``to_line`` m from it)
    if it can still stop before the line at its full deceleration, else before the zone."""
    if to_line < 0.0:
        return d_zone  # its front is past the line
    d_line = to_line - p[STOP_LINE_GAP_M]
    d_line = d_line if d_line > 0.0 else 0.0
    if ego_speed * ego_speed > 2.0 * p[EGO_BRAKE_MPS2] * to_line or d_line >= d_zone:
        return d_zone  # it cannot stop before the line any more
    return d_line


@njit(cache=True)
def _gives_way_now(a_in: float, v: float, acc: float, decel: float, p) -> bool:
    """Whether an agent that must give way to the ego (front ``a_in`` m before the zone, at
    ``v`` m/s, accelerating at ``acc``) is taken to yield (``ExpertConfig.yield_trust_frac``)."""
    if a_in <= 0.0:
        return False  # its front has reached the zone
    frac = p[YIELD_TRUST_FRAC]
    if acc > p[YIELD_GO_MPS2]:  # pulling out or speeding up: where it would be a second from now
        v1 = v + acc
        d1 = a_in - 0.5 * (v + v1)
        return d1 > 0.0 and v1 * v1 <= 2.0 * frac * decel * d1
    if v * v <= 2.0 * frac * decel * a_in:
        return True
    return acc <= -p[YIELD_BRAKING_MPS2] and v * v <= 2.0 * decel * a_in


@njit(cache=True)
def _time_to_cover(d: float, v0: float, accel: float, vmax: float) -> float:
    """Time to travel ``d`` metres from speed v0 accelerating at ``accel`` up to ``vmax``."""
    if d <= 0.0:
        return 0.0
    v0 = vmax if vmax < v0 else v0  # min(v0, vmax), without the call (hot)
    if accel <= 0.0:
        return d / v0 if v0 > 1e-6 else math.inf
    d_acc = (vmax * vmax - v0 * v0) / (2.0 * accel)
    if d <= d_acc:
        return (-v0 + math.sqrt(v0 * v0 + 2.0 * accel * d)) / accel
    return (vmax - v0) / accel + (d - d_acc) / vmax


_AGENT_ID = attrgetter("id")
_ACCEL = attrgetter("accel")


class _TrialTable:
    """One trial's static facts for the compiled decision, filled as agents appear: per
    planned agent its length, width, top speed and candidate movements (each: its path's
    points and arc lengths, junction entry and conflict zones with the ego's movement),
    in concatenated arrays. Keyed by the trial's plans and ego movement (identity)."""

    def __init__(self, expert: "ExpertPolicy", plans: dict, movement) -> None:
        self.expert, self.plans, self.movement = expert, plans, movement
        self.index: dict = {}
        self._sizes, self._cand_of, self._pts, self._sl, self._cinfo, self._zones = [], [], [], [], [], []
        self._n_pts = self._n_zones = 0
        self._arrays = None
        self._ids: tuple | None = None
        self._idx = np.zeros(0, dtype=np.int64)

    def _add(self, a) -> int:
        plan, cfg = self.plans[a.id], self.expert.cfg
        cands = self.expert._candidates(plan)
        self._cand_of.append((len(self._cinfo), len(cands)))
        self._sizes.append((a.length, a.width, _VCLASS_TOP_SPEED.get(a.vclass, cfg.agent_top_speed_mps),
                            agent_accel(a.vclass, cfg), agent_decel(a.vclass), float(plan.right_of_way)))
        for m in cands:
            z = self.expert._zones_of(self.movement, m, zone_width(a), packed=True)
            self._cinfo.append((self._n_pts, len(m.path._s), m.entry_s_m, self._n_zones, len(z),
                                float(m.lanes in plan.gives_way)))
            self._pts.append(m.path._pts)
            self._sl.append(m.path._s)
            self._zones.append(z)
            self._n_pts += len(m.path._s)
            self._n_zones += len(z)
        self._arrays = None
        self.index[a.id] = k = len(self._sizes) - 1
        return k

    def indices(self, agents) -> np.ndarray:
        """Each agent's row (-1: no plan), adding the agents seen for the first time. An
        agent's row never changes, so the array is kept while the ids are the same (most
        steps); it is shared: read only."""
        ids = tuple(map(_AGENT_ID, agents))
        if ids != self._ids:
            index, plans = self.index, self.plans
            self._idx = np.array([index[a.id] if a.id in index else (self._add(a) if a.id in plans else -1)
                                  for a in agents], dtype=np.int64)
            self._ids = ids
        return self._idx

    def arrays(self) -> tuple:
        if self._arrays is None:
            c = np.ascontiguousarray
            self._arrays = (np.array(self._sizes, dtype=float).reshape(-1, 6),
                            np.array(self._cand_of, dtype=np.int64).reshape(-1, 2),
                            c(np.concatenate(self._pts)) if self._pts else np.zeros((0, 2)),
                            c(np.concatenate(self._sl)) if self._sl else np.zeros(0),
                            np.array(self._cinfo, dtype=float).reshape(-1, 6),
                            c(np.concatenate(self._zones)) if self._zones else np.zeros((0, 4)))
        return self._arrays


class ExpertPolicy:
    """Privileged rule-based driver (see the module docstring)."""

    name = "expert"

    def __init__(self, ego_cfg: EgoConfig = EgoConfig(), cfg: ExpertConfig = ExpertConfig(),
                 pursuit: PursuitConfig = PursuitConfig()) -> None:
        self.ego_cfg, self.cfg, self.pursuit = ego_cfg, cfg, pursuit
        self._zones: dict = {}
        """(id of the ego's movement, id of the agent's, agent width) -> (zones, the two
        movements): :func:`conflict_zones` by identity, which costs no Movement hashing
        per step (the movements are kept, so their ids stay theirs)."""
        self._packed_params = None
        self._table = None
        """The current trial's :class:`_TrialTable` (rebuilt when the trial changes)."""

    def _zones_of(self, ego_move, move, width: float, packed: bool = False):
        """The conflict zones of the two movements (``packed``: as a (k, 4) array
        ``e0, e1, a0, a1``)."""
        key = (id(ego_move), id(move), width)
        hit = self._zones.get(key)
        if hit is None:
            zones = conflict_zones(ego_move, move, self.ego_cfg.width_m, width, self.cfg.zone_margin_m)
            arr = np.array([(z.e0, z.e1, z.a0, z.a1) for z in zones], dtype=float).reshape(-1, 4)
            hit = self._zones[key] = (zones, ego_move, move, arr)
        return hit[3] if packed else hit[0]

    def _params(self) -> np.ndarray:
        """The configuration the compiled decision reads, as the record :data:`PARAMS` names."""
        if self._packed_params is None:
            src = {"expert": self.cfg, "ego": self.ego_cfg}
            self._packed_params = np.array([getattr(src[where], field) for where, field in PARAMS], dtype=float)
        return self._packed_params

    # -- the decision -----------------------------------------------------------
    def target_speed(self, obs) -> tuple[float, float, bool]:
        """(target speed m/s, distance the ego centre must stop within m or inf, whether a
        follower is about to reach the ego). One compiled call (:func:`_decide_all`) over
        the trial's table of agents, their candidate paths and conflict zones
        (:class:`_TrialTable`): tested equal to the plain-Python decision in the tests'
        oracles (``tests/oracles.py``)."""
        if not obs.agents:
            return obs.preferred_speed_mps, math.inf, False
        table = self._table
        if table is None or table.plans is not obs.plans or table.movement is not obs.movement:
            table = self._table = _TrialTable(self, obs.plans, obs.movement)
        idx = table.indices(obs.agents)
        path = obs.path
        acc = np.fromiter(map(_ACCEL, obs.agents), float, len(obs.agents))
        target, must_stop_at, close = _decide_all(
            obs.agent_array(), acc, idx, path._pts, path._s, path._hda, *table.arrays(), obs.path_s_m, obs.goal_s_m,
            obs.ego.speed, obs.preferred_speed_mps, obs.movement.entry_s_m, self._params())
        return target, must_stop_at, close

    def _candidates(self, plan) -> tuple:
        """The movements an agent with ``plan`` may be on: its own, the lane-level
        alternatives between the same edges, and with ``intent="any"`` those to its
        approach's other exits."""
        return (plan.movement,) + plan.alternatives + (plan.possible if self.cfg.intent == "any" else ())

    def act(self, obs, command: str) -> tuple[float, float]:
        steer = pursuit_steer(obs, self.ego_cfg, self.pursuit)
        target, stop_at, _ = self.target_speed(obs)
        v = obs.ego.speed
        if stop_at < math.inf and v > target:
            # brake so as to stop at the line: a = v^2 / 2d, at least what the speed error asks
            d = max(stop_at, 0.05)
            need = v * v / (2.0 * d)
            throttle = -max(need / self.ego_cfg.max_brake_mps2, self.cfg.speed_gain_per_mps * (v - target) / 6.0)
            return steer, clip_unit(throttle)
        return steer, clip_unit(self.cfg.speed_gain_per_mps * (target - v))


@njit(cache=True)
def _stays_ahead_sim(v_e, v_pref, u_e, v_a, v_top, accel_a, u_a, half_sum, u_goal, delay, min_gap, ego_accel):
    """The ego (going now, accelerating to ``v_pref``) and the agent (after ``delay``, to
    ``v_top``) stepped 0.2 s at a time along a shared lane for up to 20 s; False as soon
    as the agent is within ``min_gap`` behind or beside once it reaches the merge point."""
    dt = 0.2
    t = 0.0
    while u_e < u_goal and t < 20.0:
        if u_a > -half_sum and u_e - u_a - half_sum < min_gap:
            return False
        t += dt
        v_e = min(v_pref, v_e + ego_accel * dt)
        u_e += v_e * dt
        if t > delay:
            v_a = min(v_top, v_a + accel_a * dt)
            u_a += v_a * dt
    return True


@njit(cache=True)
def _leaders(s, lat, head, agents, dims, s_e, half_e, ego_w, ego_speed, v_pref, min_gap, headway_s, brake,
             horizon):
    """:meth:`ExpertPolicy._leaders_and_followers` over arrays: agents' projections onto the
    ego path (``s``, ``lat``, ``head``), ``agents`` rows ``x, y, yaw, speed``, ``dims`` rows
    ``length, width, has a plan``. Returns (speed the leaders allow, a follower is about
    to reach the ego, which agents cross instead)."""
    target = v_pref
    close = False
    n = s.shape[0]
    crossing = np.zeros(n, np.bool_)
    headway = 1e-3 if 1e-3 > headway_s else headway_s
    for i in range(n):
        if dims[i, 2] == 0.0:
            continue
        speed, length = agents[i, 3], dims[i, 0]
        aligned = math.cos(agents[i, 2] - head[i]) > 0.7
        on_path = abs(lat[i]) < 0.5 * (ego_w + dims[i, 1]) + 0.3 and aligned
        if on_path and s[i] > s_e:
            gap = s[i] - s_e - half_e - 0.5 * length - min_gap
            v_follow = speed + (gap - headway_s * ego_speed) / headway
            room = 2.0 * brake * (0.0 if 0.0 > gap else gap)
            v_safe = math.sqrt((room if room > 0.0 else 0.0) + speed * speed)
            v = v_safe if v_safe < v_follow else v_follow
            v = v if v > 0.0 else 0.0
            target = v if v < target else target
        elif on_path:
            if s_e - s[i] - half_e - 0.5 * length < horizon * speed:
                close = True
        else:
            crossing[i] = True
    return target, close, crossing


@njit(cache=True)
def _must_yield_z(e0, e1, a0, a1, s_a, a_speed, a_len, top, accel, s_e, goal_s, ego_speed, v_go, margin, p,
                  gives_way=0.0, a_acc=0.0, a_decel=4.5):
    """The oracle's ``_must_yield`` (tests/oracles.py) for one zone ``e0, e1, a0, a1`` and one agent
    (``p``: the record :data:`PARAMS`; ``gives_way`` 1.0 where the agent must yield to the
    ego, ``a_acc`` its acceleration, ``a_decel`` its class's braking); the oracle's
    arithmetic in the same order."""
    zone_margin, merge_clear, startup = p[ZONE_MARGIN_M], p[MERGE_CLEAR_M], p[STARTUP_DELAY_S]
    stopped_mps, committed = p[STOPPED_MPS], p[COMMITTED_MPS]
    ego_accel, half_e = p[EGO_ACCEL_MPS2], 0.5 * p[EGO_LENGTH_M]
    half_a = 0.5 * a_len
    stopped = a_speed < stopped_mps
    e1c = goal_s if goal_s < e1 else e1
    if e0 > goal_s:
        return False
    d_in = e0 - half_e - s_e
    d_out = e1c + half_e - s_e
    if d_out <= 0.0:
        return False  # the ego is past this zone
    a_in = a0 - half_a - s_a
    if gives_way > 0.0 and _gives_way_now(a_in, a_speed, a_acc, a_decel, p):
        return False  # it must yield to the ego and is seen to
    a_clear = a0 + merge_clear
    a_out = (a_clear if a_clear < a1 else a1) + half_a - s_a
    if a_out <= 0.0:
        return False  # the agent is past this zone
    top = a_speed if a_speed > top else top
    t_a_in = _time_to_cover(a_in, a_speed, accel, top)
    if stopped and a_in > 0.0:
        t_a_in += startup
    t_a_out = a_out / a_speed if a_speed > 0.3 else math.inf
    if d_in <= 0.0:
        if ego_speed > committed or d_in < -zone_margin:
            return False  # committed
        d_in = 0.0
    t_go_in = _time_to_cover(d_in, ego_speed, ego_accel, v_go)
    t_go_out = _time_to_cover(d_out, ego_speed, ego_accel, v_go)
    if e1 - e0 > 2.0 * merge_clear:  # a merge: going first is fine if the agent never closes in
        if _stays_ahead_sim(ego_speed, v_go, s_e - e0, a_speed, top, accel, s_a - a0, half_e + half_a,
                            goal_s - e0, startup if stopped and a_in > 0 else 0.0, p[MIN_GAP_M], ego_accel):
            return False
    elif t_go_out + margin <= t_a_in:
        return False  # clears the zone before the agent arrives
    if t_go_in >= t_a_out + margin:
        return False  # arrives after the agent has left
    return True


@njit(cache=True)
def _decide(zones, rows, s_e, goal_s, ego_speed, v_pref, target, followers_close, p, line=-1.0):
    """:meth:`ExpertPolicy._go_speed`, :meth:`~ExpertPolicy._stop_distance`,
    :meth:`~ExpertPolicy._back_off` and the stop's speed cap over packed arrays: ``zones``
    (M, 4) ``e0, e1, a0, a1`` of every crossing movement in turn, ``rows`` one per such
    movement ``s_a, speed, length, top, accel, its zone count, gives way, observed
    acceleration, deceleration, right of way played``; ``line`` the ego path's arc length
    at the stop line. Returns (target speed, stop distance or inf)."""
    margin_s, pressed, stop_buffer = p[MARGIN_S], p[PRESSED_MARGIN_S], p[STOP_BUFFER_M]
    merge_clear, startup, stopped_mps = p[MERGE_CLEAR_M], p[STARTUP_DELAY_S], p[STOPPED_MPS]
    min_gap, ego_accel, ego_len, brake = p[MIN_GAP_M], p[EGO_ACCEL_MPS2], p[EGO_LENGTH_M], p[COMFORT_BRAKE_MPS2]
    half_e = 0.5 * ego_len
    m = zones.shape[0]
    owner = np.empty(m, np.int64)
    r = 0
    for c in range(rows.shape[0]):
        for _ in range(int(rows[c, 5])):
            owner[r] = c
            r += 1
    # going on: at most what the leaders allow; an agent merging in ahead caps it too
    v_go = max(min(v_pref, target), 1.0)
    for r in range(m):
        c = owner[r]
        e0, e1, a0 = zones[r, 0], zones[r, 1], zones[r, 2]
        s_a, a_speed, a_len, top, accel = rows[c, 0], rows[c, 1], rows[c, 2], rows[c, 3], rows[c, 4]
        if e1 - e0 > 2.0 * merge_clear and e0 < goal_s and a0 + 0.5 * a_len >= s_a and e0 + half_e > s_e:
            if not _stays_ahead_sim(ego_speed, v_go, s_e - e0, a_speed, a_speed if a_speed > top else top, accel,
                                    s_a - a0, half_e + 0.5 * a_len, goal_s - e0,
                                    startup if a_speed < stopped_mps else 0.0, min_gap, ego_accel):
                v_go = max(min(v_go, max(a_speed, min(top, 4.0))), 1.0)
    # gap acceptance over every zone ahead
    must = math.inf
    margin = pressed if followers_close else margin_s
    to_line = line - s_e - half_e
    for r in range(m):
        c = owner[r]
        m_r = _rules_margin(zones[r, 2], rows[c], to_line, margin, p) if rows[c, 9] > 0.0 else margin
        if m_r < 0.0:
            continue
        if _must_yield_z(zones[r, 0], zones[r, 1], zones[r, 2], zones[r, 3], rows[c, 0], rows[c, 1], rows[c, 2],
                         rows[c, 3], rows[c, 4], s_e, goal_s, ego_speed, v_go, m_r, p,
                         rows[c, 6], rows[c, 7], rows[c, 8]):
            d = zones[r, 0] - half_e - s_e - stop_buffer
            if rows[c, 9] > 0.0:  # right of way played: wait at the line, not on the junction
                d = _line_stop(d, to_line, ego_speed, p)
            must = d if d < must else must
    if must == math.inf:
        return target, must
    must = _back_off_z(zones, must, s_e, half_e, ego_len, stop_buffer)
    d = 0.0 if 0.0 > must else must
    v = math.sqrt(2.0 * brake * d)
    return (v if v < target else target), must


@njit(cache=True)
def _moves_on(x, y, c0, nc, cpts, csl, cinfo, lane_match, s_c, lat_c, keep):
    """Which of an agent's ``nc`` candidate movements (table rows ``c0``...) it may be on
    (``keep``) and its progress along each (``s_c``; ``lat_c`` its offsets, both buffers
    of at least ``nc``), as the oracle's ``_agent_moves`` picks them: the nearest path
    (the first of equals) and, once past its junction entry, any within ``lane_match`` or
    its distance; before it, all."""
    best = 0
    for j in range(nc):
        off, npts = int(cinfo[c0 + j, 0]), int(cinfo[c0 + j, 1])
        s_c[j], lat_c[j], _ = _scan(cpts, csl, x, y, off, off + npts - 1)
        if abs(lat_c[j]) < abs(lat_c[best]):
            best = j
    past = nc > 1 and s_c[best] > cinfo[c0 + best, 2]
    lim = abs(lat_c[best])
    lim = lim if lim >= lane_match else lane_match
    for j in range(nc):
        keep[j] = not (past and abs(lat_c[j]) > lim)


@njit(cache=True)
def _agent_rows(agents, acc, idx, cross, sizes, cand_of, cpts, csl, cinfo, zall, p, pressed=False):
    """The crossing agents' movements as :func:`_decide` takes them (``zones``, ``rows``):
    the oracle's ``_agent_moves`` over the trial table. An agent with several
    candidate movements is on the nearest (the first of equals) and, once past its
    junction entry, on any within ``lane_match_m`` or its distance; before it, on all."""
    lane_match = p[LANE_MATCH_M]
    n_rows, n_zones = 0, 0
    for i in range(agents.shape[0]):
        if cross[i]:
            c0, nc = cand_of[idx[i], 0], cand_of[idx[i], 1]
            for c in range(c0, c0 + nc):
                n_rows += 1
                n_zones += int(cinfo[c, 4])
    rows, zones = np.empty((n_rows, 10)), np.empty((n_zones, 4))
    r, zr = 0, 0
    s_c, lat_c, keep = np.empty(32), np.empty(32), np.empty(32, np.bool_)
    for i in range(agents.shape[0]):
        if not cross[i]:
            continue
        k = idx[i]
        c0, nc = cand_of[k, 0], cand_of[k, 1]
        if nc > s_c.shape[0]:
            s_c, lat_c, keep = np.empty(nc), np.empty(nc), np.empty(nc, np.bool_)
        _moves_on(agents[i, 0], agents[i, 1], c0, nc, cpts, csl, cinfo, lane_match, s_c, lat_c, keep)
        for j in range(nc):
            nz = int(cinfo[c0 + j, 4])
            if not keep[j] or nz == 0:
                continue
            rows[r, 0], rows[r, 1], rows[r, 2] = s_c[j], agents[i, 3], sizes[k, 0]
            # a class's own pull-away (sizes[k, 3]) only from a standstill: the start it makes
            # when the way clears; moving agents are assumed at agent_accel_mps2
            rows[r, 3], rows[r, 5] = sizes[k, 2], nz
            rows[r, 4] = sizes[k, 3] if agents[i, 3] < p[STOPPED_MPS] and not pressed else p[AGENT_ACCEL_MPS2]
            rows[r, 6], rows[r, 7], rows[r, 8], rows[r, 9] = cinfo[c0 + j, 5], acc[i], sizes[k, 4], sizes[k, 5]
            z0 = int(cinfo[c0 + j, 3])
            zones[zr:zr + nz] = zall[z0:z0 + nz]
            r += 1
            zr += nz
    return zones[:zr], rows[:r]


@njit(cache=True)
def _decide_all(agents, acc, idx, ep, es, eh, sizes, cand_of, cpts, csl, cinfo, zall, s_e, goal_s, ego_speed, v_pref,
                line, p):
    """:meth:`ExpertPolicy.target_speed` in one call: every agent projected onto the ego
    path (``ep``, ``es``, headings ``eh``), :func:`_leaders`, the crossing agents'
    movements (:func:`_agent_rows`) and :func:`_decide`. ``idx``: each agent's row in the
    trial table (-1: no plan). Returns (target speed, stop distance or inf, follower close)."""
    n, m = agents.shape[0], ep.shape[0] - 1
    s, lat, head = np.empty(n), np.empty(n), np.empty(n)
    dims = np.zeros((n, 3))
    for i in range(n):
        s[i], lat[i], j = _scan(ep, es, agents[i, 0], agents[i, 1], 0, m)
        head[i] = eh[j]
        if idx[i] >= 0:
            dims[i, 0], dims[i, 1], dims[i, 2] = sizes[idx[i], 0], sizes[idx[i], 1], 1.0
    target, close, cross = _leaders(s, lat, head, agents, dims, s_e, 0.5 * p[EGO_LENGTH_M], p[EGO_WIDTH_M], ego_speed,
                                    v_pref, p[MIN_GAP_M], p[HEADWAY_S], p[COMFORT_BRAKE_MPS2], p[FOLLOWER_HORIZON_S])
    zones, rows = _agent_rows(agents, acc, idx, cross, sizes, cand_of, cpts, csl, cinfo, zall, p, close)
    target, must = _decide(zones, rows, s_e, goal_s, ego_speed, v_pref, target, close, p, line)
    return target, must, close
