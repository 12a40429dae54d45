"""The one restart rule, on both real backends (spawned processes, actors on a Ray head this
module starts in-process): a worker that dies mid-job gives its job back and is replaced; one
that fails as it starts is started again, then its place is given up and the pool fails."""

import os
import time
from collections.abc import Callable
from pathlib import Path

import pytest

from agent.evaluation.local_pool import LocalPool
from agent.evaluation.pool import Outcome, WorkerStartError, drain, start_error
from agent.evaluation.ray_pool import RayPool


class Flaky:
    """Counts its starts in ``log`` and does as ``how`` says at starts up to ``until``; its
    first job ``"die"`` (marked in ``log``.died) kills its process."""

    def __init__(self, log: str, how: str, until: int):
        with open(log, "a") as fh:
            fh.write(f"{os.getpid()}\n")
        if len(Path(log).read_text().split()) <= until:
            if how == "exit":
                os._exit(3)
            if how == "raise":
                raise RuntimeError("no SUMO on this node")
            if how == "hang":
                time.sleep(600)
        self.log = log

    def serve(self, job: object) -> tuple[object, int]:
        died = Path(self.log + ".died")
        if job == "die" and not died.exists():
            died.touch()
            os._exit(4)
        return job, os.getpid()

    def close(self) -> None:
        pass


MakePool = Callable[..., LocalPool | RayPool]


@pytest.fixture(params=["local", "ray"])
def kind(request) -> str:
    return request.param


@pytest.fixture
def pool(kind, request) -> MakePool:
    """A pool of one worker of ``kind``, with these start settings."""
    if kind == "local":
        return lambda **kw: LocalPool(1, **kw)
    address = request.getfixturevalue("ray_head")
    return lambda **kw: RayPool(address, 1, **kw)


def _drain(
    pool: LocalPool | RayPool, log: Path, how: str, until: int, jobs: list, retry: bool = False
) -> list[Outcome]:
    """``jobs`` through one worker of ``pool``; with ``retry``, a died job is run again."""
    workers = pool.start(Flaky, (str(log), how, until), 1)
    outcomes: list[Outcome] = []
    queue = list(reversed(jobs))

    def handle(outcome: Outcome) -> None:
        outcomes.append(outcome)
        if outcome.died and retry:
            queue.append(outcome.job)

    try:
        drain(workers, queue, handle)
    finally:
        workers.close()
    return outcomes


def _starts(log: Path) -> list[int]:
    return [int(x) for x in log.read_text().split()] if log.exists() else []


def test_a_worker_that_dies_mid_job_gives_it_back_and_a_fresh_one_takes_its_place(
    kind, pool, tmp_path
):
    log = tmp_path / "starts"
    outcomes = _drain(pool(), log, "none", 0, ["die", 1, 2], retry=True)
    died, *served = outcomes
    assert died.job == "die" and died.died
    local = died.error == "worker died (exit code 4)"
    assert local if kind == "local" else died.error.startswith("worker died (ActorDiedError")
    assert [o.result[0] for o in served] == ["die", 1, 2]  # retried at once, then the rest
    first, second = _starts(log)
    assert {o.result[1] for o in served} == {second} != {first}


def test_a_worker_that_fails_its_first_starts_is_replaced_and_no_job_is_lost(pool, tmp_path):
    log = tmp_path / "starts"
    outcomes = _drain(pool(start_attempts=3), log, "raise", 2, [1, 2, 3])
    assert [o.result[0] for o in outcomes] == [1, 2, 3]
    assert not any(o.died for o in outcomes)  # no job went to a worker that was not ready
    assert len(_starts(log)) == 3 and {o.result[1] for o in outcomes} == {_starts(log)[-1]}


@pytest.mark.parametrize(
    ("how", "says", "timeout_s"),
    [
        ("raise", "RuntimeError: no SUMO on this node", 300.0),
        ("hang", "not ready after 2 s", 2.0),
    ],
)
def test_a_worker_that_never_starts_fails_the_pool_after_its_attempts(
    pool, tmp_path, how, says, timeout_s
):
    log = tmp_path / "starts"
    t0 = time.perf_counter()
    with pytest.raises(WorkerStartError, match="no worker could start") as err:
        _drain(pool(start_timeout_s=timeout_s, start_attempts=2), log, how, 99, [1, 2])
    assert says in str(err.value) and "2 times in a row" in str(err.value)
    # Two starts (one that hangs may be cut off before it gets to its log, on a loaded machine).
    assert len(_starts(log)) == 2 or (how == "hang" and len(_starts(log)) < 2)
    assert time.perf_counter() - t0 < 40


def test_the_pools_error_names_each_reason_once_and_how_many_places_failed():
    assert start_error(["exit code 3"], 2) == (
        "no worker could start: the worker died as it started, 2 times in a row (exit code 3)"
    )
    text = start_error(["a", "b", "a"], 3, hint="a hint")
    assert text.startswith("no worker could start: all 3 workers died as they started, 3 times")
    assert text.endswith("(a; b); a hint")
