"""Per-agent conflict features: where each agent's possible paths meet the ego's (map, not intent).

The paper's agent features (``x_i``) say where an agent is and how it moves, in the ego
frame; whether its lane crosses the ego's path, and where, is left for the network to
infer from one training geometry. On a junction it never saw it cannot: the learned
drivers wait for agents that never cross them and drive into ones that do. These
features give each agent node that relation directly, from the junction's map only:

- ``path_s``: the agent's projection onto the ego's reference path, arc length ahead of
  the ego (m, negative behind; clipped to +-``CLIP_M``): ahead on the path or behind it.
- ``path_lat``: its signed distance from that path (m, left positive; clipped to
  +-``LAT_CLIP_M``): on the ego's lane or beside it.
- ``zone_ego``, ``zone_agent``: over every movement the agent *may* take from where it
  is (all movements from its approach lane(s) until its position inside the junction
  tells them apart, as the intent-blind expert allows for; its planned movement is
  never singled out), the conflict zone it will reach first (smallest ``t_agent``)
  among those neither has passed: the ego's and the agent's arc length to that zone's
  entry (m, negative once inside; clipped to +-``CLIP_M``; ``CLIP_M`` when none).
- ``t_ego``, ``t_agent``: those distances over the current speed (at least
  ``MIN_SPEED_MPS``), clipped to [0, ``T_CLIP_S``] (s; ``T_CLIP_S`` when none): who
  gets there first if nobody changes speed.
- ``has_zone``: 1 when such a zone exists, else 0.

Conflict zones are the expert's (:func:`sumo_bridge.expert.conflict_zones`: where the
two centrelines come closer than half the summed widths plus a margin). Pure numpy and
numba: no SUMO here. The per-step call is compiled (:func:`_conflict_kernel`) and
tested equal to the plain-Python computation in the tests' oracles.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .expert import ExpertConfig, ExpertPolicy, _moves_on, _TrialTable
from .features import CONFLICT_FEATURES
from .geometry import _scan

CLIP_M = 50.0
LAT_CLIP_M = 20.0
T_CLIP_S = 10.0
MIN_SPEED_MPS = 1.0

_MAP = ExpertPolicy(cfg=ExpertConfig(intent="any"))
"""The conflict geometry (candidate movements, zones) as the intent-blind expert has it."""


def _clip(v: float, lo: float, hi: float) -> float:
    return lo if v < lo else (hi if v > hi else v)


_clip_c = njit(cache=True)(_clip)


@njit(cache=True)
def _zone_row(out, d_e, d_a, v_e, v_a):
    """Fill ``out[2:7]`` for the chosen zone (ego and agent distances to its entry)."""
    out[2] = _clip_c(d_e, -CLIP_M, CLIP_M)
    out[3] = _clip_c(d_a, -CLIP_M, CLIP_M)
    out[4] = _clip_c(d_e / (v_e if v_e > MIN_SPEED_MPS else MIN_SPEED_MPS), 0.0, T_CLIP_S)
    out[5] = _clip_c(d_a / (v_a if v_a > MIN_SPEED_MPS else MIN_SPEED_MPS), 0.0, T_CLIP_S)
    out[6] = 1.0


@njit(cache=True)
def _conflict_kernel(agents, idx, ep, es, sizes, cand_of, cpts, csl, cinfo, zall, s_e, v_e, half_e, lane_match):
    """(N, 7) :data:`CONFLICT_FEATURES` over the trial table's arrays (see
    :class:`sumo_bridge.expert._TrialTable`); ``ep``, ``es``: the ego path's points and
    arc lengths; ``s_e``, ``v_e``, ``half_e``: the ego's progress, speed and half length."""
    n, m = agents.shape[0], ep.shape[0] - 1
    out = np.zeros((n, 7))
    s_c, lat_c, keep = np.empty(32), np.empty(32), np.empty(32, np.bool_)
    for i in range(n):
        s, lat, _ = _scan(ep, es, agents[i, 0], agents[i, 1], 0, m)
        out[i, 0], out[i, 1] = _clip_c(s - s_e, -CLIP_M, CLIP_M), _clip_c(lat, -LAT_CLIP_M, LAT_CLIP_M)
        out[i, 2], out[i, 3], out[i, 4], out[i, 5] = CLIP_M, CLIP_M, T_CLIP_S, T_CLIP_S
        k = idx[i]
        if k < 0:
            continue
        c0, nc = cand_of[k, 0], cand_of[k, 1]
        if nc > s_c.shape[0]:
            s_c, lat_c, keep = np.empty(nc), np.empty(nc), np.empty(nc, np.bool_)
        _moves_on(agents[i, 0], agents[i, 1], c0, nc, cpts, csl, cinfo, lane_match, s_c, lat_c, keep)
        v_a, half_a = agents[i, 3], 0.5 * sizes[k, 0]
        best_t, best_de, best_da = math.inf, 0.0, 0.0
        for j in range(nc):
            if not keep[j]:
                continue
            z0 = int(cinfo[c0 + j, 3])
            for z in range(z0, z0 + int(cinfo[c0 + j, 4])):
                e0, e1, a0, a1 = zall[z, 0], zall[z, 1], zall[z, 2], zall[z, 3]
                if s_e - half_e > e1 or s_c[j] - half_a > a1:
                    continue  # one of them is past this zone
                d_e, d_a = e0 - s_e, a0 - s_c[j]
                t = (d_a if d_a > 0.0 else 0.0) / (v_a if v_a > MIN_SPEED_MPS else MIN_SPEED_MPS)
                if t < best_t or (t == best_t and d_e < best_de):
                    best_t, best_de, best_da = t, d_e, d_a
        if best_t < math.inf:
            _zone_row(out[i], best_de, best_da, v_e, v_a)
    return out


def _table(obs) -> _TrialTable:
    table = _MAP._table
    if table is None or table.plans is not obs.plans or table.movement is not obs.movement:
        table = _MAP._table = _TrialTable(_MAP, obs.plans, obs.movement)
    return table


_HALF_EGO_M, _LANE_MATCH_M = 0.5 * _MAP.ego_cfg.length_m, _MAP.cfg.lane_match_m
_NONE = np.zeros((0, len(CONFLICT_FEATURES)))


def conflict_features(obs) -> np.ndarray:
    """(N, 7) :data:`CONFLICT_FEATURES` of the observation's agents (one compiled call)."""
    if not obs.agents:
        return _NONE
    table = _table(obs)
    path = obs.path
    return _conflict_kernel(obs.agent_array(), table.indices(obs.agents), path._pts, path._s, *table.arrays(),
                            obs.path_s_m, obs.ego.speed, _HALF_EGO_M, _LANE_MATCH_M)
