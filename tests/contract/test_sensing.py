"""The sensing window: one rule, what the grid paints, the same in numpy, Python and numba."""

import numpy as np
import pytest

from agent.contract.config import GridSpec
from agent.contract.grid import VehicleView, build_grid
from agent.contract.sensing import SensedScene, in_window
from agent.sim.dp import in_window_compiled

G = GridSpec()
LENGTH = 5.0


@pytest.mark.parametrize(
    ("rel", "seen"),
    [
        (104.99, True),  # its rear 99.99 m ahead: inside
        (105.0, False),  # its rear on the window's front edge
        (-74.99, True),  # its front just inside the back edge
        (-75.0, False),  # its front on the back edge
        (0.0, True),
    ],
)
def test_the_edges_by_hand(rel, seen):
    assert in_window(rel, LENGTH, G.ahead_m, G.behind_m) is seen


def test_the_grid_paints_exactly_the_vehicles_in_the_window():
    rng = np.random.default_rng(0)
    # ego front at 500 m; the others spread well past both edges, many within a tile of them
    rels = np.concatenate([rng.uniform(-90, 120, 400), G.ahead_m + LENGTH + rng.normal(0, 0.3, 50)])
    rels = np.concatenate([rels, -G.behind_m + rng.normal(0, 0.3, 50)])
    painted = [
        bool(
            (build_grid(1, 500.0, 20.0, [VehicleView(2, 500.0 + r, LENGTH, 10.0)])[0] == 10.0).any()
        )
        for r in rels
    ]
    assert painted == list(in_window(rels, LENGTH, G.ahead_m, G.behind_m))


def test_python_numpy_and_the_compiled_twin_agree():
    rels = np.random.default_rng(1).uniform(-100, 130, 300)
    as_array = in_window(rels, LENGTH, float(G.ahead_m), float(G.behind_m))
    one_by_one = [in_window(float(r), LENGTH, G.ahead_m, G.behind_m) for r in rels]
    compiled = [
        in_window_compiled(float(r), LENGTH, float(G.ahead_m), float(G.behind_m)) for r in rels
    ]
    assert list(as_array) == one_by_one == compiled
    assert 0 < as_array.sum() < len(rels)


def test_a_scenes_front_bounds_come_together():
    """A tracked scene has both bounds or neither: one alone would leave its spans half the
    tracker's and half the sensor's, so it is refused, naming the one given."""
    one, row = np.ones(1), np.ones((1, 1))
    fields = dict(
        ego_lane=one, ego_speed_mps=one, n_lanes=3 * one, steps_left=one, lane=row,
        front_m=row, speed_mps=row, length_m=5 * row, sensed=row.astype(bool),
    )  # fmt: skip
    assert SensedScene(**fields, front_lo_m=0.9 * row, front_hi_m=1.1 * row).spans(0, 0.1)[0] == 0.9
    with pytest.raises(ValueError, match="front_lo_m was given without the other"):
        SensedScene(**fields, front_lo_m=0.9 * row)
    with pytest.raises(ValueError, match="front_hi_m was given without the other"):
        SensedScene(**fields, front_hi_m=1.1 * row)
