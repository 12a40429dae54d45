"""``freeway scenario`` on networks made in the tests: 4 lanes, 2 lanes, a curve, a merge + drop.

The networks are those of ``conftest.nets`` (netgenerate/netconvert). Grids are built by the real
bridge on hand-placed scenes in the real SUMO and compared with grids written by hand from the
geometry given to netconvert (and the lane/junction lengths it wrote, read from the .net.xml).
"""

import json
from pathlib import Path

import numpy as np
import pytest

from agent.cli import main
from agent.contract import Action

TILES = 175


def _scenario(net: Path, out: Path, policy: str, model: Path, *extra: str) -> list[str]:
    argv = ["scenario", "--net", str(net), "--policy", policy, "--episodes", "2", "--seed", "4"]
    return [*argv, "--out", str(out), "--model", str(model), *extra]


def _exit(argv: list[str], capsys) -> tuple[int, str]:
    with pytest.raises(SystemExit) as exc:
        main(argv)
    return exc.value.code, capsys.readouterr().err


# --------------------------------------------------------------------------- batches run through

ROUTES = {
    "four": ["A0B0", "B0C0"],
    "two": ["A0B0"],
    "curve": ["E1", "E2", "E3"],
    "merge": ["A", "B", "C"],
}


@pytest.mark.parametrize("name", ["four", "two", "curve", "merge"])
def test_batch_runs_through_and_reports_the_route(name, nets, tmp_path, model_path):
    for policy in ("rl", "sumo-default"):
        out = tmp_path / policy
        assert main(_scenario(nets[name], out, policy, model_path, "--trajectories")) == 0
        summary = json.loads((out / "summary.json").read_text())
        (row,) = summary["rows"]
        assert row["policy"] == policy and row["episodes"] == 2
        assert row["condition"]["net"] == f"{name}.net.xml"
        assert summary["route"]["edges"] == ROUTES[name]
        assert row["km"] > 0 and row["collisions_per_km"] == row["collisions"] / row["km"]
        records = [json.loads(line) for line in (out / "episodes.jsonl").read_text().splitlines()]
        assert len(records) == 2
        for r in records:
            assert r["end"] in ("time", "collision", "route_end")
            assert 0 < r["distance_km"] <= summary["route"]["length_m"] / 1000 + 1e-9
            assert 1 <= r["steps"] <= 60
            # one state per second driven and the final one, also when the route ends
            traj = json.loads((out / "trajectories" / f"{r['episode']}.json").read_text())
            assert [s["t"] for s in traj["steps"]] == [float(t) for t in range(r["steps"] + 1)]
        assert not (out / "failures.jsonl").exists() or not (out / "failures.jsonl").read_text()


def test_explicit_route_and_own_routes_file(nets, tmp_path, model_path):
    """--route B,C and the user's own traffic, ramp flow included (with SUMO's default vType)."""
    routes = tmp_path / "own.rou.xml"
    routes.write_text(
        "<routes>"
        '<flow id="main" begin="0" end="200" vehsPerHour="1800" from="A" to="C"'
        ' departLane="random" departSpeed="max"/>'
        '<flow id="ramp" begin="0" end="200" vehsPerHour="300" from="R" to="C"'
        ' departLane="0" departSpeed="max"/>'
        "</routes>"
    )
    out = tmp_path / "own"
    argv = _scenario(nets["merge"], out, "sumo-default", model_path, "--route", "B,C")
    assert main([*argv, "--routes", str(routes)]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["route"]["edges"] == ["B", "C"]
    assert summary["route"]["routes_file"] == str(routes)
    assert summary["rows"][0]["episodes"] == 2


# --------------------------------------------------------------------------- hand-computed grids


def test_grid_at_the_lane_drop(nets, scene_on):
    """Merge network: A (3 lanes) -> B (4 lanes, lane 0 from the ramp, dropped) -> C (3 lanes).

    Route x: A_0 is 450.5 m, the junction A->B 3.32 m, B 342.18 m (ends at 796.0), the junction
    B->C 8.0 m (C starts at 804.0). The ego is in B's lane 1 (route lane 0, it continues as C_0)
    with its front at x = 750 (lane position 296.18): the window is [675, 850).
    """
    s = scene_on(nets["merge"])
    assert s.route.starts_m == pytest.approx((0.0, 453.82, 804.0), abs=0.01)
    s.place("right", 0, 316.18, 15.0, edge="B")  # x 770, B_0 (the lane that ends at 796)
    s.place("ahead", 0, 30.0, 17.0, edge="C")  # x 834, C_0: the ego's own lane continued
    s.place("left", 2, 266.18, 19.0, edge="B")  # x 720, one lane left, behind the ego
    s.place("two_left", 3, 306.18, 14.0, edge="B")  # two lanes left: not in the grid
    obs = s.start(lane=1, front_m=296.18, speed_mps=20.0, edge="B")
    assert obs.x_m == pytest.approx(750.0, abs=1e-6)
    expected = np.zeros((3, TILES), dtype=np.float32)
    expected[1, 70:75] = 20.0  # the ego: front at tile 75, 5 m long
    expected[2, 90:95] = 15.0  # [765, 770)
    expected[2, 121:] = -1.0  # the right lane ends at 796: tile centres 675.5 + j >= 796
    expected[1, 154:159] = 17.0  # [829, 834), across the junction
    expected[0, 40:45] = 19.0  # [715, 720)
    np.testing.assert_array_equal(obs.grid, expected)
    # A lane change into the lane that ends is infeasible: kept, not counted.
    out = s.episode.step(int(Action.LANE_RIGHT))
    assert out.applied == Action.KEEP and s.episode.stats.lane_changes == 0
    assert s.episode.last.ego.lane == 1


def test_grid_on_the_two_lane_road(nets, scene_on):
    """2-lane road A0B0, 300 m, limit 13.89 m/s: from lane 0 there is no lane to the right."""
    s = scene_on(nets["two"])
    s.place("left", 1, 170.0, 11.0)  # [165, 170): tiles 90..94 of row 0
    s.place("behind", 0, 100.0, 12.5)  # [95, 100): tiles 20..24 of row 1
    obs = s.start(lane=0, front_m=150.0, speed_mps=13.0)
    expected = np.zeros((3, TILES), dtype=np.float32)
    expected[0, 90:95] = 11.0
    expected[1, 20:25] = 12.5
    expected[1, 70:75] = 13.0
    expected[2, :] = -1.0
    np.testing.assert_array_equal(obs.grid, expected)
    out = s.episode.step(int(Action.LANE_RIGHT))  # off the road: kept
    assert out.applied == Action.KEEP
    out = s.episode.step(int(Action.LANE_LEFT))
    assert out.applied == Action.LANE_LEFT and s.episode.last.ego.lane == 1
    assert s.episode.stats.lane_changes == 1
    assert (s.episode.last.grid[0] == -1).all() and (s.episode.last.grid[2] != -1).all()


def test_grid_on_the_four_lane_road_shows_three_lanes(nets, scene_on):
    """4 lanes: the ego in lane 2 sees lanes 3, 2, 1; lane 0 is not shown."""
    s = scene_on(nets["four"])
    s.place("l3", 3, 120.0, 11.0)  # tiles 90..94 of row 0
    s.place("l1", 1, 60.0, 12.0)  # [55, 60): tiles 30..34 of row 2
    s.place("l0", 0, 110.0, 12.5)  # two lanes right: not shown
    obs = s.start(lane=2, front_m=100.0, speed_mps=13.0)
    expected = np.zeros((3, TILES), dtype=np.float32)
    expected[0, 90:95] = 11.0
    expected[1, 70:75] = 13.0
    expected[2, 30:35] = 12.0
    np.testing.assert_array_equal(obs.grid, expected)


# --------------------------------------------------------------------------- bad input


def _bad(nets, tmp_path, capsys, net: str, *extra: str) -> str:
    argv = ["scenario", "--net", str(nets[net]), "--policy", "sumo-manual", "--episodes", "1"]
    code, err = _exit([*argv, "--out", str(tmp_path / "out"), *extra], capsys)
    assert code == 2, err
    return err


def test_no_multilane_edge_exits_2(nets, tmp_path, capsys):
    assert "no edge with at least two lanes" in _bad(nets, tmp_path, capsys, "one")


def test_unconnected_route_exits_2(nets, tmp_path, capsys):
    err = _bad(nets, tmp_path, capsys, "merge", "--route", "A,C")
    assert "'A' and 'C' are not connected" in err


def test_unknown_edge_exits_2(nets, tmp_path, capsys):
    assert "'Z' does not exist" in _bad(nets, tmp_path, capsys, "merge", "--route", "A,Z")


def test_routes_file_with_unknown_edges_exits_2(nets, tmp_path, capsys):
    routes = tmp_path / "bad.rou.xml"
    routes.write_text('<routes><route id="r" edges="A B Q"/></routes>')
    err = _bad(nets, tmp_path, capsys, "merge", "--routes", str(routes))
    assert "<route id='r'> references edge 'Q'" in err and str(routes) in err
    routes.write_text('<routes><vType id="slow"/></routes>')
    err = _bad(nets, tmp_path, capsys, "merge", "--routes", str(routes))
    assert "<vType id='slow'> clashes" in err
    err = _bad(nets, tmp_path, capsys, "merge", "--routes", str(tmp_path / "none.rou.xml"))
    assert "routes file not found" in err
