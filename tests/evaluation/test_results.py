"""The summary rows' 95 % intervals: Wilson for collision rates, normal for mean speeds."""

import math

import pytest

from agent.evaluation.results import (
    EpisodeRecord,
    mean_interval,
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
    assert row["collision_rate_ci95_pct"] == wilson_interval_pct(2, 20)
    low, high = row["mean_speed_ci95_mps"]
    assert low < row["mean_speed_mps"] == 20.5 < high
    assert speed_text(row) == f"20.50 ± {(high - low) / 2:.2f}"
