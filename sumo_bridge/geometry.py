"""Pure 2-D geometry: polylines with arc length, oriented boxes, SUMO angle conversion.

No SUMO import. Angles: ``yaw`` in radians, counter-clockwise from east (+x).
SUMO reports headings in degrees clockwise from north: ``yaw = radians(90 - angle)``.
"""
from __future__ import annotations

import math
from bisect import bisect_right
from dataclasses import dataclass, field
from typing import NamedTuple, Sequence

import numpy as np
from numba import njit


def sumo_angle_to_yaw(angle_deg: float) -> float:
    """SUMO heading (deg, clockwise from north) to yaw (rad, counter-clockwise from east)."""
    return math.radians(90.0 - angle_deg)


def yaw_to_sumo_angle(yaw: float) -> float:
    """Inverse of :func:`sumo_angle_to_yaw`, wrapped to [0, 360)."""
    return (90.0 - math.degrees(yaw)) % 360.0


def wrap_angle(a: float) -> float:
    """Wrap an angle in radians to (-pi, pi]."""
    return math.atan2(math.sin(a), math.cos(a))


class Projection(NamedTuple):
    """Closest point of a polyline to a query point.

    ``s_m``: arc length of the closest point; ``lateral_m``: signed offset (left of the
    polyline's direction positive); ``heading``: yaw of the segment; ``index``: segment.
    """

    s_m: float
    lateral_m: float
    heading: float
    index: int


@dataclass
class Polyline:
    """A path as a sequence of points with cumulative arc length.

    Shapes: ``points`` (K, 2) metres, ``s`` (K,) metres, K >= 2.
    """

    points: np.ndarray
    s: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        pts = np.asarray(self.points, dtype=float)
        # Drop repeated points: zero-length segments have no heading.
        keep = np.ones(len(pts), dtype=bool)
        keep[1:] = np.linalg.norm(np.diff(pts, axis=0), axis=1) > 1e-9
        pts = pts[keep]
        if pts.ndim != 2 or pts.shape[1] != 2 or len(pts) < 2:
            raise ValueError("a Polyline needs at least two distinct (x, y) points")
        self.points = pts
        seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
        self.s = np.concatenate([[0.0], np.cumsum(seg)])
        # Plain-Python copies: per-step projection of one point is faster without numpy.
        self._xy = [tuple(p) for p in pts.tolist()]
        self._sl = self.s.tolist()
        self._pts, self._s = np.ascontiguousarray(pts), np.ascontiguousarray(self.s)
        self._hd = [math.atan2(y1 - y0, x1 - x0) for (x0, y0), (x1, y1) in zip(self._xy, self._xy[1:])]
        self._hda = np.array(self._hd)
        self._n = len(self._sl) - 1

    @classmethod
    def concat(cls, shapes: Sequence[Sequence[tuple[float, float]]]) -> "Polyline":
        pts: list[tuple[float, float]] = []
        for shape in shapes:
            pts.extend(tuple(p[:2]) for p in shape)
        return cls(np.array(pts))

    @property
    def length(self) -> float:
        return float(self.s[-1])

    def point_at(self, s_m: float) -> tuple[float, float, float]:
        """(x, y, heading) at arc length ``s_m`` (clamped to the ends)."""
        sl = self._sl
        s_m = min(max(s_m, 0.0), sl[-1])
        i = bisect_right(sl, s_m) - 1
        i = min(max(i, 0), len(sl) - 2)
        (x0, y0), (x1, y1) = self._xy[i], self._xy[i + 1]
        seg = self._sl[i + 1] - self._sl[i]
        u = (s_m - self._sl[i]) / seg
        return x0 + u * (x1 - x0), y0 + u * (y1 - y0), math.atan2(y1 - y0, x1 - x0)

    def project(self, x: float, y: float, hint: int | None = None, window: int = 3) -> Projection:
        """Closest point on the polyline to (x, y).

        With ``hint`` (the previous segment index) only ``window`` segments either side are
        searched: O(1) per step for a point that moves along the path. The scan is
        compiled (:func:`_scan`; tested equal to the plain-Python scan in the tests'
        oracles): the expert projects every agent onto several paths at every step.
        """
        n = self._n
        if hint is None:
            s_m, lat, i = _scan(self._pts, self._s, x, y, 0, n)
        else:
            lo, hi = hint - window, hint + window + 1
            s_m, lat, i = _scan(self._pts, self._s, x, y, lo if lo > 0 else 0, hi if hi < n else n)
        return _new(Projection, (s_m, lat, self._hd[i], i))

    def project_all(self, xy: np.ndarray) -> list[Projection]:
        """:meth:`project` (no hint) of every row ``(x, y, ...)`` of ``xy`` (float64, C order),
        in one compiled call: the same scan, point by point, so the same results."""
        s, lat, idx = _scan_all(self._pts, self._s, xy)
        hd, new = self._hd, _new
        return [new(Projection, (si, li, hd[i], i)) for si, li, i in zip(s.tolist(), lat.tolist(), idx.tolist())]


    def min_distance_to(self, other: "Polyline", step_m: float = 0.5) -> float:
        """Smallest distance between two polylines (sampled along ``other``)."""
        n = max(2, int(other.length / step_m) + 1)
        best = math.inf
        for s_m in np.linspace(0.0, other.length, n):
            x, y, _ = other.point_at(float(s_m))
            p = self.project(x, y)
            px, py, _ = self.point_at(p.s_m)
            best = min(best, math.hypot(px - x, py - y))
        return best


def box_corners(cx: float, cy: float, yaw: float, length: float, width: float) -> np.ndarray:
    """Corners (4, 2) of an oriented rectangle centred at (cx, cy)."""
    c, s = math.cos(yaw), math.sin(yaw)
    hl, hw = length / 2.0, width / 2.0
    return np.array([[cx + c * dx - s * dy, cy + s * dx + c * dy]
                     for dx, dy in ((hl, hw), (-hl, hw), (-hl, -hw), (hl, -hw))])


def boxes_overlap(a: tuple[float, float, float, float, float],
                  b: tuple[float, float, float, float, float]) -> bool:
    """Separating-axis test of two oriented rectangles ``(cx, cy, yaw, length, width)``.

    Touching edges (zero-area contact) do not count as overlap. A bounding-circle test
    rejects far pairs first, so the common case costs a few float operations.
    """
    ax, ay, ayaw, al, aw = a
    bx, by, byaw, bl, bw = b
    dx, dy = bx - ax, by - ay
    reach = 0.5 * (math.hypot(al, aw) + math.hypot(bl, bw))
    if dx * dx + dy * dy >= reach * reach:
        return False
    ca, sa, cb, sb = math.cos(ayaw), math.sin(ayaw), math.cos(byaw), math.sin(byaw)
    for ux, uy in ((ca, sa), (-sa, ca), (cb, sb), (-sb, cb)):
        # half-extent of each box projected on axis u, and the centre distance on it
        ra = 0.5 * al * abs(ca * ux + sa * uy) + 0.5 * aw * abs(-sa * ux + ca * uy)
        rb = 0.5 * bl * abs(cb * ux + sb * uy) + 0.5 * bw * abs(-sb * ux + cb * uy)
        if abs(dx * ux + dy * uy) >= ra + rb:
            return False
    return True


_new = tuple.__new__


@njit(cache=True)
def _scan(pts, sl, x, y, lo, hi):
    """(arc length, signed lateral offset, segment) of the closest point of segments
    ``lo..hi-1``, compiled (the tests' oracles hold the loop in plain Python)."""
    best_d2, best_s, best_lat, best_i = math.inf, 0.0, 0.0, 0
    for i in range(lo, hi):
        x0, y0 = pts[i, 0], pts[i, 1]
        ex, ey = pts[i + 1, 0] - x0, pts[i + 1, 1] - y0
        seg2 = ex * ex + ey * ey
        u = ((x - x0) * ex + (y - y0) * ey) / seg2
        u = 0.0 if u < 0.0 else (1.0 if u > 1.0 else u)
        px, py = x0 + u * ex - x, y0 + u * ey - y
        d2 = px * px + py * py
        if d2 < best_d2:
            seg = math.sqrt(seg2)
            best_d2, best_s, best_lat, best_i = d2, sl[i] + u * seg, (ex * (y - y0) - ey * (x - x0)) / seg, i
    return best_s, best_lat, best_i


@njit(cache=True)
def _point_xy(pts, sl, s_m):
    """(x, y) at arc length ``s_m``: :meth:`Polyline.point_at`'s arithmetic, compiled."""
    n = sl.shape[0]
    s_m = min(max(s_m, 0.0), sl[n - 1])
    i = np.searchsorted(sl, s_m, side="right") - 1
    i = min(max(i, 0), n - 2)
    u = (s_m - sl[i]) / (sl[i + 1] - sl[i])
    return pts[i, 0] + u * (pts[i + 1, 0] - pts[i, 0]), pts[i, 1] + u * (pts[i + 1, 1] - pts[i, 1])


@njit(cache=True)
def _scan_all(pts, sl, xy):
    """:func:`_scan` over all segments for every row of ``xy``: (arc lengths, lateral
    offsets, segments)."""
    n, m = xy.shape[0], pts.shape[0] - 1
    s, lat, idx = np.empty(n), np.empty(n), np.empty(n, np.int64)
    for k in range(n):
        s[k], lat[k], idx[k] = _scan(pts, sl, xy[k, 0], xy[k, 1], 0, m)
    return s, lat, idx
