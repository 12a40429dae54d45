"""Route coordinates on networks made here with netgenerate/netconvert (agent.sumo.network).

Each network is small and built once per module. Expected values are computed by hand from the
geometry we gave netconvert (and the lane/junction lengths it wrote into the .net.xml), and then
checked against what SUMO itself does: vehicles driven by the real ``sumo`` binary (fcd output)
must move along the route coordinate by exactly their speed each second, across every edge and
junction boundary.
"""

import xml.etree.ElementTree as ET
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from agent.contract import GridSpec, build_grid
from agent.contract.grid import VehicleView
from agent.sumo.config import SumoConfig
from agent.sumo.network import (
    GRID_EGO_LANE,
    GRID_LANES,
    NetworkError,
    Route,
    check_routes_file,
    choose_route,
    lane_change_target_ok,
    lane_continues,
    load_network,
    parse_route_option,
    road_mask,
)
from agent.sumo.scenario import MANUAL_DIST_ID, ROUTE_ID, write_variant

SPEC = GridSpec()
TILES = np.arange(SPEC.tiles)


def _length(net, lane_id: str) -> float:
    return net.getLane(lane_id).getLength()


def _via(net, a: str, b: str, from_lane: int) -> str:
    """The internal lane of the connection a_from_lane -> b, as netconvert named it."""
    (conn,) = [
        c
        for c in net.getEdge(a).getConnections(net.getEdge(b))
        if c.getFromLane().getIndex() == from_lane
    ]
    return conn.getViaLaneID()


def _mask_from(ranges: list[list[tuple[int, int]]]) -> np.ndarray:
    """A hand-written mask: for each row, the half-open tile ranges that are road."""
    mask = np.zeros(SPEC.shape, dtype=bool)
    for row, spans in enumerate(ranges):
        for lo, hi in spans:
            mask[row, lo:hi] = True
    return mask


ALL = [(0, SPEC.tiles)]


# --------------------------------------------------------------------------- 4 lanes


def test_four_lanes_route_positions_and_mask(nets):
    net = load_network(nets["four"])
    route = choose_route(net)
    # Both carriageways are 800.1 m; the tie goes to the smaller ids; no U-turn route.
    assert route.edges == ("A0B0", "B0C0")
    via = _via(net, "A0B0", "B0C0", 2)
    gap = _length(net, via)
    assert gap == pytest.approx(0.1)  # a straight junction: SUMO's minimal internal length
    assert route.starts_m == pytest.approx((0.0, 400.0 + gap))
    assert route.length_m == pytest.approx(800.0 + gap)
    assert route.route_x("A0B0", 3, 123.4) == pytest.approx(123.4)
    assert route.route_x("B0C0", 2, 10.0) == pytest.approx(410.0 + gap)
    edge_id, lane = via.rsplit("_", 1)
    assert route.route_x(edge_id, int(lane), 0.05) == pytest.approx(400.05)
    assert route.route_x("B0A0", 0, 5.0) is None  # the opposite carriageway is not on the route
    # Leftmost of 4 lanes at 100 m: no lane to the left; only ego +-1 shown.
    assert np.array_equal(road_mask(route, 100.0, 3, "A0B0"), _mask_from([[], ALL, ALL]))
    # Lane 1 near the start: the first edge's lanes continue behind x = 0 (where the ego enters).
    assert np.array_equal(road_mask(route, 30.0, 1, "A0B0"), _mask_from([ALL] * 3))
    # Rightmost lane near the end: no lane to the right; the last edge's lanes continue ahead.
    assert np.array_equal(road_mask(route, 750.0, 0, "B0C0"), _mask_from([ALL, ALL, []]))
    # Two lanes left of the ego: outside the grid, the builder drops it.
    assert route.lateral_index("B0C0", 3, "A0B0", 1) == 2
    assert lane_change_target_ok(route, "A0B0", 1, +1)
    assert not lane_change_target_ok(route, "A0B0", 3, +1)
    assert not lane_change_target_ok(route, "A0B0", 0, -1)
    assert not lane_change_target_ok(route, edge_id, int(lane), -1)  # never on a junction


# --------------------------------------------------------------------------- 2 lanes


def test_two_lanes(nets):
    net = load_network(nets["two"])
    route = choose_route(net)
    assert route.edges == ("A0B0",)
    assert route.length_m == pytest.approx(300.0)
    assert np.array_equal(road_mask(route, 150.0, 0, "A0B0"), _mask_from([ALL, ALL, []]))
    assert np.array_equal(road_mask(route, 150.0, 1, "A0B0"), _mask_from([[], ALL, ALL]))
    assert lane_change_target_ok(route, "A0B0", 0, +1)
    assert not lane_change_target_ok(route, "A0B0", 1, +1)


# --------------------------------------------------------------------------- curved road


def test_curved_road_positions(nets):
    net = load_network(nets["curve"])
    route = choose_route(net)
    assert route.edges == ("E1", "E2", "E3")
    j1 = _length(net, _via(net, "E1", "E2", 1))
    j2 = _length(net, _via(net, "E2", "E3", 1))
    e2 = _length(net, "E2_0")
    # The curve is longer than the chord polyline (2 x 76.54 m); all lanes share one length.
    assert e2 > 150.0 and _length(net, "E2_2") == pytest.approx(e2)
    assert route.starts_m == pytest.approx((0.0, 200.0 + j1, 200.0 + j1 + e2 + j2))
    assert route.route_x("E2", 2, 50.0) == pytest.approx(200.0 + j1 + 50.0)
    assert route.route_x("E3", 0, 5.0) == pytest.approx(200.0 + j1 + e2 + j2 + 5.0)
    assert route.length_m == pytest.approx(400.0 + j1 + e2 + j2)
    # Middle lane in the curve: all three lanes are road as far as the grid reaches.
    assert np.array_equal(road_mask(route, 250.0, 1, "E2"), _mask_from([ALL] * 3))
    assert route.lateral_index("E3", 2, "E2", 1) == 1


def test_explicit_routes(nets):
    net = load_network(nets["curve"])
    assert choose_route(net, ["E2", "E3"]).edges == ("E2", "E3")
    assert parse_route_option(" E1, E2 ,E3") == ["E1", "E2", "E3"]
    assert parse_route_option("") is None


# --------------------------------------------------------------------------- merge + lane drop


@pytest.fixture(scope="module")
def merge(nets) -> tuple[object, Route]:
    net = load_network(nets["merge"])
    return net, choose_route(net)


def test_merge_route_and_positions(merge):
    net, route = merge
    assert route.edges == ("A", "B", "C")  # the 1-lane ramp is not part of the default route
    a, b = _length(net, "A_0"), _length(net, "B_0")
    j1 = _length(net, _via(net, "A", "B", 0))
    j2 = _length(net, _via(net, "B", "C", 1))
    assert a == pytest.approx(450.5) and b == pytest.approx(342.18)  # as netconvert wrote them
    assert route.starts_m == pytest.approx((0.0, a + j1, a + j1 + b + j2))
    assert route.route_x("B", 1, 10.0) == pytest.approx(a + j1 + 10.0)
    assert route.route_x("C", 2, 100.0) == pytest.approx(a + j1 + b + j2 + 100.0)
    # The ramp's junction lane spans the same gap as the main road's, from the end of A.
    ramp_via = _via(net, "R", "B", 0)
    edge_id, lane = ramp_via.rsplit("_", 1)
    assert route.route_x(edge_id, int(lane), 0.0) == pytest.approx(a)
    assert route.route_x(edge_id, int(lane), _length(net, ramp_via)) == pytest.approx(a + j1)
    assert route.route_x("R", 0, 100.0) is None  # the ramp itself runs apart from the road


def test_merge_lateral_mapping(merge):
    _, route = merge
    # Lane 0 of A continues as lane 1 of B and as lane 0 of C; B's lane 0 is the added one.
    assert route.shifts == (0, -1, 0)
    assert route.lateral_index("B", 1, "A", 0) == 0
    assert route.lateral_index("B", 0, "A", 0) == -1
    assert route.lateral_index("C", 0, "B", 1) == 0
    assert route.lateral_index("B", 3, "C", 2) == 0
    assert route.lateral_index("A", 1, "B", 0) == 2
    ramp_lane = route.lateral_of(*_split(_via(merge[0], "R", "B", 0)))
    assert ramp_lane == -1


def _split(lane_id: str) -> tuple[str, int]:
    edge_id, lane = lane_id.rsplit("_", 1)
    return edge_id, int(lane)


def test_merge_masks(merge):
    net, route = merge
    a, j1 = _length(net, "A_0"), _length(net, _via(net, "A", "B", 0))
    b_end = a + j1 + _length(net, "B_0")
    assert a == pytest.approx(450.5) and b_end == pytest.approx(796.0)
    # Ego in A's right lane at 400 m: the added lane begins where A ends, 50.5 m ahead:
    # centre 325 + j + 0.5 >= 450.5  <=>  j >= 125.
    assert np.array_equal(
        road_mask(route, 400.0, 0, "A"), _mask_from([ALL, ALL, [(125, SPEC.tiles)]])
    )
    # Ego in B's lane 1 at 750 m: the lane to its right drops at 796 m:
    # 675.5 + j < 796 <=> j <= 120.
    ego_b = 750.0 - a - j1
    x = route.route_x("B", 1, ego_b)
    assert x == pytest.approx(750.0)
    assert np.array_equal(road_mask(route, x, 1, "B"), _mask_from([ALL, ALL, [(0, 121)]]))
    # Ego in B's lane 0 (the acceleration lane): nothing to its right, its own row ends at 796 m.
    assert np.array_equal(road_mask(route, x, 0, "B"), _mask_from([ALL, [(0, 121)], []]))


def test_merge_grid_by_hand(merge):
    """The grid the bridge builds at the lane drop equals a hand-written one."""
    net, route = merge
    ego_edge, ego_lane, ego_pos, ego_v = "B", 1, 750.0 - 453.82, 20.0
    ego_x = route.route_x(ego_edge, ego_lane, ego_pos)
    others = [  # (edge, lane, lane position, speed): right of the ego, ahead on C, left behind
        ("B", 0, ego_pos + 20.0, 15.0),
        ("C", 0, 30.0, 17.0),
        ("A", 1, 440.0, 19.0),
    ]
    views = [
        VehicleView(
            GRID_EGO_LANE + route.lateral_index(e, lane, ego_edge, ego_lane),
            route.route_x(e, lane, pos),
            5.0,
            v,
        )
        for e, lane, pos, v in others
    ]
    grid = build_grid(
        GRID_EGO_LANE,
        ego_x,
        ego_v,
        views,
        n_lanes=GRID_LANES,
        ego_length_m=5.0,
        road_mask=road_mask(route, ego_x, ego_lane, ego_edge),
    )
    expected = np.zeros(SPEC.shape, dtype=np.float32)
    expected[1, 70:75] = 20.0  # ego: front at tile 75, 5 m long
    expected[2, 90:95] = 15.0  # B_0, 20 m ahead of the ego in the lane to the right
    expected[2, 121:] = -1.0  # ... which ends at 796 m (46 m ahead of the ego)
    c_front = 804.0 + 30.0  # C_0 continues B_1, the ego's own lane: 84 m ahead
    expected[1, 154:159] = 17.0
    assert route.route_x("C", 0, 30.0) == pytest.approx(c_front)
    a_front = 440.0  # A_1 continues as B_2, left of the ego: 310 m behind, outside the grid
    assert route.route_x("A", 1, 440.0) == pytest.approx(a_front)
    np.testing.assert_array_equal(grid, expected)


def test_merge_lane_changes(merge):
    _, route = merge
    assert not lane_change_target_ok(route, "B", 1, -1)  # into the lane that ends
    assert lane_change_target_ok(route, "B", 2, -1)
    assert not lane_change_target_ok(route, "A", 0, -1)
    assert not lane_change_target_ok(route, "C", 2, +1)
    assert not lane_continues(route, "B", 0) and lane_continues(route, "B", 1)


# --------------------------------------------------------------------------- against SUMO itself


STEP_S = 0.1


def _fcd_steps(tools, net_file: Path, routes: Path, tmp: Path, end_s: int) -> dict[str, list]:
    """Drive the real sumo and collect each vehicle's (lane id, pos, speed) per step.

    Plain vTypes under the product's distribution id: without an action step of their own they
    move by exactly new speed x step (Euler) each step, which the route-x check relies on.
    """
    vtypes = tmp / "plain_vtypes.add.xml"
    vtypes.write_text(
        f'<additional><vTypeDistribution id="{MANUAL_DIST_ID}">'
        '<vType id="fast" maxSpeed="25" speedDev="0" sigma="0" probability="0.5"/>'
        '<vType id="slow" maxSpeed="18" speedDev="0" sigma="0" probability="0.5"/>'
        "</vTypeDistribution></additional>"
    )
    fcd = tmp / "fcd.xml"
    tools.run(
        "sumo",
        "-n",
        str(net_file),
        "-r",
        str(routes),
        "-a",
        str(vtypes),
        "--end",
        str(end_s),
        "--fcd-output",
        str(fcd),
        "--precision",
        "4",  # at SUMO's default 2 decimals the rounding alone can reach the 0.01 m tolerance
        "--no-step-log",
        "--seed",
        "1",
        "--step-length",
        str(STEP_S),
    )
    return tools.fcd_tracks(fcd)


@pytest.mark.parametrize("name", ["curve", "merge"])
def test_route_x_follows_sumo(nets, name, tmp_path, sumo_tools):
    """Each step a vehicle's route x grows by new speed x step (Euler), across every boundary.

    Short steps, so that cars are seen on the few metres of junction lanes too. The flows are
    the product's own (``write_variant``'s routes file), plus ramp cars on the merge.
    """
    net = load_network(nets[name])
    route = choose_route(net)
    files = write_variant(tmp_path, replace(SumoConfig(), net_file=nets[name]))
    assert files.route.edges == route.edges
    routes = files.routes
    if name == "merge":  # ramp traffic, to cross the ramp's junction lane
        routes.write_text(
            routes.read_text().replace(
                "</routes>",
                '    <flow id="ramp" type="slow" begin="0" end="30" period="3" from="R" to="C"'
                ' departLane="0" departSpeed="desired"/>\n</routes>',
            )
        )
    check_routes_file(net, routes)
    tracks = _fcd_steps(sumo_tools, nets[name], routes, tmp_path, 60)
    crossings, checked = set(), 0
    for track in tracks.values():
        prev = None
        for lane_id, pos, speed in track:
            edge_id, lane = _split(lane_id)
            x = route.route_x(edge_id, lane, pos)
            if x is not None and prev is not None:
                assert x - prev[0] == pytest.approx(speed * STEP_S, abs=0.01), (lane_id, prev[1])
                checked += 1
                if edge_id != prev[1]:
                    crossings.add((prev[1], edge_id))
            prev = None if x is None else (x, edge_id)
    assert checked > 200
    assert any(a.startswith(":") or b.startswith(":") for a, b in crossings)
    assert {e for pair in crossings for e in pair} >= set(route.edges)
    if name == "merge":  # a ramp car went from the ramp's junction lane onto B, checked
        assert (_split(_via(net, "R", "B", 0))[0], "B") in crossings


# --------------------------------------------------------------------------- traffic files


def test_generated_traffic_flows_along_the_route(nets, merge, tmp_path):
    """Without --routes the product writes one Bernoulli flow per entry lane along the route."""
    net, route = merge
    files = write_variant(tmp_path, replace(SumoConfig(), net_file=nets["merge"]))
    assert files.route.edges == route.edges and files.entry_lanes == (0, 1, 2)
    check_routes_file(net, files.routes)
    root = ET.parse(files.routes).getroot()
    (r,) = root.findall("route")
    assert (r.get("id"), r.get("edges")) == (ROUTE_ID, "A B C")
    flows = root.findall("flow")
    assert [f.get("departLane") for f in flows] == ["0", "1", "2"]
    for f in flows:
        assert (f.get("type"), f.get("route")) == (MANUAL_DIST_ID, ROUTE_ID)
        assert float(f.get("probability")) == pytest.approx(600.0 / 3600.0, abs=1e-6)


# --------------------------------------------------------------------------- bad input


def test_bad_network_files(nets, tmp_path):
    with pytest.raises(NetworkError, match="not found"):
        load_network(tmp_path / "nope.net.xml")
    garbage = tmp_path / "garbage.net.xml"
    garbage.write_text("this is not xml <<<")
    with pytest.raises(NetworkError, match="cannot read SUMO network"):
        load_network(garbage)
    routes_as_net = tmp_path / "routes.net.xml"
    routes_as_net.write_text('<routes><route id="r" edges="a b"/></routes>')
    with pytest.raises(NetworkError, match="no road edges"):
        load_network(routes_as_net)
    with pytest.raises(NetworkError, match="no edge with at least two lanes"):
        load_network(nets["one"])


TINY_NET = """<net{version}>
  <edge id="a" from="J0" to="J1">
    <lane id="a_0" index="0" speed="{speed}" length="100" shape="0,-4.8 100,-4.8"/>
    <lane id="a_1" index="1" speed="30" length="100" shape="0,-1.6 100,-1.6"/>
  </edge>
  <junction id="J0" type="dead_end" x="0" y="0" incLanes="" intLanes="" shape="0,0"/>
  <junction id="J1" type="dead_end" x="100" y="0" incLanes="a_0 a_1" intLanes="" shape="100,0"/>
</net>
"""


def test_malformed_net_names_the_file_and_the_problem(tmp_path):
    """Not sumolib's bare ``KeyError: 'version'``: the file, line, element and attribute."""
    good = tmp_path / "good.net.xml"
    good.write_text(TINY_NET.format(version=' version="1.20"', speed="30"))
    assert [e.getID() for e in load_network(good).getEdges(withInternal=False)] == ["a"]
    no_version = tmp_path / "no_version.net.xml"
    no_version.write_text(TINY_NET.format(version="", speed="30"))
    with pytest.raises(NetworkError) as exc:
        load_network(no_version)
    assert str(exc.value) == (
        f"cannot read SUMO network {no_version}: line 1, <net>: missing required attribute "
        "'version'"
    )
    bad_speed = tmp_path / "bad_speed.net.xml"
    bad_speed.write_text(TINY_NET.format(version=' version="1.20"', speed="fast"))
    with pytest.raises(NetworkError, match=r"bad_speed\.net\.xml: line 3, <lane>: bad attribute"):
        load_network(bad_speed)
    cut = tmp_path / "cut.net.xml"
    cut.write_text(TINY_NET.format(version=' version="1.20"', speed="30")[:200])
    with pytest.raises(NetworkError, match=r"cut\.net\.xml: not well-formed XML at line \d+"):
        load_network(cut)


def test_ring_needs_an_explicit_route(tmp_path, sumo_tools):
    ring = sumo_tools.plain(
        tmp_path,
        "ring",
        '<node id="p" x="0" y="0"/><node id="q" x="300" y="0"/><node id="s" x="150" y="200"/>',
        '<edge id="pq" from="p" to="q" numLanes="2"/><edge id="qs" from="q" to="s" numLanes="2"/>'
        '<edge id="sp" from="s" to="p" numLanes="2"/>',
    )
    net = load_network(ring)
    with pytest.raises(NetworkError, match="closed loops.*--route"):
        choose_route(net)
    assert choose_route(net, ["pq", "qs", "sp"]).edges == ("pq", "qs", "sp")


def test_bad_routes(nets):
    net = load_network(nets["merge"])
    with pytest.raises(NetworkError, match="'Z' does not exist"):
        choose_route(net, ["A", "Z"])
    with pytest.raises(NetworkError, match="'A' and 'C' are not connected"):
        choose_route(net, ["A", "C"])
    with pytest.raises(NetworkError, match="'C' and 'A' are not connected"):
        choose_route(net, ["C", "A"])
    with pytest.raises(NetworkError, match="appears twice"):
        choose_route(net, ["A", "A"])
    with pytest.raises(NetworkError, match="empty"):
        choose_route(net, [])
    with pytest.raises(NetworkError, match="internal"):
        choose_route(net, [_split(_via(net, "A", "B", 0))[0]])


def test_bad_routes_file(nets, tmp_path):
    net = load_network(nets["merge"])
    with pytest.raises(NetworkError, match="routes file not found"):
        check_routes_file(net, tmp_path / "none.rou.xml")
    bad = tmp_path / "bad.rou.xml"
    bad.write_text('<routes><route id="r1" edges="A B"/><route id="r2" edges="A Q C"/></routes>')
    with pytest.raises(NetworkError, match=r"<route id='r2'> references edge 'Q'"):
        check_routes_file(net, bad)
    bad.write_text('<routes><trip id="t" from="A" to="nowhere"/></routes>')
    with pytest.raises(NetworkError, match="'nowhere'"):
        check_routes_file(net, bad)
    bad.write_text("<routes><flow")
    with pytest.raises(NetworkError, match="cannot read routes file"):
        check_routes_file(net, bad)
