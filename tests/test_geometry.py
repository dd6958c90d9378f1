import math

import numpy as np
import pytest

from sumo_bridge.geometry import (Polyline, box_corners, boxes_overlap, sumo_angle_to_yaw,
                                  wrap_angle, yaw_to_sumo_angle)


def test_sumo_angle_conversion():
    assert sumo_angle_to_yaw(0.0) == pytest.approx(math.pi / 2)  # north
    assert sumo_angle_to_yaw(90.0) == pytest.approx(0.0)  # east
    assert sumo_angle_to_yaw(180.0) == pytest.approx(-math.pi / 2)
    for yaw in (-3.0, -1.0, 0.0, 0.5, 3.1):
        assert wrap_angle(sumo_angle_to_yaw(yaw_to_sumo_angle(yaw))) == pytest.approx(yaw)


def test_box_corners():
    c = box_corners(1.0, 2.0, math.pi / 2, 4.0, 2.0)
    assert np.allclose(sorted(map(tuple, c.round(9))), sorted([(0, 4), (2, 4), (0, 0), (2, 0)]))


@pytest.mark.parametrize("b,expected", [
    ((0.0, 0.0, 0.0, 4.0, 2.0), True),               # identical
    ((3.9, 0.0, 0.0, 4.0, 2.0), True),               # rear-end, 0.1 m overlap
    ((4.1, 0.0, 0.0, 4.0, 2.0), False),              # 0.1 m gap
    ((4.0, 0.0, 0.0, 4.0, 2.0), False),              # touching edge only
    ((0.0, 1.95, math.pi / 2, 4.0, 2.0), True),      # T-bone: crossing box reaches in
    ((0.0, 3.05, math.pi / 2, 4.0, 2.0), False),     # crossing box 0.05 m short
    ((0.0, 10.0, 0.0, 4.0, 2.0), False),             # far
])
def test_boxes_overlap_cases(b, expected):
    a = (0.0, 0.0, 0.0, 4.0, 2.0)
    assert boxes_overlap(a, b) is expected
    assert boxes_overlap(b, a) is expected


def test_rotated_corner_near_miss_is_not_overlap():
    # A box rotated 45 deg whose axis-aligned bounding box overlaps ours, but whose
    # corner stops short of our corner: the separating axis is its own diagonal axis.
    a = (0.0, 0.0, 0.0, 2.0, 2.0)
    d = math.sqrt(2)  # half-diagonal of the rotated square
    b_touch = (1.0 + d + 0.05, 1.0 + 0.0, math.pi / 4, 2.0, 2.0)
    assert not boxes_overlap(a, b_touch)
    b_in = (1.0 + d - 0.05, 0.5, math.pi / 4, 2.0, 2.0)
    assert boxes_overlap(a, b_in)
    # the same pair with a corner just across the line
    b_diag = (1.0 + d * math.cos(math.pi / 4) + 0.7, 1.0 + 0.7, math.pi / 4, 2.0, 2.0)
    assert boxes_overlap(a, b_diag) == _brute_overlap(a, b_diag)


def _brute_overlap(a, b, n=200):
    """Independent check: sample points of box b and test them inside box a (and back)."""
    def inside(p, box):
        cx, cy, yaw, l, w = box
        dx, dy = p[0] - cx, p[1] - cy
        lx = math.cos(yaw) * dx + math.sin(yaw) * dy
        ly = -math.sin(yaw) * dx + math.cos(yaw) * dy
        return abs(lx) < l / 2 and abs(ly) < w / 2

    def samples(box):
        cx, cy, yaw, l, w = box
        for u in np.linspace(-0.5, 0.5, n):
            for v in (-0.5, 0.5):
                for lx, ly in ((u * l, v * w), (v * l, u * w)):
                    yield (cx + math.cos(yaw) * lx - math.sin(yaw) * ly,
                           cy + math.sin(yaw) * lx + math.cos(yaw) * ly)
    return any(inside(p, a) for p in samples(b)) or any(inside(p, b) for p in samples(a))


def test_overlap_agrees_with_brute_force_on_random_pairs():
    rng = np.random.default_rng(0)
    for _ in range(300):
        a = (0.0, 0.0, rng.uniform(-3, 3), rng.uniform(1, 6), rng.uniform(0.5, 2.5))
        b = (rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-3, 3), rng.uniform(1, 6), rng.uniform(0.5, 2.5))
        if boxes_overlap(a, b) != _brute_overlap(a, b):
            # disagreements are allowed only for grazing contact below the sampling step
            shrink = (b[0], b[1], b[2], b[3] * 0.98, b[4] * 0.98)
            grow = (b[0], b[1], b[2], b[3] * 1.02, b[4] * 1.02)
            assert not boxes_overlap(a, shrink) and boxes_overlap(a, grow)


def test_polyline_point_and_projection():
    pl = Polyline(np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0]]))
    assert pl.length == pytest.approx(20.0)
    assert pl.point_at(15.0) == pytest.approx((10.0, 5.0, math.pi / 2))
    assert pl.point_at(-3.0)[:2] == pytest.approx((0.0, 0.0))
    p = pl.project(4.0, 1.5)
    assert p.s_m == pytest.approx(4.0) and p.lateral_m == pytest.approx(1.5)  # left is positive
    p = pl.project(11.0, 6.0)
    assert p.s_m == pytest.approx(16.0) and p.lateral_m == pytest.approx(-1.0)
    assert pl.project(11.0, 6.0, hint=1).s_m == pytest.approx(16.0)


def test_polyline_rejects_degenerate():
    with pytest.raises(ValueError):
        Polyline(np.array([[1.0, 1.0], [1.0, 1.0]]))
