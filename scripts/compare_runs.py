"""Whether two runs' output folders hold the same episodes: a refactoring's check that every
table and batch still gives the records it gave (issue 29's bar).

    .venv/bin/python scripts/compare_runs.py BEFORE AFTER

``BEFORE`` and ``AFTER`` each hold one folder per run (``table1/``, ``scenario/``, ...), as the
same commands write them before and after a change. Per folder it compares the records of
``episodes.jsonl`` key by key (not the commit, the command, the attempts and where the model
file lies, which differ by design), every trajectory file and the summary's rows, and lists
the keys one side adds. Exit 0 when everything is the same, 1 (naming the differences) if not.
"""

import argparse
import json
import sys
from pathlib import Path
from typing import Any

#: What a record may differ in by design: where and when it ran, not what happened.
VOLATILE = frozenset({"commit", "command", "attempts", "wall_s"})


def _record(line: str) -> dict[str, Any]:
    r = json.loads(line)
    if "model" in r:  # the same shipped model, from another checkout
        r["model"] = r["model"].split("/models/")[-1]
    return {k: v for k, v in r.items() if k not in VOLATILE}


def records(run: Path) -> dict[str, dict[str, Any]]:
    """A run's records by episode id, without what differs by design."""
    lines = (run / "episodes.jsonl").read_text().splitlines()
    return {r["episode"]: r for r in map(_record, lines)}


def _rows(run: Path) -> list[dict[str, Any]]:
    drop = {"model", "commit", "command", "models"}
    rows = json.loads((run / "summary.json").read_text())["rows"]
    return [{k: v for k, v in row.items() if k not in drop} for row in rows]


def compare(before: Path, after: Path) -> list[str]:
    """What differs between the two folders of one run (empty: the same)."""
    if not (after / "episodes.jsonl").exists():
        return [f"{after}: no episodes.jsonl"]
    a, b = records(before), records(after)
    out = [f"{k}: only before" for k in a.keys() - b.keys()]
    out += [f"{k}: only after" for k in b.keys() - a.keys()]
    for k in sorted(a.keys() & b.keys()):
        fields = sorted(f for f in a[k].keys() | b[k].keys() if a[k].get(f) != b[k].get(f))
        if fields:
            out.append(f"{k}: {', '.join(fields)} differ")
    for t in sorted((before / "trajectories").glob("*.json")):
        other = after / "trajectories" / t.name
        if not other.exists() or json.loads(t.read_text()) != json.loads(other.read_text()):
            out.append(f"trajectory {t.name} differs or is missing")
    if (before / "summary.json").exists():
        rows_before, rows_after = _rows(before), _rows(after)
        if rows_before != rows_after:
            out.append(f"summary rows differ in {', '.join(_row_keys(rows_before, rows_after))}")
    return out


def _row_keys(a: list[dict[str, Any]], b: list[dict[str, Any]]) -> list[str]:
    """The summary rows' keys that differ (one side's alone included: a key a newer summary
    adds, such as ``desired_speed_ci95_pct``), or the row count."""
    if len(a) != len(b):
        return [f"their number ({len(a)} before, {len(b)} after)"]
    return sorted(
        {k for x, y in zip(a, b, strict=True) for k in x.keys() | y.keys() if x.get(k) != y.get(k)}
    )


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("before", type=Path)
    p.add_argument("after", type=Path)
    args = p.parse_args(argv)
    runs = sorted(d.name for d in args.before.iterdir() if (d / "episodes.jsonl").exists())
    if not runs:
        p.exit(2, f"{args.before} holds no run folder (none with an episodes.jsonl)\n")
    bad = 0
    for name in runs:
        diffs = compare(args.before / name, args.after / name)
        n = len(records(args.before / name))
        print(f"{name}: {n} records, " + ("the same" if not diffs else f"{len(diffs)} differences"))
        for d in diffs[:10]:
            print(f"  {d}")
        bad += bool(diffs)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
