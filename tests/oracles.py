"""Plain-Python oracles of the compiled production kernels: the readable statement of
each computation, which the tests compare the kernels against (never imported by the
package; the compiled path is the one production path).

- :func:`project_reference`: ``Polyline.project`` (``sumo_bridge.geometry._scan``);
- :func:`route_features` / :func:`route_features_reference`: ``Observation.route_features``
  (``sumo_bridge.features.route_features_path``);
- :func:`conflict_zones_reference`: ``sumo_bridge.expert.conflict_zones`` (``_zone_runs``);
- :func:`conflict_features_reference`: ``sumo_bridge.conflict.conflict_features``;
- :func:`target_speed_reference`: ``ExpertPolicy.target_speed`` (``_decide_all``), with the
  expert's decision in Python functions of the expert (leaders and followers, crossing
  zones, the go speed, gap acceptance, backing off);
- :func:`stays_ahead_reference`: ``sumo_bridge.expert._stays_ahead_sim``.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from sumo_bridge.conflict import CLIP_M, LAT_CLIP_M, MIN_SPEED_MPS, T_CLIP_S, _MAP, _clip
from sumo_bridge.expert import (_VCLASS_TOP_SPEED, Zone, _stays_ahead_sim, _time_to_cover, agent_accel, agent_decel,
                                zone_width)
from sumo_bridge.features import CONFLICT_FEATURES, LOOKAHEAD_M, ROUTE_CLIP_M, ROUTE_FEATURES
from sumo_bridge.geometry import Projection


# -- geometry -------------------------------------------------------------------------
def project_reference(path, x: float, y: float, hint: int | None = None, window: int = 3) -> Projection:
    """``Polyline.project`` (``path``: the polyline) in plain Python."""
    pts, sl = path._xy, path._sl
    n = len(pts) - 1
    lo, hi = (0, n) if hint is None else (max(0, hint - window), min(n, hint + window + 1))
    best = (math.inf, 0.0, 0.0, 0)
    for i in range(lo, hi):
        x0, y0 = pts[i]
        x1, y1 = pts[i + 1]
        ex, ey = x1 - x0, y1 - y0
        seg2 = ex * ex + ey * ey
        u = ((x - x0) * ex + (y - y0) * ey) / seg2
        u = 0.0 if u < 0.0 else (1.0 if u > 1.0 else u)
        px, py = x0 + u * ex - x, y0 + u * ey - y
        d2 = px * px + py * py
        if d2 < best[0]:
            seg = math.sqrt(seg2)
            cross = (ex * (y - y0) - ey * (x - x0)) / seg
            best = (d2, sl[i] + u * seg, cross, i)
    d2, s_m, lat, i = best
    x0, y0 = pts[i]
    x1, y1 = pts[i + 1]
    return Projection(s_m, lat, math.atan2(y1 - y0, x1 - x0), i)


# -- route features ---------------------------------------------------------------------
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


def route_features_reference(obs) -> np.ndarray:
    """``Observation.route_features`` (``obs``: the observation) through ``Polyline.point_at``
    and :func:`route_features`."""
    e, path, s, move = obs.ego, obs.path, obs.path_s_m, obs.movement
    ahead = [path.point_at(s + d)[:2] for d in LOOKAHEAD_M]
    return route_features(e.x, e.y, e.yaw, obs.lateral_m, path.point_at(s)[2], ahead, move.entry_s_m - s,
                            move.exit_s_m - s)


# -- the expert -----------------------------------------------------------------------
def conflict_zones_reference(ego_move, agent_move, ego_width: float, agent_width: float,
                             margin: float, step_m: float = 0.5) -> tuple[Zone, ...]:
    """:func:`sumo_bridge.expert.conflict_zones` in plain Python."""
    ego, agent = ego_move.path, agent_move.path
    clearance = 0.5 * (ego_width + agent_width) + margin
    samples = np.arange(0.0, ego.length, step_m)
    zones, run = [], []
    for s in samples:
        x, y, _ = ego.point_at(float(s))
        p = agent.project(x, y)
        ax, ay, _ = agent.point_at(p.s_m)
        if math.hypot(ax - x, ay - y) < clearance:
            run.append((float(s), p.s_m))
        elif run:
            zones.append(run)
            run = []
    if run:
        zones.append(run)
    return tuple(Zone(r[0][0], r[-1][0], min(a for _, a in r), max(a for _, a in r)) for r in zones)


class Crossing(NamedTuple):
    """A crossing agent as the expert sees it this step."""

    agent: object
    s_m: float
    """The agent's progress along its own path (m)."""
    top_mps: float
    accel_mps2: float
    zones: tuple
    gives_way: bool = False
    """It must yield to the ego on this movement (agent mode ``right-of-way``)."""
    decel_mps2: float = 4.5
    right_of_way: bool = False
    """The trial plays the right of way between it and the ego."""


def target_speed_reference(expert, obs) -> tuple[float, float, bool]:
    """:meth:`target_speed` in plain Python (the reference the compiled path is tested against)."""
    target, followers_close, crossing = _leaders_and_followers(expert, obs)
    crossing = _crossing_zones(expert, obs, crossing, followers_close)
    v_go = _go_speed(expert, obs, target, crossing)
    must_stop_at = _stop_distance(expert, obs, crossing, v_go, followers_close)
    if must_stop_at < math.inf:
        must_stop_at = _back_off(expert, obs, crossing, must_stop_at)
        d = max(0.0, must_stop_at)
        target = min(target, math.sqrt(2.0 * expert.cfg.comfort_brake_mps2 * d))
    return target, must_stop_at, followers_close


def _leaders_and_followers(expert, obs) -> tuple[float, bool, list]:
    """Agents on the ego's own stretch: leaders cap the speed, followers press it.
    Returns (speed the leaders allow, a follower is about to reach the ego, the other
    agents with their plans)."""
    cfg, ego_cfg, e = expert.cfg, expert.ego_cfg, obs.ego
    s_e, half_e = obs.path_s_m, 0.5 * ego_cfg.length_m
    target = obs.preferred_speed_mps
    followers_close = False
    crossing = []
    # where each agent is relative to the ego's path (one compiled call for all)
    projections = obs.path.project_all(obs.agent_array()) if obs.agents else ()
    for a, pe in zip(obs.agents, projections):
        plan = obs.plans.get(a.id)
        if plan is None:
            continue
        aligned = math.cos(a.yaw - pe.heading) > 0.7
        on_path = abs(pe.lateral_m) < 0.5 * (ego_cfg.width_m + a.width) + 0.3 and aligned
        if on_path and pe.s_m > s_e:
            # leader: keep a gap and a headway
            gap = pe.s_m - s_e - half_e - 0.5 * a.length - cfg.min_gap_m
            # min/max written out (each exactly the builtin's choice): this runs per agent and step
            headway = 1e-3 if 1e-3 > cfg.headway_s else cfg.headway_s
            v_follow = a.speed + (gap - cfg.headway_s * e.speed) / headway
            room = 2.0 * cfg.comfort_brake_mps2 * (0.0 if 0.0 > gap else gap)
            v_safe = math.sqrt((room if room > 0.0 else 0.0) + a.speed * a.speed)
            v = v_safe if v_safe < v_follow else v_follow
            v = v if v > 0.0 else 0.0
            target = v if v < target else target
        elif on_path:
            # follower on our stretch: would it reach a stopped ego soon?
            gap = s_e - pe.s_m - half_e - 0.5 * a.length
            if gap < cfg.follower_horizon_s * a.speed:
                followers_close = True
        else:
            crossing.append((a, plan))
    return target, followers_close, crossing


def _agent_moves(expert, a, plan) -> list:
    """The movements agent ``a`` may be on now, each with its projection onto it."""
    cfg = expert.cfg
    cands = expert._candidates(plan)
    if len(cands) == 1:
        return [(plan.movement, plan.movement.path.project(a.x, a.y))]
    moves = [(m, m.path.project(a.x, a.y)) for m in cands]
    m0, p0 = min(moves, key=lambda mp: abs(mp[1].lateral_m))
    if p0.s_m > m0.entry_s_m:
        moves = [(m, p) for m, p in moves if abs(p.lateral_m) <= max(abs(p0.lateral_m), cfg.lane_match_m)]
    return moves


def _crossing_zones(expert, obs, crossing, followers_close: bool = False) -> list:
    """Per crossing agent and movement it may be on, once: (agent, its progress on that
    path, top speed, acceleration, zones). On a multi-lane road the agent may be on
    another lane than planned: SUMO changes lanes from one step to the next, so before
    its junction entry every lane-level movement between its edges counts; inside the
    junction the nearest one and any within ``lane_match_m``. With ``intent="any"`` the
    movements to the agent's other exits count the same way. A stopped agent pulls away at
    its class's acceleration unless a follower presses the ego (then, like a moving one,
    at ``agent_accel_mps2``)."""
    cfg, ego_move = expert.cfg, obs.movement
    out = []
    for a, plan in crossing:
        top = _VCLASS_TOP_SPEED.get(a.vclass, cfg.agent_top_speed_mps)
        accel = agent_accel(a.vclass, cfg) if a.speed < cfg.stopped_mps and not followers_close \
            else cfg.agent_accel_mps2
        out += [Crossing(a, p.s_m, top, accel, expert._zones_of(ego_move, m, zone_width(a)), m.lanes in plan.gives_way,
                         agent_decel(a.vclass), plan.right_of_way)
                for m, p in _agent_moves(expert, a, plan)]
    return out


def _go_speed(expert, obs, target: float, crossing) -> float:
    """Going on means at most what the leaders allow: the zones are timed with that
    speed; an agent that will merge in ahead of the ego caps it as well."""
    cfg, e = expert.cfg, obs.ego
    s_e, half_e, goal_s = obs.path_s_m, 0.5 * expert.ego_cfg.length_m, obs.goal_s_m
    v_go = max(min(obs.preferred_speed_mps, target), 1.0)
    for a, s_a, top, accel, zones, *_ in crossing:
        for z in zones:
            if _is_merge(expert, z) and z.e0 < goal_s \
                    and z.a0 + 0.5 * a.length >= s_a and z.e0 + half_e > s_e:
                if not _stays_ahead(expert, e.speed, v_go, s_e - z.e0, a.speed, a.speed if a.speed > top else top, accel,
                                         s_a - z.a0, half_e + 0.5 * a.length, goal_s - z.e0,
                                         cfg.startup_delay_s if a.speed < cfg.stopped_mps else 0.0):
                    v_go = max(min(v_go, max(a.speed, min(top, 4.0))), 1.0)
    return v_go


def _stop_distance(expert, obs, crossing, v_go: float, followers_close: bool) -> float:
    """Gap acceptance over every zone ahead: the distance (ego centre) within which the
    ego must stop to yield, or inf when it can go."""
    must_stop_at = math.inf
    margin = expert.cfg.pressed_margin_s if followers_close else expert.cfg.margin_s
    to_line = obs.movement.entry_s_m - obs.path_s_m - 0.5 * expert.ego_cfg.length_m
    cfg = expert.cfg
    for c in crossing:
        for z in c.zones:
            m_c = margin
            if c.right_of_way:
                if to_line < 0.0 and c.agent.speed < cfg.stopped_mps and c.agent.accel <= cfg.yield_go_mps2 \
                        and z.a0 - 0.5 * c.agent.length - c.s_m > -cfg.zone_margin_m:
                    continue  # the ego is on the junction: a stopped agent before the zone waits for it
                if not c.gives_way:
                    m_c = max(margin, cfg.priority_margin_s)
            if _must_yield(expert, obs, c, z, v_go, m_c):
                d_in = z.e0 - 0.5 * expert.ego_cfg.length_m - obs.path_s_m
                d = d_in - expert.cfg.stop_buffer_m
                if c.right_of_way:  # right of way played: wait at the stop line, not on the junction
                    d_line = max(to_line - expert.cfg.stop_line_gap_m, 0.0)
                    if to_line >= 0.0 and obs.ego.speed ** 2 <= 2.0 * expert.ego_cfg.max_brake_mps2 * to_line \
                            and d_line < d:
                        d = d_line
                must_stop_at = min(must_stop_at, d)
    return must_stop_at


def _must_yield(expert, obs, c: Crossing, z: Zone, v_go: float, margin: float) -> bool:
    """Whether the ego, going now at up to ``v_go``, would meet agent ``c`` in zone ``z``."""
    cfg, ego_cfg, e = expert.cfg, expert.ego_cfg, obs.ego
    a, s_a, top = c.agent, c.s_m, c.top_mps
    s_e, half_e, goal_s = obs.path_s_m, 0.5 * ego_cfg.length_m, obs.goal_s_m
    half_a = 0.5 * a.length
    stopped = a.speed < cfg.stopped_mps
    e0 = z.e0
    e1 = goal_s if goal_s < z.e1 else z.e1  # min/max written out here: per zone and step
    if e0 > goal_s:
        return False
    d_in = e0 - half_e - s_e
    d_out = e1 + half_e - s_e
    if d_out <= 0.0:
        return False  # the ego is past this zone
    a_in = z.a0 - half_a - s_a
    if c.gives_way and _seen_to_yield(cfg, a_in, a.speed, a.accel, c.decel_mps2):
        return False  # it must yield to the ego and is seen to
    # the agent has cleared a zone once its rear is past it, or, where the
    # paths merge into one lane, past the merge point (then it leads the ego)
    a_clear = z.a0 + cfg.merge_clear_m
    a_out = (a_clear if a_clear < z.a1 else z.a1) + half_a - s_a
    if a_out <= 0.0:
        return False  # the agent is past this zone
    top = a.speed if a.speed > top else top
    t_a_in = _time_to_cover(a_in, a.speed, c.accel_mps2, top)
    if stopped and a_in > 0.0:
        t_a_in += cfg.startup_delay_s
    t_a_out = a_out / a.speed if a.speed > 0.3 else math.inf
    if d_in <= 0.0:
        if e.speed > cfg.committed_mps or d_in < -cfg.zone_margin_m:
            return False  # committed: the ego's front is inside the zone
        d_in = 0.0  # barely inside and slow: hold here unless the gap allows going
    t_go_in = _time_to_cover(d_in, e.speed, ego_cfg.max_accel_mps2, v_go)
    t_go_out = _time_to_cover(d_out, e.speed, ego_cfg.max_accel_mps2, v_go)
    if _is_merge(expert, z):
        # a shared lane from here on: going first is fine if the agent, which
        # ignores the ego, never closes in on it before the ego's goal
        if _stays_ahead(expert, e.speed, v_go, s_e - e0, a.speed, top, c.accel_mps2,
                             s_a - z.a0, half_e + half_a, goal_s - e0,
                             cfg.startup_delay_s if stopped and a_in > 0 else 0.0):
            return False
    elif t_go_out + margin <= t_a_in:
        return False  # clears the zone before the agent arrives
    if t_go_in >= t_a_out + margin:
        return False  # arrives after the agent has left
    return True


def _seen_to_yield(cfg, a_in: float, v: float, acc: float, decel: float) -> bool:
    """Whether an agent that must give way to the ego is taken to (``ExpertConfig.yield_trust_frac``)."""
    if a_in <= 0.0:
        return False
    if acc > cfg.yield_go_mps2:
        v1 = v + acc
        d1 = a_in - 0.5 * (v + v1)
        return d1 > 0.0 and v1 * v1 <= 2.0 * cfg.yield_trust_frac * decel * d1
    if v * v <= 2.0 * cfg.yield_trust_frac * decel * a_in:
        return True
    return acc <= -cfg.yield_braking_mps2 and v * v <= 2.0 * decel * a_in


def _back_off(expert, obs, crossing, must_stop_at: float) -> float:
    """Never stop with the front inside another conflict zone: back off before it."""
    half_e, s_e, buf = 0.5 * expert.ego_cfg.length_m, obs.path_s_m, expert.cfg.stop_buffer_m
    spans = sorted({(z.e0, z.e1) for c in crossing for z in c.zones})
    moved = True
    while moved:
        moved = False
        front = s_e + must_stop_at + half_e
        for e0, e1 in spans:
            if e0 < front <= e1 + expert.ego_cfg.length_m and e0 - half_e - s_e - buf > -half_e:
                new = e0 - half_e - s_e - buf
                if new < must_stop_at - 1e-6:
                    must_stop_at, moved = new, True
    return must_stop_at


def _is_merge(expert, z: Zone) -> bool:
    """A long zone: the two paths share a lane from the merge point on."""
    return z.e1 - z.e0 > 2.0 * expert.cfg.merge_clear_m


def _stays_ahead(expert, v_e, v_pref, u_e, v_a, v_top, accel_a, u_a, half_sum, u_goal, delay) -> bool:
    """Simulate ego (going now) and agent along a shared lane, positions relative to
    the merge point; True if the agent stays ``min_gap_m`` behind until the ego's goal
    (:func:`_stays_ahead_sim`, compiled)."""
    return _stays_ahead_sim(float(v_e), float(v_pref), float(u_e), float(v_a), float(v_top), float(accel_a),
                            float(u_a), float(half_sum), float(u_goal), float(delay), expert.cfg.min_gap_m,
                            expert.ego_cfg.max_accel_mps2)


# -- conflict features ---------------------------------------------------------------
def conflict_features_reference(obs) -> np.ndarray:
    """:func:`sumo_bridge.conflict.conflict_features` in plain Python, through the expert's own movement choice
    (:func:`_agent_moves`) and zones (the reference the kernel is tested against)."""
    out = np.zeros((len(obs.agents), len(CONFLICT_FEATURES)))
    half_e, s_e, v_e = 0.5 * _MAP.ego_cfg.length_m, obs.path_s_m, obs.ego.speed
    for i, a in enumerate(obs.agents):
        p = obs.path.project(a.x, a.y)
        out[i, :6] = (_clip(p.s_m - s_e, -CLIP_M, CLIP_M), _clip(p.lateral_m, -LAT_CLIP_M, LAT_CLIP_M),
                      CLIP_M, CLIP_M, T_CLIP_S, T_CLIP_S)
        plan = obs.plans.get(a.id)
        if plan is None:
            continue
        live = [(max(z.a0 - pa.s_m, 0.0) / max(a.speed, MIN_SPEED_MPS), z.e0 - s_e, z.a0 - pa.s_m)
                for m, pa in _agent_moves(_MAP, a, plan) for z in _MAP._zones_of(obs.movement, m, zone_width(a))
                if not (s_e - half_e > z.e1 or pa.s_m - 0.5 * a.length > z.a1)]
        if live:
            _, d_e, d_a = min(live, key=lambda r: (r[0], r[1]))
            out[i, 2:] = (_clip(d_e, -CLIP_M, CLIP_M), _clip(d_a, -CLIP_M, CLIP_M),
                          _clip(d_e / max(v_e, MIN_SPEED_MPS), 0.0, T_CLIP_S),
                          _clip(d_a / max(a.speed, MIN_SPEED_MPS), 0.0, T_CLIP_S), 1.0)
    return out


# -- the merge simulation ----------------------------------------------------------
def stays_ahead_reference(v_e, v_pref, u_e, v_a, v_top, accel_a, u_a, half_sum, u_goal, delay, min_gap, ego_accel):
    """(answer, closeness): closeness is how near any comparison came to flipping, so
    cases that another CPU's rounding (fused multiply-add) could decide otherwise are
    told apart from real disagreements."""
    dt, t, close = 0.2, 0.0, math.inf
    while u_e < u_goal and t < 20.0:
        close = min(close, abs(u_goal - u_e), abs(u_a + half_sum), abs(u_e - u_a - half_sum - min_gap), abs(t - delay))
        if u_a > -half_sum and u_e - u_a - half_sum < min_gap:
            return False, close
        t += dt
        v_e = min(v_pref, v_e + ego_accel * dt)
        u_e += v_e * dt
        if t > delay:
            v_a = min(v_top, v_a + accel_a * dt)
            u_a += v_a * dt
    return True, close
