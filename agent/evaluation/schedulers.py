"""Where a batch's jobs run: one interface, a local process pool or a Ray cluster.

A scheduler starts ``size`` workers, each one stateful object built once from ``make(*args)`` (a
SUMO batch's worker owns its SUMO: libsumo holds one simulation per process and is not
thread-safe, so every worker is its own process). A worker runs one job at a time through its
``serve(job)``; :func:`drain` hands queued jobs to idle workers and passes each outcome back as it
finishes. A worker that dies mid-job is replaced (a fresh process here, a fresh actor on a
cluster) and its job comes back as an :class:`Outcome` without a result, for the caller to retry.

- :class:`LocalPool`: ``spawn``-ed processes on this machine (the default).
- :class:`RayPool`: Ray actors on a running cluster (``--ray auto`` or ``--ray HOST:PORT``); the
  workers' ``args`` (the models) go into the object store once, whatever the number of workers.

Ray is imported only here and only when a :class:`RayPool` connects (``pip install '.[ray]'``).
"""

import multiprocessing as mp
import socket
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from multiprocessing.connection import Connection, wait
from typing import Any, Protocol

from agent.contract.errors import UsageError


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
def _serve(conn: Connection, make: Callable[..., PoolWorker], args: Sequence[Any]) -> None:
    """A worker process: build the worker, serve jobs until told to stop (None)."""
    worker = make(*args)
    try:
        while True:
            job = conn.recv()
            if job is None:
                break
            conn.send(worker.serve(job))
    except (EOFError, KeyboardInterrupt):
        pass
    finally:
        worker.close()


@dataclass
class _Slot:
    proc: Any
    conn: Connection
    job: Any = None
    busy: bool = False


class _Processes:
    """:class:`LocalPool`'s workers: one ``spawn``-ed process each, replaced when it dies."""

    def __init__(self, make: Callable[..., PoolWorker], args: Sequence[Any], size: int):
        self._ctx = mp.get_context("spawn")
        self._make, self._args = make, tuple(args)
        self.slots = [self._spawn() for _ in range(size)]

    def _spawn(self) -> _Slot:
        parent, child = self._ctx.Pipe()
        proc = self._ctx.Process(target=_serve, args=(child, self._make, self._args), daemon=True)
        proc.start()
        child.close()
        return _Slot(proc, parent)

    def idle(self) -> bool:
        return any(not s.busy for s in self.slots)

    def busy(self) -> int:
        return sum(s.busy for s in self.slots)

    def submit(self, job: Any) -> None:
        slot = next(s for s in self.slots if not s.busy)
        slot.job, slot.busy = job, True
        slot.conn.send(job)

    def wait(self) -> list[Outcome]:
        busy = [s for s in self.slots if s.busy]
        ready = wait([s.conn for s in busy] + [s.proc.sentinel for s in busy])
        out = []
        for i, s in enumerate(self.slots):
            if not s.busy or (s.conn not in ready and s.proc.sentinel not in ready):
                continue
            msg, got = None, False
            try:
                if s.conn.poll():
                    msg, got = s.conn.recv(), True
            except (EOFError, OSError):
                got = False
            if not got:  # the worker died (with its SUMO): a fresh one takes its place
                out.append(Outcome(s.job, error=f"worker died (exit code {s.proc.exitcode})"))
                s.conn.close()
                self.slots[i] = self._spawn()
                continue
            out.append(Outcome(s.job, msg))
            s.job, s.busy = None, False
        return out

    def close(self) -> None:
        for s in self.slots:
            try:
                s.conn.send(None)
            except (OSError, BrokenPipeError):
                pass
        for s in self.slots:
            s.proc.join(timeout=10)
            if s.proc.is_alive():
                s.proc.terminate()


@dataclass(frozen=True)
class LocalPool:
    """Worker processes on this machine."""

    workers: int = 1

    def start(self, make: Callable[..., PoolWorker], args: Sequence[Any], size: int) -> Workers:
        return _Processes(make, args, size)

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

    def serve(self, job: Any) -> Any:
        return self.worker.serve(job)

    def close(self) -> None:
        self.worker.close()


class _Actors:
    """:class:`RayPool`'s workers: one actor each, replaced by a fresh one when its process dies
    (as the local pool replaces a process; Ray's own restarts would re-run a constructor that
    fails for good forever, and warn on every start about arguments in the object store)."""

    def __init__(self, make: Callable[..., PoolWorker], args: Sequence[Any], size: int):
        import ray

        #: Put once, read by every actor, the replacements too (so kept alive here).
        self.refs = [ray.put(a) for a in args]
        self._host = ray.remote(_Host).options(num_cpus=1, max_restarts=0, max_task_retries=0)
        self._make = make
        self.actors = [self._spawn() for _ in range(size)]
        self.jobs: list[Any] = [None] * size
        self.busy_at: list[bool] = [False] * size
        self.pending: dict[Any, int] = {}  # ObjectRef of a serve call -> its actor's index

    def _spawn(self) -> Any:
        return self._host.remote(self._make, self.refs)

    def idle(self) -> bool:
        return not all(self.busy_at)

    def busy(self) -> int:
        return sum(self.busy_at)

    def submit(self, job: Any) -> None:
        i = self.busy_at.index(False)
        self.jobs[i], self.busy_at[i] = job, True
        self.pending[self.actors[i].serve.remote(job)] = i

    def wait(self) -> list[Outcome]:
        import ray

        refs = list(self.pending)
        ray.wait(refs, num_returns=1)
        ready, _ = ray.wait(refs, num_returns=len(refs), timeout=0)
        out = []
        for ref in sorted(ready, key=self.pending.__getitem__):  # in worker order, as locally
            i = self.pending.pop(ref)
            try:
                outcome = Outcome(self.jobs[i], ray.get(ref))
            except ray.exceptions.RayError as exc:  # the actor is gone: a fresh one
                why = f"{type(exc).__name__}: {(str(exc).strip().splitlines() or [''])[0]}"
                outcome = Outcome(self.jobs[i], error=f"worker died ({why})")
                ray.kill(self.actors[i])
                self.actors[i] = self._spawn()
            out.append(outcome)
            self.jobs[i], self.busy_at[i] = None, False
        return out

    def close(self) -> None:
        import ray

        try:
            ray.get([a.close.remote() for a in self.actors], timeout=30)
        except ray.exceptions.RayError:
            pass
        for a in self.actors:
            ray.kill(a)


@dataclass
class RayPool:
    """Ray actors on a running cluster: ``address`` is ``auto`` or ``HOST:PORT`` (the head's GCS
    port, ``ray start --head --port PORT``). ``workers`` 0: one per CPU of the cluster."""

    address: str
    workers: int = 0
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
        return _Actors(make, args, size)

    def describe(self) -> str:
        return f"ray {self.address}"

    def close(self) -> None:
        """Leave the cluster if :meth:`connect` joined it (the cluster keeps running)."""
        if self._connected:
            import ray

            ray.shutdown()
            self._connected = False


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
