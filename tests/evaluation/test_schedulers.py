"""Workers that die as they start, on real spawned processes: retried a few times, then the pool
fails with a message, never a hang (a script without a main guard hung a batch for ever)."""

import os
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from agent.evaluation.schedulers import LocalPool, Outcome, WorkerStartError, drain

#: More than a pipe holds (64 KiB): spawn's own start-up data of this size blocked the parent
#: for ever when the child died before reading it.
BIG = b"x" * 1_000_000


class Echo:
    """A worker that counts its starts in ``log`` and does as ``how`` says at its ``n``th."""

    def __init__(self, log: str, how: str, until: int, payload: bytes):
        with open(log, "a") as fh:
            fh.write(f"{os.getpid()}\n")
        starts = len(Path(log).read_text().split())
        if starts <= until:
            if how == "exit":
                os._exit(3)
            if how == "raise":
                raise RuntimeError("no SUMO on this node")
            if how == "hang":
                time.sleep(600)
        self.size = len(payload)

    def serve(self, job: int) -> int:
        return job + self.size

    def close(self) -> None:
        pass


def _run(pool: LocalPool, log: Path, how: str, until: int, jobs: int = 2) -> list[Outcome]:
    workers = pool.start(Echo, (str(log), how, until, BIG), pool.workers)
    outcomes: list[Outcome] = []
    try:
        drain(workers, list(range(jobs)), outcomes.append)
    finally:
        workers.close()
    return outcomes


def _starts(log: Path) -> int:
    return len(log.read_text().split()) if log.exists() else 0


@pytest.mark.parametrize(
    ("how", "says", "timeout_s"),
    [
        ("exit", "exit code 3", 300.0),
        ("raise", "RuntimeError: no SUMO on this node", 300.0),
        ("hang", "not ready after 1 s", 1.0),
    ],
)
def test_a_worker_that_never_starts_fails_the_pool_after_its_attempts(
    tmp_path, how, says, timeout_s
):
    log = tmp_path / "starts"
    t0 = time.perf_counter()
    with pytest.raises(WorkerStartError, match="no worker could start") as err:
        _run(LocalPool(1, start_timeout_s=timeout_s, start_attempts=2), log, how, until=99)
    assert says in str(err.value) and "2 times in a row" in str(err.value)
    assert ("__main__" in str(err.value)) is (how == "exit")  # it died without saying why
    # Two starts (one that hangs may be cut off before it gets to its log, on a loaded machine).
    assert _starts(log) == 2 or (how == "hang" and _starts(log) < 2)
    assert time.perf_counter() - t0 < 20


def test_a_worker_that_dies_as_it_starts_is_replaced_and_no_job_is_lost(tmp_path):
    log = tmp_path / "starts"
    outcomes = _run(LocalPool(1), log, "exit", until=2, jobs=4)  # the third start of three
    assert [o.result for o in outcomes] == [len(BIG) + j for j in reversed(range(4))]
    assert not any(o.died for o in outcomes)  # a job never went to a worker that was not ready
    assert _starts(log) == 3


def test_a_batch_script_without_a_main_guard_fails_with_a_message_not_a_hang(tmp_path):
    """What hung: each spawned worker re-runs the script, which starts a batch of its own and
    dies; the parent used to block for ever sending it the model (a zombie worker, no output)."""
    script = tmp_path / "sweep.py"
    script.write_text(
        textwrap.dedent(
            f"""
            from pathlib import Path
            from agent.evaluation.batch import BatchConfig, make_tasks, run_batch
            from agent.evaluation.conditions import SumoCondition

            tasks = make_tasks(["rl"], [SumoCondition(16.0, 0.5)], 1, seed=1)
            run_batch(tasks, BatchConfig(out=Path({str(tmp_path / "out")!r})), workers=1)
            """
        )
    )
    t0 = time.perf_counter()
    done = subprocess.run(
        [sys.executable, str(script)], capture_output=True, text=True, timeout=60, cwd=tmp_path
    )
    assert done.returncode != 0
    last = done.stderr.strip().splitlines()[-1]
    assert last.startswith("agent.evaluation.pool.WorkerStartError: no worker could start")
    assert 'if __name__ == "__main__":' in last
    assert time.perf_counter() - t0 < 30
