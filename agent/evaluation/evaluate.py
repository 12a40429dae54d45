"""Evaluate policies on conditions (cells): the same seed gives the same scenarios for every policy.

In-process by default; with a scheduler (``--workers``, ``--ray``), every cell's episodes are
cut into chunks that share one start of its workers (:mod:`agent.evaluation.schedulers`), each
chunk the same rollout.
"""

from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import Any

from agent.contract import DrivingConfig
from agent.contract.streams import Stream
from agent.evaluation.conditions import Condition
from agent.evaluation.results import (
    EpisodeRecord,
    ResultsDir,
    condition_key,
    episode_key,
    episode_record,
)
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
    finished: Callable[[Chunk, list[EpisodeEnd]], None],
) -> None:
    """Every chunk on one start of the scheduler's workers; ``finished`` gets each chunk and its
    episodes as it ends. A chunk whose worker dies is retried, up to :data:`MAX_ATTEMPTS` tries."""
    queue = list(reversed(jobs))  # pop() from the end keeps the order

    def handle(outcome: Outcome) -> None:
        job: Chunk = outcome.job
        if not outcome.died:
            finished(job, outcome.result)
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


def cell_chunks(
    policy: str,
    condition: Condition,
    episodes: int,
    seed: int,
    tracked: int,
    stream: Stream,
    workers: int | None,
    chunk: int = 256,
) -> list[Chunk]:
    """One cell's episodes as chunks: ``chunk`` envs side by side in ours, one SUMO with its
    episodes one after another in SUMO; with ``workers``, small enough that each gets a share."""
    if episodes < 1:
        return []
    one_env = condition.max_envs == 1
    span = episodes if one_env else min(chunk, condition.max_envs)
    if workers is not None:
        span = min(span, -(-episodes // max(workers, 1)))
    return [
        Chunk(policy, condition, start, min(span, episodes - start), seed, tracked, stream)
        for start in range(0, episodes, span)
    ]


def run_cells(
    cells: Sequence[tuple[Policy, Condition]],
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
    """Run ``episodes`` scenarios of each (policy, condition) cell; records are appended to
    ``results`` as episodes end.

    ``trajectories``: True writes every episode's trajectory file, an integer each cell's
    first n. Scenarios come from ``stream`` (the tables' evaluate stream unless told
    otherwise); every record names it, the policy's weights and the ``provenance`` given
    (commit, command). In-process the cells run one after another. With a ``scheduler``
    (``--workers``, ``--ray``) the workers start once for all the cells and every cell's
    chunks, about ``episodes / scheduler.workers`` each, share them, so no worker waits for a
    cell's last chunk; the records come in the order chunks end, each episode the same as
    in-process.
    """
    n_tracked = episodes if trajectories is True else int(trajectories)
    cfg = DrivingConfig()
    records: list[EpisodeRecord] = []
    by_name: dict[str, Policy] = {}
    seen: set[tuple[str, str]] = set()
    for policy, condition in cells:
        if by_name.setdefault(policy.name, policy) is not policy:
            raise ValueError(f"two policies are named {policy.name!r}: a cell's records would mix")
        cell = (policy.name, condition_key(condition.as_dict()))
        if cell in seen:
            raise ValueError(f"the cell {policy.name} {condition.as_dict()} is given twice")
        seen.add(cell)
    extras = {
        name: {**policy_provenance(policy), "stream": str(stream), **(provenance or {})}
        for name, policy in by_name.items()
    }

    def finished(job: Chunk, ends: list[EpisodeEnd]) -> None:
        extra = extras[job.policy]
        new = [episode_record(end, job.policy, seed, job.condition, extra) for end in ends]
        records.extend(new)
        if results is not None:
            results.append(new)
            for end, record in zip(ends, new, strict=True):
                if end.trajectory is not None:
                    results.write_trajectory(record, end.trajectory, cfg)
        if on_episodes is not None:
            on_episodes(len(new))

    workers = None if scheduler is None else scheduler.workers
    jobs = [
        job
        for policy, condition in cells
        for job in cell_chunks(
            policy.name, condition, episodes, seed, n_tracked, stream, workers, chunk
        )
    ]
    if scheduler is not None:  # every worker holds every policy: any chunk may come its way
        run_chunks(scheduler, by_name, jobs, finished)
    else:
        for job in jobs:
            rollout_chunk(
                by_name[job.policy], job, on_episodes=lambda ends, job=job: finished(job, ends)
            )
    return records


def cell_keys(
    cells: Sequence[tuple[Policy, Condition]], episodes: int, seed: int
) -> list[tuple[str, str, str]]:
    """The cells' episode keys, cell by cell, each cell's in episode order: the order that
    :meth:`ResultsDir.write_summary` sums in, so that a table's rows and figures do not depend
    on the order its chunks ended in (the float sums would differ in the last digits)."""
    return [
        episode_key(policy.name, cond, seed, i) for policy, cond in cells for i in range(episodes)
    ]


def run_condition(
    policy: Policy, condition: Condition, episodes: int, seed: int, stream: Stream = Stream.EVALUATE
) -> list[EpisodeRecord]:
    """One cell in-process, nothing written: what validation and the benchmarks ask for."""
    return run_cells([(policy, condition)], episodes, seed, stream=stream)
