"""Reproductions of the paper's Tables 1 and 2 on our simulator.

Each writes, into its output folder, ``summary.json``, ``episodes.jsonl``, ``table.md`` (ours
beside the paper's), a PNG chart and one space-time plot per condition.
"""

import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

from tqdm import tqdm

from agent.contract.errors import IncompleteRun
from agent.contract.policies import PolicyName
from agent.evaluation.conditions import FreewayCondition
from agent.evaluation.evaluate import cell_keys, run_cells
from agent.evaluation.paper import TABLE1, TABLE2
from agent.evaluation.plots import COLLISION_RATE, MEAN_SPEED, Metric, plot_rows, plot_trajectory
from agent.evaluation.results import (
    RATE_INTERVAL_NOTE,
    SUPERVISOR_NOTE,
    ResultsDir,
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
class TableSpec:
    name: str
    conditions: tuple[FreewayCondition, ...]
    default_policies: tuple[str, ...]
    render: Callable[[list[dict], dict[str, str]], str]
    chart_metrics: tuple[Metric, ...]
    chart_title: str = ""


def run_table(
    spec: TableSpec,
    policies: Sequence[Policy],
    episodes: int,
    seed: int,
    out: Path,
    command: str,
    overwrite: bool = False,
    scheduler: Scheduler | None = None,
) -> dict:
    """Every condition x policy on the same scenarios; outputs as described in the module doc.

    A folder that holds results is refused unless ``overwrite`` (:meth:`ResultsDir.begin`).
    With a ``scheduler`` (``--ray``, ``--workers``), the workers start once and every cell's
    episodes run on them (:func:`run_cells`)."""
    results = ResultsDir(out)
    run = run_description(model_checksums(policies), seed, spec.conditions, command)
    results.begin(run, overwrite=overwrite)
    provenance = {"commit": git_commit(), "command": command}
    cells = [(policy, cond) for cond in spec.conditions for policy in policies]
    each = {"results": results, "trajectories": 1, "provenance": provenance}
    incomplete: list[IncompleteRun] = []
    with tqdm(total=len(cells) * episodes, desc=spec.name, unit="ep") as bar:
        if scheduler is None:  # cell by cell, the bar naming the one running
            for policy, cond in cells:
                bar.set_postfix_str(f"{policy.name} {cond.as_dict()}")
                try:
                    run_cells([(policy, cond)], episodes, seed, on_episodes=bar.update, **each)
                except IncompleteRun as exc:  # recorded; the other cells still run
                    incomplete.append(exc)
        else:  # every cell's tasks on one start of the workers
            bar.set_postfix_str(f"{len(cells)} cells on {scheduler.workers} workers")
            try:
                run_cells(
                    cells, episodes, seed, on_episodes=bar.update, scheduler=scheduler, **each
                )
            except IncompleteRun as exc:
                incomplete.append(exc)
    order = cell_keys(cells, episodes, seed)
    summary = results.write_summary(seed, command, {"table": spec.name}, order=order)
    plots = {}
    for traj in sorted((out / "trajectories").glob("*.json")):
        png = plot_trajectory(traj, out / "plots" / f"{traj.stem}.png")
        plots[traj.stem] = str(png.relative_to(out))
    chart = plot_rows(
        summary["rows"],
        chart_label,
        spec.chart_metrics,
        out / "chart.png",
        title=spec.chart_title,
    )
    md = spec.render(summary["rows"], plots)
    md += f"\n![chart]({chart.name})\n\nProduced by `{command}` (seed {seed}).\n"
    (out / "table.md").write_text(md)
    if incomplete:  # the table holds what finished; the run still did less than asked
        raise IncompleteRun("; ".join(str(e) for e in incomplete))
    return summary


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


def render_table1(rows: list[dict], plots: dict[str, str]) -> str:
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
            f" {r['desired_speed_pct']:.1f} | {supervisor_text(r)} | {paper_txt} |"
            f" [plot]({_plot_path(plots, r)}) |"
        )
    lines += ["", PER_100_NOTE, RATE_INTERVAL_NOTE, SUPERVISOR_NOTE]
    return "\n".join(lines) + "\n"


#: The paper counts over 100 scenarios; ours are scaled to its unit at any episode count.
PER_100_NOTE = (
    "Collisions and lane changes per 100 scenarios, the paper's unit (its tables count 100); "
    "the totals are in summary.json."
)


def _per_100(row: dict) -> str:
    """Episodes with a collision per 100 (an episode ends at its first), with the interval."""
    return f"{row['collision_rate_pct']:.1f} ({rate_interval_text(row)})"


def render_table2(rows: list[dict], plots: dict[str, str]) -> str:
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
    chart_metrics=(
        COLLISION_RATE,
        MEAN_SPEED,
        Metric("lane_changes", "lane changes"),
        Metric("desired_speed_pct", "time at desired speed (%)"),
    ),
    chart_title="Table 1: RL vs DP on our simulator",
)

TABLE2_SPEC = TableSpec(
    name="table2",
    conditions=tuple(FreewayCondition(i, n) for i in ENTRY_INTERVALS_S for n in NOISES),
    default_policies=(PolicyName.RL, PolicyName.RL_SHIELD),
    render=render_table2,
    chart_metrics=(COLLISION_RATE,),
    chart_title="Table 2: collisions under position errors",
)
