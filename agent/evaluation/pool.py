"""What every pool of workers shares: the worker's protocol, outcomes, :func:`drain`, and the one
restart rule.

A pool starts ``size`` workers, each one stateful object built once from ``make(*args)`` (a SUMO
batch's worker owns its SUMO: libsumo holds one simulation per process, so every worker is its
own process or actor). A worker gets jobs only once it says it is ready. :class:`Restarting` is
the rule, whatever a worker runs in (a :class:`Backend`: a local process, a Ray actor):

- a worker that dies mid-job is replaced by a fresh one, and its job comes back as an
  :class:`Outcome` without a result, for the caller to retry (or record as failed);
- one that dies as it starts, or is not ready within ``start_timeout_s``, is started again,
  ``start_attempts`` times in a row at most; then its place is given up, and with every place
  given up the pool fails with a :class:`WorkerStartError`, never a hang.
"""

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, Generic, Protocol, TypeVar

from agent.contract.errors import UsageError

#: A worker that has not said it is ready this long after it was started counts as dead.
START_TIMEOUT_S = 300.0
#: Starts in a row that one worker's place may fail (its process or actor dies, or does not get
#: ready in time) before it is given up; with every place given up the pool fails.
START_ATTEMPTS = 3


class WorkerStartError(UsageError):
    """Every worker died as it started, attempt after attempt: no job can run."""


class PoolWorker(Protocol):
    """What a pool runs: built once per worker process, then one job after another."""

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


@dataclass(frozen=True)
class Reply:
    """What a backend heard from a worker: for one that starts, ``ok`` is ready (else ``value``
    says why not); for one that runs a job, ``ok`` is its result in ``value`` (else why it
    died). ``hint`` is what a failed start most likely ran into, for the pool's error."""

    ok: bool
    value: Any = None
    hint: str = ""


H = TypeVar("H")


class Backend(Protocol[H]):
    """How one kind of worker (``H``: its process, its actor) is started, given a job, heard
    from and stopped; :class:`Restarting` decides when."""

    def start(self) -> H:
        """A new worker, building itself (``make(*args)``) and saying when it is ready."""
        ...

    def submit(self, worker: H, job: Any) -> None:
        """Hand ``job`` to a ready worker; one that died idle is left for :meth:`wait` to see."""
        ...

    def wait(
        self, starting: Sequence[H], running: Sequence[H], timeout_s: float | None
    ) -> dict[H, Reply]:
        """Block until one of these workers is heard from (or ``timeout_s``); a
        :class:`Reply` for each that was (keyed by the worker)."""
        ...

    def stop(self, worker: H, kill: bool) -> None:
        """A worker that is gone or going (``kill``: one that hangs): release it."""
        ...

    def close(self, ready: Sequence[H], starting: Sequence[H]) -> None:
        """Stop every worker: ready ones close theirs, starting ones are cut off."""
        ...


@dataclass(eq=False)
class _Place(Generic[H]):
    """One worker's place in the pool, and what its worker does."""

    worker: H
    #: It must say it is ready by then (``time.monotonic()``), or it counts as dead.
    deadline: float
    #: Failed starts in a row of this place before this one.
    failed_starts: int = 0
    ready: bool = False
    job: Any = None
    busy: bool = False


class Restarting(Generic[H]):
    """``size`` workers of ``backend``, replaced as the module says; the :class:`Workers` that
    :func:`drain` runs. ``given_up`` holds why each given-up place's last start failed."""

    def __init__(
        self,
        backend: Backend[H],
        size: int,
        start_timeout_s: float = START_TIMEOUT_S,
        start_attempts: int = START_ATTEMPTS,
    ):
        self.backend = backend
        self._timeout_s, self._attempts = start_timeout_s, start_attempts
        self.given_up: list[str] = []
        self._hint = ""
        self.places = [self._start() for _ in range(size)]

    def _start(self, failed_starts: int = 0) -> _Place[H]:
        return _Place(self.backend.start(), time.monotonic() + self._timeout_s, failed_starts)

    def idle(self) -> bool:
        return any(p.ready and not p.busy for p in self.places)

    def busy(self) -> int:
        return sum(p.busy for p in self.places)

    def submit(self, job: Any) -> None:
        place = next(p for p in self.places if p.ready and not p.busy)
        place.job, place.busy = job, True
        self.backend.submit(place.worker, job)

    def wait(self) -> list[Outcome]:
        """Finished jobs (and jobs whose worker died), in place order; also takes in workers as
        they start, and restarts (or gives up) those that fail to."""
        watched = [p for p in self.places if not p.ready or p.busy]
        if not watched:
            return []
        starting = [p for p in watched if not p.ready]
        timeout = None
        if starting:
            timeout = max(0.0, min(p.deadline for p in starting) - time.monotonic())
        running = [p.worker for p in watched if p.ready]
        heard = self.backend.wait([p.worker for p in starting], running, timeout)
        out = []
        for p in watched:
            reply = heard.get(p.worker)
            if not p.ready:
                if reply is None and time.monotonic() >= p.deadline:
                    self._start_failed(p, f"not ready after {self._timeout_s:g} s", kill=True)
                elif reply is not None and reply.ok:
                    p.ready, p.failed_starts = True, 0
                elif reply is not None:
                    self._hint = reply.hint or self._hint
                    self._start_failed(p, reply.value)
            elif reply is not None and reply.ok:
                out.append(Outcome(p.job, reply.value))
                p.job, p.busy = None, False
            elif reply is not None:  # the worker died (with its SUMO): a fresh one takes its place
                self.backend.stop(p.worker, kill=False)
                out.append(Outcome(p.job, error=f"worker died ({reply.value})"))
                self.places[self.places.index(p)] = self._start()
        return out

    def _start_failed(self, place: _Place[H], why: str, kill: bool = False) -> None:
        """Another worker in its place, or (after ``start_attempts`` in a row) the place given
        up; none left is a :class:`WorkerStartError`."""
        self.backend.stop(place.worker, kill)
        i = self.places.index(place)
        if place.failed_starts + 1 < self._attempts:
            self.places[i] = self._start(place.failed_starts + 1)
            return
        del self.places[i]
        self.given_up.append(why)
        if not self.places:
            raise WorkerStartError(start_error(self.given_up, self._attempts, self._hint))

    def close(self) -> None:
        self.backend.close(
            [p.worker for p in self.places if p.ready],
            [p.worker for p in self.places if not p.ready],
        )


def start_error(why: Sequence[str], attempts: int, hint: str = "") -> str:
    """Why a pool failed: each of its places (``why``: its last start's reason) failed
    ``attempts`` starts in a row."""
    reasons = "; ".join(dict.fromkeys(why))
    who = "the worker died as it" if len(why) == 1 else f"all {len(why)} workers died as they"
    text = f"no worker could start: {who} started, {attempts} times in a row ({reasons})"
    if hint:
        text += f"; {hint}"
    return text
