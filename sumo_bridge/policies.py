"""The rule-based drivers of the bridge: the blind driver and the expert.

Every policy has ``act(observation, command) -> (steer, throttle)`` with both values in
[-1, 1]. :class:`BlindPolicy` follows the command's reference path at the preferred
speed and ignores every agent: the reference row that shows the scenes hold conflicts.
The registry of every method (these and the learned models) is
:mod:`evaluation.methods`, above the bridge.
"""
from __future__ import annotations

from .config import EgoConfig
from .expert import ExpertConfig, ExpertPolicy
from .pursuit import PursuitConfig, pursuit_steer, speed_throttle


class BlindPolicy:
    """Follows the reference path at the preferred speed; ignores the agents."""

    name = "blind"

    def __init__(self, ego_cfg: EgoConfig = EgoConfig(), cfg: PursuitConfig = PursuitConfig()) -> None:
        self.ego_cfg, self.cfg = ego_cfg, cfg

    def act(self, obs, command: str) -> tuple[float, float]:
        return (pursuit_steer(obs, self.ego_cfg, self.cfg),
                speed_throttle(obs.ego.speed, obs.preferred_speed_mps, self.cfg))


__all__ = ["BlindPolicy", "ExpertConfig", "ExpertPolicy", "PursuitConfig"]
