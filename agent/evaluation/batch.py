"""The one episode pipeline: any condition's episodes, ours or SUMO's, on a scheduler's workers.

Every command that runs episodes (``evaluate``, ``table1``/``table2``, ``scenario``, ``table3``)
hands :func:`run_batch` its :class:`Task` list. Each worker (:class:`Worker`) holds the
policies by name and, once it is given a SUMO episode, one SUMO that it keeps between episodes
and cells (:class:`agent.evaluation.sumo_site.SumoSite`: libsumo holds one simulation per
process, and two cores run two SUMOs). The workers run on a scheduler
(:mod:`agent.evaluation.schedulers`): local processes, Ray actors with ``--ray``, or this
process (:class:`InProcess`, the tables' default); the same loop drives all three.

The one retry rule: a task whose worker (and its in-process SUMO) dies, or whose SUMO dies, is
tried again, up to ``max_attempts`` times; a task that fails every attempt is recorded in
``failures.jsonl`` and the run carries on, and the command exits 1 at the end naming what is
missing. Results go to ``episodes.jsonl`` as they arrive (append-only, fsync'd), so ``--resume``
skips exactly the finished episodes; the parent writes every trajectory file.
"""

import json
import shutil
import tempfile
import time
import traceback
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from agent.contract import DrivingConfig
from agent.contract.errors import UsageError
from agent.contract.streams import Stream
from agent.evaluation.conditions import Condition, SumoCondition
from agent.evaluation.results import (
    EpisodeRecord,
    ResultsDir,
    episode_key,
    episode_record,
    record_key,
    trajectory_file,
)
from agent.evaluation.rollout import rollout
from agent.evaluation.schedulers import LocalPool, Outcome, Scheduler, Workers, drain
from agent.policy.policies import Policy, policy_provenance
from agent.policy.registry import DEFAULT_SUMO_MODEL, POLICIES, make_policy
from agent.sumo.config import RunnerConfig, SumoConfig

if TYPE_CHECKING:
    from agent.evaluation.sumo_site import SumoSite

#: Tries of a task before the run records it as failed and carries on.
MAX_ATTEMPTS = 3


@dataclass(frozen=True)
class Task:
    """Episodes ``index .. index + n - 1`` of ``seed`` under ``condition`` for one policy, in one
    env (``n`` scenarios side by side in ours; always one in SUMO)."""

    policy: str
    condition: Condition
    index: int
    seed: int
    n: int = 1

    @property
    def episode_id(self) -> str:
        """The episode's id, or the first and last ids of a task of several."""
        first = self.condition.episode_id(self.policy, self.seed, self.index)
        if self.n == 1:
            return first
        return (
            f"{first}..{self.condition.episode_id(self.policy, self.seed, self.index + self.n - 1)}"
        )

    def keys(self) -> list[tuple[str, str, str]]:
        """The keys of its episodes' records (:func:`~agent.evaluation.results.record_key`)."""
        return [
            episode_key(self.policy, self.condition, self.seed, i)
            for i in range(self.index, self.index + self.n)
        ]

    def key(self) -> tuple[str, str, str]:
        """The key of a one-episode task's record."""
        if self.n != 1:
            raise ValueError(f"{self.episode_id} is {self.n} episodes: use keys()")
        return self.keys()[0]


@dataclass(frozen=True)
class BatchConfig:
    """What every worker needs to run any task of a batch."""

    #: The results folder; None: nothing is written, the records are returned.
    out: Path | None
    model: Path | None = None
    runner: RunnerConfig = field(default_factory=RunnerConfig)
    #: Trajectory files: True for every episode, an integer for each cell's first n.
    trajectories: bool | int = False
    sumo: SumoConfig = field(default_factory=SumoConfig)
    driving: DrivingConfig = field(default_factory=DrivingConfig)
    #: Attempts per task (a SUMO or worker death costs one).
    max_attempts: int = MAX_ATTEMPTS
    #: ``--service URL``: the rl policy's actions come from the HTTP service
    #: (:class:`agent.policy.remote.ServicePolicy`, built by :func:`make_action_source`).
    service_url: str | None = None
    service_api_key: str | None = None
    #: The scenario stream the episodes come from (:mod:`agent.contract.streams`).
    stream: Stream = Stream.EVALUATE
    #: What every record names besides its policy's weights and stream: commit, command.
    provenance: dict[str, str] = field(default_factory=dict)


def make_action_source(policy: str, cfg: BatchConfig) -> Policy:
    """The policy that acts, by name (:data:`agent.policy.registry.POLICIES`): the model
    in-process or over HTTP (``cfg.service_url``); SUMO's own drivers' actions are ignored."""
    return make_policy(
        policy,
        cfg.model or DEFAULT_SUMO_MODEL,
        service_url=cfg.service_url,
        service_api_key=cfg.service_api_key,
    )


def preload_sources(policies: Sequence[str], cfg: BatchConfig) -> dict[str, Policy]:
    """The in-process models the workers act with, loaded once by the parent (a bad checkpoint
    fails here, not in every worker) and handed to each worker (Ray: through its object store).
    The service's client and the policies without weights are made in each worker."""
    if cfg.service_url is not None:
        return {}
    learned = [p for p in dict.fromkeys(policies) if p in POLICIES and POLICIES[p].learned]
    return {p: make_action_source(p, cfg) for p in learned}


class Worker:
    """Runs tasks, any condition's, with the policies by name; keeps one SUMO (made when its
    first SUMO task comes) and restarts it when it dies. Lives in a worker process, or in this
    one (:class:`InProcess`)."""

    def __init__(
        self,
        cfg: BatchConfig,
        scratch: Path | None = None,
        sources: dict[str, Policy] | None = None,
    ):
        self.cfg = cfg
        self.scratch = scratch
        self.sources: dict[str, Policy] = dict(sources or {})
        self._site: SumoSite | None = None

    def _site_for(self, cond: Condition) -> "SumoSite | None":
        if not isinstance(cond, SumoCondition):
            return None
        if self._site is None:
            from agent.evaluation.sumo_site import SumoSite  # SUMO loads with a SUMO task

            c = self.cfg
            self._site = SumoSite(c.runner, c.sumo, c.driving, c.out, self.scratch)
        return self._site

    def _source(self, policy: str) -> Policy:
        if policy not in self.sources:
            self.sources[policy] = make_action_source(policy, self.cfg)
        return self.sources[policy]

    def serve(self, job: tuple[Task, int]) -> dict[str, Any]:
        """A scheduler's job (a task and its attempt): its result, or why it failed or must stop
        the batch, as a dict the parent can pickle."""
        task, attempt = job
        try:
            return self.run(task, attempt)
        except UsageError as exc:  # no retry fixes it (e.g. the action service is gone)
            return {"task": task, "stop": str(exc)}
        except Exception:
            return {"task": task, "failed": [traceback.format_exc(limit=5)]}

    def run(self, task: Task, attempt: int) -> dict[str, Any]:
        """One task, retried here after a SUMO death; a dict the parent can pickle."""
        from agent.sumo.runner import SumoError

        failures: list[str] = []
        while True:
            try:
                return self._run_once(task, attempt, failures)
            except SumoError as exc:
                failures.append(f"attempt {attempt}: {exc}")
                if self._site is not None:
                    self._site.restart()
                if attempt >= self.cfg.max_attempts:
                    return {"task": task, "failed": failures}
                attempt += 1

    def _run_once(self, task: Task, attempt: int, failures: list[str]) -> dict[str, Any]:
        cond = task.condition
        site = self._site_for(cond)
        source = self._source(task.policy)
        every = self.cfg.trajectories is True
        env = cond.make_env(
            task.n,
            record_trajectories=task.index + task.n if every else int(self.cfg.trajectories),
            policy=task.policy,
            stream=self.cfg.stream,
            site=site,
        )
        try:
            ends = rollout(env, source, task.n, task.seed, task.index)
        finally:
            env.close()
        if site is not None:
            site.ended(task.episode_id)
        extra = {
            "attempts": attempt,
            **policy_provenance(source),
            "stream": str(self.cfg.stream),
            **self.cfg.provenance,
        }
        records = [episode_record(end, task.policy, task.seed, cond, extra) for end in ends]
        trajectories = [
            None if end.trajectory is None else trajectory_file(r, end.trajectory, self.cfg.driving)
            for end, r in zip(ends, records, strict=True)
        ]
        return {
            "task": task,
            "records": records,
            "trajectories": trajectories,
            "failures": failures,
        }

    def close(self) -> None:
        if self._site is not None:
            self._site.close()


# -- in this process -------------------------------------------------------------------------
class _Inline:
    """One worker in this process, one job at a time: the :class:`Workers` of :class:`InProcess`."""

    def __init__(self, worker: Worker):
        self.worker = worker
        self.job: Any = None

    def idle(self) -> bool:
        return self.job is None

    def busy(self) -> int:
        return int(self.job is not None)

    def submit(self, job: Any) -> None:
        self.job = job

    def wait(self) -> list[Outcome]:
        job, self.job = self.job, None
        return [Outcome(job, self.worker.serve(job))]

    def close(self) -> None:
        self.worker.close()


class InProcess:
    """The scheduler of a run in this process: its one worker is built here, its policies are
    the objects given (not copies), and nothing is pickled."""

    workers: int = 1

    def start(self, make: Callable[..., Worker], args: Sequence[Any], size: int) -> Workers:
        return _Inline(make(*args))

    def describe(self) -> str:
        return "in-process"

    def close(self) -> None:
        pass


# -- the parent ------------------------------------------------------------------------------
@dataclass
class BatchResult:
    """This run's finished records, every failure logged, the episodes ``--resume`` skipped."""

    records: list[EpisodeRecord]
    failures: list[dict]
    skipped: int
    wall_s: float

    @property
    def failed(self) -> list[dict]:
        """The failures of tasks that failed every attempt (the others were retried)."""
        return [f for f in self.failures if not f["retried"]]


def run_batch(
    tasks: Sequence[Task],
    cfg: BatchConfig,
    workers: int = 1,
    resume: bool = False,
    on_episode: Callable[[EpisodeRecord | None], None] | None = None,
    scheduler: Scheduler | None = None,
    policies: dict[str, Policy] | None = None,
) -> BatchResult:
    """Run every task not yet in ``cfg.out/episodes.jsonl`` (with ``resume``) on ``workers``
    workers of ``scheduler`` (default: a :class:`LocalPool`, processes on this machine).

    ``policies``: the policies to act with, by name (default: each built by name once, in the
    parent for the trained ones, :func:`preload_sources`). ``on_episode`` sees every finished
    episode's record, and None for each episode of a task that failed every attempt.
    """
    results = None if cfg.out is None else ResultsDir(cfg.out)
    done: set[tuple[str, str, str]] = set()
    if results is not None and resume:
        done = results.done_keys()
    elif results is not None:
        results.start_fresh()
        (results.out / "failures.jsonl").unlink(missing_ok=True)
    todo = [t for t in tasks if not set(t.keys()) <= done]
    queue: list[tuple[Task, int]] = [(t, 1) for t in todo]
    queue.reverse()  # pop() from the end keeps the task order
    new: list[EpisodeRecord] = []
    failures: list[dict] = []
    stop: str | None = None
    t0 = time.perf_counter()
    scratch = Path(tempfile.mkdtemp(prefix="freeway-batch-", dir=cfg.runner.shared_dir))

    def log_failure(entry: dict) -> None:
        failures.append(entry)
        if results is not None:
            with (results.out / "failures.jsonl").open("a") as fh:
                fh.write(json.dumps(entry) + "\n")

    def fail(slot_task: Task, attempt: int, why: list[str]) -> None:
        retried = attempt < cfg.max_attempts
        log_failure(
            {"episode": slot_task.episode_id, "attempt": attempt, "errors": why, "retried": retried}
        )
        if retried:
            queue.append((slot_task, attempt + 1))
        elif on_episode is not None:
            for _ in range(slot_task.n):
                on_episode(None)

    def handle(outcome: Outcome) -> None:
        nonlocal stop
        task, attempt = outcome.job
        if outcome.died:  # the worker died (with its SUMO): retry on a fresh one
            fail(task, attempt, [outcome.error])
            return
        msg = outcome.result
        if "stop" in msg:  # let the busy workers finish their episodes, then stop
            stop = stop or msg["stop"]
            queue.clear()
            return
        if "failed" in msg:
            fail(task, cfg.max_attempts, msg["failed"])
            return
        for f in msg["failures"]:
            log_failure({"episode": task.episode_id, "errors": [f], "retried": True})
        finished = [
            (r, t)
            for r, t in zip(msg["records"], msg["trajectories"], strict=True)
            if record_key(r) not in done
        ]
        if results is not None:
            for record, trajectory in finished:
                if trajectory is not None:
                    results.trajectory_path(record.episode).write_text(json.dumps(trajectory))
            results.append([r for r, _ in finished])
        new.extend(r for r, _ in finished)
        if on_episode is not None:
            for record, _ in finished:
                on_episode(record)

    pool = None
    try:
        if queue:
            if policies is None:
                policies = preload_sources([t.policy for t in todo], cfg)
            size = max(1, min(workers, len(queue)))
            # Absolute: a cluster's workers write collisions from another working directory.
            out = None if cfg.out is None else cfg.out.resolve()
            shared = (replace(cfg, out=out), scratch, policies)
            pool = (scheduler or LocalPool(workers)).start(Worker, shared, size)
            drain(pool, queue, handle)
        if stop is not None:
            raise UsageError(
                f"{stop}; the batch stopped, its {len(new)} finished episodes are kept in "
                f"{cfg.out} (rerun with --resume to finish it)"
            )
    finally:
        if pool is not None:
            pool.close()
        shutil.rmtree(scratch, ignore_errors=True)
    skipped = sum(t.n for t in tasks) - sum(t.n for t in todo)
    return BatchResult(new, failures, skipped, time.perf_counter() - t0)


def write_summary(
    results: ResultsDir,
    tasks: Sequence[Task],
    seed: int,
    command: str,
    extra: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """``summary.json`` of the batch's finished episodes, rows in task order."""
    return results.write_summary(seed, command, extra, order=[k for t in tasks for k in t.keys()])


def make_tasks(
    policies: Sequence[str],
    conditions: Sequence[Condition],
    episodes: int,
    seed: int,
    workers: int | None = None,
    chunk: int = 256,
) -> list[Task]:
    """Every (condition, policy) cell's ``episodes`` as tasks, cell after cell, each cell's in
    episode order. A SUMO cell's tasks are one episode each (a SUMO that dies costs one); ours
    are ``chunk`` scenarios side by side, and with ``workers`` small enough that each gets a
    share."""
    tasks = []
    for cond in conditions:
        span = 1 if cond.max_envs == 1 else min(chunk, cond.max_envs, episodes)
        if workers is not None and cond.max_envs > 1:
            span = min(span, -(-episodes // max(workers, 1)))
        for p in policies:
            tasks += [
                Task(p, cond, i, seed, min(span, episodes - i)) for i in range(0, episodes, span)
            ]
    return tasks
