"""Evaluate a policy on one condition: the same seed gives the same scenarios for every policy.

In-process by default; with a scheduler (``--ray``), the condition's episodes are cut into
chunks that run on its workers (:mod:`agent.evaluation.schedulers`), each chunk the same rollout.
"""

from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

from agent.contract import DrivingConfig
from agent.contract.streams import Stream
from agent.evaluation.conditions import Condition
from agent.evaluation.results import EpisodeRecord, ResultsDir, episode_record
from agent.evaluation.rollout import EpisodeEnd, rollout
from agent.evaluation.schedulers import Outcome, Scheduler, drain
from agent.policy.policies import Policy, policy_provenance


@dataclass(frozen=True)
class Chunk:
    """Episodes ``start .. start + n - 1`` of ``seed`` under ``condition`` for one policy, in one
    env (``n`` scenarios side by side; one SUMO after another in SUMO)."""

    policy: str
    condition: Condition
    start: int
    n: int
    seed: int
    tracked: int = 0
    stream: Stream = Stream.EVALUATE
    attempt: int = 1


def rollout_chunk(
    policy: Policy, job: Chunk, on_episodes: Callable[[list[EpisodeEnd]], None] | None = None
) -> list[EpisodeEnd]:
    """Drive a chunk's episodes to their end (trajectories of those below ``job.tracked``)."""
    one_env = job.condition.max_envs == 1
    env = job.condition.make_env(
        1 if one_env else job.n,
        record_trajectories=job.tracked,
        policy=policy.name,
        stream=job.stream,
    )
    try:
        return rollout(
            env, policy, job.n, job.seed, first_episode=job.start, on_episodes=on_episodes
        )
    finally:
        env.close()


class ChunkWorker:
    """A scheduler's worker: the policies by name (from the object store on Ray), any chunk."""

    def __init__(self, policies: dict[str, Policy]):
        self.policies = policies

    def serve(self, job: Chunk) -> list[EpisodeEnd]:
        return rollout_chunk(self.policies[job.policy], job)

    def close(self) -> None:
        pass


#: Tries of a chunk whose worker dies before the run gives up.
MAX_ATTEMPTS = 3


def run_chunks(
    scheduler: Scheduler,
    policies: dict[str, Policy],
    jobs: list[Chunk],
    finished: Callable[[list[EpisodeEnd]], None],
) -> None:
    """Every chunk on the scheduler's workers; ``finished`` gets each chunk's episodes as it
    ends. A chunk whose worker dies is retried, up to :data:`MAX_ATTEMPTS` tries."""
    queue = list(reversed(jobs))  # pop() from the end keeps the order

    def handle(outcome: Outcome) -> None:
        job: Chunk = outcome.job
        if not outcome.died:
            finished(outcome.result)
        elif job.attempt < MAX_ATTEMPTS:
            queue.append(replace(job, attempt=job.attempt + 1))
        else:
            raise RuntimeError(
                f"episodes {job.start}-{job.start + job.n - 1} of {job.policy} "
                f"{job.condition.as_dict()}: {outcome.error}, {job.attempt} times"
            )

    workers = scheduler.start(ChunkWorker, (policies,), min(scheduler.workers, len(jobs)))
    try:
        drain(workers, queue, handle)
    finally:
        workers.close()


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
    scheduler: Scheduler | None = None,
) -> list[EpisodeRecord]:
    """Run ``episodes`` scenarios of one condition, ``chunk`` envs at a time (one SUMO at a time
    in SUMO); records are appended to ``results`` as episodes end.

    ``trajectories``: True writes every episode's trajectory file, an integer the first n.
    Scenarios come from ``stream`` (the tables' evaluate stream unless told otherwise); every
    record names it, the policy's weights and the ``provenance`` given (commit, command).
    With a ``scheduler``, chunks of about ``episodes / scheduler.workers`` run on its workers;
    the records come in the order chunks end, each episode the same as in-process.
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
    if scheduler is not None:  # every worker gets a share
        span = min(span, -(-episodes // scheduler.workers))
    jobs = [
        Chunk(policy.name, condition, start, min(span, episodes - start), seed, n_tracked, stream)
        for start in range(0, episodes, span)
    ]
    if scheduler is not None:
        run_chunks(scheduler, {policy.name: policy}, jobs, finished)
    else:
        for job in jobs:
            rollout_chunk(policy, job, on_episodes=finished)
    return records
