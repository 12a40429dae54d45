"""The contract's collision test, exact in continuous time: against hand-worked parabolas and
against the kinematics sampled densely."""

import numpy as np
import pytest

from agent.contract.collision import meets, parabola_range, step_range

REACH = 5.0 + 2.0  # a collision: fronts within a car's length + delta0 of each other


@pytest.mark.parametrize(
    "g0, dv, half_a, t0, t1, expected",
    [
        (0.0, 2.0, 1.0, 0.0, 2.0, (0.0, 1.0)),  # 2t - t^2: 0 at both ends, 1 at the vertex t=1
        (0.0, 2.0, 1.0, 0.0, 0.5, (0.0, 0.75)),  # the vertex lies beyond the interval
        (3.0, -4.0, 0.0, 0.0, 1.0, (-1.0, 3.0)),  # a line: its ends
        (0.0, -2.0, -1.0, 0.0, 3.0, (-1.0, 3.0)),  # -2t + t^2: -1 at t=1, 3 at t=3
        (5.0, 0.0, 0.0, 0.0, 1.0, (5.0, 5.0)),  # standing still relative to each other
    ],
)
def test_parabola_range_by_hand(g0, dv, half_a, t0, t1, expected):
    assert parabola_range(g0, dv, half_a, t0, t1) == pytest.approx(expected)


def test_a_crash_between_two_samples_is_found():
    """At 30 m/s towards a stopped car, 10 m of gap (fronts 15 m apart): the samples at 0 s
    and 1 s see +10 m and a car passed through; within the second they met."""
    lo, hi = step_range(0.0, 0.0, 30.0, 0.0, 0.0, 1.0)  # its front relative to the ego's start
    assert (lo, hi) == (-30.0, 0.0)
    assert meets(-15.0, lo, hi, REACH)
    assert not meets(-40.0, lo, hi, REACH)  # 35 m of gap: it stops short of 2 m


def test_a_gap_of_exactly_delta0_is_a_collision():
    """f(delta) >= 1 at delta = delta0: both fronts 7 m apart, same speed."""
    lo, hi = step_range(7.0, 15.0, 15.0, 0.0, 0.0, 1.0)
    assert meets(0.0, lo, hi, REACH)  # 2 m behind the car
    assert not meets(-1e-9, lo, hi, REACH)
    assert meets(14.0, lo, hi, REACH) and not meets(14.0 + 1e-9, lo, hi, REACH)  # 2 m ahead


def test_agrees_with_the_kinematics_sampled_densely():
    """Random steps: an ego (speed, acceleration) against an obstacle (speed) held for the
    step; a collision is a moment the fronts are within REACH. Cases within 1 cm of the edge
    are left out, as a 10 000-point sampling cannot settle them."""
    rng = np.random.default_rng(0)
    tau = np.linspace(0.0, 1.0, 10_001)
    checked = hits = 0
    for _ in range(2_000):
        x = rng.uniform(-40, 40)
        front0, v_other, v_ego = rng.uniform(-40, 40), rng.uniform(0, 30), rng.uniform(0, 30)
        a_ego = rng.choice([-9.0, -2.0, -1.0, 0.0, 1.0, 2.0])
        ego = x + v_ego * tau + 0.5 * a_ego * tau * tau
        other = front0 + v_other * tau
        closest = np.abs(other - ego).min()
        if abs(closest - REACH) < 0.01:
            continue
        lo, hi = step_range(front0, v_other, v_ego, a_ego, 0.0, 1.0)
        assert meets(x, lo, hi, REACH) == (closest <= REACH), (x, front0, v_other, v_ego, a_ego)
        checked += 1
        hits += closest <= REACH
    assert checked > 1_900 and 200 < hits < checked - 200  # both outcomes, often
