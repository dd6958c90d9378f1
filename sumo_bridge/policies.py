"""Rule-based policies and the policy registry.

Every policy has ``act(observation, command) -> (steer, throttle)`` with both values in
[-1, 1]. :class:`BlindPolicy` follows the command's reference path at the preferred
speed and ignores every agent: the reference row that shows the scenes hold conflicts.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

from .config import EgoConfig
from .errors import ConfigError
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
    return clip_unit(cfg.speed_gain_per_mps * (target - speed))


class BlindPolicy:
    """Follows the reference path at the preferred speed; ignores the agents."""

    name = "blind"

    def __init__(self, ego_cfg: EgoConfig = EgoConfig(), cfg: PursuitConfig = PursuitConfig()) -> None:
        self.ego_cfg, self.cfg = ego_cfg, cfg

    def act(self, obs, command: str) -> tuple[float, float]:
        return (pursuit_steer(obs, self.ego_cfg, self.cfg),
                speed_throttle(obs.ego.speed, obs.preferred_speed_mps, self.cfg))


def _expert(**kwargs):
    from .expert import ExpertPolicy
    return ExpertPolicy(**kwargs)


def _learned(kind: str) -> Callable[..., object]:
    def factory(checkpoint=None, **kwargs):
        # the learned models live in gcil (torch); imported only when asked for
        from gcil.policy import LearnedPolicy
        from gcil.shipped import shipped_checkpoint
        return LearnedPolicy.from_checkpoint(checkpoint or shipped_checkpoint(kind), kind=kind, **kwargs)
    return factory


POLICIES: dict[str, Callable[..., object]] = {"blind": BlindPolicy, "expert": _expert,
                                              "gcil": _learned("gcil"), "nn-cil": _learned("nn-cil"),
                                              "set-cil": _learned("set-cil")}
"""Rule-based policies, and the shipped learned models (``gcil.shipped``) by kind."""


def make_policy(name: str, **kwargs):
    """Build a registered policy by name; an unknown name lists the known ones."""
    try:
        factory = POLICIES[name]
    except KeyError:
        raise ConfigError(f"unknown policy {name!r}; known: {', '.join(sorted(POLICIES))}") from None
    return factory(**kwargs)
