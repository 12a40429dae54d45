"""Evaluate a policy on one condition: the same seed gives the same scenarios for every policy."""

from collections.abc import Callable
from typing import Any

from agent.contract import DrivingConfig
from agent.contract.streams import Stream
from agent.evaluation.conditions import Condition
from agent.evaluation.results import EpisodeRecord, ResultsDir, episode_record
from agent.evaluation.rollout import EpisodeEnd, rollout
from agent.policy.policies import Policy, policy_provenance


def run_condition(
    policy: Policy,
    condition: Condition,
    episodes: int,
    seed: int,
    results: ResultsDir | None = None,
    trajectories: bool | int = False,
    on_episodes: Callable[[int], None] | None = None,
    chunk: int = 256,
    stream: Stream = Stream.EVALUATE,
    provenance: dict[str, Any] | None = None,
) -> list[EpisodeRecord]:
    """Run ``episodes`` scenarios of one condition, ``chunk`` envs at a time (one SUMO at a time
    in SUMO); records are appended to ``results`` as episodes end.

    ``trajectories``: True writes every episode's trajectory file, an integer the first n.
    Scenarios come from ``stream`` (the tables' evaluate stream unless told otherwise); every
    record names it, the policy's weights and the ``provenance`` given (commit, command).
    """
    extra = {**policy_provenance(policy), "stream": str(stream), **(provenance or {})}
    n_tracked = episodes if trajectories is True else int(trajectories)
    cfg = DrivingConfig()
    records: list[EpisodeRecord] = []

    def finished(ends: list[EpisodeEnd]) -> None:
        new = [episode_record(end, policy.name, seed, condition, extra) for end in ends]
        records.extend(new)
        if results is not None:
            results.append(new)
            for end, record in zip(ends, new, strict=True):
                if end.trajectory is not None:
                    results.write_trajectory(record, end.trajectory, cfg)
        if on_episodes is not None:
            on_episodes(len(new))

    # Ours: ``chunk`` scenarios side by side. SUMO: one SUMO, its episodes one after another.
    one_env = condition.max_envs == 1
    span = episodes if one_env else min(chunk, condition.max_envs)
    for start in range(0, episodes, span):
        n = min(span, episodes - start)
        env = condition.make_env(
            1 if one_env else n, record_trajectories=n_tracked, policy=policy.name, stream=stream
        )
        try:
            rollout(env, policy, n, seed, first_episode=start, on_episodes=finished)
        finally:
            env.close()
    return records
