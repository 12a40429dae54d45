"""The summary rows' 95 % intervals: Wilson for collision rates, normal for mean speeds and for
the pooled share of steps at the desired speed."""

import math
from dataclasses import replace

import numpy as np
import pytest

from agent.evaluation.results import (
    EpisodeRecord,
    desired_speed_text,
    mean_interval,
    ratio_interval,
    speed_text,
    summarize,
    wilson_interval_pct,
)


def test_wilson_interval_matches_published_values():
    # 3 of 100: 1.03 % to 8.45 % (the textbook Wilson score interval at 95 %).
    low, high = wilson_interval_pct(3, 100)
    assert low == pytest.approx(1.0255, abs=1e-3) and high == pytest.approx(8.4519, abs=1e-3)
    # No collision in 100 episodes still allows a rate of z^2 / (n + z^2) = 3.7 %.
    assert wilson_interval_pct(0, 100) == [0.0, pytest.approx(100 * 3.8415 / 103.8415, abs=1e-3)]
    assert wilson_interval_pct(100, 100)[1] == 100.0
    for k in range(0, 11):
        low, high = wilson_interval_pct(k, 10)
        assert 0.0 <= low <= 100 * k / 10 <= high <= 100.0


def test_wilson_interval_refuses_no_episodes():
    with pytest.raises(ValueError, match="at least one episode"):
        wilson_interval_pct(0, 0)


def test_mean_interval_is_mean_plus_minus_1_96_standard_errors():
    low, high = mean_interval([1.0, 2.0, 3.0])
    half = 1.959964 * 1.0 / math.sqrt(3)
    assert (low, high) == (pytest.approx(2 - half), pytest.approx(2 + half))
    assert mean_interval([20.0]) is None
    assert mean_interval([20.0, 20.0]) == [20.0, 20.0]


def test_ratio_interval_with_equal_denominators_is_the_mean_interval_of_the_ratios():
    shares = [0.2, 0.5, 0.9, 0.4, 0.7]
    steps = [60.0] * 5
    assert ratio_interval([60 * s for s in shares], steps) == pytest.approx(mean_interval(shares))
    assert ratio_interval([3.0], [60.0]) is None and ratio_interval([0.0, 0.0], [0.0, 0.0]) is None


def test_ratio_interval_weighs_episodes_by_their_steps_by_hand():
    # 30 of 60 and 20 of 20 steps: R = 50 / 80 = 0.625; residuals 30 - 37.5 = -7.5 and
    # 20 - 12.5 = 7.5, s = 10.6066, mean steps 40: half = 1.96 x 10.6066 / (sqrt(2) x 40).
    low, high = ratio_interval([30.0, 20.0], [60.0, 20.0])
    half = 1.959964 * math.sqrt(112.5) / (math.sqrt(2) * 40)
    assert (low, high) == (pytest.approx(0.625 - half), pytest.approx(0.625 + half))


def test_ratio_interval_covers_like_a_bootstrap_of_episodes():
    """Episodes of 10 to 60 steps (collisions end some early), each a share of its steps at
    the desired speed: the interval's half-width is the bootstrap's to within 10 %."""
    rng = np.random.default_rng(0)
    steps = rng.integers(10, 61, 300).astype(float)
    shares = np.clip(rng.normal(0.5, 0.25, 300) + (steps - 35) / 200, 0, 1)
    at = np.round(shares * steps)
    low, high = ratio_interval(list(at), list(steps))
    picks = rng.integers(0, 300, (4000, 300))
    boot = at[picks].sum(1) / steps[picks].sum(1)
    assert low < at.sum() / steps.sum() < high
    assert (high - low) == pytest.approx(
        np.percentile(boot, 97.5) - np.percentile(boot, 2.5), rel=0.1
    )


def _record(i: int, collisions: int, speed: float) -> EpisodeRecord:
    return EpisodeRecord(
        episode=f"e{i}",
        seed=0,
        policy="rl",
        condition={"entry_interval_s": 2.0, "noise": 0.0},
        steps=60,
        collisions=collisions,
        lane_changes=1,
        desired_speed_pct=50.0,
        mean_speed_mps=speed,
        ret=-1.0,
    )


def test_summary_rows_carry_both_intervals():
    records = [_record(i, int(i < 2), 20.0 + (i % 2)) for i in range(20)]
    (row,) = summarize(records)
    assert row["collision_rate_pct"] == 10.0
    # Wilson at 2 of 20 by hand: p = 0.1, z^2 = 3.8415, d = 1 + z^2 / 20 = 1.19207;
    # centre = (0.1 + z^2 / 40) / d = 0.164449, half = z sqrt(0.0045 + z^2 / 1600) / d
    # = 1.96 x 0.083072 / 1.19207 = 0.136584: 2.787 % to 30.103 %.
    low, high = row["collision_rate_ci95_pct"]
    assert low == pytest.approx(2.7866, abs=1e-3) and high == pytest.approx(30.1034, abs=1e-3)
    # Ten speeds of 20 and ten of 21: mean 20.5, s = sqrt(20 x 0.25 / 19) = 0.51299, so
    # 1.96 s / sqrt(20) = 0.22482 either side.
    low, high = row["mean_speed_ci95_mps"]
    assert row["mean_speed_mps"] == 20.5
    assert low == pytest.approx(20.27518, abs=1e-4) and high == pytest.approx(20.72482, abs=1e-4)
    assert speed_text(row) == "20.50 ± 0.22"
    # Every episode 50 % at the desired speed, 60 steps each: no spread, a zero-width interval.
    assert row["desired_speed_ci95_pct"] == [pytest.approx(50.0), pytest.approx(50.0)]
    assert desired_speed_text(row) == "50.0 ± 0.0"
    assert desired_speed_text({"desired_speed_pct": 50.0}) == "50.0"  # an older summary


def test_summary_weighs_desired_speed_by_steps_and_counts_crashed_episodes_once():
    """Two episodes: 60 steps at 50 % desired speed with no collision, and 20 steps at 100 %
    ending in two collisions (at fault in one). By hand: (30 + 20) / 80 steps = 62.5 % at
    desired speed (not the mean of the two, 75 %); one episode of two crashed, 50 %; the
    at-fault rate counts the episode, not its collisions."""
    a = _record(0, 0, 20.0)
    b = EpisodeRecord(
        episode="e1",
        seed=0,
        policy="rl",
        condition={"entry_interval_s": 2.0, "noise": 0.0},
        steps=20,
        collisions=2,
        lane_changes=4,
        desired_speed_pct=100.0,
        mean_speed_mps=10.0,
        ret=-41.0,
    )
    a.extra.update(collisions_at_fault=0, collision_class=None)
    b.extra.update(collisions_at_fault=1, collision_class="ahead")
    (row,) = summarize([a, b])
    assert row["episodes"] == 2 and row["collisions"] == 2
    assert row["desired_speed_pct"] == pytest.approx(62.5)
    assert row["collision_rate_pct"] == 50.0 and row["at_fault_rate_pct"] == 50.0
    assert row["lane_changes"] == 5 and row["lane_changes_per_episode"] == 2.5
    assert row["mean_speed_mps"] == 15.0 and row["mean_return"] == -21.0
    assert row["collision_classes"] == {"ahead": 1}


def test_summary_keeps_policies_and_conditions_apart_in_order_of_first_appearance():
    dense = {"entry_interval_s": 1.0, "noise": 0.0}
    recs = [_record(0, 0, 20.0), _record(1, 1, 19.0)]
    recs[1] = replace(recs[1], condition=dense)
    recs.append(replace(recs[0], policy="dp", episode="e2"))
    rows = summarize(recs)
    assert [(r["policy"], r["condition"]["entry_interval_s"]) for r in rows] == [
        ("rl", 2.0),
        ("rl", 1.0),
        ("dp", 2.0),
    ]
    assert [r["collisions"] for r in rows] == [0, 1, 0]


def test_the_desired_speed_interval_stays_within_0_and_100():
    """29 of 30 episodes all at the desired speed, one at none: the normal interval's upper
    end would pass 100 %."""
    recs = [replace(_record(i, 0, 20.0), desired_speed_pct=100.0) for i in range(29)]
    recs.append(replace(_record(29, 0, 20.0), desired_speed_pct=0.0))
    (row,) = summarize(recs)
    low, high = row["desired_speed_ci95_pct"]
    assert 0.0 < low < row["desired_speed_pct"] < high == 100.0
