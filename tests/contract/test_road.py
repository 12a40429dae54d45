"""What an env knows beyond the grid: the open road's defaults, a subset of scenes, and a
vector env's info merged slot by slot after a partial reset."""

import numpy as np

from agent.contract.road import NUMBERS, RoadContext


def test_the_open_road_has_no_limit_others_that_keep_speed_and_an_exact_sensor():
    road = RoadContext.open_road(2)
    assert road.speed_limit_mps.tolist() == [np.inf, np.inf]
    assert np.isnan(road.others_decel_mps2).all() and road.position_error.tolist() == [0, 0]
    assert np.isnan(road.leaders_decel_mps2).all() and np.isnan(road.others_accel_mps2).all()
    assert road.recent_lane_change.tolist() == [0, 0]
    assert road.lane_change_age_s.tolist() == [np.inf, np.inf]
    assert road.action_mask is None


def test_rows_keeps_the_chosen_scenes_of_every_field():
    mask = np.eye(3, 7, dtype=bool)
    road = RoadContext(
        np.array([30.0, 25.0, 20.0]),
        np.array([4.5, 4.0, 3.5]),
        np.array([0.0, 0.05, 0.1]),
        action_mask=mask,
        recent_lane_change=np.array([1.0, 0.0, -1.0]),
    )
    sub = road.rows(np.array([2, 0]))
    assert sub.speed_limit_mps.tolist() == [20.0, 30.0]
    assert sub.others_decel_mps2.tolist() == [3.5, 4.5]
    assert sub.position_error.tolist() == [0.1, 0.0]
    assert sub.recent_lane_change.tolist() == [-1.0, 1.0]
    np.testing.assert_array_equal(sub.action_mask, mask[[2, 0]])
    assert np.isinf(sub.lane_change_age_s).all()


def test_an_info_updates_only_the_slots_it_covers():
    """After a partial reset gymnasium marks the slots reset (``_road``, ``_action_mask``):
    the others keep what they had."""
    road = RoadContext.from_info(
        {"road": {"speed_limit_mps": np.array([30.0, 30.0]), "position_error": 0.1}}, 2
    )
    assert road.speed_limit_mps.tolist() == [30.0, 30.0]
    assert road.position_error.tolist() == [0.1, 0.1]  # one number for every slot
    mask = np.ones((2, 7), dtype=bool)
    road = road.updated({"action_mask": mask})
    info = {
        "road": {"speed_limit_mps": np.array([20.0, 25.0])},
        "_road": np.array([False, True]),
        "action_mask": np.zeros((2, 7), dtype=bool),
        "_action_mask": np.array([False, True]),
    }
    new = road.updated(info)
    assert new.speed_limit_mps.tolist() == [30.0, 25.0]
    assert new.action_mask[0].all() and not new.action_mask[1].any()
    assert road.speed_limit_mps.tolist() == [30.0, 30.0]  # the old context is left alone
    assert set(NUMBERS) >= {"speed_limit_mps", "recent_lane_change"}


def test_an_info_without_a_road_changes_nothing():
    road = RoadContext.open_road(3)
    same = road.updated({})
    for name in NUMBERS:
        np.testing.assert_array_equal(getattr(same, name), getattr(road, name))
    assert same.action_mask is None
