"""A table on worker processes: one start of the workers for all its cells, and the same
episodes, trajectories and table as in-process."""

import json
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from agent.evaluation.batch import BatchConfig
from agent.evaluation.evaluate import cell_keys, run_cells
from agent.evaluation.results import ResultsDir
from agent.evaluation.schedulers import LocalPool
from agent.evaluation.tables import TABLE1_SPEC, run_table
from agent.policy.policies import KeepPolicy
from agent.policy.registry import DEFAULT_MODEL, make_policy


@dataclass
class CountingPool:
    """The real local pool, counting how often its workers are started."""

    workers: int
    starts: list[int] = field(default_factory=list)

    def start(self, make, args, size):
        self.starts.append(size)
        return LocalPool(self.workers).start(make, args, size)

    def describe(self) -> str:
        return "local"

    def close(self) -> None:
        pass


def _episodes(out: Path) -> list[str]:
    return sorted((out / "episodes.jsonl").read_text().splitlines())


@pytest.mark.slow
def test_table1_on_two_workers_starts_them_once_and_gives_the_in_process_table(tmp_path):
    policies = [make_policy(name, str(DEFAULT_MODEL)) for name in ("rl", "keep")]
    here, pool_out = tmp_path / "here", tmp_path / "pool"
    run_table(TABLE1_SPEC, policies, 6, 3, BatchConfig(out=here), "freeway table1 (test)")
    pool = CountingPool(workers=2)
    cfg = BatchConfig(out=pool_out)
    run_table(TABLE1_SPEC, policies, 6, 3, cfg, "freeway table1 (test)", scheduler=pool)

    assert pool.starts == [2]  # 4 conditions x 2 policies, 16 chunks, one start of 2 workers
    assert _episodes(pool_out) == _episodes(here) and len(_episodes(here)) == 4 * 2 * 6
    trajectories = sorted(p.name for p in (here / "trajectories").glob("*.json"))
    assert len(trajectories) == 4 * 2  # each cell's first episode, not each chunk's
    assert sorted(p.name for p in (pool_out / "trajectories").glob("*.json")) == trajectories
    for name in trajectories:
        assert (pool_out / "trajectories" / name).read_text() == (
            here / "trajectories" / name
        ).read_text()
    rows = [json.loads((out / "summary.json").read_text())["rows"] for out in (here, pool_out)]
    assert rows[0] == rows[1]  # in cell order, summed in episode order: not the end order
    assert [(r["policy"], r["condition"]["entry_interval_s"]) for r in rows[1]] == [
        (p, i) for i in (8.0, 4.0, 2.0, 1.0) for p in ("rl", "keep")
    ]
    assert (pool_out / "table.md").read_text() == (here / "table.md").read_text()


def test_two_policies_of_one_name_or_a_cell_twice_are_refused_before_any_episode():
    a, b = make_policy("keep", str(DEFAULT_MODEL)), make_policy("keep", str(DEFAULT_MODEL))
    cond = TABLE1_SPEC.conditions[0]
    with pytest.raises(ValueError, match="two policies are named 'keep'"):
        run_cells([(a, cond), (b, cond)], 1, 0)
    with pytest.raises(ValueError, match="given twice"):
        run_cells([(a, cond), (a, cond)], 1, 0)


def test_a_summary_sums_in_episode_order_whatever_order_the_episodes_ended_in(tmp_path):
    """A cell's records appended in order and reversed: without an order their float sums
    differ in the last digits (this cell is one where they do); with it, the summaries agree."""
    keep = make_policy("keep", str(DEFAULT_MODEL))
    cells = [(keep, TABLE1_SPEC.conditions[0])]
    records = run_cells(cells, 40, 0)
    summaries: dict[str, list] = {}
    for name, ordered in (("in", records), ("reversed", records[::-1])):
        results = ResultsDir(tmp_path / name)
        results.begin({"seed": 0})
        results.append(ordered)
        summaries[name] = results.write_summary(0, "test")["rows"]
        summaries[f"{name}, ordered"] = results.write_summary(
            0, "test", order=cell_keys(cells, 40, 0)
        )["rows"]
    assert summaries["in"][0]["mean_return"] != summaries["reversed"][0]["mean_return"]
    assert summaries["in, ordered"] == summaries["reversed, ordered"]


class BrokenPolicy(KeepPolicy):
    """A policy of ours with a bug: every decision raises."""

    def act(self, grids):
        raise ValueError("a bug of ours")


def test_a_table_where_every_task_fails_says_none_finished_and_keeps_the_failures(tmp_path):
    """No episode finished: the run says so (0 of 12) and where the failures are, instead of
    failing to draw an empty chart."""
    from agent.contract.errors import IncompleteRun

    cfg = BatchConfig(out=tmp_path / "t", max_attempts=1)
    with pytest.raises(IncompleteRun, match="only 0 of 12 episodes finished") as caught:
        run_table(TABLE1_SPEC, [BrokenPolicy()], 3, 0, cfg, "freeway table1 (test)")
    assert "failures.jsonl" in str(caught.value)
    assert "a bug of ours" in (tmp_path / "t" / "failures.jsonl").read_text()
