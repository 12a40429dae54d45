"""The tile grid: hand-placed scenes against hand-computed tiles."""

import numpy as np
import pytest

from agent.contract import GridSpec, build_grid
from agent.contract.grid import VehicleView


def test_shape_ego_tiles_and_off_road_rows():
    grid = build_grid(ego_lane=0, ego_front_m=100.0, ego_speed_mps=20.0, vehicles=[], n_lanes=3)
    assert grid.shape == GridSpec().shape == (3, 175)
    # Ego in the rightmost lane: the row to its right (row 2) is off the road.
    assert (grid[2] == -1).all()
    assert (grid[0] == 0).all()
    # Ego front at tile 75: its 5 m cover tiles 70..74 of the middle row.
    assert np.flatnonzero(grid[1]).tolist() == [70, 71, 72, 73, 74]
    assert (grid[1, 70:75] == 20.0).all()


def test_vehicles_land_on_the_tiles_beneath_them():
    vehicles = [
        VehicleView(lane=2, front_m=110.5, length_m=5.0, speed_mps=15.0),  # left, ahead
        VehicleView(lane=1, front_m=60.0, length_m=4.0, speed_mps=12.0),  # own lane, behind
        VehicleView(lane=0, front_m=300.0, length_m=5.0, speed_mps=13.0),  # out of range
    ]
    grid = build_grid(1, 100.0, 21.0, vehicles, n_lanes=3)
    # Left vehicle spans [105.5, 110.5] -> relative [80.5, 85.5] -> tiles 80..85.
    assert np.flatnonzero(grid[0]).tolist() == list(range(80, 86))
    assert (grid[0, 80:86] == 15.0).all()
    # Own-lane vehicle spans [56, 60] -> relative [31, 35] -> tiles 31..34.
    assert (grid[1, 31:35] == 12.0).all() and grid[1, 30] == 0 and grid[1, 35] == 0
    assert (grid[2] == 0).all()


def test_vehicle_cut_by_the_window_edge():
    v = [VehicleView(lane=1, front_m=202.0, length_m=5.0, speed_mps=9.0)]  # spans 197..202
    grid = build_grid(1, 100.0, 20.0, v)
    assert (grid[1, 172:175] == 9.0).all() and grid[1, 171] == 0  # 197-100+75 = 172


def test_road_mask_marks_missing_lanes():
    mask = np.ones((3, 175), dtype=bool)
    mask[0, 100:] = False  # the left lane ends 25 m ahead
    grid = build_grid(1, 0.0, 20.0, [], road_mask=mask)
    assert (grid[0, 100:] == -1).all() and (grid[0, :100] == 0).all()


@pytest.mark.parametrize("lane,expected_off", [(0, 2), (2, 0)])
def test_off_road_row_follows_the_ego_lane(lane, expected_off):
    grid = build_grid(lane, 0.0, 20.0, [], n_lanes=3)
    assert (grid[expected_off] == -1).all()
    assert sum((row == -1).all() for row in grid) == 1
