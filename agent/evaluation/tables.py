"""The paper's tables as one idea: a :class:`TableSpec` run by :func:`run_table`; here Tables 1
and 2 on our simulator (Table 3 and a SUMO scenario batch: :mod:`agent.evaluation.table3`).

Each writes, into its output folder, ``episodes.jsonl``, ``summary.json``, ``table.md`` (ours
beside the paper's) and a PNG chart; ours also one space-time plot per cell.
"""

import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from tqdm import tqdm

from agent.contract.errors import IncompleteRun
from agent.contract.policies import PolicyName
from agent.evaluation.batch import (
    BatchConfig,
    BatchResult,
    InProcess,
    make_tasks,
    run_batch,
    write_summary,
)
from agent.evaluation.conditions import Condition, FreewayCondition, SumoCondition
from agent.evaluation.paper import TABLE1, TABLE2
from agent.evaluation.plots import COLLISION_RATE, MEAN_SPEED, Metric, plot_rows, plot_trajectory
from agent.evaluation.results import (
    DESIRED_SPEED_INTERVAL_NOTE,
    RATE_INTERVAL_NOTE,
    SUPERVISOR_NOTE,
    EpisodeRecord,
    ResultsDir,
    desired_speed_text,
    fault_text,
    model_checksums,
    rate_interval_text,
    run_description,
    supervisor_text,
)
from agent.evaluation.schedulers import Scheduler
from agent.policy.checkpoint import git_commit
from agent.policy.policies import Policy

ENTRY_INTERVALS_S = (8.0, 4.0, 2.0, 1.0)
NOISES = (0.05, 0.10, 0.15)


@dataclass(frozen=True)
class TableOutputs:
    """What a table's text may cite: its seed, each cell's space-time plot (episode id -> path
    in the folder) and how SUMO changed lanes (None: our simulator)."""

    seed: int
    plots: dict[str, str]
    lane_changes: str | None = None


@dataclass(frozen=True)
class TableSpec:
    """A table: its cells' conditions (a run may give its own, e.g. on another network), its
    rows' default policies, its text and its chart."""

    name: str
    conditions: tuple[Condition, ...]
    default_policies: tuple[str, ...]
    render: Callable[[list[dict], TableOutputs], str]
    chart: Callable[[list[dict], Path], Path]
    #: A space-time plot of each cell's first episode (our simulator's tables).
    space_time_plots: bool = False


def run_table(
    spec: TableSpec,
    policies: Sequence[Policy] | Sequence[str],
    episodes: int,
    seed: int,
    cfg: BatchConfig,
    command: str,
    *,
    conditions: Sequence[Condition] | None = None,
    scheduler: Scheduler | None = None,
    resume: bool = False,
    overwrite: bool = False,
    models: dict[str, str] | None = None,
    extra: dict[str, Any] | None = None,
) -> dict:
    """Every condition x policy on the same scenarios, through the one episode pipeline
    (:func:`~agent.evaluation.batch.run_batch`), into ``cfg.out``: ``episodes.jsonl``,
    ``summary.json``, ``table.md`` and the chart (and each cell's first space-time plot).

    ``policies``: objects to act with as they are (our simulator's tables), or names that the
    pipeline builds (:func:`~agent.evaluation.batch.preload_sources`, SUMO's, with ``models``
    their weights' checksums as checked). In this process unless a ``scheduler`` is given. A
    folder that holds results is refused unless ``resume`` or ``overwrite``
    (:meth:`ResultsDir.begin`). The table is written from what finished; if episodes failed
    every attempt, :class:`IncompleteRun` says so after it is written.
    """
    scheduler = scheduler or InProcess()
    objects = {p.name: p for p in policies if not isinstance(p, str)}
    cfg = replace(cfg, provenance={"commit": git_commit(), "command": command, **cfg.provenance})
    names = [p if isinstance(p, str) else p.name for p in policies]
    conditions = list(conditions if conditions is not None else spec.conditions)
    out = cfg.out
    results = ResultsDir(out)
    checksums = models if models is not None else model_checksums(list(objects.values()))
    run = run_description(
        {n: checksums.get(n, "none") for n in names}, seed, conditions, command, cfg.stream
    )
    lane_changes = None
    if any(isinstance(c, SumoCondition) for c in conditions):
        lane_changes = run["lane_changes_counted"] = cfg.sumo.lane_changes_counted
    results.begin(run, resume=resume, overwrite=overwrite)
    if spec.space_time_plots:  # each cell's first episode
        cfg = replace(cfg, trajectories=1)
    tasks = make_tasks(names, conditions, episodes, seed, scheduler.workers)
    asked = sum(t.n for t in tasks)
    done = results.done_keys()
    resumed = sum(k in done for t in tasks for k in t.keys())
    with tqdm(total=asked, initial=resumed, desc=spec.name, unit="ep") as bar:

        def tick(record: EpisodeRecord | None) -> None:
            if record is not None:
                bar.set_postfix_str(f"{record.policy} {record.condition}", refresh=False)
            bar.update(1)

        result = run_batch(
            tasks,
            cfg,
            workers=scheduler.workers,
            resume=True,  # begin() above kept or cleared the folder
            on_episode=tick,
            scheduler=scheduler,
            policies=objects or None,
        )
    run_extra = {
        "table": spec.name,
        "scheduler": scheduler.describe(),
        "wall_s": round(result.wall_s, 2),
        "episodes_run": len(result.records),
        "episodes_resumed": result.skipped,
        "failures": result.failures,
        **({"lane_changes_counted": lane_changes} if lane_changes else {}),
        **(extra or {}),
    }
    summary = write_summary(results, tasks, seed, command, run_extra)
    if not summary["rows"]:  # nothing to tabulate or chart
        raise _incomplete(0, asked, result, out)
    plots = {}
    if spec.space_time_plots:
        for traj in sorted((out / "trajectories").glob("*.json")):
            png = plot_trajectory(traj, out / "plots" / f"{traj.stem}.png")
            plots[traj.stem] = str(png.relative_to(out))
    chart = spec.chart(summary["rows"], out)
    md = spec.render(summary["rows"], TableOutputs(seed, plots, lane_changes))
    md += f"\n![chart]({chart.name})\n\nProduced by `{command}` (seed {seed}).\n"
    (out / "table.md").write_text(md)
    finished = sum(r["episodes"] for r in summary["rows"])
    summary["finished"] = finished
    if finished < asked:  # the table holds what finished; the run still did less than asked
        raise _incomplete(finished, asked, result, out)
    return summary


def _incomplete(finished: int, asked: int, result: BatchResult, out: Path) -> IncompleteRun:
    """What a run that finished less than asked says: how many, where the failures are."""
    failed = len({f["episode"] for f in result.failed})
    return IncompleteRun(
        f"only {finished} of {asked} episodes finished ({failed} tasks failed every "
        f"attempt: {out / 'failures.jsonl'}); rerun with --resume to finish them"
    )


def _chart(metrics: tuple[Metric, ...], title: str) -> Callable[[list[dict], Path], Path]:
    """Our simulator's tables' chart: ``metrics`` per condition and policy, as ``chart.png``."""

    def chart(rows: list[dict], out: Path) -> Path:
        return plot_rows(rows, chart_label, metrics, out / "chart.png", title=title)

    return chart


def chart_label(row: dict) -> str:
    """A row's condition in words, for the charts: "1 veh./2 s" or "1 veh./2 s, ±5 %"."""
    c = row["condition"]
    noise = f", ±{100 * c['noise']:g} %" if c["noise"] else ""
    return f"1 veh./{c['entry_interval_s']:g} s{noise}"


def _label(row: dict) -> str:
    c = row["condition"]
    noise = f" ±{100 * c['noise']:g}%" if c["noise"] else ""
    return f"1/{c['entry_interval_s']:g}s{noise}"


def _plot_path(plots: dict[str, str], row: dict) -> str:
    """The space-time plot of this row's first episode (its policy, its condition)."""
    cond = row["condition"]
    cell = f"-i{cond['entry_interval_s']:g}-n{cond['noise']:g}-"
    # an episode id of this policy, any seed and index: rl's must not match rl-shield's
    pattern = rf"{re.escape(row['policy'])}-s\d+{re.escape(cell)}e\d+"
    paths = [p for name, p in sorted(plots.items()) if re.fullmatch(pattern, name)]
    return paths[0] if paths else ""


def render_table1(rows: list[dict], outputs: TableOutputs) -> str:
    plots = outputs.plots
    n = rows[0]["episodes"] if rows else 0
    lines = [
        f"# Table 1: RL vs DP ({n} scenarios per density)",
        "",
        "| density | policy | collisions per 100 (95 % interval) | at fault | lane changes per 100"
        " | desired speed (%) | supervisor | paper, per 100: collisions"
        " / lane changes / desired speed (%) | episode 0 |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for r in rows:
        interval = r["condition"]["entry_interval_s"]
        paper = TABLE1.get(interval, {}).get(r["policy"])
        paper_txt = " / ".join(map(str, paper)) if paper else "—"
        lines.append(
            f"| 1 veh./{interval:g} s | {r['policy']} | {_per_100(r)} | {fault_text(r)}"
            f" | {100 * r['lane_changes_per_episode']:.0f} |"
            f" {desired_speed_text(r)} | {supervisor_text(r)} | {paper_txt} |"
            f" [plot]({_plot_path(plots, r)}) |"
        )
    lines += ["", PER_100_NOTE, RATE_INTERVAL_NOTE, DESIRED_SPEED_INTERVAL_NOTE, SUPERVISOR_NOTE]
    return "\n".join(lines) + "\n"


#: The paper counts over 100 scenarios; ours are scaled to its unit at any episode count.
PER_100_NOTE = (
    "Collisions and lane changes per 100 scenarios, the paper's unit (its tables count 100); "
    "the totals are in summary.json."
)


def _per_100(row: dict) -> str:
    """Episodes with a collision per 100 (an episode ends at its first), with the interval."""
    return f"{row['collision_rate_pct']:.1f} ({rate_interval_text(row)})"


def render_table2(rows: list[dict], outputs: TableOutputs) -> str:
    plots = outputs.plots
    n = rows[0]["episodes"] if rows else 0
    lines = [
        f"# Table 2: collisions under position errors ({n} scenarios per cell)",
        "",
        "| density | policy | collisions per 100 at ±5 % | ±10 % | ±15 %"
        " | paper, per 100 (±5 / ±10 / ±15 %) |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    by_cell = {
        (r["policy"], r["condition"]["entry_interval_s"], r["condition"]["noise"]): r for r in rows
    }
    for policy in dict.fromkeys(r["policy"] for r in rows):
        for interval in ENTRY_INTERVALS_S:
            cells = [by_cell.get((policy, interval, noise)) for noise in NOISES]
            if not any(cells):
                continue
            ours = " | ".join(
                f"{_per_100(c)}, at fault {fault_text(c)}" if c else "—" for c in cells
            )
            paper = " / ".join(str(TABLE2[interval][noise]) for noise in NOISES)
            lines.append(f"| 1 veh./{interval:g} s | {policy} | {ours} | {paper} |")
    links = ", ".join(f"[{_label(r)} {r['policy']}]({_plot_path(plots, r)})" for r in rows)
    lines += ["", PER_100_NOTE, RATE_INTERVAL_NOTE, SUPERVISOR_NOTE]
    lines += ["", f"Space-time plots of episode 0 of each cell: {links}."]
    return "\n".join(lines) + "\n"


TABLE1_SPEC = TableSpec(
    name="table1",
    conditions=tuple(FreewayCondition(i) for i in ENTRY_INTERVALS_S),
    default_policies=(PolicyName.RL, PolicyName.RL_SHIELD, PolicyName.DP),
    render=render_table1,
    chart=_chart(
        (
            COLLISION_RATE,
            MEAN_SPEED,
            Metric("lane_changes", "lane changes"),
            Metric("desired_speed_pct", "time at desired speed (%)"),
        ),
        "Table 1: RL vs DP on our simulator",
    ),
    space_time_plots=True,
)

TABLE2_SPEC = TableSpec(
    name="table2",
    conditions=tuple(FreewayCondition(i, n) for i in ENTRY_INTERVALS_S for n in NOISES),
    default_policies=(PolicyName.RL, PolicyName.RL_SHIELD),
    render=render_table2,
    chart=_chart((COLLISION_RATE,), "Table 2: collisions under position errors"),
    space_time_plots=True,
)
