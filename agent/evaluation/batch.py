"""Batches of SUMO episodes on worker processes, appended episode by episode by the parent.

Why processes: libsumo holds one simulation per process, and two cores run two SUMOs. Each
worker keeps one SUMO and reloads it per episode. The parent hands out one task at a time, so it
always knows which episode a worker holds: if the worker (and its in-process SUMO) dies, the
episode is retried on a fresh worker, up to ``max_attempts`` times, and every failure is recorded
in ``failures.jsonl``. A SUMO that dies inside a live worker (traci mode) is restarted there.
Results go to ``episodes.jsonl`` as they arrive (append-only, fsync'd), so ``--resume`` skips
exactly the finished episodes.
"""

import json
import multiprocessing as mp
import shutil
import tempfile
import time
import traceback
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from multiprocessing.connection import Connection, wait
from pathlib import Path
from typing import Any

from agent.contract import DrivingConfig
from agent.contract.errors import UsageError
from agent.contract.streams import Stream
from agent.evaluation.conditions import SUMO_DRIVERS, SumoCondition, single_env, sumo_driver
from agent.evaluation.results import (
    EpisodeRecord,
    ResultsDir,
    condition_key,
    episode_record,
    trajectory_file,
)
from agent.evaluation.rollout import rollout
from agent.policy.policies import KeepPolicy, Policy, policy_provenance
from agent.sumo.bridge import SumoEpisode
from agent.sumo.config import EgoDriver, RunnerConfig, SumoConfig
from agent.sumo.env import SumoEnv
from agent.sumo.runner import SumoError, SumoRunner
from agent.sumo.scenario import DEFAULT_NET, ScenarioFiles, write_variant

#: Policies of the SUMO commands.
SUMO_POLICIES = ("rl", *SUMO_DRIVERS)


@dataclass(frozen=True)
class Task:
    """One episode of a batch: a policy on episode ``index`` of ``seed`` under ``condition``."""

    policy: str
    condition: SumoCondition
    index: int
    seed: int

    @property
    def episode_id(self) -> str:
        return self.condition.episode_id(self.policy, self.seed, self.index)

    def key(self) -> tuple[str, str, str]:
        return (self.policy, condition_key(self.condition.as_dict()), self.episode_id)


@dataclass(frozen=True)
class BatchConfig:
    """What every worker needs to run any task of a batch."""

    out: Path
    net_file: Path = DEFAULT_NET
    model: Path | None = None
    runner: RunnerConfig = field(default_factory=RunnerConfig)
    trajectories: bool = False
    sumo: SumoConfig = field(default_factory=SumoConfig)
    driving: DrivingConfig = field(default_factory=DrivingConfig)
    #: Attempts per episode (a SUMO or worker death costs one).
    max_attempts: int = 3
    #: ``--service URL``: the rl policy's actions come from the HTTP service
    #: (:class:`agent.policy.remote.ServicePolicy`, built by :func:`make_action_source`).
    service_url: str | None = None
    service_api_key: str | None = None
    #: ``--route``: the ego's route (edge ids); None = the network's longest multi-lane route.
    route_edges: tuple[str, ...] | None = None
    #: ``--routes``: the user's own traffic; None = flows along the ego's route.
    routes_file: Path | None = None
    #: The scenario stream the episodes come from (:mod:`agent.contract.streams`).
    stream: Stream = Stream.EVALUATE
    #: What every record names besides its policy's weights and stream: commit, command.
    provenance: dict[str, str] = field(default_factory=dict)


def make_action_source(policy: str, cfg: BatchConfig) -> Policy:
    """The policy that acts: the model in-process or over HTTP (``cfg.service_url``); for
    SUMO's own drivers keep, which their env ignores."""
    if policy in SUMO_DRIVERS:
        return KeepPolicy(name=policy)
    from agent.policy.registry import DEFAULT_SUMO_MODEL, make_policy

    if cfg.service_url is not None:
        from agent.policy.remote import ServicePolicy

        return ServicePolicy(cfg.service_url, api_key=cfg.service_api_key, name=policy)
    return make_policy(policy, cfg.model or DEFAULT_SUMO_MODEL)


def conditions_config(cfg: BatchConfig, cond: SumoCondition) -> SumoConfig:
    traffic = replace(cfg.sumo.traffic, slow_speed_mps=cond.slow_speed_mps, sigma=cond.sigma)
    return replace(cfg.sumo, traffic=traffic, net_file=cfg.net_file)


class Worker:
    """Runs tasks on one reused SUMO; restarts it when it dies. Lives in a worker process."""

    def __init__(self, cfg: BatchConfig, scratch: Path | None = None):
        self.cfg = cfg
        #: Scenario files; under the batch's ``scratch``, which the parent removes even when
        #: this process is killed before :meth:`close`.
        self.tmp = Path(tempfile.mkdtemp(prefix="freeway-sumo-", dir=scratch))
        self.runner = SumoRunner(cfg.runner)
        self.files: dict[SumoCondition, ScenarioFiles] = {}
        self.sources: dict[str, Any] = {}
        self._last_collision_file: Path | None = None

    def _files(self, cond: SumoCondition) -> ScenarioFiles:
        if cond not in self.files:
            self.files[cond] = write_variant(
                self.tmp,
                conditions_config(self.cfg, cond),
                self.cfg.driving,
                route_edges=self.cfg.route_edges,
                routes_file=self.cfg.routes_file,
            )
        return self.files[cond]

    def _source(self, policy: str) -> Policy:
        if policy not in self.sources:
            self.sources[policy] = make_action_source(policy, self.cfg)
        return self.sources[policy]

    def run(self, task: Task, attempt: int) -> dict[str, Any]:
        """One task, retried here after a SUMO death; a dict the parent can pickle."""
        failures: list[str] = []
        while True:
            try:
                return self._run_once(task, attempt, failures)
            except SumoError as exc:
                failures.append(f"attempt {attempt}: {exc}")
                self.runner.close()
                self.runner = SumoRunner(self.cfg.runner)
                if attempt >= self.cfg.max_attempts:
                    return {"task": task, "failed": failures}
                attempt += 1

    def _run_once(self, task: Task, attempt: int, failures: list[str]) -> dict[str, Any]:
        cond = task.condition
        episode = SumoEpisode(
            self.runner,
            self._files(cond),
            EgoDriver(sumo_driver(task.policy)),
            conditions_config(self.cfg, cond),
            self.cfg.driving,
            collision_dir=self.cfg.out / "collisions",
        )
        env = SumoEnv(
            episode=episode,
            record_trajectories=task.index + 1 if self.cfg.trajectories else 0,
            episode_id=lambda seed, index: cond.episode_id(task.policy, seed, index),
            stream=self.cfg.stream,
        )
        source = self._source(task.policy)
        (end,) = rollout(single_env(env), source, 1, task.seed, task.index)
        self._prune_collision_file()
        self._last_collision_file = episode.collision_file(task.episode_id)
        extra = {
            "attempts": attempt,
            **policy_provenance(source),
            "stream": str(self.cfg.stream),
            **self.cfg.provenance,
        }
        record = episode_record(end, task.policy, task.seed, cond, extra)
        trajectory = None
        if end.trajectory is not None:
            trajectory = trajectory_file(record, end.trajectory, self.cfg.driving)
        return {"task": task, "record": record, "trajectory": trajectory, "failures": failures}

    def _prune_collision_file(self) -> None:
        """SUMO closes an episode's collision output on the next load: drop it if empty."""
        p = self._last_collision_file
        if p is not None and p.exists() and "<collision " not in p.read_text():
            p.unlink()
        self._last_collision_file = None

    def close(self) -> None:
        self.runner.close()
        self._prune_collision_file()
        shutil.rmtree(self.tmp, ignore_errors=True)


def _worker_main(conn: Connection, cfg: BatchConfig, scratch: Path) -> None:
    worker = Worker(cfg, scratch)
    try:
        while True:
            msg = conn.recv()
            if msg is None:
                break
            task, attempt = msg
            try:
                conn.send(worker.run(task, attempt))
            except UsageError as exc:  # no retry fixes it (e.g. the action service is gone)
                conn.send({"task": task, "stop": str(exc)})
            except Exception:
                conn.send({"task": task, "failed": [traceback.format_exc(limit=5)]})
    except (EOFError, KeyboardInterrupt):
        pass
    finally:
        worker.close()


# -- the parent ------------------------------------------------------------------------------
@dataclass
class _Slot:
    proc: Any
    conn: Connection
    task: Task | None = None
    attempt: int = 0


@dataclass
class BatchResult:
    records: list[EpisodeRecord]
    failures: list[dict]
    skipped: int
    wall_s: float


def run_batch(
    tasks: Sequence[Task],
    cfg: BatchConfig,
    workers: int = 1,
    resume: bool = False,
    on_episode: Callable[[EpisodeRecord | None], None] | None = None,
) -> BatchResult:
    """Run every task not yet in ``cfg.out/episodes.jsonl`` (with ``resume``) on ``workers``."""
    results = ResultsDir(cfg.out)
    if resume:
        done = results.done_keys()
    else:
        results.start_fresh()
        (cfg.out / "failures.jsonl").unlink(missing_ok=True)
        done = set()
    todo = [t for t in tasks if t.key() not in done]
    queue: list[tuple[Task, int]] = [(t, 1) for t in todo]
    queue.reverse()  # pop() from the end keeps the task order
    ctx = mp.get_context("spawn")
    slots: list[_Slot] = []
    new: list[EpisodeRecord] = []
    failures: list[dict] = []
    stop: str | None = None
    t0 = time.perf_counter()
    scratch = Path(tempfile.mkdtemp(prefix="freeway-batch-"))

    def spawn() -> _Slot:
        parent, child = ctx.Pipe()
        proc = ctx.Process(target=_worker_main, args=(child, cfg, scratch), daemon=True)
        proc.start()
        child.close()
        return _Slot(proc, parent)

    def fail(slot_task: Task, attempt: int, why: list[str]) -> None:
        entry = {
            "episode": slot_task.episode_id,
            "attempt": attempt,
            "errors": why,
            "retried": attempt < cfg.max_attempts,
        }
        failures.append(entry)
        with (cfg.out / "failures.jsonl").open("a") as fh:
            fh.write(json.dumps(entry) + "\n")
        if attempt < cfg.max_attempts:
            queue.append((slot_task, attempt + 1))
        elif on_episode is not None:
            on_episode(None)

    try:
        slots = [spawn() for _ in range(max(1, min(workers, len(queue))))] if queue else []
        while queue or any(s.task is not None for s in slots):
            for s in slots:
                if s.task is None and queue:
                    s.task, s.attempt = queue.pop()
                    s.conn.send((s.task, s.attempt))
            busy = [s for s in slots if s.task is not None]
            ready = wait([s.conn for s in busy] + [s.proc.sentinel for s in busy])
            for i, s in enumerate(slots):
                if s.task is None or (s.conn not in ready and s.proc.sentinel not in ready):
                    continue
                msg = None
                try:
                    if s.conn.poll():
                        msg = s.conn.recv()
                except (EOFError, OSError):
                    msg = None
                if msg is None:  # the worker died with its SUMO: retry on a fresh one
                    code = s.proc.exitcode
                    fail(s.task, s.attempt, [f"worker died (exit code {code})"])
                    s.conn.close()
                    slots[i] = spawn()
                    continue
                task = s.task
                s.task = None
                if "stop" in msg:  # let the busy workers finish their episodes, then stop
                    stop = stop or msg["stop"]
                    queue.clear()
                    continue
                if "failed" in msg:
                    fail(task, cfg.max_attempts, msg["failed"])
                    continue
                for f in msg["failures"]:
                    fail_entry = {"episode": task.episode_id, "errors": [f], "retried": True}
                    failures.append(fail_entry)
                    with (cfg.out / "failures.jsonl").open("a") as fh:
                        fh.write(json.dumps(fail_entry) + "\n")
                record: EpisodeRecord = msg["record"]
                if msg["trajectory"] is not None:
                    path = results.trajectory_path(task.episode_id)
                    path.write_text(json.dumps(msg["trajectory"]))
                results.append([record])
                new.append(record)
                if on_episode is not None:
                    on_episode(record)
        if stop is not None:
            raise UsageError(
                f"{stop}; the batch stopped, its {len(new)} finished episodes are kept in "
                f"{cfg.out} (rerun with --resume to finish it)"
            )
    finally:
        for s in slots:
            try:
                s.conn.send(None)
            except (OSError, BrokenPipeError):
                pass
        for s in slots:
            s.proc.join(timeout=10)
            if s.proc.is_alive():
                s.proc.terminate()
        shutil.rmtree(scratch, ignore_errors=True)
    return BatchResult(new, failures, len(tasks) - len(todo), time.perf_counter() - t0)


def write_summary(
    results: ResultsDir,
    tasks: Sequence[Task],
    seed: int,
    command: str,
    extra: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """``summary.json`` of the batch's finished episodes, rows in task order."""
    return results.write_summary(seed, command, extra, order=[t.key() for t in tasks])


def make_tasks(
    policies: Sequence[str], conditions: Sequence[SumoCondition], episodes: int, seed: int
) -> list[Task]:
    return [Task(p, c, i, seed) for c in conditions for p in policies for i in range(episodes)]
