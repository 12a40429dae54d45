"""The one rollout loop: the same episodes whichever way an env resets, and each exactly once."""

import numpy as np

from agent.evaluation.conditions import FreewayCondition, single_env
from agent.evaluation.results import episode_record
from agent.evaluation.rollout import rollout
from agent.sim.dp import DPPolicy
from agent.sim.env import FreewayEnv


class Wobbly:
    """A deterministic policy that changes lanes and speed (so episodes end at different times)."""

    name = "wobbly"

    def act(self, grids: np.ndarray) -> np.ndarray:
        return (np.asarray(grids).sum(axis=1).astype(np.int64) // 7) % 7


def test_autoresetting_and_hand_reset_envs_give_the_same_episodes():
    cond = FreewayCondition(1.0)
    policy = Wobbly()
    native = rollout(cond.make_env(5), policy, 12, seed=3, first_episode=4)
    by_hand = rollout(
        single_env(FreewayEnv(1.0, stream="evaluate")), policy, 12, seed=3, first_episode=4
    )
    assert sorted(e.index for e in native) == list(range(4, 16))  # each once, none beyond
    assert len({e.metrics["steps"] for e in native}) > 1  # they did end at different steps

    def records(ends):
        return sorted(
            (episode_record(e, policy.name, 3, cond).to_json() for e in ends),
            key=lambda r: r["episode"],
        )

    assert records(native) == records(by_hand)


def test_a_planning_policy_is_told_each_episode_it_drives():
    """The DP plans from each slot's scenario as episodes start, also after an autoreset."""
    cond = FreewayCondition(2.0)
    dp = DPPolicy(workers=1)
    ends = rollout(cond.make_env(2), dp, 3, seed=1)
    assert sorted(e.index for e in ends) == [0, 1, 2]
    assert all(e.metrics["collisions"] == 0 for e in ends)  # the optimum never crashes here
    alone = rollout(cond.make_env(1), DPPolicy(workers=1), 1, seed=1, first_episode=2)
    third = next(e for e in ends if e.index == 2)
    assert third.metrics == alone[0].metrics


def test_trajectories_are_recorded_for_the_first_episodes_only():
    ends = rollout(FreewayCondition(4.0).make_env(3, record_trajectories=2), Wobbly(), 3, seed=0)
    recorded = {e.index: e.trajectory for e in ends}
    assert recorded[2] is None
    for k in (0, 1):
        steps = recorded[k]["steps"]
        assert len(steps) == next(e for e in ends if e.index == k).metrics["steps"] + 1
        assert steps[-1]["ego"]["action"] is None and steps[0]["ego"]["action"] is not None
