"""Any SUMO network in the ego's route coordinates: route choice, positions, lanes, road mask.

The policy only ever sees a 3 x 175 tile grid of a straight road, so on a user's network
(several edges, curves, junctions, on-ramps, lane drops, 2 or 5 lanes) each vehicle's SUMO
``(edge, lane index, lane position)`` becomes a distance along the ego's route and a lane
relative to the ego's. sumolib and numpy only, no traci: it is tested without a running SUMO
and the bridge stays a thin caller. The definitions (default route, route x, lanes across
edges, road mask, lane-change feasibility): docs/sumo.md, "Definitions and rules".
"""

from __future__ import annotations

import gzip
import xml.etree.ElementTree as ET
import xml.sax
from collections import Counter
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType

import numpy as np
import sumolib

from agent.contract.config import GridSpec
from agent.contract.grid import DEFAULT_SPEC

#: The vehicle class whose permissions decide which lanes are road for the policy.
VCLASS = "passenger"
#: Lane that the bridge passes to ``build_grid`` as the ego's: with ``n_lanes=GRID_LANES`` every row
#: is on the road for the builder, and :func:`road_mask` alone decides which rows are off the road.
GRID_EGO_LANE = 1
GRID_LANES = 3

Net = sumolib.net.Net


class NetworkError(ValueError):
    """A network, route or routes file the product cannot use; the message names the problem."""


# --------------------------------------------------------------------------- loading


def load_network(path: str | Path) -> Net:
    """Read a ``.net.xml`` (internal lanes included, needed for junction positions) or fail clearly.

    Fails with :class:`NetworkError` for a missing file, a file sumolib cannot parse, a file without
    road edges, and a network without any edge of at least two passenger lanes: the policy decides
    lane changes, so a road where none is possible is a user error, not a silent no-op.
    """
    p = Path(path)
    if not p.exists():
        raise NetworkError(f"network file not found: {p}")
    if not p.is_file():
        raise NetworkError(f"network path is not a file: {p}")
    try:
        net = sumolib.net.readNet(str(p), withInternal=True)
    except Exception as exc:  # lxml/sax syntax errors, missing attributes, bad numbers
        raise NetworkError(f"cannot read SUMO network {p}: {_read_problem(p, exc)}") from exc
    edges = net.getEdges(withInternal=False)
    if not edges:
        raise NetworkError(f"{p} contains no road edges; is it a SUMO .net.xml?")
    if not any(is_multilane(e) for e in edges):
        widest = max(len(passenger_lanes(e)) for e in edges)
        raise NetworkError(
            f"{p} has no edge with at least two lanes open to passenger cars "
            f"({len(edges)} edges, the widest has {widest}); the policy needs a multi-lane road"
        )
    return net


class _LocatingReader(sumolib.net.NetReader):
    """sumolib's own reader, noting the element (and its line) it is at: for the error message."""

    where = ""

    def startElement(self, name: str, attrs: Mapping) -> None:  # noqa: N802 (SAX's name)
        self.where = f"line {self._line()}, <{name}>"
        super().startElement(name, attrs)

    def endElement(self, name: str) -> None:  # noqa: N802
        self.where = f"line {self._line()}, </{name}>"
        super().endElement(name)

    def _line(self) -> object:
        locator = getattr(self, "_locator", None)  # set by the SAX parser
        return locator.getLineNumber() if locator is not None else "?"


def _read_problem(path: Path, exc: Exception) -> str:
    """What is wrong with a network sumolib failed on, and where, in words.

    sumolib's reader indexes attributes directly, so a missing one surfaces as a bare
    ``KeyError: 'version'``; reading the file again with the reader that notes its position
    says which element on which line lacks it (a failure is the rare path, so twice is fine).
    """
    if isinstance(exc, xml.sax.SAXParseException):
        return (
            f"not well-formed XML at line {exc.getLineNumber()}, column "
            f"{exc.getColumnNumber()}: {exc.getMessage()}"
        )
    where = ""
    reader = _LocatingReader(withInternal=True)
    try:
        with gzip.open(path) as probe:  # sumolib reads .net.xml.gz too
            probe.read(10)
        source: object = gzip.open(path)
    except OSError:
        source = str(path)
    try:
        xml.sax.parse(source, reader)
    except Exception:
        where = reader.where  # the same failure, now with the element it happened in
    finally:
        if hasattr(source, "close"):
            source.close()
    if isinstance(exc, KeyError) and exc.args:
        problem = f"missing required attribute {exc.args[0]!r}"
    elif isinstance(exc, ValueError):
        problem = f"bad attribute value ({exc})"
    else:
        problem = f"{type(exc).__name__}: {exc}"
    return f"{where}: {problem}" if where else problem


def passenger_lanes(edge: sumolib.net.edge.Edge) -> list[int]:
    """Indices of the lanes passenger cars may use (sidewalks, bike and bus lanes are not road)."""
    return [lane.getIndex() for lane in edge.getLanes() if lane.allows(VCLASS)]


def is_multilane(edge: sumolib.net.edge.Edge) -> bool:
    """A normal (not internal) edge with at least two passenger lanes."""
    return edge.getFunction() == "" and len(passenger_lanes(edge)) >= 2


def _forward_connections(edge: sumolib.net.edge.Edge, to: sumolib.net.edge.Edge) -> list:
    """Connections from ``edge`` to ``to`` that passenger cars may drive, turnarounds excluded.

    Turnarounds are excluded because a route that turns back onto the opposite carriageway is not a
    freeway drive, and including them would make the longest route a U-turn at every dead end.
    """
    return [
        c
        for c in edge.getConnections(to)
        if c.getDirection() != "t"
        and c.allows(VCLASS)
        and c.getFromLane().allows(VCLASS)
        and c.getToLane().allows(VCLASS)
    ]


# --------------------------------------------------------------------------- the route


@dataclass(frozen=True)
class _Place:
    """Where the lane positions of one lane land in route coordinates."""

    x0: float  # route x of lane position 0
    scale: float  # route metres per lane metre
    lateral: int  # route lane coordinate


@dataclass(frozen=True)
class Route:
    """The ego's route and its coordinate system (see the module docstring for the definitions).

    ``edges``, ``starts_m`` and ``length_m`` are the public description; the mappings are built once
    by :func:`choose_route` so that the per-vehicle look-ups in the bridge are dictionary hits.
    """

    edges: tuple[str, ...]
    starts_m: tuple[float, ...]
    lengths_m: tuple[float, ...]
    length_m: float
    #: Lateral shift of each route edge: lane i of edges[k] is route lane i + shifts[k].
    shifts: tuple[int, ...]
    _places: Mapping[str, _Place] = field(repr=False, compare=False)
    #: Segments along the route: start x, and for each the route lanes that exist there.
    _segment_starts: np.ndarray = field(repr=False, compare=False)
    #: ``_segment_table[k, lat - _lateral_min]``: route lane ``lat`` exists in segment ``k``.
    _segment_table: np.ndarray = field(repr=False, compare=False)
    _lateral_min: int = field(repr=False, compare=False)
    #: Lane ids (route edges only) that a lane change may target.
    _continuing: frozenset[str] = field(repr=False, compare=False)
    #: Each route edge's speed limit (m/s): the lowest of its passenger lanes'.
    limits_mps: tuple[float, ...] = ()

    def place(self, edge_id: str, lane_index: int) -> _Place | None:
        """The mapping of one lane, or None if the lane is not on (or joining) the route."""
        return self._places.get(f"{edge_id}_{lane_index}")

    def route_x(self, edge_id: str, lane_index: int, lane_pos: float) -> float | None:
        """Distance along the route (m) of SUMO's ``lane_pos`` on ``edge_id``'s lane ``lane_index``.

        ``lane_pos`` is what traci's ``vehicle.getLanePosition`` gives: the front bumper's distance
        from the lane's start. Works for internal junction lanes (``:J_0``) too. None off the route.
        """
        p = self.place(edge_id, lane_index)
        return None if p is None else p.x0 + float(lane_pos) * p.scale

    def lateral_of(self, edge_id: str, lane_index: int) -> int | None:
        """The route lane coordinate of a lane, or None if it is not on the route."""
        p = self.place(edge_id, lane_index)
        return None if p is None else p.lateral

    def lateral_index(
        self, edge_id: str, lane_index: int, ego_edge: str, ego_lane: int
    ) -> int | None:
        """A vehicle's lane relative to the ego's: +1 one lane left, -1 one lane right, 0 same lane.

        Right across edges whose lane counts differ, because both lanes are first expressed in the
        route's lateral coordinate. None if either lane is off the route.
        """
        a, b = self.lateral_of(edge_id, lane_index), self.lateral_of(ego_edge, ego_lane)
        return None if a is None or b is None else a - b

    def speed_limit(self, x_m: float, reach_m: float = 0.0) -> float:
        """The lowest speed limit of the route's edges over ``[x_m, x_m + reach_m]``; in a
        junction gap, the next edge's; beyond either end, the nearest edge's."""
        starts = np.asarray(self.starts_m)
        ends = starts + np.asarray(self.lengths_m)
        limits = np.asarray(self.limits_mps)
        over = (ends >= x_m) & (starts <= x_m + reach_m)
        if not over.any():
            over = np.zeros(len(starts), dtype=bool)
            over[min(int(np.searchsorted(starts, x_m)), len(starts) - 1)] = True
        return float(limits[over].min())

    def describe(self) -> dict:
        """The route as it goes into results files: edges and length, so runs can be reproduced."""
        return {"edges": list(self.edges), "length_m": round(self.length_m, 3)}


def _lane_shift(conns: Sequence) -> int:
    """The ``to_lane - from_lane`` offset that most connections between two edges share.

    Ties go to the offset of the leftmost from-lane: lanes are added and dropped on the right in
    right-hand traffic, so the left lanes are the ones that line up.
    """
    counts = Counter(c.getToLane().getIndex() - c.getFromLane().getIndex() for c in conns)
    leftmost: dict[int, int] = {}
    for c in conns:
        d = c.getToLane().getIndex() - c.getFromLane().getIndex()
        leftmost[d] = max(leftmost.get(d, -1), c.getFromLane().getIndex())
    return max(counts, key=lambda d: (counts[d], leftmost[d]))


def _via_chain(net: Net, conn) -> list:
    """The internal lanes a connection drives through, in order (empty without internal links)."""
    chain = []
    via = conn.getViaLaneID() or ""
    while via:
        lane = net.getLane(via)
        chain.append(lane)
        outs = lane.getOutgoing()
        via = (outs[0].getViaLaneID() or "") if outs else ""
    return chain


def _chain_length(chain: Sequence) -> float:
    return float(sum(lane.getLength() for lane in chain))


def _map_chain(places: dict[str, _Place], chain: Sequence, x0: float, gap: float, lateral: int):
    """Spread an internal-lane chain over the junction gap [x0, x0 + gap)."""
    total = _chain_length(chain)
    if total <= 0.0:
        return
    scale = gap / total
    done = 0.0
    for lane in chain:
        places.setdefault(lane.getID(), _Place(x0 + done * scale, scale, lateral))
        done += lane.getLength()


def _lanes_set(edge, shift: int) -> frozenset[int]:
    return frozenset(i + shift for i in passenger_lanes(edge))


def _build_route(net: Net, edge_ids: Sequence[str]) -> Route:
    """Lay the route's edges and junction gaps end to end and record every lane's mapping."""
    edges = [net.getEdge(e) for e in edge_ids]
    on_route = set(edge_ids)
    places: dict[str, _Place] = {}
    seg_starts: list[float] = []
    seg_lanes: list[frozenset[int]] = []
    starts: list[float] = []
    lengths: list[float] = []
    shifts: list[int] = []
    limits: list[float] = []
    continuing: set[str] = set()
    x = 0.0
    for k, edge in enumerate(edges):
        shift = 0
        if k > 0:
            prev = edges[k - 1]
            conns = _forward_connections(prev, edge)
            shift = shifts[-1] - _lane_shift(conns)
            chains = [(c, _via_chain(net, c)) for c in conns]
            gap = float(np.mean([_chain_length(ch) for _, ch in chains])) if chains else 0.0
            if gap > 0.0:
                seg_starts.append(x)
                seg_lanes.append(_lanes_set(edge, shift))
                feeders = [
                    c
                    for src, cs in edge.getIncoming().items()
                    if src.getID() not in on_route and src.getFunction() == ""
                    for c in cs
                    if c.getDirection() != "t"
                ]
                for c, ch in chains + [(c, _via_chain(net, c)) for c in feeders]:
                    _map_chain(places, ch, x, gap, c.getToLane().getIndex() + shift)
            x += gap
        length = edge.getLength()
        for lane in edge.getLanes():
            scale = length / lane.getLength() if lane.getLength() > 0 else 1.0
            places[lane.getID()] = _Place(x, scale, lane.getIndex() + shift)
        if k + 1 < len(edges):
            nxt = edges[k + 1]
            continuing |= {c.getFromLane().getID() for c in _forward_connections(edge, nxt)}
        else:
            continuing |= {lane.getID() for lane in edge.getLanes() if lane.allows(VCLASS)}
        seg_starts.append(x)
        seg_lanes.append(_lanes_set(edge, shift))
        starts.append(x)
        lengths.append(length)
        shifts.append(shift)
        lanes = [lane for lane in edge.getLanes() if lane.allows(VCLASS)] or edge.getLanes()
        limits.append(min(lane.getSpeed() for lane in lanes))
        x += length
    lo = min(min(s, default=0) for s in seg_lanes)
    hi = max(max(s, default=0) for s in seg_lanes)
    table = np.zeros((len(seg_lanes), hi - lo + 1), dtype=bool)
    for k, lanes in enumerate(seg_lanes):
        table[k, [lat - lo for lat in lanes]] = True
    return Route(
        edges=tuple(edge_ids),
        starts_m=tuple(starts),
        lengths_m=tuple(lengths),
        length_m=x,
        shifts=tuple(shifts),
        _places=MappingProxyType(places),
        _segment_starts=np.asarray(seg_starts, dtype=np.float64),
        _segment_table=table,
        _lateral_min=lo,
        _continuing=frozenset(continuing),
        limits_mps=tuple(limits),
    )


def _check_route(net: Net, edge_ids: Sequence[str]) -> None:
    """Every edge exists, is a passenger road, appears once and follows its predecessor."""
    if not edge_ids:
        raise NetworkError("the route is empty; give at least one edge id")
    seen: set[str] = set()
    for eid in edge_ids:
        if not net.hasEdge(eid):
            raise NetworkError(f"route edge {eid!r} does not exist in the network")
        edge = net.getEdge(eid)
        if edge.getFunction() != "":
            raise NetworkError(f"route edge {eid!r} is an internal/special edge, not a road edge")
        if not passenger_lanes(edge):
            raise NetworkError(f"route edge {eid!r} has no lane open to passenger cars")
        if eid in seen:
            raise NetworkError(
                f"route edge {eid!r} appears twice; loops make positions along the route ambiguous"
            )
        seen.add(eid)
    for a, b in zip(edge_ids, edge_ids[1:], strict=False):
        if not _forward_connections(net.getEdge(a), net.getEdge(b)):
            raise NetworkError(
                f"route edges {a!r} and {b!r} are not connected (no lane of {a!r} leads to {b!r})"
            )


def _multilane_graph(net: Net) -> tuple[list, dict[str, list]]:
    """Multi-lane edges (sorted by id) and their multi-lane successors, turnarounds ignored."""
    multi = sorted(
        (e for e in net.getEdges(withInternal=False) if is_multilane(e)), key=lambda e: e.getID()
    )
    ids = {e.getID() for e in multi}
    succ = {
        e.getID(): [t for t in e.getOutgoing() if t.getID() in ids and _forward_connections(e, t)]
        for e in multi
    }
    return multi, succ


def _inside_subgraph(path: Sequence, succ: Mapping[str, list]) -> bool:
    return all(e.getID() in succ for e in path) and all(
        b in succ[a.getID()] for a, b in zip(path, path[1:], strict=False)
    )


def longest_multilane_route(net: Net) -> list[str]:
    """The default route: the longest shortest path from an entry to an exit, multi-lane only.

    Longest, because the episode should have as much road as the network offers; *shortest* paths
    between the ends, so the route is what a driver from that entry to that exit would take and the
    search is sumolib's Dijkstra, not an enumeration of paths. A network whose multi-lane edges form
    only cycles has no entries or exits: then the user must name the route (``--route``), since
    every edge would be a candidate end and the search would grow with the square of the network.
    """
    multi, succ = _multilane_graph(net)
    has_pred = {t.getID() for ts in succ.values() for t in ts}
    entries = [e for e in multi if e.getID() not in has_pred]
    exits = [e for e in multi if not succ[e.getID()]]
    if not entries or not exits:
        raise NetworkError(
            "the multi-lane roads form closed loops only (no entry or no exit edge); "
            "name the ego's route with --route EDGE,EDGE,..."
        )
    best: tuple[float, list[str]] | None = None
    for a in entries:
        for b in exits:
            path, cost = net.getShortestPath(a, b, vClass=VCLASS)
            if path is None or not _inside_subgraph(path, succ):
                continue
            ids = [e.getID() for e in path]
            longer = best is None or cost > best[0] + 1e-9
            if longer or (abs(cost - best[0]) <= 1e-9 and ids < best[1]):
                best = (cost, ids)
    if best is None:
        raise NetworkError("no drivable route through multi-lane edges was found")
    return best[1]


def choose_route(net: Net, route: Sequence[str] | None = None) -> Route:
    """The ego's route: the given edge ids, checked, or :func:`longest_multilane_route`."""
    if route is None:
        edge_ids = longest_multilane_route(net)
    else:
        edge_ids = [str(e).strip() for e in route]
        _check_route(net, edge_ids)
    return _build_route(net, edge_ids)


def parse_route_option(text: str | None) -> list[str] | None:
    """``--route A,B,C`` as a list of edge ids (None when the option is absent or empty)."""
    if text is None or not text.strip():
        return None
    return [part.strip() for part in text.split(",") if part.strip()]


# --------------------------------------------------------------------------- grid helpers


def road_mask(
    route: Route,
    ego_x: float,
    ego_lane_index: int,
    ego_edge: str,
    spec: GridSpec = DEFAULT_SPEC,
) -> np.ndarray:
    """``(3, 175)`` bool, True where the grid row's lane exists at the tile's place on the route.

    Row 0 is the route lane left of the ego's, row 2 the one right of it; tile ``j`` covers route
    x in ``[ego_x - behind + j, ego_x - behind + j + 1)`` (``ego_x`` = the ego's front bumper, as in
    ``build_grid``) and is judged at its centre. False for a lane that does not exist there (a lane
    drop ahead, a 2-lane stretch, beyond the outermost lane). Before the route's start the first
    edge's lanes continue, after its end the last edge's (see the module docstring). With more
    than 3 lanes only the ego lane and its two neighbours are shown.
    """
    ego = route.lateral_of(ego_edge, ego_lane_index)
    if ego is None:
        raise NetworkError(f"ego lane {ego_edge}_{ego_lane_index} is not on the route")
    rows, tiles = spec.shape
    centres = ego_x - spec.behind_m + (np.arange(tiles) + 0.5) * spec.tile_m
    starts = route._segment_starts
    # Clipping to the first/last segment extends the route's end lanes beyond its ends.
    seg = np.clip(np.searchsorted(starts, centres, side="right") - 1, 0, len(starts) - 1)
    cols = ego + 1 - np.arange(rows) - route._lateral_min  # table column of each grid row
    known = (cols >= 0) & (cols < route._segment_table.shape[1])
    mask = np.zeros(spec.shape, dtype=bool)
    for r in np.flatnonzero(known):
        mask[r] = route._segment_table[seg, cols[r]]
    return mask


def lane_change_target_ok(route: Route, edge: str, lane_index: int, delta: int) -> bool:
    """Whether a change from ``lane_index`` by ``delta`` (+1 left, -1 right) is feasible.

    Feasible: ``edge`` is a route edge and the target lane exists, allows passenger cars and leads
    to the next route edge (any lane of the last edge). On internal junction lanes: never. The
    bridge applies an infeasible change as keep, as our simulator does, so that a policy trained
    there meets the same rule here.
    """
    if delta == 0:
        return True
    return f"{edge}_{lane_index + delta}" in route._continuing


def lane_continues(route: Route, edge: str, lane_index: int) -> bool:
    """Whether the ego's own lane leads along the route (False in a lane that ends here)."""
    return f"{edge}_{lane_index}" in route._continuing


# --------------------------------------------------------------------------- routes files


def check_routes_file(net: Net, path: str | Path) -> None:
    """Raise :class:`NetworkError` if a routes file is missing, unreadable or names unknown edges.

    SUMO would also refuse such a file, but only after starting, with a message about its own
    internals; checking first gives the user the file, the element and the edge id.
    """
    p = Path(path)
    if not p.is_file():
        raise NetworkError(f"routes file not found: {p}")
    try:
        tree = ET.parse(p)
    except ET.ParseError as exc:
        raise NetworkError(f"cannot read routes file {p}: {exc}") from exc
    for el in tree.iter():
        names: list[str] = []
        if el.tag == "route":
            names = el.get("edges", "").split()
        elif el.tag in ("vehicle", "trip", "flow"):
            names = [el.get(a, "") for a in ("from", "to")] + el.get("via", "").split()
        for name in names:
            if name and not net.hasEdge(name):
                ident = el.get("id", "")
                raise NetworkError(
                    f"{p}: <{el.tag}{f' id={ident!r}' if ident else ''}> references edge "
                    f"{name!r}, which does not exist in the network"
                )
