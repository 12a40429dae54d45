"""Our simulator's scenarios: how many vehicles, when and where they enter, drawn the same from
the same seed, and traffic settings refused where they make no road."""

import numpy as np
import pytest

from agent.sim.scenario import TrafficConfig, draw_scenario, episode_rng, n_manual


@pytest.mark.parametrize(
    "interval, expected",
    [(2.0, 9 + 30), (4.0, 9 + 15), (7.0, 9 + 9), (1.0, 9 + 60), (120.0, 9 + 1)],
)
def test_vehicles_are_those_before_the_ego_and_those_entering_in_its_60_s(interval, expected):
    """9 entered before the ego; ceil(60 / interval) enter during its 60 s."""
    assert n_manual(TrafficConfig(entry_interval_s=interval), 60.0) == expected


def test_a_drawn_scenario_enters_one_vehicle_per_interval_the_ego_tenth():
    traffic = TrafficConfig(entry_interval_s=4.0, n_lanes=4)
    sc = draw_scenario(episode_rng(3, 7), traffic, 60.0)
    m = n_manual(traffic, 60.0)
    assert sc.lanes.shape == sc.speeds_mps.shape == sc.entry_times_s.shape == (m,)
    # -36, -32, ..., -4 (nine before the ego at 0), then 4, 8, ..., 60
    expected = [4.0 * k for k in range(-9, 16) if k != 0]
    assert sc.entry_times_s.tolist() == expected
    assert set(sc.lanes.tolist()) <= {0, 1, 2, 3} and 0 <= sc.ego_lane < 4
    assert ((sc.speeds_mps >= 12.0) & (sc.speeds_mps <= 17.0)).all()
    assert sc.ego_speed_mps == round(sc.ego_speed_mps) and 12 <= sc.ego_speed_mps <= 17


def test_over_many_draws_every_lane_is_used_and_speeds_spread_over_the_range():
    traffic = TrafficConfig()
    lanes, speeds = [], []
    for e in range(50):
        sc = draw_scenario(episode_rng(0, e), traffic, 60.0)
        lanes += sc.lanes.tolist()
        speeds += sc.speeds_mps.tolist()
    counts = np.bincount(lanes, minlength=3)
    assert counts.min() > 0.25 * len(lanes)  # about a third each
    assert min(speeds) < 12.5 and max(speeds) > 16.5
    assert np.mean(speeds) == pytest.approx(14.5, abs=0.2)


def test_the_ego_speed_is_the_drawn_one_unrounded_when_asked():
    whole = draw_scenario(episode_rng(1, 2), TrafficConfig(), 60.0)
    exact = draw_scenario(episode_rng(1, 2), TrafficConfig(ego_whole_speed=False), 60.0)
    assert whole.ego_speed_mps == round(exact.ego_speed_mps) != exact.ego_speed_mps
    np.testing.assert_array_equal(whole.speeds_mps, exact.speeds_mps)


def test_same_seed_and_episode_same_scenario_other_episode_part_or_stream_another():
    def draw(*args, **kw):
        sc = draw_scenario(episode_rng(*args, **kw), TrafficConfig(), 60.0)
        return sc.ego_lane, sc.ego_speed_mps, sc.lanes.tolist(), sc.speeds_mps.tolist()

    assert draw(5, 11) == draw(5, 11) == draw(5, 11, 0, "train")
    others = [draw(5, 12), draw(6, 11), draw(5, 11, 1), draw(5, 11, 0, "evaluate")]
    assert all(o != draw(5, 11) for o in others)


@pytest.mark.parametrize(
    "kw, message",
    [
        ({"n_lanes": 0}, "n_lanes must be >= 1"),
        ({"entry_interval_s": 0.0}, "entry_interval_s must be > 0"),
        ({"entry_interval_s": float("nan")}, "entry_interval_s must be > 0"),
        ({"noise": 1.0}, r"noise must be in \[0, 1\)"),
        ({"noise": -0.1}, r"noise must be in \[0, 1\)"),
    ],
)
def test_traffic_that_makes_no_road_is_refused(kw, message):
    with pytest.raises(ValueError, match=message):
        TrafficConfig(**kw)
