"""How a driven second is counted and how an episode's sums become its metrics, for one
episode (numbers) and for a batch (arrays)."""

import numpy as np
import pytest

from agent.contract.blame import CollisionClass
from agent.contract.config import DrivingConfig
from agent.contract.stats import METRICS, EpisodeStats, kind_code

CFG = DrivingConfig()  # desired speed 21 m/s


def test_one_episode_by_hand():
    """Three seconds at 21, 20 and 21 m/s, one lane change, rewards 0.5, 0.25, -1."""
    s = EpisodeStats()
    s.add_step(0.5, 0, True, 21.0, CFG)
    s.add_step(0.25, 0, False, 20.0, CFG)
    s.add_step(-1.0, 0, 0, 21.0, CFG)
    m = s.metrics()
    assert m["steps"] == 3 and m["collisions"] == 0 and m["lane_changes"] == 1
    assert m["desired_speed_pct"] == pytest.approx(200.0 / 3)
    assert m["mean_speed_mps"] == pytest.approx(62.0 / 3)
    assert m["ret"] == pytest.approx(-0.25)
    assert m["collision_class"] is None and m["collisions_at_fault"] == 0
    assert set(METRICS) <= set(m)


def test_a_second_off_the_desired_speed_by_any_whole_step_is_not_at_it():
    s = EpisodeStats()
    for v in (20.0, 22.0, 21.0 + 1e-7):
        s.add_step(0.0, 0, 0, v, CFG)
    assert s.metrics()["desired_speed_pct"] == pytest.approx(100.0 / 3)


def test_a_batch_keeps_each_episodes_collisions_fault_and_first_class():
    s = EpisodeStats.zeros(3)
    ahead, rear = kind_code(CollisionClass.AHEAD), kind_code(CollisionClass.REAR_ENDED)
    s.add_step(
        np.zeros(3), np.array([1, 1, 0]), np.zeros(3), np.full(3, 21.0), CFG,
        at_fault=np.array([True, False, False]), kind=np.array([ahead, rear, 0]),
    )  # fmt: skip
    # a later collision in episode 0 does not change its first class
    s.add_step(
        np.zeros(3), np.array([1, 0, 0]), np.zeros(3), np.full(3, 21.0), CFG,
        at_fault=np.array([False, False, False]), kind=np.array([rear, 0, 0]),
    )  # fmt: skip
    m = s.metrics()
    assert m["collisions"].tolist() == [2, 1, 0]
    assert m["collisions_at_fault"].tolist() == [1, 0, 0]
    assert m["collision_class"].tolist() == ["ahead", "rear_ended", None]
    assert s.metrics(1)["collision_class"] == "rear_ended"


def test_without_a_blame_a_collision_counts_as_the_egos():
    s = EpisodeStats()
    s.add_step(-20.0, 1, 0, 10.0, CFG)
    assert s.metrics()["collisions_at_fault"] == 1


def test_metrics_are_copies_and_reset_zeroes_only_the_masked_episodes():
    s = EpisodeStats.zeros(2)
    s.add_step(np.ones(2), np.zeros(2), np.array([1, 0]), np.array([21.0, 15.0]), CFG)
    before = s.metrics()
    s.add_step(np.ones(2), np.zeros(2), np.array([1, 1]), np.array([21.0, 15.0]), CFG)
    assert before["steps"].tolist() == [1, 1] and before["lane_changes"].tolist() == [1, 0]
    s.reset(np.array([True, False]))
    assert s.metrics()["steps"].tolist() == [0, 2]
    assert s.metrics()["lane_changes"].tolist() == [0, 1]
    assert s.metrics(1)["mean_speed_mps"] == 15.0


def test_an_episode_of_no_steps_reads_zeros_not_a_division_by_zero():
    m = EpisodeStats().metrics()
    assert m["desired_speed_pct"] == 0.0 and m["mean_speed_mps"] == 0.0


def test_kind_codes_are_one_based_and_distinct():
    codes = [kind_code(k) for k in CollisionClass]
    assert kind_code(None) == 0 and sorted(codes) == list(range(1, len(CollisionClass) + 1))
