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

import numpy as np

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
DEFAULT_EGO_BEARING_DEG = 270.0
"""The ego comes from the arm nearest south unless an approach is named."""
NODE_CLEARANCE_M = 1.0
"""A vehicle never starts closer than this before a node its arm crosses (m); its start
speed leaves half of it to spare."""
REAR_CLEARANCE_M = 2.5
"""A vehicle starting just past a node keeps its rear this far clear of it (m; SUMO's
``minGap``): closer, SUMO may leave the ego pending behind the node's traffic for good."""
START_REACTION_S = 1.0
"""The reaction time SUMO's insertion check adds to a stop (its default ``tau``, s)."""
START_BRAKE_MPS2 = 4.0
"""Braking a start speed allows for (m/s^2): below the 4.5 of SUMO's passenger car, whose
insertion checks use it."""
_ROLE_ANGLE = {"right": 90.0, "opposite": 180.0, "left": 270.0}


@dataclass(frozen=True)
class Movement:
    """One way through the junction: a chain of lanes from the start of its arm through
    the junction to the end of its exit.

    ``lanes`` holds every lane in driving order: the arm's lanes upstream of the junction
    (with the internal lanes of the nodes between them), the approach lane (the one that
    ends at the junction, ``lanes[entry_index]``), the junction's internal lanes, the exit
    lane and the exit's chain downstream. ``path`` runs along all of them;
    ``entry_s_m`` / ``exit_s_m`` are its arc lengths where the junction begins / ends.
    ``edges`` is the route (every normal edge of the chain) and ``spans`` the arc-length
    interval of each lane (``(lane id, start, end, normal)``). Where the arm and the exit
    are one edge each, ``lanes`` is (approach lane, internal lanes, exit lane).
    """

    command: str
    from_edge: str
    """The approach edge: the edge that ends at the junction."""
    to_edge: str
    """The exit edge: the edge that starts at the junction."""
    lanes: tuple[str, ...]
    path: Polyline = field(compare=False, repr=False)
    entry_s_m: float
    exit_s_m: float
    edges: tuple[str, ...] = ()
    entry_index: int = 0
    spans: tuple = field(default=(), compare=False, repr=False)
    arm_end: str = field(default="", compare=False, repr=False)
    """What ends the arm short of :data:`ARM_CHAIN_M` upstream (:data:`CHAIN_ENDS`), or ""."""
    exit_end: str = field(default="", compare=False, repr=False)
    """What ends the exit short of :data:`EXIT_CHAIN_M` downstream, or ""."""

    @property
    def approach_lane(self) -> str:
        """The lane that ends at the junction."""
        return self.lanes[self.entry_index]

    @property
    def link_key(self) -> tuple[str, str]:
        """(approach lane, exit lane): the connection through the junction this movement takes."""
        exit_lane = next((ln for ln, _, _, normal in self.spans[self.entry_index + 1:] if normal), self.lanes[-1])
        return self.approach_lane, exit_lane

    @property
    def first_lane(self) -> str:
        """The lane the chain starts on (the approach lane where the arm is one edge)."""
        return self.lanes[0]

    @property
    def upstream_nodes(self) -> list[tuple[float, float]]:
        """``(start, end)`` arc lengths of the nodes the arm crosses before the junction
        (empty where the arm is one edge)."""
        return [(a, b) for _, a, b, normal in self.spans if not normal and b <= self.entry_s_m + 1e-9]

    def depart_s(self, s_m: float, min_s_m: float = 0.0, length_m: float = 0.0) -> float:
        """Where a vehicle ``length_m`` long whose front is drawn at ``s_m`` starts: moved
        back, if its front falls inside a node upstream of the junction or within
        :data:`NODE_CLEARANCE_M` before it, or its rear within :data:`REAR_CLEARANCE_M` after
        such a node, to that far
        before the node (SUMO inserts vehicles on normal lanes only, not where they could not
        stop for a node, and a vehicle reaching back into a node meets its traffic); if that
        would put it before ``min_s_m`` (its rear before the arm begins), just past the node
        instead. Unchanged where the arm is one edge."""
        nodes = self.upstream_nodes
        if not nodes:
            return s_m

        gap = REAR_CLEARANCE_M if length_m > 0.0 else 0.0

        def clash(front):  # the vehicle, and its minimum gap behind, overlap a node (or stand too close)
            return next(((a, b) for a, b in reversed(nodes) if a - NODE_CLEARANCE_M < front and front - length_m - gap < b),
                        None)

        back, hit = s_m, clash(s_m)
        while hit is not None and back >= min_s_m:  # back over nodes with tiny edges between
            back = hit[0] - NODE_CLEARANCE_M
            hit = clash(back)
        if back >= min_s_m:
            return back
        ahead, hit = s_m, clash(s_m)
        while hit is not None:  # no room behind: just past the node instead, the rear clear of it
            ahead = hit[1] + length_m + gap + 0.01
            hit = clash(ahead)
        return ahead

    def locate(self, s_m: float) -> tuple[str, int, float]:
        """``(edge id, lane index, position on the lane)`` of arc length ``s_m`` of the arm
        (on a normal lane; see :meth:`depart_s`)."""
        best = None
        for lane, a, b, normal in self.spans:
            if normal and a - 1e-9 <= s_m <= b + 1e-9:
                best = (lane, a)
                if s_m < b:
                    break
        if best is None:
            raise SceneError(f"arc length {s_m:.2f} m of movement {self.from_edge} -> {self.to_edge} is not on a "
                             "normal lane")
        lane, a = best
        edge, index = lane.rsplit("_", 1)
        return edge, int(index), s_m - a

    def route_from(self, edge: str) -> tuple[str, ...]:
        """The route's edges from ``edge`` on."""
        return self.edges[self.edges.index(edge):]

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
    length_m: float = 0.0
    """Length of the arm up to the stop line, edges upstream included (m)."""
    priority: int = 0
    """The approach edge's ``priority`` in the net (netconvert ranks roads by it)."""

    @property
    def commands(self) -> tuple[str, ...]:
        return tuple(c for c in COMMANDS if c in self.movements)


@dataclass(frozen=True)
class Crossing:
    """A pedestrian crossing over one arm of the junction and the two ways across it."""

    crossing_id: str
    """SUMO's crossing edge (``:<junction>_c<k>``)."""
    crossed: tuple[str, ...]
    """The road edges it crosses (the arm's incoming and outgoing edges)."""
    width_m: float
    walks: tuple = ()
    """The two :class:`Movement` s across it, one per direction: from the sidewalk nearest one
    end (``from_edge``, :data:`PED_START_M` from the node; usually the crossed arm's own,
    so pedestrians cross the street beside the junction) over the crossing to the sidewalk
    nearest the other end (``to_edge``); ``edges`` is the walking route (sidewalk, walking
    area, crossing, walking area, sidewalk); the path
    runs along the sidewalk to its end at the node, straight to the crossing, over it, and
    on to the other sidewalk (``entry_s_m`` / ``exit_s_m``: where the crossing begins and
    ends; SUMO's walkers keep to a stripe of the sidewalk and cut across the walking areas
    near it: the expert allows for the sidewalk's width, ``PED_CORRIDOR_M``). ``spans``
    hold each end's ``(edge, lane position)``."""


PED_START_M = 8.0
"""A pedestrian starts on its sidewalk this far from the junction's node (m; about 6 s away)."""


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
    lane_allowed: dict = field(default_factory=dict, repr=False)
    """lane id -> the vehicle classes that may use it (SUMO's ``allow`` / ``disallow``)."""
    lane_speeds: dict = field(default_factory=dict, repr=False)
    """lane id -> its speed limit (m/s)."""
    crossings: tuple = ()
    """The :class:`Crossing` s over its arms (pedestrians); empty where the net has none."""
    link_response: dict = field(default_factory=dict, repr=False)
    """(approach lane, exit lane) of each connection through the junction -> (its link
    index, SUMO's ``response`` bits: the links it must yield to; the net's ``<request>``)."""

    def gives_way(self, movement: Movement, other: Movement) -> bool:
        """Whether ``movement`` must yield to ``other`` here by the junction's right of way
        (SUMO's junction logic: the major road over the minor, the right over the left at a
        right_before_left junction, straight-on over an opposite left turn). False at an
        all-way stop, where whoever stopped first goes, and where the net holds no logic."""
        if self.junction_type == "allway_stop":
            return False
        mine, theirs = self.link_response.get(movement.link_key), self.link_response.get(other.link_key)
        if mine is None or theirs is None:
            return False
        response, index = mine[1], theirs[0]
        return 0 <= index < len(response) and response[-(index + 1)] == "1"

    def road_of(self, approach: Approach) -> str:
        """``major``, ``minor`` or ``equal``: the road ``approach`` is on, for a driver coming
        from it (``equal`` where no road has the way: right_before_left, left_before_right,
        all-way stop, or every approach ranked alike)."""
        if self.junction_type in ("right_before_left", "left_before_right", "allway_stop"):
            return "equal"
        ranks = [a.priority for a in self.approaches]
        if min(ranks) == max(ranks):
            return "equal"
        return "major" if approach.priority == max(ranks) else "minor"

    def has_priority(self, movement: Movement, other: Movement) -> bool:
        """``other`` must yield to ``movement`` and not the other way round."""
        return self.gives_way(other, movement) and not self.gives_way(movement, other)

    def allows(self, movement: Movement, vclass: str) -> bool:
        """Whether a vehicle of ``vclass`` may use every lane of ``movement``."""
        allowed = self.lane_allowed
        return all(vclass in allowed[ln] for ln in movement.lanes if ln in allowed)

    def start_speed_cap(self, movement: Movement, s_m: float, brake_mps2: float = START_BRAKE_MPS2,
                        upstream_nodes: bool = True) -> float:
        """The highest speed a vehicle may start with at arc length ``s_m`` of ``movement``
        (m/s): its lane's speed limit, and low enough to brake at ``brake_mps2`` to every
        slower lane ahead and to a stop before every node it crosses (upstream nodes of
        a chained arm and the junction itself), as SUMO demands of an inserted vehicle.
        ``upstream_nodes=False`` leaves out the nodes a chained arm crosses before the
        junction: the ego's own start speed (it is driven by its kinematic model, which no
        such node holds up; only SUMO's insertion check asks for them)."""
        cap = math.inf
        for lane, a, b, normal in movement.spans:
            if b <= s_m:
                continue
            if a > movement.exit_s_m:
                break
            d = max(a - s_m, 0.0)
            if normal:  # brake to a slower lane ahead
                v = self.lane_speeds.get(lane, math.inf)
                cap = min(cap, math.sqrt(v * v + 2.0 * brake_mps2 * d) if math.isfinite(v) else math.inf)
            elif upstream_nodes or b > movement.entry_s_m + 1e-9:
                # stop before a node, reaction time included: v * tau + v^2 / 2b <= d
                d = max(d - 0.5 * NODE_CLEARANCE_M, 0.0)
                tau = START_REACTION_S
                cap = min(cap, brake_mps2 * (math.sqrt(tau * tau + 2.0 * d / brake_mps2) - tau))
        return cap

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
        raise SceneError(f"edge {edge_id!r} is not an approach of junction {self.junction_id!r}; its approaches: "
                         f"{', '.join(a.edge_id for a in self.approaches)}")

    def ego_approach(self, which: str | float | None = None) -> Approach:
        """The ego's approach: the one whose edge id is ``which`` (a string), or whose arm
        points closest to bearing ``which`` (degrees), by default (None) south (270)."""
        if isinstance(which, str):
            return self.approach(which)
        bearing = DEFAULT_EGO_BEARING_DEG if which is None else float(which)
        return min(self.approaches, key=lambda a: angle_gap(a.bearing_deg, bearing))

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


VCLASS = "passenger"
"""The class whose lanes make a junction's arms and movements: the ego is a passenger car.
Agents of other classes are placed only where every lane of their movement allows them."""
SIGNALLED_TYPES = ("traffic_light", "traffic_light_unregulated", "traffic_light_right_on_red", "rail_signal")
ARM_CHAIN_M = 150.0
"""An arm is followed upstream from the junction through other nodes (geometry nodes and
unsignalled junctions, along the straight-on connection a passenger car may use) until it
is at least this long (m), ending earlier at a signalled junction, a dead end, a node
where the road does not go straight on, or the network's edge: enough for every scene's
start range."""
SHORT_ARM_M = 25.0
"""An arm still shorter than this (m) where its road begins at a node it is fed from only
by turns (the stem of a T, a street that starts at a crossing road) is followed on through
that node along the right turn into it (the left turn where there is none): the one
exception to going straight on, so that a street shorter than a car's start range can
still be played. A road shorter than :data:`TURN_FEEDER_M` (no room for a car) or one that
also leads into the junction by another arm (the two arms would share lanes) does not
count as a feeder: where the right turn comes from one, the left turn is taken; a signal,
a dead end, a U-turn or no feeder at all still ends the arm."""
TURN_FEEDER_M = 10.0
EXIT_CHAIN_M = 60.0
"""An exit is followed downstream the same way until it is at least this long (m): the
goal (``TrialConfig.goal_past_junction_m`` past the junction) and the off-route rule
follow it."""
GOAL_END_MARGIN_M = 1.0
"""Where an exit ends before ``TrialConfig.goal_past_junction_m``, the goal lies this far
before its end (m)."""
MIN_GOAL_PAST_M = 4.5 / 2 + 2.5
"""The ego's goal must lie at least this far past the junction (m): half the ego's length
(4.5 m, ``scenes.EGO_TYPE``) and the default ``TrialConfig.goal_tolerance_m`` (2.5 m), so
the whole ego is off the junction when it reaches its goal. An exit still too short for
that where its road does not go straight on (a T just past the junction) follows the
right turn out of that node (the left where there is none), as a short arm does; one that
ends sooner at a dead end (a city net's edge, often) or a signal cannot be played by the
ego (``author.py check`` says so). Before this rule such a goal lay on the junction
itself and the trial asked the ego to stop there."""


def road_edges(edges) -> list:
    """The non-internal edges of ``edges`` with a lane a passenger car may use."""
    return [e for e in edges if e.getFunction() != "internal" and any(ln.allows(VCLASS) for ln in e.getLanes())]


def candidate_junctions(net) -> list:
    """Unsignalled nodes with at least three incoming road edges (edges with a lane a
    passenger car may use: footpaths, cycle tracks and bus-only roads are not arms)."""
    out = []
    for node in net.getNodes():
        if node.getType() not in UNSIGNALLED_TYPES:
            continue
        if len(road_edges(node.getIncoming())) >= 3:
            out.append(node)
    return out


def read_net(path: str):
    """sumolib net with internal lanes, or a :class:`NetworkError` naming the problem.
    Read once per file version (path, size, modification time) and kept."""
    _check_is_net(path)
    st = Path(path).stat()
    return _read_net(str(Path(path).resolve()), st.st_size, st.st_mtime_ns)


@lru_cache(maxsize=2)
def _read_net(path: str, size: int, mtime_ns: int):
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
"""An arm at most this long (m) is a malformed net, never a junction to play."""


def junction_ids(net_file: str | Path) -> list[str]:
    """Ids of every candidate junction of a net, sorted."""
    return sorted(n.getID() for n in candidate_junctions(read_net(str(Path(net_file).resolve()))))


@lru_cache(maxsize=256)
def _load(path: str, junction_id: str | None) -> Junction:
    net = read_net(path)
    candidates = candidate_junctions(net)
    if junction_id is not None:
        try:
            node = net.getNode(junction_id)
        except KeyError:
            known = ", ".join(sorted(n.getID() for n in candidates)) or "none"
            raise NetworkError(f"junction {junction_id!r} does not exist in {path}; candidates: {_few(known)}") from None
        if node not in candidates:
            known = ", ".join(sorted(n.getID() for n in candidates)) or "none"
            raise NetworkError(f"junction {junction_id!r} in {path} is not an unsignalled junction "
                               f"with three or more arms (type {node.getType()}); candidates: {_few(known)}")
    elif not candidates:
        raise NetworkError(f"{path} has no unsignalled junction with three or more arms "
                           "(signalled junctions are not supported)")
    elif len(candidates) > 1:
        ids = ", ".join(sorted(n.getID() for n in candidates))
        raise NetworkError(f"{path} has several candidate junctions ({_few(ids)}); choose one with --junction ID "
                           "(or --junction all)")
    else:
        node = candidates[0]

    cx, cy = node.getCoord()[:2]
    lanes = _Lanes()
    lane_movements: dict[tuple[str, str], list[Movement]] = {}
    try:
        approaches = [_approach(net, node, edge, (cx, cy), lanes, lane_movements)
                      for edge in road_edges(node.getIncoming())]
    except ValueError as exc:  # a lane or path whose shape collapses to one point
        raise NetworkError(f"{path}: junction {node.getID()} has a lane whose shape collapses to one point ({exc}); "
                           "the net is malformed: rebuild it with netconvert") from None
    # a lane declared (nearly) zero long: all of them, or one drawn metres long, is a
    # malformed net; a real stub arm of a few decimetres stays (no scene starts on it)
    def drawn(a):  # the geometric length of the approach edge's first lane
        return float(np.hypot(*np.diff(np.array(lanes.shapes[f"{a.edge_id}_0"], dtype=float), axis=0).T).sum())

    short = [a for a in approaches if not a.lane_length_m > MIN_LANE_M
             and (drawn(a) > 2.0 * MIN_LANE_M or all(not b.lane_length_m > MIN_LANE_M for b in approaches))]
    if short:
        raise NetworkError(f"{path}: approach {short[0].edge_id} of junction {node.getID()} has a lane of length "
                           f"{short[0].lane_length_m} m (at most {MIN_LANE_M} m); the net is malformed: rebuild it "
                           "with netconvert")
    approaches.sort(key=lambda a: a.bearing_deg)
    for edge in node.getOutgoing():
        for lane in edge.getLanes():
            lanes.add(lane)
    shape = [tuple(p[:2]) for p in node.getShape()]
    return Junction(Path(path), node.getID(), node.getType(), (cx, cy), shape, approaches,
                    lanes.shapes, lanes.widths, {k: tuple(v) for k, v in lane_movements.items()},
                    lanes.allowed, lanes.speeds, _crossings(net, node), _link_response(node))


def _crossings(net, node) -> tuple:
    """The node's pedestrian crossings (:class:`Crossing`), each with its two walks."""
    out = []
    prefix = f":{node.getID()}_c"
    ends = []  # (point near the node, edge id, lane position) of every sidewalk at the node
    for edge in list(node.getIncoming()) + list(node.getOutgoing()):
        if edge.getFunction() not in ("", "normal"):
            continue  # internal lanes, walking areas and the crossings themselves
        for lane in edge.getLanes():
            if lane.allows("pedestrian") and not lane.allows(VCLASS):
                shape, length = lane.getShape(), lane.getLength()
                incoming = edge.getToNode() is node
                pos = max(length - PED_START_M, 0.0) if incoming else min(PED_START_M, length)
                ends.append((shape[-1] if incoming else shape[0], edge.getID(), pos, shape))
    areas = []  # (id, polygon) of the node's walking areas (SUMO names them :<node>_w<k>)
    while True:
        try:
            wa = net.getEdge(f":{node.getID()}_w{len(areas)}")
        except KeyError:
            break
        areas.append((wa.getID(), [tuple(p[:2]) for p in wa.getLanes()[0].getShape()]))
    crossing_edges = []
    for lid in node.getInternal():  # the node's internal lanes, its crossings' among them
        if lid.startswith(prefix):
            try:
                crossing_edges.append(net.getLane(lid).getEdge())
            except KeyError:
                continue
    for edge in dict.fromkeys(crossing_edges):
        if edge.getFunction() != "crossing":
            continue
        crossed = tuple(e.getID() for e in edge.getCrossingEdges())
        lane = edge.getLanes()[0]
        pts = [tuple(p[:2]) for p in lane.getShape()]
        if len(pts) < 2 or len(ends) < 2:
            continue

        def nearest(p, other=None):
            return min((e for e in ends if e[1] != other),
                       key=lambda e: math.hypot(e[0][0] - p[0], e[0][1] - p[1]))

        walks = []
        for a, b in ((pts[0], pts[-1]), (pts[-1], pts[0])):
            start = nearest(a)
            goal = nearest(b, other=start[1])
            # SUMO walks the route it is given; only the sidewalks, it may take the long way
            # round (seen: away from the junction, over a dead end's walking area)
            route = (start[1], _walking_area(areas, a), edge.getID(), _walking_area(areas, b), goal[1])
            s_pt, g_pt = _point_along(start[3], start[2]), _point_along(goal[3], goal[2])
            s_end, g_end = tuple(start[0][:2]), tuple(goal[0][:2])  # the sidewalks' ends at the node
            over = pts if a == pts[0] else pts[::-1]  # the crossing in this walk's direction
            path = Polyline(np.array([s_pt, s_end] + over + [g_end, g_pt], dtype=float))
            entry = Polyline(np.array([s_pt, s_end, a], dtype=float)).length
            cross = Polyline(np.array(over, dtype=float)).length
            walks.append(Movement("forward", start[1], goal[1], (lane.getID(),), path, entry, entry + cross,
                                  tuple(e for e in route if e), 0, ((start[1], start[2]), (goal[1], goal[2]))))
        out.append(Crossing(edge.getID(), crossed, lane.getWidth(), tuple(walks)))
    return tuple(sorted(out, key=lambda c: c.crossing_id))


def _walking_area(areas, p) -> str:
    """The walking area (id) whose outline passes nearest point ``p`` (a crossing's end);
    "" where the node has none."""
    best, best_d = "", math.inf
    for wid, poly in areas:
        d = min(math.hypot(x - p[0], y - p[1]) for x, y in poly)
        if d < best_d:
            best, best_d = wid, d
    return best


def _point_along(shape, pos: float) -> tuple[float, float]:
    """The point ``pos`` metres along a lane's ``shape`` (measured from its start)."""
    pl = Polyline(np.array([tuple(p[:2]) for p in shape], dtype=float))
    x, y, _ = pl.point_at(min(max(pos, 0.0), pl.length))
    return (float(x), float(y))


def _link_response(node) -> dict:
    """(approach lane, exit lane) -> (link index, response bits) of every connection
    through ``node`` (see :attr:`Junction.link_response`)."""
    out = {}
    responses = getattr(node, "_prohibits", {})  # sumolib keeps the <request> rows here
    for edge in node.getIncoming():
        for lane in edge.getLanes():
            for conn in lane.getOutgoing():
                if conn.getTo().getFromNode() is not node:
                    continue
                index = node.getLinkIndex(conn)
                if index >= 0 and index in responses:
                    out[(lane.getID(), conn.getToLane().getID())] = (index, responses[index])
    return out


def _few(ids: str, most: int = 12) -> str:
    parts = ids.split(", ")
    return ids if len(parts) <= most else ", ".join(parts[:most]) + f", ... ({len(parts)} in all)"


class _Lanes:
    """Shapes, widths, permitted classes and speed limits of the lanes a junction uses."""

    def __init__(self) -> None:
        self.shapes: dict[str, list[tuple[float, float]]] = {}
        self.widths: dict[str, float] = {}
        self.allowed: dict[str, frozenset] = {}
        self.speeds: dict[str, float] = {}

    def add(self, lane) -> list[tuple[float, float]]:
        lid = lane.getID()
        shape = self.shapes.get(lid)
        if shape is None:
            shape = self.shapes[lid] = [tuple(p[:2]) for p in lane.getShape()]
            self.widths[lid] = lane.getWidth()
            self.allowed[lid] = frozenset(lane.getPermissions())
            self.speeds[lid] = lane.getSpeed()
        return shape


def _vias(net, conn) -> list:
    """The internal lanes of a connection, in driving order, and the lane it ends on."""
    out = []
    via = conn.getViaLaneID()
    to_lane = conn.getToLane()
    while via:
        internal = net.getLane(via)
        out.append(internal)
        nxt = internal.getOutgoing()
        via = nxt[0].getViaLaneID() if nxt else ""
        if nxt:
            to_lane = nxt[0].getToLane()
    return out, to_lane


def _pick(conns, lane_of, ref_index: int, turns: bool = False):
    """The connection a chain follows: straight on (``s``) if any, else the only road
    there is, else with ``turns`` the right turn (then the left turn); nearest ``ref_index``
    in lane index, then by id (deterministic). None: the road does not go on unambiguously."""
    conns = [c for c in conns if c.getDirection() != "t" and lane_of(c).allows(VCLASS)]
    straight = [c for c in conns if c.getDirection() == "s"]
    if straight:
        conns = straight
    elif len({lane_of(c).getEdge().getID() for c in conns}) != 1:
        turn = next((t for d in ("r", "R", "l", "L") if (t := [c for c in conns if c.getDirection() == d])), None)
        if not turns or turn is None or len({lane_of(c).getEdge().getID() for c in turn}) != 1:
            return None
        conns = turn
    if not conns:
        return None
    return min(conns, key=lambda c: (abs(lane_of(c).getIndex() - ref_index), lane_of(c).getID()))


def _feeds_another_arm(conn, node, edge) -> bool:
    """Whether the road ``conn`` comes from leaves junction ``node`` (one of its exits) or
    also leads into it by another edge than ``edge`` (another arm): an arm turning in from
    it would share that arm's or exit's lanes, or loop."""
    feeder = conn.getFrom()
    return feeder.getFromNode() is node or any(e is not edge and e.getToNode() is node for e in feeder.getOutgoing())


def _upstream(net, node, lane) -> tuple[list, str]:
    """The lanes before ``lane`` along its arm (see :data:`ARM_CHAIN_M`), in driving order,
    and where the arm begins (:func:`_chain`)."""
    return _chain(net, node, lane, upstream=True)


def _downstream(net, node, lane) -> tuple[list, str]:
    """The lanes after exit lane ``lane`` along its road (see :data:`EXIT_CHAIN_M`), and
    where it ends (:func:`_chain`)."""
    return _chain(net, node, lane, upstream=False)


def _chain(net, node, lane, upstream: bool) -> tuple[list, str]:
    """The lanes a road continues with from ``lane``, away from junction ``node``: upstream
    (towards where traffic comes from) to :data:`ARM_CHAIN_M`, or downstream to
    :data:`EXIT_CHAIN_M`; each step through one node along :func:`_pick`'s connection, the
    node's internal lanes included, in driving order. With it, what ends the chain short of
    that length, in words (:data:`CHAIN_ENDS`; "" where it reached it): what ``check`` says
    of an arm or an exit too short to play."""
    chain: list = []
    total = lane.getLength()
    seen = {lane.getEdge().getID()}
    cur = lane
    end = ""
    lane_of = (lambda c: c.getFromLane()) if upstream else (lambda c: c.getToLane())  # the far side of a connection
    while total < (ARM_CHAIN_M if upstream else EXIT_CHAIN_M):
        far = cur.getEdge().getFromNode() if upstream else cur.getEdge().getToNode()
        if far is node:
            end = CHAIN_ENDS["loop"]
            break
        if far.getType() in SIGNALLED_TYPES:
            end = CHAIN_ENDS["signal"].format(node=far.getID())
            break
        if upstream:
            conns = [c for e, cs in cur.getEdge().getIncoming().items()
                     if e.getFunction() != "internal" and e.getID() not in seen
                     for c in cs if c.getToLane().getID() == cur.getID()]
            c = _pick(conns, lane_of, cur.getIndex())
            if c is None and total < SHORT_ARM_M:  # a short street fed by turns only: the right turn in
                # not from a stub, nor from a road that is itself another arm of the junction
                feeders = [c for c in conns if c.getFromLane().getLength() >= TURN_FEEDER_M
                           and not _feeds_another_arm(c, node, cur.getEdge())]
                c = _pick(feeders, lane_of, cur.getIndex(), turns=True)
        else:
            conns = [c for c in cur.getOutgoing() if c.getToLane().getEdge().getID() not in seen]
            c = _pick(conns, lane_of, cur.getIndex())
            if c is None and total < MIN_GOAL_PAST_M + GOAL_END_MARGIN_M:  # no room for a goal: the right turn out
                c = _pick(conns, lane_of, cur.getIndex(), turns=True)
        if c is None:
            ways = [x for x in conns if x.getDirection() != "t" and lane_of(x).allows(VCLASS)]
            kind = "ambiguous" if ways else "dead end"
            if ways and upstream and total < SHORT_ARM_M:
                kind = "turns"
            end = CHAIN_ENDS[kind].format(node=far.getID())
            break
        vias, to_lane = _vias(net, c)
        nxt = c.getFromLane() if upstream else to_lane
        chain = [nxt] + vias + chain if upstream else chain + vias + [nxt]
        total += nxt.getLength() + sum(v.getLength() for v in vias)
        seen.add(nxt.getEdge().getID())
        cur = nxt
    return chain, end


CHAIN_ENDS = {
    "loop": "a road that loops back to the junction",
    "signal": "signalled junction {node}",
    "dead end": "dead end {node} (nothing leads on; often the network's edge)",
    "ambiguous": "node {node}, where the road does not go on unambiguously",
    "turns": "node {node}, which feeds it by turns only, none from a road that will do",
}
"""What can end an arm or an exit short of its chain length (:func:`_chain`), as ``check``
names it."""


def _approach(net, node, edge, center, lanes: _Lanes, lane_movements) -> Approach:
    """An incoming edge: its movements per command (right turns from the rightmost lane,
    the rest from the leftmost lane that allows them; lanes and connections a passenger
    car may use only) and, on multi-lane edges, every lane-level movement into
    ``lane_movements``."""
    cx, cy = center
    movements = {}
    all_lanes = edge.getLanes()
    for lane in all_lanes:
        lanes.add(lane)
    road = [ln for ln in all_lanes if ln.allows(VCLASS)]
    ups: dict[str, tuple[list, str]] = {}

    def up(lane) -> tuple[list, str]:
        if lane.getID() not in ups:
            ups[lane.getID()] = _upstream(net, node, lane)
        return ups[lane.getID()]

    usable: dict[str, list] = {}

    def conns(lane):
        if lane.getID() not in usable:
            usable[lane.getID()] = _usable(net, lane)
        return usable[lane.getID()]

    # every lane-level way between two edges, where there are several: several approach
    # lanes, or one approach lane fanning out to several exit lanes (SUMO's vehicle picks
    # its own, so an expert must allow for each)
    pairs: dict[str, list] = {}
    for lane in road:
        for command, conn in conns(lane):
            pairs.setdefault(conn.getTo().getID(), []).append((command, lane, conn))
    for to_edge, ways in pairs.items():
        if len(road) > 1 or len(ways) > 1:
            for command, lane, conn in ways:
                m = _movement(net, node, command, lane, conn, *up(lane), lanes)
                lane_movements.setdefault((m.from_edge, m.to_edge), []).append(m)
    for command in COMMANDS:
        best = None
        for lane in road:
            for cmd, conn in conns(lane):
                if cmd != command:
                    continue
                # lane index 0 is the rightmost
                key = lane.getIndex() if command == "right" else -lane.getIndex()
                if best is None or key < best[0]:
                    best = (key, lane, conn)
        if best is not None:
            movements[command] = _movement(net, node, command, best[1], best[2], *up(best[1]), lanes)
    # bearing of the arm: from the centre towards a point ~20 m up the approach (its
    # rightmost road lane and the lanes before it)
    first = road[0] if road else all_lanes[0]
    arm = Polyline.concat([lanes.add(ln) for ln in up(first)[0] + [first]])
    px, py, _ = arm.point_at(max(0.0, arm.length - 20.0))
    bearing = math.degrees(math.atan2(py - cy, px - cx)) % 360.0
    return Approach(edge.getID(), bearing, first.getLength(), len(road), movements, arm.length, edge.getPriority())


def _usable(net, lane) -> list:
    """(command, connection) of every way through the junction a passenger car may take from
    ``lane`` (every lane of it, internal ones and the exit, allows the class)."""
    out = []
    for conn in lane.getOutgoing():
        command = DIRECTION_TO_COMMAND.get(conn.getDirection())
        if command is None:
            continue
        vias, to_lane = _vias(net, conn)
        if all(ln.allows(VCLASS) for ln in vias + [to_lane]):
            out.append((command, conn))
    return out


def _movement(net, node, command, lane, conn, upstream, arm_end: str, lanes: _Lanes) -> Movement:
    vias, to_lane = _vias(net, conn)
    downstream, exit_end = _downstream(net, node, to_lane)
    chain = list(upstream) + [lane] + vias + [to_lane] + downstream
    shapes = [lanes.add(ln) for ln in chain]
    path = Polyline.concat(shapes)
    # arc length at the end of each lane: the raw concatenation's cumulative length (the
    # polyline only drops repeated points, which add no length)
    raw = np.array([p for sh in shapes for p in sh], dtype=float)
    cum = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(raw, axis=0).T))])
    ends = np.cumsum([len(sh) for sh in shapes]) - 1
    starts = ends - np.array([len(sh) - 1 for sh in shapes])
    spans = tuple((ln.getID(), float(cum[a]), float(cum[b]), ln.getEdge().getFunction() != "internal")
                  for ln, a, b in zip(chain, starts, ends))
    i_entry = len(upstream)
    i_exit = i_entry + 1 + len(vias)
    # the junction's ends as lengths of the parts before / after it (for one-edge arms and
    # exits the very arithmetic of the movements before arms were chained)
    entry = Polyline.concat(shapes[:i_entry + 1]).length
    exit_ = path.length - Polyline.concat(shapes[i_exit:]).length
    edges = tuple(dict.fromkeys(ln.getEdge().getID() for ln in chain if ln.getEdge().getFunction() != "internal"))
    return Movement(command, lane.getEdge().getID(), to_lane.getEdge().getID(),
                    tuple(ln.getID() for ln in chain), path, entry, exit_, edges, i_entry, spans, arm_end, exit_end)


ALL = "all"
"""``--junction all`` / ``--ego-approach all``: every candidate junction / every approach."""


def select_junctions(net_file: str | Path, junctions: list[str] | None, sample: int | None = None,
                     seed: int = 0) -> list[str]:
    """The junction ids a run plays: ``junctions`` as given (``["all"]``: every candidate of
    the net), then, with ``sample``, that many of them drawn with ``seed`` (sorted). None
    with no sample: the net's only candidate (a net with several must name them). Unknown or
    unplayable ids, ``all`` beside ids and ``sample`` below 1 are one-line errors."""
    from .errors import ConfigError
    path = str(Path(net_file).resolve())
    candidates = junction_ids(path)
    if sample is not None and sample < 1:
        raise ConfigError(f"--sample must be at least 1 junction, got {sample}")
    if not junctions:
        if sample is None:
            return [Junction.from_net(path).junction_id]  # the only candidate, or a one-line error
        junctions = [ALL]
    if ALL in junctions:
        if len(junctions) > 1:
            raise ConfigError("--junction all plays every junction; give it alone, or a list of ids")
        ids = candidates
        if not ids:
            raise NetworkError(f"{path} has no unsignalled junction with three or more arms")
    else:
        ids = list(dict.fromkeys(junctions))
        unknown = [j for j in ids if j not in candidates]
        if unknown:
            raise ConfigError(f"--junction: {', '.join(map(repr, unknown[:5]))} "
                              f"{'is not a candidate junction' if len(unknown) == 1 else 'are not candidate junctions'}"
                              f" of {path} (unsignalled, three or more arms); candidates: "
                              f"{_few(', '.join(candidates)) or 'none'}")
    if sample is not None and sample < len(ids):
        rng = np.random.default_rng(seed)
        ids = sorted(str(x) for x in rng.choice(np.array(ids, dtype=object), size=sample, replace=False))
    return ids


def ego_approaches(junction: Junction, ego_approach: str | None) -> list[Approach]:
    """The approaches the ego comes from: ``all`` of them, the named edge, or (None) the
    arm nearest south."""
    from .errors import ConfigError
    if ego_approach == ALL:
        return list(junction.approaches)
    if ego_approach is None:
        return [junction.ego_approach()]
    try:
        return [junction.approach(ego_approach)]
    except SceneError as exc:
        raise ConfigError(f"--ego-approach: {exc}") from None
