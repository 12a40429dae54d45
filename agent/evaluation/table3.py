"""Table 3 of the paper (and a SUMO batch on any network): our rows beside the paper's figures,
as markdown and a PNG chart, run by :func:`agent.evaluation.tables.run_table`."""

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from agent.evaluation.conditions import SumoCondition
from agent.evaluation.paper import TABLE3
from agent.evaluation.results import (
    RATE_INTERVAL_NOTE,
    SPEED_INTERVAL_NOTE,
    SUPERVISOR_NOTE,
    fault_text,
    rate_interval_text,
    speed_text,
    supervisor_text,
)
from agent.evaluation.tables import TableOutputs, TableSpec
from agent.policy.registry import SUMO_POLICIES
from agent.sumo.config import DEFAULT_NET

SLOW_SPEEDS_MPS = (18.0, 16.0)
SIGMAS = (0.0, 0.5)
#: What a row's condition means (the legend under the table).
CONDITION_NOTE = (
    "Slow m/s: the desired speed of the slow drivers, 90 % of the traffic (the other 10 % want "
    "25 m/s). Sigma: SUMO's driver imperfection (Krauss' sigma, 0 to 1) of the manual drivers "
    "and of SUMO's own egos (sumo-default, sumo-manual): 0 drives perfectly, 0.5 dawdles, "
    "slowing down at random once a second (docs/sumo.md, Decisions)."
)


def conditions(
    net_file: Path = DEFAULT_NET,
    route_edges: tuple[str, ...] | None = None,
    routes_file: Path | None = None,
) -> list[SumoCondition]:
    """The paper's four, in its order (slow 18 then 16, sigma 0 then 0.5), on ``net_file``."""
    return [
        SumoCondition.on(net_file, v, s, route_edges, routes_file)
        for v in SLOW_SPEEDS_MPS
        for s in SIGMAS
    ]


def paper_figures(row: dict[str, Any]) -> tuple[float, float, float] | None:
    """The paper's (collisions %, lane changes, average speed) for a summary row, if it has them."""
    c = row["condition"]
    by_sigma = TABLE3.get(float(c["slow_speed_mps"]), {})
    return by_sigma.get(float(c["sigma"]), {}).get(row["policy"])


def markdown(
    rows: Sequence[dict[str, Any]],
    seed: int,
    command: str | None = None,
    lane_changes: str | None = None,
) -> str:
    """One line per row: ours, then the paper's figures (and the ``command`` that ran them;
    ``lane_changes``: how SUMO changed lanes, :attr:`SumoConfig.lane_changes_counted`)."""
    head = (
        "| policy | slow m/s | sigma | episodes | collisions % (95 % interval) | at fault %"
        " | lane changes / ep | avg speed m/s | supervisor | paper collisions %"
        " | paper lane changes | paper avg speed |\n"
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n"
    )
    lines = []
    for r in rows:
        c = r["condition"]
        p = paper_figures(r)
        paper = " | ".join(f"{x:g}" for x in p) if p else "- | - | -"
        lines.append(
            f"| {r['policy']} | {c['slow_speed_mps']:g} | {c['sigma']:g} | {r['episodes']} | "
            f"{r['collision_rate_pct']:.1f} ({rate_interval_text(r)}) | {fault_text(r)} | "
            f"{r['lane_changes_per_episode']:.2f} | {speed_text(r)} | {supervisor_text(r)} | "
            f"{paper} |"
        )
    table = f"# Table 3 (SUMO), seed {seed}\n\n" + head + "\n".join(lines) + "\n"
    table += (
        f"\n{CONDITION_NOTE}\n\n{RATE_INTERVAL_NOTE} {SPEED_INTERVAL_NOTE}\n\n{SUPERVISOR_NOTE}\n"
    )
    if lane_changes is not None:
        table += f"\n{LANE_CHANGE_NOTE[lane_changes.startswith('instant')]}\n"
    return table + (f"\nProduced by `{command}`.\n" if command else "")


#: How SUMO changed lanes, said under the table (continuous, instant): the paper's SUMO changed
#: lanes instantly, for every vehicle.
LANE_CHANGE_NOTE = (
    "Lane changes: SUMO's own continuous lane change lasting the contract's second, for every "
    "vehicle (the ego's and SUMO's drivers'), so that a changing car is in both lanes and SUMO "
    "counts every collision; the paper's SUMO changed lanes instantly (`--instant-lane-changes`).",
    "Lane changes: instantaneous, for every vehicle, as in the paper's SUMO "
    "(`--instant-lane-changes`); SUMO's drivers cannot see a car between lanes.",
)


#: Where each chart metric is in the paper's (collisions %, lane changes, average speed).
_PAPER_INDEX = {"collision_rate_pct": 0, "lane_changes_per_episode": 1, "mean_speed_mps": 2}


def chart_label(row: dict[str, Any], with_net: bool = False) -> str:
    """A row's condition in words: "slow 18 m/s, sigma 0.5" (and its network if asked)."""
    c = row["condition"]
    net = f", {c['net']}" if with_net and c.get("net") else ""
    return f"slow {c['slow_speed_mps']:g} m/s, sigma {c['sigma']:g}{net}"


def chart(rows: Sequence[dict[str, Any]], path: Path) -> Path:
    """Average speed and collision rate per condition and policy, with their 95 % intervals,
    the paper's figure on each as a black ring."""
    from agent.evaluation.plots import COLLISION_RATE, MEAN_SPEED, Metric, plot_rows

    with_net = len({r["condition"].get("net") for r in rows}) > 1

    def paper(row: dict[str, Any], key: str) -> float | None:
        figures = paper_figures(row)
        return None if figures is None or key not in _PAPER_INDEX else figures[_PAPER_INDEX[key]]

    plot_rows(
        rows,
        lambda r: chart_label(r, with_net),
        [MEAN_SPEED, COLLISION_RATE, Metric("lane_changes_per_episode", "lane changes / episode")],
        path,
        reference=paper,
        title="Table 3 (SUMO): ours beside the paper",
        columns=1,
    )
    return path


def render(rows: list[dict], outputs: TableOutputs, title: str | None = None) -> str:
    """Table 3's text for :func:`~agent.evaluation.tables.run_table` (``title``: another
    heading, a batch's network)."""
    md = markdown(rows, outputs.seed, None, outputs.lane_changes)
    return md if title is None else md.replace("# Table 3 (SUMO)", f"# {title}", 1)


TABLE3_SPEC = TableSpec(
    name="table3",
    conditions=tuple(conditions()),
    default_policies=SUMO_POLICIES,
    render=render,
    chart=lambda rows, out: chart(rows, out / "table3.png"),
)


def scenario_spec(cond: SumoCondition) -> TableSpec:
    """``freeway scenario``: one SUMO condition on any network, as a table of its own."""
    return TableSpec(
        name="scenario",
        conditions=(cond,),
        default_policies=SUMO_POLICIES,
        render=lambda rows, outputs: render(rows, outputs, title=cond.net),
        chart=lambda rows, out: chart(rows, out / "scenario.png"),
    )
