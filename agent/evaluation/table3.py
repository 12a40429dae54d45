"""Table 3 of the paper: its figures, our rows beside them, as markdown and a PNG chart."""

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from agent.evaluation.conditions import SumoCondition
from agent.evaluation.paper import TABLE3
from agent.evaluation.results import (
    RATE_INTERVAL_NOTE,
    SPEED_INTERVAL_NOTE,
    rate_interval_text,
    speed_text,
)

SLOW_SPEEDS_MPS = (18.0, 16.0)
SIGMAS = (0.0, 0.5)


def conditions(net: str) -> list[SumoCondition]:
    """The paper's order: slow 18 then 16, sigma 0 then 0.5."""
    return [SumoCondition(v, s, net) for v in SLOW_SPEEDS_MPS for s in SIGMAS]


def paper_figures(row: dict[str, Any]) -> tuple[float, float, float] | None:
    """The paper's (collisions %, lane changes, average speed) for a summary row, if it has them."""
    c = row["condition"]
    by_sigma = TABLE3.get(float(c["slow_speed_mps"]), {})
    return by_sigma.get(float(c["sigma"]), {}).get(row["policy"])


def markdown(rows: Sequence[dict[str, Any]], seed: int, command: str | None = None) -> str:
    """One line per row: ours, then the paper's figures (and the ``command`` that ran them)."""
    head = (
        "| policy | slow m/s | sigma | episodes | collisions % (95 % interval) | lane changes / ep"
        " | avg speed m/s | paper collisions % | paper lane changes | paper avg speed |\n"
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n"
    )
    lines = []
    for r in rows:
        c = r["condition"]
        p = paper_figures(r)
        paper = " | ".join(f"{x:g}" for x in p) if p else "- | - | -"
        lines.append(
            f"| {r['policy']} | {c['slow_speed_mps']:g} | {c['sigma']:g} | {r['episodes']} | "
            f"{r['collision_rate_pct']:.1f} ({rate_interval_text(r)}) | "
            f"{r['lane_changes_per_episode']:.2f} | {speed_text(r)} | {paper} |"
        )
    table = f"# Table 3 (SUMO), seed {seed}\n\n" + head + "\n".join(lines) + "\n"
    table += f"\n{RATE_INTERVAL_NOTE} {SPEED_INTERVAL_NOTE}\n"
    return table + (f"\nProduced by `{command}`.\n" if command else "")


def chart(rows: Sequence[dict[str, Any]], path: Path) -> None:
    """Average speed and collision rate, ours beside the paper's, one bar pair per row."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    labels = [
        f"{r['policy']}\nv{r['condition']['slow_speed_mps']:g} s{r['condition']['sigma']:g}"
        for r in rows
    ]
    papers = [paper_figures(r) for r in rows]
    x = range(len(rows))
    fig, axes = plt.subplots(2, 1, figsize=(max(8, len(rows) * 0.9), 7), sharex=True)
    for ax, key, idx, title in (
        (axes[0], "mean_speed_mps", 2, "average speed (m/s)"),
        (axes[1], "collision_rate_pct", 0, "collision rate (%)"),
    ):
        ax.bar([i - 0.2 for i in x], [r[key] for r in rows], 0.4, label="ours")
        ax.bar([i + 0.2 for i in x], [p[idx] if p else 0 for p in papers], 0.4, label="paper")
        ax.set_ylabel(title)
        ax.legend()
    axes[0].set_ylim(14, 22)
    axes[1].set_xticks(list(x), labels, fontsize=7)
    fig.suptitle("Table 3: SUMO scenarios, ours vs the paper")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
