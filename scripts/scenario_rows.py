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

HEADER = (
    "| run | episodes | collisions (rate) | at fault | collisions / km | lane changes / episode "
    "| lane changes / km | mean speed m/s | km |\n" + "| --- " * 9 + "|"
)


def row(label: str, summary: dict) -> str:
    """One Markdown row of a run's single summary row (one policy, one condition)."""
    (r,) = summary["rows"]
    low, high = r["mean_speed_ci95_mps"]
    at_fault = round(r["at_fault_rate_pct"] * r["episodes"] / 100)
    return (
        f"| {label} | {r['episodes']} | {r['collisions']} ({r['collision_rate_pct']:.0f} %) "
        f"| {at_fault} | {r['collisions_per_km']:.3f} | {r['lane_changes_per_episode']:.2f} "
        f"| {r['lane_changes_per_km']:.2f} | {r['mean_speed_mps']:.2f} ± {(high - low) / 2:.2f} "
        f"| {r['km']:.1f} |"
    )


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
        print(row(label or Path(folder).name, json.loads(path.read_text())))
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main())
