"""The local pool's own cases, on real spawned processes: a worker that dies without a word as
it starts is named with the likely cause (a script without a main guard hung a batch for ever),
and closing the pool leaves no process behind."""

import multiprocessing as mp
import os
import subprocess
import sys
import textwrap
import time

import pytest

from agent.evaluation.local_pool import MAIN_GUARD_HINT, LocalPool
from agent.evaluation.pool import Outcome, WorkerStartError, drain

#: More than a pipe holds (64 KiB): spawn's own start-up data of this size blocked the parent
#: for ever when the child died before reading it.
BIG = b"x" * 1_000_000


class Echo:
    """A worker that dies as it starts (``how``: exit at once, or raise), or echoes its jobs
    with its process id and the size of its args."""

    def __init__(self, how: str, payload: bytes):
        if how == "exit":
            os._exit(3)
        if how == "raise":
            raise RuntimeError("no SUMO on this node")
        self.size = len(payload)

    def serve(self, job: int) -> tuple[int, int]:
        return job + self.size, os.getpid()

    def close(self) -> None:
        pass


def _run(pool: LocalPool, how: str, jobs: int = 2) -> list[Outcome]:
    workers = pool.start(Echo, (how, BIG), pool.workers)
    outcomes: list[Outcome] = []
    try:
        drain(workers, list(range(jobs)), outcomes.append)
    finally:
        workers.close()
    return outcomes


@pytest.mark.parametrize(("how", "hinted"), [("exit", True), ("raise", False)])
def test_only_a_worker_that_died_without_a_word_is_hinted_at_the_main_guard(how, hinted):
    t0 = time.perf_counter()
    with pytest.raises(WorkerStartError) as err:
        _run(LocalPool(1, start_attempts=2), how)
    assert ("exit code 3" in str(err.value)) is hinted
    assert str(err.value).endswith(MAIN_GUARD_HINT) is hinted
    assert time.perf_counter() - t0 < 20  # its 1 MB of args did not block the parent


def test_every_job_runs_in_a_worker_process_and_closing_leaves_none():
    outcomes = _run(LocalPool(2), "none", jobs=8)
    assert sorted(o.result[0] for o in outcomes) == [len(BIG) + j for j in range(8)]
    assert os.getpid() not in {o.result[1] for o in outcomes}
    assert mp.active_children() == []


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
