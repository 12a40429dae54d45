"""Batches of SUMO episodes on worker processes, appended episode by episode by the parent.

Why processes: libsumo holds one simulation per process, and two cores run two SUMOs. Each
worker keeps one SUMO and reloads it per episode. The workers run on a scheduler
(:mod:`agent.evaluation.schedulers`): local processes by default, Ray actors with ``--ray``; the
same loop drives both. The parent hands out one task at a time, so it always knows which episode
a worker holds: if the worker (and its in-process SUMO) dies, the episode is retried on a fresh
worker, up to ``max_attempts`` times, and every failure is recorded in ``failures.jsonl``. A SUMO
that dies inside a live worker (traci mode) is restarted there. Results go to ``episodes.jsonl``
as they arrive (append-only, fsync'd), so ``--resume`` skips exactly the finished episodes.
"""

import json
import shutil
import tempfile
import time
import traceback
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from agent.contract import DrivingConfig
from agent.contract.errors import UsageError
from agent.contract.streams import Stream
from agent.evaluation.conditions import SUMO_DRIVERS, SumoCondition, single_env, sumo_driver
from agent.evaluation.results import (
    EpisodeRecord,
    ResultsDir,
    episode_key,
    episode_record,
    trajectory_file,
)
from agent.evaluation.rollout import rollout
from agent.evaluation.schedulers import LocalPool, Outcome, Scheduler, drain
from agent.policy.policies import KeepPolicy, Policy, policy_provenance
from agent.policy.registry import DEFAULT_SUMO_MODEL, MODEL_POLICIES, make_policy
from agent.sumo.bridge import SumoEpisode
from agent.sumo.config import EgoDriver, RunnerConfig, SumoConfig, SumoMode
from agent.sumo.env import SumoEnv
from agent.sumo.runner import SumoError, SumoRunner
from agent.sumo.scenario import DEFAULT_NET, ScenarioFiles, write_variant

#: Policies of the SUMO commands.
SUMO_POLICIES = (*MODEL_POLICIES, *SUMO_DRIVERS)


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
        return episode_key(self.policy, self.condition, self.seed, self.index)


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
    if cfg.service_url is not None:
        from agent.policy.remote import ServicePolicy

        return ServicePolicy(cfg.service_url, api_key=cfg.service_api_key, name=policy)
    return make_policy(policy, cfg.model or DEFAULT_SUMO_MODEL)


def conditions_config(cfg: BatchConfig, cond: SumoCondition) -> SumoConfig:
    traffic = replace(cfg.sumo.traffic, slow_speed_mps=cond.slow_speed_mps, sigma=cond.sigma)
    return replace(cfg.sumo, traffic=traffic, net_file=cfg.net_file)


def preload_sources(policies: Sequence[str], cfg: BatchConfig) -> dict[str, Policy]:
    """The in-process models the workers act with, loaded once by the parent (a bad checkpoint
    fails here, not in every worker) and handed to each worker (Ray: through its object store).
    The service's client and SUMO's drivers are made in each worker."""
    if cfg.service_url is not None:
        return {}
    return {p: make_action_source(p, cfg) for p in dict.fromkeys(policies) if p in MODEL_POLICIES}


class Worker:
    """Runs tasks on one reused SUMO; restarts it when it dies. Lives in a worker process."""

    def __init__(
        self,
        cfg: BatchConfig,
        scratch: Path | None = None,
        sources: dict[str, Policy] | None = None,
    ):
        self.cfg = cfg
        #: Scenario files; under the batch's ``scratch``, which the parent removes even when
        #: this process is killed before :meth:`close` (made here on a cluster's other nodes).
        #: A SUMO that sees only a shared folder (attach mode) reads them there: the batch's
        #: scratch is in it then.
        if scratch is not None:
            scratch.mkdir(parents=True, exist_ok=True)
        where = scratch if scratch is not None else cfg.runner.shared_dir
        self.tmp = Path(tempfile.mkdtemp(prefix="freeway-sumo-", dir=where))
        self.runner = SumoRunner(cfg.runner)
        self.files: dict[SumoCondition, ScenarioFiles] = {}
        self.sources: dict[str, Any] = dict(sources or {})
        self._last_collision_file: Path | None = None

    def _files(self, cond: SumoCondition) -> ScenarioFiles:
        if cond not in self.files:
            self.files[cond] = write_variant(
                self.tmp,
                conditions_config(self.cfg, cond),
                self.cfg.driving,
                route_edges=self.cfg.route_edges,
                routes_file=self.cfg.routes_file,
                self_contained=self.cfg.runner.shared_dir is not None,
            )
        return self.files[cond]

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
            collision_dir=self._collision_dir(),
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

    def _collision_dir(self) -> Path:
        """Where SUMO writes collision output: the results' ``collisions/``, or this worker's
        folder in the shared one where SUMO sees only that (kept files are moved out)."""
        if self.cfg.runner.shared_dir is None:
            return self.cfg.out / "collisions"
        return self.tmp / "collisions"

    def _prune_collision_file(self, wait_s: float = 0.0) -> None:
        """SUMO closes an episode's collision output on the next load: drop it if empty, else
        keep it in the results' ``collisions/``. ``wait_s``: for the file's end after a close,
        which an attached SUMO writes after it answered."""
        p, self._last_collision_file = self._last_collision_file, None
        if p is None or not p.exists():
            return
        deadline = time.monotonic() + wait_s
        while not (text := p.read_text()).rstrip().endswith("</collisions>"):
            if time.monotonic() >= deadline:
                break
            time.sleep(0.02)
        kept = self.cfg.out / "collisions" / p.name
        if "<collision " not in text:
            p.unlink()
        elif p != kept:
            kept.parent.mkdir(parents=True, exist_ok=True)
            shutil.move(p, kept)

    def close(self) -> None:
        self.runner.close()
        attached = self.cfg.runner.mode is SumoMode.ATTACH
        self._prune_collision_file(wait_s=5.0 if attached else 0.0)
        shutil.rmtree(self.tmp, ignore_errors=True)


# -- the parent ------------------------------------------------------------------------------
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
    scheduler: Scheduler | None = None,
) -> BatchResult:
    """Run every task not yet in ``cfg.out/episodes.jsonl`` (with ``resume``) on ``workers``
    workers of ``scheduler`` (default: a :class:`LocalPool`, processes on this machine)."""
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
    new: list[EpisodeRecord] = []
    failures: list[dict] = []
    stop: str | None = None
    t0 = time.perf_counter()
    scratch = Path(tempfile.mkdtemp(prefix="freeway-batch-", dir=cfg.runner.shared_dir))

    def log_failure(entry: dict) -> None:
        failures.append(entry)
        with (cfg.out / "failures.jsonl").open("a") as fh:
            fh.write(json.dumps(entry) + "\n")

    def fail(slot_task: Task, attempt: int, why: list[str]) -> None:
        log_failure(
            {
                "episode": slot_task.episode_id,
                "attempt": attempt,
                "errors": why,
                "retried": attempt < cfg.max_attempts,
            }
        )
        if attempt < cfg.max_attempts:
            queue.append((slot_task, attempt + 1))
        elif on_episode is not None:
            on_episode(None)

    def handle(outcome: Outcome) -> None:
        nonlocal stop
        task, attempt = outcome.job
        if outcome.died:  # the worker died with its SUMO: retry on a fresh one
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
        record: EpisodeRecord = msg["record"]
        if msg["trajectory"] is not None:
            path = results.trajectory_path(task.episode_id)
            path.write_text(json.dumps(msg["trajectory"]))
        results.append([record])
        new.append(record)
        if on_episode is not None:
            on_episode(record)

    pool = None
    try:
        if queue:
            sources = preload_sources([t.policy for t in todo], cfg)
            size = max(1, min(workers, len(queue)))
            # Absolute: a cluster's workers write collisions from another working directory.
            shared = (replace(cfg, out=cfg.out.resolve()), scratch, sources)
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
