"""The rows of docs/sumo.md's tables of ``freeway scenario`` runs, read from each run's
``summary.json``: one Markdown row a run, labelled as given.

    .venv/bin/python scripts/scenario_rows.py runs/my="rl, generated traffic" runs/my-default=...

A folder given without ``=LABEL`` is labelled by its name. A folder without a summary is named
on stderr and the exit code is 1 (the rows of the others are still printed).
"""

import argparse
import json
import sys
from pathlib import Path

from agent.evaluation.results import speed_text

HEADER = (
    "| run | episodes | collisions (rate) | at fault | collisions / km | lane changes / episode "
    "| lane changes / km | mean speed m/s | km |\n" + "| --- " * 9 + "|"
)


def _number(r: dict, key: str, spec: str) -> str:
    """A row's figure, or "—" where an older or another command's summary lacks it."""
    value = r.get(key)
    return "—" if value is None else format(value, spec)


def row(label: str, r: dict) -> str:
    """One Markdown row of a summary row (one policy, one condition)."""
    fault = r.get("at_fault_rate_pct")
    at_fault = "—" if fault is None else str(round(fault * r["episodes"] / 100))
    return (
        f"| {label} | {r['episodes']} | {r['collisions']} ({r['collision_rate_pct']:.0f} %) "
        f"| {at_fault} | {_number(r, 'collisions_per_km', '.3f')} "
        f"| {r['lane_changes_per_episode']:.2f} | {_number(r, 'lane_changes_per_km', '.2f')} "
        f"| {speed_text(r)} | {_number(r, 'km', '.1f')} |"
    )


def rows(label: str, summary: dict) -> list[str]:
    """A run's rows: one labelled as given, or, where the run has several (a table3 folder),
    each labelled with its policy and condition too."""
    if len(summary["rows"]) == 1:
        return [row(label, summary["rows"][0])]
    return [
        row(f"{label}, {r['policy']} {', '.join(f'{k} {v}' for k, v in r['condition'].items())}", r)
        for r in summary["rows"]
    ]


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("runs", nargs="+", help="FOLDER or FOLDER=LABEL")
    args = p.parse_args(argv)
    print(HEADER)
    missing = 0
    for spec in args.runs:
        folder, _, label = spec.partition("=")
        path = Path(folder) / "summary.json"
        if not path.is_file():
            print(f"{folder}: no summary.json (not run, or not finished)", file=sys.stderr)
            missing += 1
            continue
        print(*rows(label or Path(folder).name, json.loads(path.read_text())), sep="\n")
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main())
