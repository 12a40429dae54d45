"""The simulators the trainer drives, by name: their training envs and validation cells, and
what their symmetry and Ray flags allow."""

import pytest

from agent.evaluation.conditions import FreewayCondition, SumoCondition
from agent.learn.ddqn import LearnerConfig
from agent.learn.simulators import SIMULATORS, VALIDATION_SEED
from agent.learn.train import TrainConfig


def test_our_simulator_shares_the_envs_among_the_trained_conditions():
    cfg = TrainConfig(num_envs=8, conditions=((2.0, 0.0), (1.0, 0.1)))
    envs = SIMULATORS["freeway"].make_envs(cfg, 3.0)
    try:
        assert [e.num_envs for e in envs] == [4, 4]
        got = [(e.unwrapped.traffic.entry_interval_s, e.unwrapped.traffic.noise) for e in envs]
        assert got == [(2.0, 0.0), (1.0, 0.1)]
        assert {e.unwrapped.cfg.delta0_m for e in envs} == {3.0}  # the learner's margin
    finally:
        for e in envs:
            e.close()


def test_each_condition_gets_an_env_even_with_fewer_envs_than_conditions():
    cfg = TrainConfig(num_envs=2, conditions=((2.0, 0.0), (1.0, 0.0), (4.0, 0.0)))
    envs = SIMULATORS["freeway"].make_envs(cfg, 2.0)
    try:
        assert [e.num_envs for e in envs] == [1, 1, 1]
    finally:
        for e in envs:
            e.close()


def test_our_validation_is_every_distinct_trained_condition_once_in_order():
    cfg = TrainConfig(conditions=((2.0, 0.0), (1.0, 0.0), (2.0, 0.0), (2.0, 0.1)), eval_episodes=7)
    cells = SIMULATORS["freeway"].validation(cfg)
    assert [c.condition for c in cells] == [
        FreewayCondition(2.0, 0.0),
        FreewayCondition(1.0, 0.0),
        FreewayCondition(2.0, 0.1),
    ]
    assert {(c.episodes, c.seed) for c in cells} == {(7, VALIDATION_SEED)}


@pytest.mark.parametrize(
    "episodes, shares", [(10, [3, 3, 2, 2]), (4, [1, 1, 1, 1]), (2, [1, 1]), (100, [25] * 4)]
)
def test_sumo_validation_shares_the_episodes_among_the_papers_four_conditions(episodes, shares):
    cfg = TrainConfig(sim="sumo", learner=LearnerConfig(mirror=False), eval_episodes=episodes)
    cells = SIMULATORS["sumo"].validation(cfg)
    assert [c.episodes for c in cells] == shares and sum(shares) == episodes
    order = [(18.0, 0.0), (16.0, 0.0), (18.0, 0.5), (16.0, 0.5)]
    assert [c.condition for c in cells] == [SumoCondition(*c) for c in order[: len(cells)]]
    assert [c.seed for c in cells] == [VALIDATION_SEED + k for k in range(len(cells))]


def test_mirrored_replay_only_where_traffic_is_symmetric_and_ray_only_for_sumo():
    """SUMO's drivers keep right: mirroring its replay would teach the wrong side. Our
    simulator steps in one numpy batch: no Ray actors."""
    assert SIMULATORS["freeway"].symmetric and not SIMULATORS["sumo"].symmetric
    assert SIMULATORS["sumo"].on_ray and not SIMULATORS["freeway"].on_ray
    with pytest.raises(ValueError, match="symmetric"):
        TrainConfig(sim="sumo")  # mirrored replay is the learner's default
    with pytest.raises(ValueError, match="ray is for SUMO"):
        TrainConfig(ray="auto")
    TrainConfig(sim="sumo", learner=LearnerConfig(mirror=False), ray="auto")  # allowed
    with pytest.raises(ValueError, match="sim: 'carla' is not one of freeway, sumo"):
        TrainConfig(sim="carla")
