"""Where a batch's jobs run: one interface, a local process pool or a Ray cluster.

A scheduler starts ``size`` workers, each one stateful object built once from ``make(*args)`` (a
SUMO batch's worker owns its SUMO: libsumo holds one simulation per process and is not
thread-safe, so every worker is its own process). A worker runs one job at a time through its
``serve(job)``; :func:`drain` hands queued jobs to idle workers and passes each outcome back as it
finishes. A worker that dies mid-job is replaced (a fresh process here, a fresh actor on a
cluster) and its job comes back as an :class:`Outcome` without a result, for the caller to retry.
A worker gets jobs only once it says it is ready; one that dies as it starts (or is not ready
within ``start_timeout_s``) is started again, :data:`START_ATTEMPTS` times in a row at most,
and a pool whose every worker failed so fails with a :class:`WorkerStartError`, never a hang.

- :class:`LocalPool`: ``spawn``-ed processes on this machine (the default).
- :class:`RayPool`: Ray actors on a running cluster (``--ray auto`` or ``--ray HOST:PORT``); the
  workers' ``args`` (the models) go into the object store once, whatever the number of workers.
- :class:`RayVectorEnv`: training's vector env on the same cluster (``freeway train --sim sumo
  --ray``), one env per actor, the learner in this process.

Ray is imported only here and only when a :class:`RayPool` connects (``pip install '.[ray]'``).
"""

import multiprocessing as mp
import socket
import threading
import time
import traceback
from collections.abc import Callable, Sequence
from contextlib import suppress
from dataclasses import dataclass, field
from multiprocessing.connection import Connection, wait
from multiprocessing.reduction import ForkingPickler
from typing import Any, Protocol

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode
from gymnasium.vector.utils import batch_space, concatenate, create_empty_array, iterate

from agent.contract.errors import UsageError

#: A worker that has not said it is ready this long after it was started counts as dead.
START_TIMEOUT_S = 300.0
#: Starts in a row that one worker's place may fail (its process or actor dies, or does not get
#: ready in time) before it is given up; with every place given up the pool fails.
START_ATTEMPTS = 3


class WorkerStartError(UsageError):
    """Every worker died as it started, attempt after attempt: no job can run."""


class PoolWorker(Protocol):
    """What a scheduler runs: built once per worker process, then one job after another."""

    def serve(self, job: Any) -> Any: ...

    def close(self) -> None: ...


@dataclass(frozen=True)
class Outcome:
    """A job that finished (``result``) or whose worker died (``result`` None, ``error`` why)."""

    job: Any
    result: Any = None
    error: str | None = None

    @property
    def died(self) -> bool:
        return self.error is not None


class Workers(Protocol):
    """Started workers: give an idle one a job, wait for finished ones, close them all."""

    def idle(self) -> bool: ...

    def busy(self) -> int: ...

    def submit(self, job: Any) -> None: ...

    def wait(self) -> list[Outcome]: ...

    def close(self) -> None: ...


class Scheduler(Protocol):
    """A kind of place to run workers (:class:`LocalPool`, :class:`RayPool`)."""

    workers: int

    def start(self, make: Callable[..., PoolWorker], args: Sequence[Any], size: int) -> Workers:
        """``size`` workers, each ``make(*args)``."""
        ...

    def describe(self) -> str: ...

    def close(self) -> None:
        """Release what the scheduler holds (a cluster connection)."""
        ...


def drain(workers: Workers, queue: list[Any], handle: Callable[[Outcome], None]) -> None:
    """Run ``queue``'s jobs (taken from its end) until it is empty and no worker is busy.

    ``handle`` sees every outcome in turn; it may push a job back onto ``queue`` (a retry) or
    clear it (a stop: the busy workers finish their jobs).
    """
    while queue or workers.busy():
        while queue and workers.idle():
            workers.submit(queue.pop())
        for outcome in workers.wait():
            handle(outcome)


# -- this machine ------------------------------------------------------------------------------
_READY, _FAILED = "ready", "failed"


def _serve(conn: Connection, make: Callable[..., PoolWorker]) -> None:
    """A worker process: take its args, build the worker and say so (or why not), then serve
    jobs until told to stop (None)."""
    try:
        payload = conn.recv_bytes()
    except (EOFError, OSError, KeyboardInterrupt):  # the pool closed before this one started
        return
    try:
        worker = make(*ForkingPickler.loads(payload))
    except BaseException:
        with suppress(OSError):
            conn.send((_FAILED, traceback.format_exc()))
        raise
    try:
        conn.send((_READY, None))
        while True:
            job = conn.recv()
            if job is None:
                break
            conn.send(worker.serve(job))
    except (EOFError, BrokenPipeError, KeyboardInterrupt):
        pass
    finally:
        worker.close()


def _send_args(conn: Connection, payload: bytes) -> None:
    """A worker's args, in a thread: it blocks until the worker has started and reads them, and
    fails when the worker died first, which :meth:`_Processes.wait` sees for itself."""
    with suppress(OSError, ValueError, TypeError):
        conn.send_bytes(payload)


def _receive(conn: Connection) -> tuple[bool, Any]:
    """(True, the message) if one came, (False, None) if the worker's end is gone."""
    try:
        if conn.poll():
            return True, conn.recv()
    except (EOFError, OSError):
        pass
    return False, None


@dataclass
class _Slot:
    proc: Any
    conn: Connection
    sender: threading.Thread
    #: It must say it is ready by then (``time.monotonic()``), or it counts as dead.
    deadline: float
    #: Failed starts in a row of this place before this one.
    failed_starts: int = 0
    ready: bool = False
    job: Any = None
    busy: bool = False


class _Processes:
    """:class:`LocalPool`'s workers: one ``spawn``-ed process each, replaced when it dies.

    A worker's args (the models, megabytes) go through its pipe once it runs, not with the
    process's start-up data: ``spawn`` writes that while it holds the read end of its pipe too,
    so a child that dies before it read it all (one that re-ran a script without a main guard)
    left the parent blocked in ``Process.start()`` for ever. A worker says when it is ready; one
    that dies first, or is not ready within ``start_timeout_s``, is started again, up to
    ``start_attempts`` times in a row; when every place is given up, :meth:`wait` raises
    :class:`WorkerStartError`. No job goes to a worker before it is ready.
    """

    def __init__(
        self,
        make: Callable[..., PoolWorker],
        args: Sequence[Any],
        size: int,
        start_timeout_s: float = START_TIMEOUT_S,
        start_attempts: int = START_ATTEMPTS,
    ):
        self._ctx = mp.get_context("spawn")
        self._make = make
        self._args = bytes(ForkingPickler.dumps(tuple(args)))  # once; one that won't, fails here
        self._timeout_s, self._attempts = start_timeout_s, start_attempts
        #: Why each given-up place's last start failed.
        self.given_up: list[str] = []
        self._hint = ""
        self.slots = [self._spawn() for _ in range(size)]

    def _spawn(self, failed_starts: int = 0) -> _Slot:
        parent, child = self._ctx.Pipe()
        proc = self._ctx.Process(target=_serve, args=(child, self._make), daemon=True)
        proc.start()
        child.close()
        sender = threading.Thread(target=_send_args, args=(parent, self._args), daemon=True)
        sender.start()
        deadline = time.monotonic() + self._timeout_s
        return _Slot(proc, parent, sender, deadline, failed_starts)

    def idle(self) -> bool:
        return any(s.ready and not s.busy for s in self.slots)

    def busy(self) -> int:
        return sum(s.busy for s in self.slots)

    def submit(self, job: Any) -> None:
        slot = next(s for s in self.slots if s.ready and not s.busy)
        slot.job, slot.busy = job, True
        with suppress(OSError):  # it died idle: wait() sees it gone and hands the job back
            slot.conn.send(job)

    def wait(self) -> list[Outcome]:
        """Finished jobs (and jobs whose worker died); also takes in workers as they start."""
        watched = [s for s in self.slots if s.busy or not s.ready]
        if not watched:
            return []
        deadlines = [s.deadline for s in watched if not s.ready]
        timeout = max(0.0, min(deadlines) - time.monotonic()) if deadlines else None
        fired = wait([s.conn for s in watched] + [s.proc.sentinel for s in watched], timeout)
        out = []
        for s in watched:
            if s.conn not in fired and s.proc.sentinel not in fired:
                if not s.ready and time.monotonic() >= s.deadline:
                    self._start_failed(s, f"not ready after {self._timeout_s:g} s", kill=True)
                continue
            got, msg = _receive(s.conn)
            if not s.ready:
                if got and msg[0] == _READY:
                    s.ready, s.failed_starts = True, 0
                    s.sender.join()
                elif got:  # make() raised: its exception's last line
                    self._start_failed(s, msg[1].strip().splitlines()[-1])
                else:
                    self._start_failed(s, None)
                continue
            if not got:  # the worker died (with its SUMO): a fresh one takes its place
                self._retire(s)
                out.append(Outcome(s.job, error=f"worker died (exit code {s.proc.exitcode})"))
                self.slots[self.slots.index(s)] = self._spawn()
                continue
            out.append(Outcome(s.job, msg))
            s.job, s.busy = None, False
        return out

    def _retire(self, s: _Slot, kill: bool = False) -> None:
        """A worker that is gone or going: its pipe closed, its process reaped."""
        s.conn.close()
        if kill:
            s.proc.terminate()
        s.proc.join(timeout=5)
        if s.proc.is_alive():
            s.proc.kill()
            s.proc.join(timeout=5)

    def _start_failed(self, s: _Slot, why: str | None, kill: bool = False) -> None:
        """A worker died (or hung) before it was ready: start another in its place, or give the
        place up after ``start_attempts`` in a row; none left is a :class:`WorkerStartError`."""
        self._retire(s, kill)
        if why is None:  # it said nothing: it died before it could (likely a main guard missing)
            why, self._hint = f"exit code {s.proc.exitcode}", MAIN_GUARD_HINT
        _restart_or_give_up(
            self.slots, s, why, self._attempts, self.given_up, self._spawn, self._hint
        )

    def close(self) -> None:
        for s in self.slots:
            if s.ready:
                with suppress(OSError):
                    s.conn.send(None)
            elif s.sender.is_alive():  # still to take its args: nothing built yet
                s.proc.terminate()
            else:  # building its worker: it stops once it finds the pipe closed
                s.conn.close()
        for s in self.slots:
            s.proc.join(timeout=10)
            if s.proc.is_alive():
                s.proc.terminate()
            s.conn.close()


#: What a worker that died as it started without saying why most likely ran into.
MAIN_GUARD_HINT = (
    "it died before it could say why (its error, if any, is above); from a script, start the "
    'batch under `if __name__ == "__main__":`, as each worker process imports the main module '
    "again (multiprocessing's spawn)"
)


def _restart_or_give_up(
    places: list[Any],
    place: Any,
    why: str,
    attempts: int,
    given_up: list[str],
    spawn: Callable[[int], Any],
    hint: str = "",
) -> None:
    """A worker that failed to start: another in its place, or (after ``attempts`` in a row)
    the place given up; none left is a :class:`WorkerStartError`. Both pools' rule."""
    i = places.index(place)
    if place.failed_starts + 1 < attempts:
        places[i] = spawn(place.failed_starts + 1)
        return
    del places[i]
    given_up.append(why)
    if not places:
        raise WorkerStartError(_start_error(len(given_up), attempts, given_up, hint))


def _start_error(workers: int, attempts: int, why: Sequence[str], hint: str = "") -> str:
    """Why a pool failed: every one of its ``workers`` places failed ``attempts`` starts."""
    reasons = "; ".join(dict.fromkeys(why))
    who = "the worker died as it" if workers == 1 else f"all {workers} workers died as they"
    text = f"no worker could start: {who} started, {attempts} times in a row ({reasons})"
    if hint:
        text += f"; {hint}"
    return text


@dataclass(frozen=True)
class LocalPool:
    """Worker processes on this machine."""

    workers: int = 1
    start_timeout_s: float = START_TIMEOUT_S
    start_attempts: int = START_ATTEMPTS

    def start(self, make: Callable[..., PoolWorker], args: Sequence[Any], size: int) -> Workers:
        return _Processes(make, args, size, self.start_timeout_s, self.start_attempts)

    def describe(self) -> str:
        return "local"

    def close(self) -> None:
        pass


# -- a Ray cluster ----------------------------------------------------------------------------
class _Host:
    """A Ray actor around one worker (its process's one SUMO)."""

    def __init__(self, make: Callable[..., PoolWorker], refs: list[Any]):
        import ray

        self.worker = make(*ray.get(refs))

    def ready(self) -> bool:
        """Answered once the constructor has built the worker."""
        return True

    def serve(self, job: Any) -> Any:
        return self.worker.serve(job)

    def close(self) -> None:
        self.worker.close()


@dataclass
class _Place:
    """One of :class:`_Actors`' places: its actor, and what it does."""

    actor: Any
    #: The actor's ``ready()`` call while it starts; None once it has answered.
    starting: Any
    #: It must be ready by then (``time.monotonic()``), or it counts as dead.
    deadline: float
    #: Failed starts in a row of this place before this one.
    failed_starts: int = 0
    job: Any = None
    #: Its ``serve(job)`` call while it runs one.
    call: Any = None


def _ray_error(exc: Exception) -> str:
    """A Ray error in a line: its kind, and the first line of what it says (or, where that
    names its creation task, the line of the exception the constructor raised)."""
    lines = [x.strip() for x in str(exc).strip().splitlines() if x.strip()]
    raised = [x for x in lines if x.split(":")[0].endswith(("Error", "Exception"))]
    if "creation task" in (lines or [""])[0] and raised:
        return raised[-1]
    return f"{type(exc).__name__}: {(lines or [''])[0]}"


class _Actors:
    """:class:`RayPool`'s workers: one actor each, replaced by a fresh one when its process dies
    (as the local pool replaces a process; Ray's own restarts would re-run a constructor that
    fails for good forever, and warn on every start about arguments in the object store).

    As locally, no job goes to an actor before it is ready; one whose constructor fails, or that
    is not ready within ``start_timeout_s`` (e.g. no free CPU for it), is started again, up to
    ``start_attempts`` times in a row, and with every place given up :meth:`wait` raises
    :class:`WorkerStartError`."""

    def __init__(
        self,
        make: Callable[..., PoolWorker],
        args: Sequence[Any],
        size: int,
        start_timeout_s: float = START_TIMEOUT_S,
        start_attempts: int = START_ATTEMPTS,
    ):
        import ray

        #: Put once, read by every actor, the replacements too (so kept alive here).
        self.refs = [ray.put(a) for a in args]
        self._host = ray.remote(_Host).options(num_cpus=1, max_restarts=0, max_task_retries=0)
        self._make = make
        self._timeout_s, self._attempts = start_timeout_s, start_attempts
        #: Why each given-up place's last start failed.
        self.given_up: list[str] = []
        self.places = [self._spawn() for _ in range(size)]

    def _spawn(self, failed_starts: int = 0) -> _Place:
        actor = self._host.remote(self._make, self.refs)
        deadline = time.monotonic() + self._timeout_s
        return _Place(actor, actor.ready.remote(), deadline, failed_starts)

    def idle(self) -> bool:
        return any(p.starting is None and p.call is None for p in self.places)

    def busy(self) -> int:
        return sum(p.call is not None for p in self.places)

    def submit(self, job: Any) -> None:
        place = next(p for p in self.places if p.starting is None and p.call is None)
        place.job, place.call = job, place.actor.serve.remote(job)

    def wait(self) -> list[Outcome]:
        """Finished jobs (and jobs whose actor died); also takes in actors as they start."""
        import ray

        starting = [p for p in self.places if p.starting is not None]
        refs = [p.call for p in self.places if p.call is not None] + [p.starting for p in starting]
        if not refs:
            return []
        timeout = None
        if starting:
            timeout = max(0.0, min(p.deadline for p in starting) - time.monotonic())
        ray.wait(refs, num_returns=1, timeout=timeout)
        done = set(ray.wait(refs, num_returns=len(refs), timeout=0)[0])
        out = []
        for p in list(self.places):  # in worker order, as locally
            if p.starting is not None:
                if p.starting in done:
                    try:
                        ray.get(p.starting)
                        p.starting, p.failed_starts = None, 0
                    except ray.exceptions.RayError as exc:
                        self._start_failed(p, _ray_error(exc))
                elif time.monotonic() >= p.deadline:
                    self._start_failed(p, f"not ready after {self._timeout_s:g} s")
                continue
            if p.call is None or p.call not in done:
                continue
            try:
                outcome = Outcome(p.job, ray.get(p.call))
            except ray.exceptions.RayError as exc:  # the actor is gone: a fresh one
                outcome = Outcome(p.job, error=f"worker died ({_ray_error(exc)})")
                ray.kill(p.actor)
                self.places[self.places.index(p)] = self._spawn()
            p.job, p.call = None, None
            out.append(outcome)
        return out

    def _start_failed(self, p: _Place, why: str) -> None:
        """An actor died (or never got ready) as it started: another in its place, or the place
        given up after ``start_attempts`` in a row; none left is a :class:`WorkerStartError`."""
        import ray

        ray.kill(p.actor)
        _restart_or_give_up(self.places, p, why, self._attempts, self.given_up, self._spawn)

    def close(self) -> None:
        import ray

        try:
            ready = [p.actor for p in self.places if p.starting is None]
            ray.get([a.close.remote() for a in ready], timeout=30)
        except ray.exceptions.RayError:
            pass
        for p in self.places:
            ray.kill(p.actor)


@dataclass
class RayPool:
    """Ray actors on a running cluster: ``address`` is ``auto`` or ``HOST:PORT`` (the head's GCS
    port, ``ray start --head --port PORT``). ``workers`` 0: one per CPU of the cluster."""

    address: str
    workers: int = 0
    start_timeout_s: float = START_TIMEOUT_S
    start_attempts: int = START_ATTEMPTS
    _connected: bool = field(default=False, repr=False)

    def connect(self) -> "RayPool":
        """Join the cluster (once), failing fast with a :class:`UsageError` naming the address;
        ``workers`` 0 becomes the cluster's CPUs, more workers than CPUs is refused."""
        if self._connected:
            return self
        try:
            import ray
        except ImportError:
            raise UsageError("--ray needs Ray: pip install '.[ray]'") from None
        if not ray.is_initialized():
            _reachable(self.address)
            try:
                ray.init(address=self.address, logging_level="WARNING", configure_logging=True)
            except ray.exceptions.AuthenticationError as exc:
                raise UsageError(
                    f"--ray {self.address}: the cluster wants its auth token on this machine "
                    f"(README, 'Running a sweep on a cluster'): {exc}"
                ) from None
            except (ConnectionError, RuntimeError, ValueError) as exc:
                raise UsageError(f"--ray {self.address}: no Ray cluster there ({exc})") from None
            self._connected = True
        cpus = int(ray.cluster_resources().get("CPU", 0))
        if cpus < 1:
            raise UsageError(f"--ray {self.address}: the cluster has no CPUs to run workers on")
        if self.workers == 0:
            self.workers = cpus
        elif self.workers > cpus:
            raise UsageError(
                f"--workers {self.workers}: the Ray cluster at {self.address} has {cpus} CPUs "
                "(one worker each); ask for at most that many"
            )
        return self

    def start(self, make: Callable[..., PoolWorker], args: Sequence[Any], size: int) -> Workers:
        self.connect()
        return _Actors(make, args, size, self.start_timeout_s, self.start_attempts)

    def describe(self) -> str:
        return f"ray {self.address}"

    def close(self) -> None:
        """Leave the cluster if :meth:`connect` joined it (the cluster keeps running)."""
        if self._connected:
            import ray

            ray.shutdown()
            self._connected = False


# -- training's envs on a Ray cluster ---------------------------------------------------------
class _EnvHost:
    """A Ray actor around one gymnasium env, reset in the step its episode ends, as the workers
    of gymnasium's ``AsyncVectorEnv`` do with ``AutoresetMode.SAME_STEP``."""

    def __init__(self, make_env: Callable[[], gym.Env]):
        self.env = make_env()

    def spaces(self) -> tuple[gym.Space, gym.Space, dict, str | None]:
        env = self.env
        return env.observation_space, env.action_space, dict(env.metadata), env.render_mode

    def reset(self, seed: int | None, options: dict | None) -> tuple[Any, dict]:
        return self.env.reset(seed=seed, options=options)

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict]:
        obs, reward, terminated, truncated, info = self.env.step(action)
        if terminated or truncated:
            final_obs, final_info = obs, info
            obs, info = self.env.reset()
            info = {"final_info": final_info, "final_obs": final_obs, **info}
        return obs, reward, terminated, truncated, info

    def call(self, name: str, args: tuple, kwargs: dict) -> Any:
        attr = getattr(self.env, name)
        return attr(*args, **kwargs) if callable(attr) else attr

    def close(self) -> None:
        self.env.close()


class RayVectorEnv(gym.vector.VectorEnv):
    """``len(env_fns)`` envs, each in its own Ray actor (one CPU, one SUMO) on the cluster at
    ``address``, stepped together: the same observations, rewards and infos as gymnasium's
    ``AsyncVectorEnv(env_fns, autoreset_mode=AutoresetMode.SAME_STEP)`` (env ``i`` reset with
    seed ``seed + i``), so the trainer in this process learns the same from either.

    A cluster that cannot be reached, or has fewer CPUs than envs, is a :class:`UsageError`
    naming it; an actor that dies as it starts a :class:`WorkerStartError`; one that dies
    later ends training with a ``RuntimeError`` (an episode cut off has no transitions to trust).
    """

    def __init__(
        self,
        env_fns: Sequence[Callable[[], gym.Env]],
        address: str,
        start_timeout_s: float = START_TIMEOUT_S,
    ):
        self._pool = RayPool(address).connect()  # an address that cannot be reached: exit 2
        import ray

        self.num_envs = n = len(env_fns)
        if n > self._pool.workers:
            self._pool.close()
            raise UsageError(
                f"--num-envs {n}: the Ray cluster at {address} has {self._pool.workers} CPUs "
                "(one env actor each); ask for at most that many"
            )
        host = ray.remote(_EnvHost).options(num_cpus=1, max_restarts=0, max_task_retries=0)
        self.actors = [host.remote(fn) for fn in env_fns]
        try:
            spaces = ray.get([a.spaces.remote() for a in self.actors], timeout=start_timeout_s)
        except ray.exceptions.RayError as exc:
            self.close()
            why = _ray_error(exc)
            if isinstance(exc, ray.exceptions.GetTimeoutError):
                why = f"not ready after {start_timeout_s:g} s"
            raise WorkerStartError(f"the Ray env actors could not start ({why})") from None
        obs_space, action_space, metadata, render_mode = spaces[0]
        if any(s[:2] != (obs_space, action_space) for s in spaces):
            self.close()
            raise RuntimeError("the envs' observation or action spaces differ")
        self.metadata = {**metadata, "autoreset_mode": AutoresetMode.SAME_STEP}
        self.render_mode = render_mode
        self.single_observation_space, self.single_action_space = obs_space, action_space
        self.observation_space = batch_space(obs_space, n)
        self.action_space = batch_space(action_space, n)

    def _gather(self, calls: list[Any]) -> list[Any]:
        """The calls' results in env order; an env's own exception is raised as it is."""
        import ray

        try:
            return ray.get(calls)
        except ray.exceptions.RayActorError:
            for i, call in enumerate(calls):  # which one
                try:
                    ray.get(call)
                except ray.exceptions.RayActorError as exc:
                    why = _ray_error(exc)
                    raise RuntimeError(f"env {i}'s Ray actor died ({why})") from None
            raise

    def _observations(self, obs: Sequence[Any]) -> Any:
        space = self.single_observation_space
        return concatenate(space, obs, create_empty_array(space, self.num_envs))

    def reset(
        self, *, seed: int | list[int | None] | None = None, options: dict | None = None
    ) -> tuple[Any, dict[str, Any]]:
        super().reset(seed=seed if isinstance(seed, int) else None)
        if seed is None:
            seeds: list[int | None] = [None] * self.num_envs
        elif isinstance(seed, int):
            seeds = [seed + i for i in range(self.num_envs)]
        else:
            seeds = list(seed)
        results = self._gather(
            [a.reset.remote(s, options) for a, s in zip(self.actors, seeds, strict=True)]
        )
        infos: dict[str, Any] = {}
        for i, (_, info) in enumerate(results):
            infos = self._add_info(infos, info, i)
        return self._observations([r[0] for r in results]), infos

    def step(self, actions: Any) -> tuple[Any, np.ndarray, np.ndarray, np.ndarray, dict]:
        each = iterate(self.action_space, actions)
        calls = [a.step.remote(x) for a, x in zip(self.actors, each, strict=True)]
        results = self._gather(calls)
        infos: dict[str, Any] = {}
        for i, result in enumerate(results):
            infos = self._add_info(infos, result[4], i)
        obs, rewards, terminated, truncated, _ = zip(*results, strict=True)
        return (
            self._observations(obs),
            np.array(rewards, dtype=np.float64),
            np.array(terminated, dtype=np.bool_),
            np.array(truncated, dtype=np.bool_),
            infos,
        )

    def call(self, name: str, *args: Any, **kwargs: Any) -> tuple[Any, ...]:
        return tuple(self._gather([a.call.remote(name, args, kwargs) for a in self.actors]))

    def render(self) -> tuple[Any, ...] | None:
        return self.call("render")

    def close_extras(self, **kwargs: Any) -> None:
        import ray

        with suppress(ray.exceptions.RayError):
            ray.get([a.close.remote() for a in self.actors], timeout=30)
        for a in self.actors:
            ray.kill(a)
        self._pool.close()


def parse_ray_address(text: str) -> str:
    """``--ray``'s value: ``auto`` or ``HOST:PORT``; anything else is a :class:`ValueError`."""
    if text == "auto":
        return text
    host, sep, port = text.rpartition(":")
    if not sep or not host or not port.isdigit() or not 0 < int(port) < 65536:
        raise ValueError(f"expected auto or HOST:PORT, got {text!r}")
    return text


def _reachable(address: str, timeout_s: float = 5.0) -> None:
    """A HOST:PORT that takes no connection within ``timeout_s`` is a :class:`UsageError` (Ray
    itself would retry for a minute); ``auto`` is left to Ray, which fails at once."""
    if address == "auto":
        return
    host, _, port = address.rpartition(":")
    try:
        socket.create_connection((host.strip("[]"), int(port)), timeout=timeout_s).close()
    except OSError as exc:
        reason = exc.strerror or type(exc).__name__
        raise UsageError(f"--ray {address}: cannot reach a Ray cluster there ({reason})") from None


def scheduler(ray_address: str | None, workers: int) -> LocalPool | RayPool:
    """``--ray``'s scheduler, connected (so a bad address fails before any work), else the
    local pool of ``workers`` processes. With Ray, ``workers`` 0 means one per cluster CPU."""
    if ray_address is None:
        return LocalPool(max(1, workers))
    return RayPool(ray_address, workers).connect()
