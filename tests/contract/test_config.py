"""The contract's typed configuration: derived sizes worked by hand, the records' fields, and
frozen values."""

import dataclasses

import pytest

from agent.contract.config import TRAJECTORY_FIELDS, DrivingConfig, GridSpec, RewardWeights


def test_the_grid_is_3_by_175_one_metre_tiles():
    g = GridSpec()
    assert (g.tiles, g.shape, g.size) == (175, (3, 175), 525)  # 75 m behind + 100 m ahead
    half = GridSpec(tile_m=0.5)
    assert (half.tiles, half.size) == (350, 1050)


def test_the_grid_as_a_dict_rebuilds_it():
    g = GridSpec(behind_m=50, ahead_m=80, stopped_value=0.1)
    d = g.as_dict()
    assert d["tiles"] == 130
    assert GridSpec(**{k: v for k, v in d.items() if k != "tiles"}) == g


def test_the_weights_are_listed_in_the_order_of_eq_5():
    w = RewardWeights(danger=1, speed=2, collision=3, acceleration=4, lane_change=5)
    assert w.as_list() == [1, 2, 3, 4, 5]


def test_a_trajectory_header_states_the_contracts_fields():
    cfg = DrivingConfig(delta0_m=3.0, weights=RewardWeights(collision=10.0))
    fields = cfg.trajectory_fields()
    assert tuple(fields) == TRAJECTORY_FIELDS
    assert fields["delta0_m"] == 3.0 and fields["weights"][2] == 10.0
    assert cfg.as_dict()["grid"] == GridSpec().as_dict()


def test_configs_are_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        DrivingConfig().delta0_m = 1.0  # type: ignore[misc]
    with pytest.raises(dataclasses.FrozenInstanceError):
        GridSpec().rows = 5  # type: ignore[misc]
