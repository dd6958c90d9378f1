"""Kinematic bicycle model of the ego (pure; no SUMO).

The reference point is the vehicle centre, with the centre of gravity midway between
the axles. Steering ``delta`` in [-1, 1] scales the maximum steering angle (positive
steers left); throttle ``tau`` in [-1, 1] scales the maximum acceleration (tau > 0) or the
maximum braking deceleration (tau < 0). Speed stays in [0, max_speed]: the ego never
reverses. Integration is semi-implicit Euler: the new speed moves the pose, so a
braking ego stops exactly instead of creeping backwards.
"""
from __future__ import annotations

import math
from typing import NamedTuple

from .config import EgoConfig


class EgoState(NamedTuple):
    """Pose and speed of the ego. Units: m, rad (CCW from east), m/s; ``slip`` is the
    side-slip angle of the velocity at the centre (rad) from the last steering input.
    (An immutable tuple: one is made every step.)"""

    x: float
    y: float
    yaw: float
    speed: float
    slip: float = 0.0

    @property
    def vx(self) -> float:
        """Longitudinal velocity in the ego frame (m/s)."""
        return self.speed * math.cos(self.slip)

    @property
    def vy(self) -> float:
        """Lateral velocity in the ego frame (m/s, left positive)."""
        return self.speed * math.sin(self.slip)


def clip_unit(u: float) -> float:
    """Clip to [-1, 1]; NaN becomes 0 (a policy's NaN must not poison the simulation)."""
    if u != u:  # NaN
        return 0.0
    return -1.0 if u < -1.0 else (1.0 if u > 1.0 else u)


def step(state: EgoState, steer: float, throttle: float, cfg: EgoConfig, dt: float) -> EgoState:
    """Advance the ego by ``dt`` seconds under normalised controls."""
    steer = clip_unit(steer)
    throttle = clip_unit(throttle)
    accel = throttle * (cfg.max_accel_mps2 if throttle >= 0.0 else cfg.max_brake_mps2)
    v = state.speed + accel * dt
    v = 0.0 if v < 0.0 else (cfg.max_speed_mps if v > cfg.max_speed_mps else v)
    delta = steer * cfg.max_steer_rad
    lr = 0.5 * cfg.wheelbase_m
    slip = math.atan(0.5 * math.tan(delta))
    heading = state.yaw + slip
    x = state.x + v * math.cos(heading) * dt
    y = state.y + v * math.sin(heading) * dt
    yaw = state.yaw + v / lr * math.sin(slip) * dt
    return EgoState(x, y, math.atan2(math.sin(yaw), math.cos(yaw)), v, slip)


def steer_for_curvature(curvature: float, cfg: EgoConfig) -> float:
    """Normalised steering that makes the model follow a circle of ``curvature`` (1/m).

    Inverse of the steady-state relation yaw_rate = v * 2 sin(slip) / L with
    tan(slip) = tan(delta) / 2 (used by path-tracking policies).
    """
    # yaw rate / v = sin(slip) / lr = curvature  ->  sin(slip) = curvature * lr
    s = max(-1.0, min(1.0, curvature * 0.5 * cfg.wheelbase_m))
    slip = math.asin(s)
    delta = math.atan(2.0 * math.tan(slip))
    return clip_unit(delta / cfg.max_steer_rad)
