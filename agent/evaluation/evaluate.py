"""Evaluate policies on conditions (cells): the same seed gives the same scenarios for every policy.

``freeway evaluate``'s, validation's and the benchmarks' front to the one episode pipeline
(:func:`agent.evaluation.batch.run_batch`): cells of policy objects in, records out (the tables
go through :func:`agent.evaluation.tables.run_table`). In this process by default; with a
scheduler (``--workers``, ``--ray``) every cell's episodes are cut into tasks that share one
start of its workers.
"""

from collections.abc import Callable, Sequence
from typing import Any

from agent.contract.errors import IncompleteRun
from agent.contract.streams import Stream
from agent.evaluation.batch import BatchConfig, InProcess, make_tasks, run_batch
from agent.evaluation.conditions import Condition
from agent.evaluation.results import EpisodeRecord, ResultsDir, condition_key, episode_key
from agent.evaluation.schedulers import Scheduler
from agent.policy.policies import Policy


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
    ``results`` as tasks end.

    ``trajectories``: True writes every episode's trajectory file, an integer each cell's
    first n. Scenarios come from ``stream`` (the tables' evaluate stream unless told
    otherwise); every record names it, the policy's weights and the ``provenance`` given
    (commit, command). In-process the cells run one after another. With a ``scheduler``
    (``--workers``, ``--ray``) the workers start once for all the cells and every cell's
    tasks, about ``episodes / scheduler.workers`` each, share them, so no worker waits for a
    cell's last task; the records come in the order tasks end, each episode the same as
    in-process. Raises :class:`IncompleteRun` after the run if a task failed every attempt.
    """
    by_name: dict[str, Policy] = {}
    seen: set[tuple[str, str]] = set()
    for policy, condition in cells:
        if by_name.setdefault(policy.name, policy) is not policy:
            raise ValueError(f"two policies are named '{policy.name}': a cell's records would mix")
        cell = (policy.name, condition_key(condition.as_dict()))
        if cell in seen:
            raise ValueError(f"the cell {policy.name} {condition.as_dict()} is given twice")
        seen.add(cell)
    scheduler = scheduler or InProcess()
    tasks = [
        task
        for policy, condition in cells
        for task in make_tasks([policy.name], [condition], episodes, seed, scheduler.workers, chunk)
    ]
    out = None if results is None else results.out
    cfg = BatchConfig(out, trajectories=trajectories, stream=stream, provenance=provenance or {})
    tick = None if on_episodes is None else (lambda _record: on_episodes(1))
    result = run_batch(
        tasks,
        cfg,
        workers=scheduler.workers,
        resume=True,  # the folder's run was begun by the caller; keep what it holds
        on_episode=tick,
        scheduler=scheduler,
        policies=by_name,
    )
    if failed := result.failed:
        where = f" ({results.out / 'failures.jsonl'})" if results is not None else ""
        raise IncompleteRun(
            f"{len(failed)} of {len(tasks)} tasks failed every attempt{where}, the first "
            f"{failed[0]['episode']}: {failed[0]['errors'][-1].strip()}"
        )
    return result.records


def cell_keys(
    cells: Sequence[tuple[Policy, Condition]], episodes: int, seed: int
) -> list[tuple[str, str, str]]:
    """The cells' episode keys, cell by cell, each cell's in episode order: the order that
    :meth:`ResultsDir.write_summary` sums in, so that a table's rows and figures do not depend
    on the order its tasks ended in (the float sums would differ in the last digits)."""
    return [
        episode_key(policy.name, cond, seed, i) for policy, cond in cells for i in range(episodes)
    ]


def run_condition(
    policy: Policy, condition: Condition, episodes: int, seed: int, stream: Stream = Stream.EVALUATE
) -> list[EpisodeRecord]:
    """One cell in-process, nothing written: what validation and the benchmarks ask for."""
    return run_cells([(policy, condition)], episodes, seed, stream=stream)
