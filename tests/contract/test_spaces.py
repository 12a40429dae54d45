"""The observation space every env declares holds every grid the one builder makes, and
nothing outside the tile values the service accepts."""

import numpy as np

from agent.contract import DrivingConfig, GridSpec, build_grid
from agent.contract.grid import VehicleView
from agent.contract.spaces import observation_space


def test_the_space_is_the_flat_grid_of_the_contract():
    space = observation_space(DrivingConfig())
    assert space.shape == (3 * 175,) and space.dtype == np.float32
    assert float(space.low.min()) == -1.0 and float(space.high.max()) == 60.0


def test_built_grids_lie_in_it_and_out_of_range_tiles_do_not():
    space = observation_space(DrivingConfig())
    cars = [VehicleView(0, 40.0, 5.0, 25.0), VehicleView(1, -20.0, 5.0, 0.0)]
    grid = build_grid(0, 0.0, 18.0, cars, n_lanes=3).reshape(-1)  # row 2 off the road
    assert (grid == -1.0).any() and (grid == 25.0).any()
    assert space.contains(grid)
    for bad in (60.5, -1.5):
        g = grid.copy()
        g[10] = bad
        assert not space.contains(g)
    assert not space.contains(grid[:-1])


def test_another_grid_spec_gives_another_space():
    cfg = DrivingConfig(grid=GridSpec(behind_m=50, ahead_m=50, max_value=40.0))
    space = observation_space(cfg)
    assert space.shape == (300,) and float(space.high.max()) == 40.0
