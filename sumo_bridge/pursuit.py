"""Path tracking shared by the rule-based drivers: pure pursuit and a speed controller.

Pure functions of an observation; the blind driver and the expert both steer with
:func:`pursuit_steer`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from .config import EgoConfig
from .kinematics import clip_unit, steer_for_curvature


@dataclass(frozen=True)
class PursuitConfig:
    """Pure-pursuit path tracking and proportional speed control."""

    lookahead_min_m: float = 4.0
    """Shortest look-ahead distance (m)."""
    lookahead_time_s: float = 0.6
    """Look-ahead grows with speed: ``max(lookahead_min_m, lookahead_time_s * v)``."""
    speed_gain_per_mps: float = 0.6
    """Throttle per m/s of speed error."""


def pursuit_steer(obs, ego_cfg: EgoConfig, cfg: PursuitConfig) -> float:
    """Pure pursuit on ``obs.path`` from the ego centre; returns normalised steering."""
    e = obs.ego
    look = max(cfg.lookahead_min_m, cfg.lookahead_time_s * e.speed)
    tx, ty, _ = obs.path.point_at(obs.path_s_m + look)
    dx, dy = tx - e.x, ty - e.y
    c, s = math.cos(e.yaw), math.sin(e.yaw)
    lx, ly = c * dx + s * dy, -s * dx + c * dy
    d2 = lx * lx + ly * ly
    if d2 < 1e-6:
        return 0.0
    return steer_for_curvature(2.0 * ly / d2, ego_cfg)


def speed_throttle(speed: float, target: float, cfg: PursuitConfig) -> float:
    """Proportional throttle towards ``target`` (m/s), clipped to [-1, 1]."""
    return clip_unit(cfg.speed_gain_per_mps * (target - speed))
