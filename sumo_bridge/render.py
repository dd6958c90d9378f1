"""Top-down pictures of a trial: the net's lanes, the ego's path, the ego and the agents.

:func:`net_polygons` gives every lane and junction of a net as polygons (also used by
the benchmark's plots); :class:`TopDown` draws one frame of a trial as an RGB array
(matplotlib, off-screen), for the Gymnasium environment's ``rgb_array`` rendering and
for the animated replays of ``python -m evaluation.watch``. The static part (lanes,
path, goal) is drawn once per trial; a frame redraws only the vehicles and the text.
"""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np

from .geometry import box_corners

VCLASS_COLOURS = {"passenger": "#4c72b0", "truck": "#8172b2", "bus": "#8172b2", "bicycle": "#55a868",
                  "motorcycle": "#ccb974", "pedestrian": "#c44e52"}
EGO_COLOUR = "#dd4b39"


def _lane_polygon(shape, width: float) -> np.ndarray:
    p = np.asarray(shape, dtype=float)
    d = np.gradient(p, axis=0)
    n = np.column_stack([-d[:, 1], d[:, 0]])
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-9)
    return np.vstack([p + n * width / 2, (p - n * width / 2)[::-1]])


@lru_cache(maxsize=16)
def net_polygons(net_file: str) -> tuple[tuple[np.ndarray, ...], tuple[np.ndarray, ...]]:
    """(lane polygons, junction polygons) of every lane (internal ones included) and node."""
    from .junction import read_net
    net = read_net(str(net_file))
    lanes = tuple(_lane_polygon([p[:2] for p in lane.getShape()], lane.getWidth())
                  for edge in net.getEdges(withInternal=True) for lane in edge.getLanes())
    nodes = tuple(s for s in (np.asarray([p[:2] for p in node.getShape()]) for node in net.getNodes())
                  if len(s) >= 3)
    return lanes, nodes


def draw_net(ax, net_file: str | Path) -> None:
    """Every lane and junction shape of the net, light grey, on a matplotlib axis."""
    lanes, nodes = net_polygons(str(Path(net_file).resolve()))
    for poly in lanes:
        ax.fill(poly[:, 0], poly[:, 1], color="0.85", lw=0)
    for shape in nodes:
        ax.fill(shape[:, 0], shape[:, 1], color="0.8", lw=0)


class TopDown:
    """Frames of one trial, ``size_px`` square, ``half_width_m`` around ``center``."""

    def __init__(self, size_px: int = 400, half_width_m: float = 45.0) -> None:
        import matplotlib
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
        matplotlib.rcParams.setdefault("font.size", 8)
        self.size_px, self.half_width_m = int(size_px), float(half_width_m)
        self.fig = Figure(figsize=(self.size_px / 100, self.size_px / 100), dpi=100)
        self.canvas = FigureCanvasAgg(self.fig)
        self.ax = self.fig.add_axes((0, 0, 1, 1))
        self._key = None
        self._dynamic: list = []

    def _background(self, net_file: str, center, path_xy, goal_xy) -> None:
        ax, (cx, cy), r = self.ax, center, self.half_width_m
        ax.clear()
        ax.set_facecolor("white")
        draw_net(ax, net_file)
        ax.plot(path_xy[:, 0], path_xy[:, 1], ls="--", lw=1.0, color=EGO_COLOUR, alpha=0.6)
        ax.plot(*goal_xy, marker="*", ms=10, color=EGO_COLOUR)
        ax.set_xlim(cx - r, cx + r)
        ax.set_ylim(cy - r, cy + r)
        ax.set_aspect("equal")
        ax.axis("off")
        self._dynamic = []

    def frame(self, net_file: str, center, path_xy: np.ndarray, goal_xy, ego, agents,
              text: str = "") -> np.ndarray:
        """(size_px, size_px, 3) uint8: ``ego`` (x, y, yaw, length, width) and ``agents``
        (objects with x, y, yaw, length, width, vclass) over the net and the ego's path."""
        key = (net_file, tuple(center), len(path_xy), tuple(goal_xy))
        if key != self._key:
            self._background(net_file, center, np.asarray(path_xy), goal_xy)
            self._key = key
        for artist in self._dynamic:
            artist.remove()
        ax, self._dynamic = self.ax, []
        for a in agents:
            c = box_corners(a.x, a.y, a.yaw, a.length, a.width)
            self._dynamic += ax.fill(c[:, 0], c[:, 1], color=VCLASS_COLOURS.get(a.vclass, "0.4"), lw=0.5,
                                     ec="black", zorder=4)
        c = box_corners(*ego)
        self._dynamic += ax.fill(c[:, 0], c[:, 1], color=EGO_COLOUR, lw=0.8, ec="black", zorder=5)
        if text:
            self._dynamic.append(ax.text(0.02, 0.98, text, transform=ax.transAxes, va="top", ha="left",
                                         fontsize=8, family="monospace", zorder=6,
                                         bbox={"fc": "white", "ec": "0.6", "alpha": 0.85}))
        self.canvas.draw()
        return np.asarray(self.canvas.buffer_rgba())[..., :3].copy()

    def trial_frame(self, loop, center, label: str = "") -> np.ndarray:
        """The frame of a :class:`~sumo_bridge.episode.TrialLoop` now: the ego, its agents,
        its path and goal, and a caption (``label``, scene, time, speed, the outcome)."""
        spec, e = loop.spec, loop.ego
        text = f"{label} {spec.scene}".strip() + f"\nt={loop.k * loop.dt:4.1f} s  v={e.speed:4.1f} m/s"
        if loop.outcome:
            kind = loop.res.collision_kind
            text += f"\n{loop.outcome}" + (f" ({kind})" if kind else "")
        return self.frame(spec.net_file, center, spec.movement.path.points, spec.goal_xy,
                          (e.x, e.y, e.yaw, loop.ego_cfg.length_m, loop.ego_cfg.width_m), loop.agents, text)
