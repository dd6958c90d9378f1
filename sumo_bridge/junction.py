"""The junction a scene is played on, read from any ``.net.xml`` with sumolib.

Nothing here assumes node, edge or lane ids: the junction is the (only, or the named)
unsignalled node with three or more incoming road edges; its approaches are the
incoming edges, ordered by the bearing of their arm; the commands are the connection
directions SUMO assigns (``s`` -> forward, ``l``/``L`` -> left, ``r``/``R`` -> right).
sumolib is a pure-Python XML reader, so this module runs without a simulation.
"""
from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

from .errors import NetworkError, SceneError
from .geometry import Polyline
from .vocabulary import COMMANDS

DIRECTION_TO_COMMAND = {"s": "forward", "l": "left", "L": "left", "r": "right", "R": "right"}
UNSIGNALLED_TYPES = ("priority", "priority_stop", "right_before_left", "left_before_right",
                     "allway_stop", "zipper", "unregulated")
"""SUMO node types without traffic lights, accepted as the junction of a net."""
AUTHOR_TYPES = ("priority", "right_before_left", "left_before_right", "allway_stop", "priority_stop")
"""The unsignalled types ``networks/author.py`` makes (zipper and unregulated have no
right-of-way rules worth testing against)."""
ROLES = ("behind", "right", "opposite", "left")
"""Arms relative to the ego: its own arm, then counter-clockwise right, opposite, left
(right-hand traffic, seen from the ego driving towards the junction)."""
_ROLE_ANGLE = {"right": 90.0, "opposite": 180.0, "left": 270.0}


@dataclass(frozen=True)
class Movement:
    """One way through the junction: an approach lane, internal lanes, an exit lane.

    ``path`` runs from the start of the approach lane to the end of the exit lane;
    ``entry_s_m`` / ``exit_s_m`` are its arc lengths where the junction begins / ends.
    """

    command: str
    from_edge: str
    to_edge: str
    lanes: tuple[str, ...]
    path: Polyline = field(compare=False, repr=False)
    entry_s_m: float
    exit_s_m: float

    @property
    def approach_lane(self) -> str:
        return self.lanes[0]

    def __hash__(self) -> int:
        # the dataclass hash of the compared fields, computed once: the expert looks its
        # conflict zones up by movement at every step
        h = self.__dict__.get("_hash")
        if h is None:
            h = hash((self.command, self.from_edge, self.to_edge, self.lanes, self.entry_s_m, self.exit_s_m))
            object.__setattr__(self, "_hash", h)
        return h


@dataclass(frozen=True)
class Approach:
    """An incoming road edge of the junction and the movements that start on it."""

    edge_id: str
    bearing_deg: float
    """Direction from the junction centre out along this arm (deg, CCW from east)."""
    lane_length_m: float
    num_lanes: int
    movements: dict = field(compare=False)
    """command -> :class:`Movement`."""

    @property
    def commands(self) -> tuple[str, ...]:
        return tuple(c for c in COMMANDS if c in self.movements)


@dataclass
class Junction:
    """An unsignalled junction of a SUMO network and everything scenes need from it."""

    net_file: Path
    junction_id: str
    junction_type: str
    center: tuple[float, float]
    shape: list[tuple[float, float]]
    approaches: list[Approach]
    lane_shapes: dict[str, list[tuple[float, float]]]
    lane_widths: dict[str, float]
    lane_movements: dict = field(default_factory=dict, repr=False)
    """(from edge, to edge) -> every :class:`Movement` between them, one per connection
    (lane pair): on a multi-lane road an agent may take any of them."""

    def alternatives(self, movement: Movement) -> tuple[Movement, ...]:
        """The other lane-level movements between ``movement``'s edges."""
        return tuple(m for m in self.lane_movements.get((movement.from_edge, movement.to_edge), ())
                     if m.lanes != movement.lanes)

    @classmethod
    def from_net(cls, net_file: str | Path, junction_id: str | None = None) -> "Junction":
        return _load(str(Path(net_file).resolve()), junction_id)

    def approach(self, edge_id: str) -> Approach:
        for a in self.approaches:
            if a.edge_id == edge_id:
                return a
        raise SceneError(f"edge {edge_id!r} is not an approach of junction {self.junction_id!r}")

    def ego_approach(self, bearing_deg: float = 270.0) -> Approach:
        """The approach whose arm points closest to ``bearing_deg`` (default: south)."""
        return min(self.approaches, key=lambda a: angle_gap(a.bearing_deg, bearing_deg))

    def roles(self, ego: Approach) -> dict[str, Approach]:
        """Map each role of :data:`ROLES` that this junction has to an approach.

        ``behind`` is the ego's own approach; the others go to the arm nearest their
        nominal angle (90/180/270 deg counter-clockwise from the ego's arm), each arm
        used once and only within 60 deg, so three-arm junctions miss one role.
        """
        out = {"behind": ego}
        pairs = []
        for a in self.approaches:
            if a is ego:
                continue
            rel = (a.bearing_deg - ego.bearing_deg) % 360.0
            for role, nominal in _ROLE_ANGLE.items():
                gap = angle_gap(rel, nominal)
                if gap <= 60.0:
                    pairs.append((gap, role, a.edge_id))
        used: set[str] = set()
        for gap, role, edge_id in sorted(pairs):
            if role not in out and edge_id not in used:
                out[role] = self.approach(edge_id)
                used.add(edge_id)
        return out


def angle_gap(a: float, b: float) -> float:
    """Angle between two bearings (deg, 0-180)."""
    d = (a - b) % 360.0
    return min(d, 360.0 - d)


def _check_is_net(path: str) -> None:
    p = Path(path)
    if not p.is_file():
        raise NetworkError(f"network file {path} does not exist; pass a SUMO .net.xml file")
    try:
        root_seen = False
        for _, elem in ET.iterparse(path, events=("start",)):
            if not root_seen:
                root_seen = True
                if elem.tag != "net":
                    raise NetworkError(f"{path} is not a SUMO network (root element <{elem.tag}>, "
                                       "expected <net>); pass a .net.xml built by netconvert")
            elem.clear()
        if not root_seen:
            raise NetworkError(f"{path} is empty; pass a SUMO .net.xml file")
    except ET.ParseError as exc:
        raise NetworkError(f"{path} is not well-formed XML ({exc}); pass a SUMO .net.xml file") from None


def candidate_junctions(net) -> list:
    """Unsignalled nodes with at least three incoming road (non-internal) edges."""
    out = []
    for node in net.getNodes():
        if node.getType() not in UNSIGNALLED_TYPES:
            continue
        incoming = [e for e in node.getIncoming() if e.getFunction() != "internal"]
        if len(incoming) >= 3:
            out.append(node)
    return out


def read_net(path: str):
    """sumolib net with internal lanes, or a :class:`NetworkError` naming the problem."""
    _check_is_net(path)
    try:
        import sumolib
    except ImportError as exc:  # pragma: no cover - install problem
        from .errors import SumoUnavailableError
        raise SumoUnavailableError("sumolib is not installed; run `pip install -e .`") from exc
    try:
        return sumolib.net.readNet(path, withInternal=True)
    except Exception as exc:  # sumolib raises bare exceptions on malformed nets
        raise NetworkError(f"{path} could not be read as a SUMO network ({exc})") from None


MIN_LANE_M = 1.0
"""An approach lane at most this long (m) is a malformed net, never a junction to play."""


@lru_cache(maxsize=16)
def _load(path: str, junction_id: str | None) -> Junction:
    net = read_net(path)
    candidates = candidate_junctions(net)
    if junction_id is not None:
        try:
            node = net.getNode(junction_id)
        except KeyError:
            known = ", ".join(sorted(n.getID() for n in candidates)) or "none"
            raise NetworkError(f"junction {junction_id!r} does not exist in {path}; candidates: {known}") from None
        if node not in candidates:
            known = ", ".join(sorted(n.getID() for n in candidates)) or "none"
            raise NetworkError(f"junction {junction_id!r} in {path} is not an unsignalled junction "
                               f"with three or more arms (type {node.getType()}); candidates: {known}")
    elif not candidates:
        raise NetworkError(f"{path} has no unsignalled junction with three or more arms "
                           "(signalled junctions are not supported)")
    elif len(candidates) > 1:
        ids = ", ".join(sorted(n.getID() for n in candidates))
        raise NetworkError(f"{path} has several candidate junctions ({ids}); choose one with --junction ID")
    else:
        node = candidates[0]

    cx, cy = node.getCoord()[:2]
    lane_shapes: dict[str, list[tuple[float, float]]] = {}
    lane_widths: dict[str, float] = {}
    lane_movements: dict[tuple[str, str], list[Movement]] = {}
    try:
        approaches = [_approach(net, edge, (cx, cy), lane_shapes, lane_widths, lane_movements)
                      for edge in node.getIncoming() if edge.getFunction() != "internal"]
    except ValueError as exc:  # a lane or path whose shape collapses to one point
        raise NetworkError(f"{path}: junction {node.getID()} has a lane whose shape collapses to one point ({exc}); "
                           "the net is malformed: rebuild it with netconvert") from None
    short = [a.edge_id for a in approaches if not a.lane_length_m > MIN_LANE_M]
    if short:
        raise NetworkError(f"{path}: approach {short[0]} of junction {node.getID()} has a lane of length "
                           f"{next(a.lane_length_m for a in approaches if a.edge_id == short[0])} m (at most "
                           f"{MIN_LANE_M} m); the net is malformed: rebuild it with netconvert")
    approaches.sort(key=lambda a: a.bearing_deg)
    for edge in node.getOutgoing():
        for lane in edge.getLanes():
            lane_shapes.setdefault(lane.getID(), [tuple(p[:2]) for p in lane.getShape()])
            lane_widths.setdefault(lane.getID(), lane.getWidth())
    shape = [tuple(p[:2]) for p in node.getShape()]
    return Junction(Path(path), node.getID(), node.getType(), (cx, cy), shape, approaches,
                    lane_shapes, lane_widths, {k: tuple(v) for k, v in lane_movements.items()})


def _approach(net, edge, center, lane_shapes, lane_widths, lane_movements) -> Approach:
    """An incoming edge: its movements per command (right turns from the rightmost lane,
    the rest from the leftmost lane that allows them) and, on multi-lane edges, every
    lane-level movement into ``lane_movements``."""
    cx, cy = center
    movements = {}
    lanes = edge.getLanes()
    for lane in lanes:
        lane_shapes[lane.getID()] = [tuple(p[:2]) for p in lane.getShape()]
        lane_widths[lane.getID()] = lane.getWidth()
    for lane in lanes:
        for conn in lane.getOutgoing():
            command = DIRECTION_TO_COMMAND.get(conn.getDirection())
            if command is not None and len(lanes) > 1:
                m = _movement(net, command, lane, conn, lane_shapes, lane_widths)
                lane_movements.setdefault((m.from_edge, m.to_edge), []).append(m)
    for command in COMMANDS:
        best = None
        for lane in lanes:
            for conn in lane.getOutgoing():
                if DIRECTION_TO_COMMAND.get(conn.getDirection()) != command:
                    continue
                # lane index 0 is the rightmost
                key = lane.getIndex() if command == "right" else -lane.getIndex()
                if best is None or key < best[0]:
                    best = (key, lane, conn)
        if best is not None:
            movements[command] = _movement(net, command, best[1], best[2], lane_shapes, lane_widths)
    # bearing of the arm: from the centre towards a point ~20 m up the approach
    far = Polyline.concat([lanes[0].getShape()])
    px, py, _ = far.point_at(max(0.0, far.length - 20.0))
    bearing = math.degrees(math.atan2(py - cy, px - cx)) % 360.0
    return Approach(edge.getID(), bearing, lanes[0].getLength(), len(lanes), movements)


def _movement(net, command, lane, conn, lane_shapes, lane_widths) -> Movement:
    chain = [lane]
    via = conn.getViaLaneID()
    to_lane = conn.getToLane()
    while via:
        internal = net.getLane(via)
        chain.append(internal)
        nxt = internal.getOutgoing()
        via = nxt[0].getViaLaneID() if nxt else ""
        if nxt:
            to_lane = nxt[0].getToLane()
    chain.append(to_lane)
    shapes = []
    for ln in chain:
        lane_shapes.setdefault(ln.getID(), [tuple(p[:2]) for p in ln.getShape()])
        lane_widths.setdefault(ln.getID(), ln.getWidth())
        shapes.append(lane_shapes[ln.getID()])
    path = Polyline.concat(shapes)
    entry = Polyline.concat([shapes[0]]).length
    exit_ = path.length - Polyline.concat([shapes[-1]]).length
    return Movement(command, lane.getEdge().getID(), to_lane.getEdge().getID(),
                    tuple(ln.getID() for ln in chain), path, entry, exit_)
