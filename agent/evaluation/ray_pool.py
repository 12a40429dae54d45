"""Workers as Ray actors on a running cluster (``--ray auto`` or ``--ray HOST:PORT``).

The workers' ``args`` (the models) go into the object store once, whatever the number of
workers. An actor whose process dies is replaced by a fresh one by :mod:`agent.evaluation.pool`'s
rule, as a local process is: Ray's own restarts would re-run a constructor that fails for good
for ever, and warn on every start about arguments in the object store. Ray is imported only
when a pool connects (``pip install '.[ray]'``).
"""

import socket
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from agent.contract.errors import UsageError
from agent.evaluation.pool import (
    START_ATTEMPTS,
    START_TIMEOUT_S,
    PoolWorker,
    Reply,
    Restarting,
    Workers,
)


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


def ray_error(exc: Exception) -> str:
    """A Ray error in a line: its kind, and the first line of what it says (or, where that
    names its creation task, the line of the exception the constructor raised)."""
    lines = [x.strip() for x in str(exc).strip().splitlines() if x.strip()]
    raised = [x for x in lines if x.split(":")[0].endswith(("Error", "Exception"))]
    if "creation task" in (lines or [""])[0] and raised:
        return raised[-1]
    return f"{type(exc).__name__}: {(lines or [''])[0]}"


@dataclass(eq=False)
class Actor:
    """One worker actor, and the call it is waited on for: ``ready()`` as it starts, then each
    job's ``serve(job)``."""

    actor: Any
    call: Any = None


class Actors:
    """The :class:`agent.evaluation.pool.Backend` of Ray actors, one CPU each."""

    def __init__(self, make: Callable[..., PoolWorker], args: Sequence[Any]):
        import ray

        #: Put once, read by every actor, the replacements too (so kept alive here).
        self.refs = [ray.put(a) for a in args]
        self._host = ray.remote(_Host).options(num_cpus=1, max_restarts=0, max_task_retries=0)
        self._make = make

    def start(self) -> Actor:
        actor = self._host.remote(self._make, self.refs)
        return Actor(actor, actor.ready.remote())

    def submit(self, worker: Actor, job: Any) -> None:
        worker.call = worker.actor.serve.remote(job)

    def wait(
        self, starting: Sequence[Actor], running: Sequence[Actor], timeout_s: float | None
    ) -> dict[Actor, Reply]:
        import ray

        refs = [w.call for w in [*starting, *running]]
        ray.wait(refs, num_returns=1, timeout=timeout_s)
        done = set(ray.wait(refs, num_returns=len(refs), timeout=0)[0])
        heard = {}
        for w in [*starting, *running]:
            if w.call not in done:
                continue
            try:
                heard[w] = Reply(True, ray.get(w.call))
            except ray.exceptions.RayError as exc:  # its constructor raised, or it is gone
                heard[w] = Reply(False, ray_error(exc))
            w.call = None
        return heard

    def stop(self, worker: Actor, kill: bool) -> None:
        import ray

        ray.kill(worker.actor)  # an actor is always cut off: its process may still run

    def close(self, ready: Sequence[Actor], starting: Sequence[Actor]) -> None:
        import ray

        try:
            ray.get([w.actor.close.remote() for w in ready], timeout=30)
        except ray.exceptions.RayError:
            pass
        for w in [*ready, *starting]:
            ray.kill(w.actor)


@dataclass
class RayPool:
    """Ray actors on a running cluster: ``address`` is ``auto`` or ``HOST:PORT`` (the head's GCS
    port, ``ray start --head --port PORT``). ``workers`` 0: one per CPU of the cluster."""

    address: str
    workers: int = 0
    start_timeout_s: float = START_TIMEOUT_S
    start_attempts: int = START_ATTEMPTS
    #: Where the address came from, as the messages name it (default ``--ray ADDRESS``).
    given_as: str = ""
    _connected: bool = field(default=False, repr=False)

    def connect(self) -> "RayPool":
        """Join the cluster (once), failing fast with a :class:`UsageError` naming the address;
        ``workers`` 0 becomes the cluster's CPUs, more workers than CPUs is refused."""
        if self._connected:
            return self
        given = self.given_as or f"--ray {self.address}"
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
                    f"{given}: the cluster wants its auth token on this machine "
                    f"(docs/cluster.md): {exc}"
                ) from None
            except (ConnectionError, RuntimeError, ValueError) as exc:
                raise UsageError(f"{given}: no Ray cluster there ({exc})") from None
            self._connected = True
        cpus = int(ray.cluster_resources().get("CPU", 0))
        if cpus < 1:
            raise UsageError(f"{given}: the cluster has no CPUs to run workers on")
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
        backend = Actors(make, args)
        return Restarting(backend, size, self.start_timeout_s, self.start_attempts)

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
