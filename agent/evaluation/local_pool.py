"""Workers as ``spawn``-ed processes on this machine: the default pool (:class:`LocalPool`).

A worker's args (the models, megabytes) go through its pipe once it runs, not with the process's
start-up data: ``spawn`` writes that while it holds the read end of its pipe too, so a child that
dies before it read it all (one that re-ran a script without a main guard) left the parent
blocked in ``Process.start()`` for ever. When to restart a worker is :mod:`agent.evaluation.pool`'s.
"""

import multiprocessing as mp
import threading
import traceback
from collections.abc import Callable, Sequence
from contextlib import suppress
from dataclasses import dataclass
from multiprocessing.connection import Connection, wait
from multiprocessing.process import BaseProcess
from multiprocessing.reduction import ForkingPickler
from typing import Any

from agent.evaluation.pool import (
    START_ATTEMPTS,
    START_TIMEOUT_S,
    PoolWorker,
    Reply,
    Restarting,
    Workers,
)

_READY, _FAILED = "ready", "failed"

#: What a worker that died as it started without saying why most likely ran into.
MAIN_GUARD_HINT = (
    "it died before it could say why (its error, if any, is above); from a script, start the "
    'batch under `if __name__ == "__main__":`, as each worker process imports the main module '
    "again (multiprocessing's spawn)"
)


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
    fails when the worker died first, which :meth:`Processes.wait` sees for itself."""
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


@dataclass(eq=False)
class Process:
    """One worker process, its end of the pipe, and the thread that sends it its args."""

    proc: BaseProcess
    conn: Connection
    sender: threading.Thread


class Processes:
    """The :class:`agent.evaluation.pool.Backend` of spawned processes."""

    def __init__(self, make: Callable[..., PoolWorker], args: Sequence[Any]):
        self._ctx = mp.get_context("spawn")
        self._make = make
        self._args = bytes(ForkingPickler.dumps(tuple(args)))  # once; one that won't, fails here

    def start(self) -> Process:
        parent, child = self._ctx.Pipe()
        proc = self._ctx.Process(target=_serve, args=(child, self._make), daemon=True)
        proc.start()
        child.close()
        sender = threading.Thread(target=_send_args, args=(parent, self._args), daemon=True)
        sender.start()
        return Process(proc, parent, sender)

    def submit(self, worker: Process, job: Any) -> None:
        with suppress(OSError):  # it died idle: wait() sees it gone and hands the job back
            worker.conn.send(job)

    def wait(
        self, starting: Sequence[Process], running: Sequence[Process], timeout_s: float | None
    ) -> dict[Process, Reply]:
        watched = [*starting, *running]
        fired = set(wait([w.conn for w in watched] + [w.proc.sentinel for w in watched], timeout_s))
        heard = {}
        for w in watched:
            if w.conn not in fired and w.proc.sentinel not in fired:
                continue
            got, msg = _receive(w.conn)
            if not got:  # it died: reaped first, so that its exit code is known
                self.stop(w, kill=False)
                hint = MAIN_GUARD_HINT if w in starting else ""  # it died before it could say why
                heard[w] = Reply(False, f"exit code {w.proc.exitcode}", hint)
            elif w not in starting:
                heard[w] = Reply(True, msg)
            elif msg[0] == _READY:
                w.sender.join()
                heard[w] = Reply(True)
            else:  # make() raised: its exception's last line
                heard[w] = Reply(False, msg[1].strip().splitlines()[-1])
        return heard

    def stop(self, worker: Process, kill: bool) -> None:
        worker.conn.close()
        if kill:
            worker.proc.terminate()
        worker.proc.join(timeout=5)
        if worker.proc.is_alive():
            worker.proc.kill()
            worker.proc.join(timeout=5)

    def close(self, ready: Sequence[Process], starting: Sequence[Process]) -> None:
        for w in ready:
            with suppress(OSError):
                w.conn.send(None)
        for w in starting:
            if w.sender.is_alive():  # still to take its args: nothing built yet
                w.proc.terminate()
            else:  # building its worker: it stops once it finds the pipe closed
                w.conn.close()
        for w in [*ready, *starting]:
            w.proc.join(timeout=10)
            if w.proc.is_alive():
                w.proc.terminate()
            w.conn.close()


@dataclass(frozen=True)
class LocalPool:
    """Worker processes on this machine."""

    workers: int = 1
    start_timeout_s: float = START_TIMEOUT_S
    start_attempts: int = START_ATTEMPTS

    def start(self, make: Callable[..., PoolWorker], args: Sequence[Any], size: int) -> Workers:
        backend = Processes(make, args)
        return Restarting(backend, size, self.start_timeout_s, self.start_attempts)

    def describe(self) -> str:
        return "local"

    def close(self) -> None:
        pass
