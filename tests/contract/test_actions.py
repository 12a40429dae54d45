"""The seven actions and the supervisor's emergency brake: labels, and what each does to the
ego's speed and lane in a step."""

import numpy as np
import pytest

from agent.contract.actions import (
    ACTION_NAMES,
    BRAKES,
    EMERGENCY_BRAKE,
    SUPERVISOR_ACTION_NAMES,
    Action,
    is_brake,
    step_acceleration,
    step_lane_delta,
)
from agent.contract.feasible import applied_actions


def test_labels_round_trip_and_an_unknown_label_names_the_choices():
    for action in Action:
        assert Action.from_label(action.label) is action
    assert [a.label for a in Action] == list(ACTION_NAMES)
    with pytest.raises(ValueError, match="unknown action 'brake'.*lane_left"):
        Action.from_label("brake")


def test_each_action_holds_its_acceleration_and_lane_change():
    """The paper's seven: +-1 and +-2 m/s^2, lane changes at constant speed; left is +1
    because SUMO counts lanes from the right."""
    actions = np.arange(7)
    speeds = np.full(7, 15.0)
    assert step_acceleration(actions, speeds, 1.0).tolist() == [0, 0, 1, 2, -1, -2, 0]
    assert step_lane_delta(actions).tolist() == [1, -1, 0, 0, 0, 0, 0]


def test_the_actions_come_in_mirrored_pairs():
    """Left and right change lanes oppositely at the same speed; accelerating and decelerating
    by the same step are opposite."""
    a = step_acceleration(np.arange(7), np.full(7, 10.0), 1.0)
    d = step_lane_delta(np.arange(7))
    assert d[Action.LANE_LEFT] == -d[Action.LANE_RIGHT] and a[0] == a[1] == 0.0
    assert a[Action.ACCELERATE_1] == -a[Action.DECELERATE_1]
    assert a[Action.ACCELERATE_2] == -a[Action.DECELERATE_2]


@pytest.mark.parametrize(
    "speed, step_s, accel",
    [
        (15.0, 1.0, -9.0),  # the full 9 m/s^2
        (9.0, 1.0, -9.0),  # stops exactly at the second's end
        (4.0, 1.0, -4.0),  # stops at the end: 4 m/s^2, not 9 (it would reverse)
        (0.0, 1.0, 0.0),  # stopped stays stopped
        (4.0, 0.5, -8.0),  # half a second: 8 m/s^2 takes 4 m/s off in it
        (6.0, 0.5, -9.0),
    ],
)
def test_the_emergency_brake_stops_at_zero_never_reversing(speed, step_s, accel):
    got = step_acceleration(np.array([EMERGENCY_BRAKE]), np.array([speed]), step_s)
    assert got.tolist() == [pytest.approx(accel)]
    assert speed + got[0] * step_s >= 0.0
    assert step_lane_delta(np.array([EMERGENCY_BRAKE])).tolist() == [0]


def test_a_batch_mixes_the_emergency_brake_with_the_seven():
    actions = np.array([EMERGENCY_BRAKE, int(Action.ACCELERATE_2), EMERGENCY_BRAKE])
    got = step_acceleration(actions, np.array([20.0, 20.0, 3.0]), 1.0)
    assert got.tolist() == [-9.0, 2.0, -3.0]
    assert SUPERVISOR_ACTION_NAMES[EMERGENCY_BRAKE] == "emergency_brake"
    assert SUPERVISOR_ACTION_NAMES[: len(ACTION_NAMES)] == ACTION_NAMES


def test_the_lighter_brakes_hold_their_whole_step_and_stop_at_zero():
    """brake_3 to brake_8 (actions 8-13): their deceleration for the step, less where the ego
    stops first; they keep the lane, and act even where the grid allows no high-level action."""
    names = [SUPERVISOR_ACTION_NAMES[a] for a in BRAKES]
    assert names == ["emergency_brake", *(f"brake_{d}" for d in range(3, 9))]
    lighter = np.array(BRAKES[1:])
    assert step_acceleration(lighter, np.full(6, 20.0), 1.0).tolist() == [-3, -4, -5, -6, -7, -8]
    assert step_acceleration(lighter, np.full(6, 4.0), 1.0).tolist() == [-3] + [-4] * 5
    assert step_lane_delta(lighter).tolist() == [0] * 6
    assert is_brake(np.array([6, 7, 8, 13])).tolist() == [False, True, True, True]
    nothing = np.zeros((4, 7), dtype=bool)  # no high-level action feasible: each acts as keep
    got = applied_actions(np.array([int(Action.LANE_LEFT), 7, 8, 13]), nothing)
    assert got.tolist() == [int(Action.KEEP), 7, 8, 13]
