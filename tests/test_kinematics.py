import math

import pytest

from sumo_bridge.config import EgoConfig
from sumo_bridge.errors import ConfigError
from sumo_bridge.kinematics import EgoState, clip_unit, steer_for_curvature, step

CFG = EgoConfig()


def test_straight_constant_speed():
    s = EgoState(0.0, 0.0, 0.0, 5.0)
    for _ in range(10):
        s = step(s, 0.0, 0.0, CFG, 0.1)
    assert s.x == pytest.approx(5.0)
    assert s.y == pytest.approx(0.0) and s.yaw == pytest.approx(0.0)
    assert s.speed == pytest.approx(5.0)


def test_throttle_accelerates_and_caps_at_max_speed():
    s = EgoState(0.0, 0.0, math.pi / 2, 0.0)
    s = step(s, 0.0, 1.0, CFG, 0.1)
    assert s.speed == pytest.approx(CFG.max_accel_mps2 * 0.1)
    assert s.y == pytest.approx(s.speed * 0.1) and abs(s.x) < 1e-12  # heading north
    for _ in range(200):
        s = step(s, 0.0, 1.0, CFG, 0.1)
    assert s.speed == pytest.approx(CFG.max_speed_mps)


def test_braking_stops_without_reversing():
    s = EgoState(0.0, 0.0, 0.0, 3.0)
    xs = []
    for _ in range(20):
        s = step(s, 0.0, -1.0, CFG, 0.1)
        xs.append(s.x)
    assert s.speed == 0.0
    # 3 m/s at 6 m/s^2: zero after 5 steps; the position never goes back
    assert all(b >= a for a, b in zip(xs, xs[1:]))
    assert xs[-1] == pytest.approx(xs[4])


def test_left_steering_turns_counter_clockwise_on_the_predicted_circle():
    kappa = 1 / 12.0  # a 12 m radius
    u = steer_for_curvature(kappa, CFG)
    assert 0 < u < 1
    s = EgoState(0.0, 0.0, 0.0, 4.0)
    for _ in range(5):
        s = step(s, u, 0.0, CFG, 0.01)
    # yaw rate = v * kappa
    assert s.yaw == pytest.approx(4.0 * kappa * 0.05, rel=1e-9)
    assert s.y > 0 and s.vy > 0  # moving left
    assert step(EgoState(0, 0, 0, 4.0), -u, 0.0, CFG, 0.1).yaw < 0


def test_inputs_clipped_and_nan_neutral():
    assert clip_unit(3.0) == 1.0 and clip_unit(-7) == -1.0 and clip_unit(float("nan")) == 0.0
    a = step(EgoState(0, 0, 0, 5.0), 5.0, 9.0, CFG, 0.1)
    b = step(EgoState(0, 0, 0, 5.0), 1.0, 1.0, CFG, 0.1)
    assert a == b
    c = step(EgoState(0, 0, 0, 5.0), float("nan"), float("nan"), CFG, 0.1)
    assert c.speed == 5.0 and c.yaw == 0.0


def test_config_rejects_bad_values_naming_the_field():
    with pytest.raises(ConfigError, match="max_accel_mps2"):
        EgoConfig(max_accel_mps2=-1)
    with pytest.raises(ConfigError, match="preferred_speed_mps"):
        EgoConfig(preferred_speed_mps=20.0)
