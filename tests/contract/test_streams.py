"""Training, validation and the tables never share a scenario, whatever seeds they are given."""

import numpy as np

from agent.contract.streams import Stream
from agent.sim.scenario import TrafficConfig, draw_scenario, episode_rng
from agent.sumo.bridge import episode_spec

SEEDS, EPISODES = range(3), range(1000)


def _our_scenarios(stream: Stream) -> set[tuple]:
    traffic = TrafficConfig()
    keys = set()
    for seed in SEEDS:
        for e in EPISODES:
            sc = draw_scenario(episode_rng(seed, e, 0, stream), traffic, 60.0)
            keys.add((sc.ego_lane, sc.ego_speed_mps, sc.lanes.tobytes(), sc.speeds_mps.tobytes()))
    return keys


def test_our_simulators_streams_are_disjoint():
    drawn = {s: _our_scenarios(s) for s in Stream}
    assert all(len(keys) == len(SEEDS) * len(EPISODES) for keys in drawn.values())
    for a in Stream:
        for b in Stream:
            if a != b:
                assert not drawn[a] & drawn[b], (a, b)


def test_sumos_streams_are_disjoint():
    def specs(stream: Stream) -> set[tuple[int, int]]:
        return {
            (s.sumo_seed, s.ego_lane)
            for seed in SEEDS
            for e in EPISODES
            for s in [episode_spec("x", seed, e, 3, stream)]
        }

    drawn = {s: specs(s) for s in Stream}
    for a in Stream:
        for b in Stream:
            if a != b:
                assert not drawn[a] & drawn[b], (a, b)


def test_a_stream_is_reproducible_and_its_noise_independent_of_its_traffic():
    a = episode_rng(7, 3, 0, Stream.EVALUATE).random(5)
    assert np.array_equal(a, episode_rng(7, 3, 0, Stream.EVALUATE).random(5))
    assert not np.array_equal(a, episode_rng(7, 3, 1, Stream.EVALUATE).random(5))
    assert not np.array_equal(a, episode_rng(7, 3, 0, Stream.TRAIN).random(5))
