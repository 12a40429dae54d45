"""The paired difference of one metric between two policies on the same scenarios, with its
95 % interval (1.96 standard errors of the per-scenario differences): whether one changes
lanes more often than another beyond chance, for instance.

    .venv/bin/python scripts/paired_difference.py docs/results/mpc/episodes.jsonl \
        docs/results/table1/episodes.jsonl --a mpc --b dp

Each file is a run's ``episodes.jsonl``; ``--a`` is read from the first, ``--b`` from the
second (they may be the same file). Scenarios pair by condition and episode number.
"""

import argparse
import json
from collections import defaultdict
from pathlib import Path

import numpy as np


def by_scenario(path: Path, policy: str, metric: str) -> dict[tuple[str, str], float]:
    """(condition, episode number) -> the metric of ``policy``'s records in ``path``."""
    out = {}
    for line in path.read_text().splitlines():
        r = json.loads(line)
        if r["policy"] == policy:
            condition = json.dumps(r["condition"], sort_keys=True)
            out[(condition, r["episode"].rsplit("-e", 1)[-1])] = float(r[metric])
    return out


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("first", type=Path)
    p.add_argument("second", type=Path)
    p.add_argument("--a", required=True, help="policy read from the first file")
    p.add_argument("--b", required=True, help="policy read from the second file")
    p.add_argument("--metric", default="lane_changes")
    args = p.parse_args()
    a = by_scenario(args.first, args.a, args.metric)
    b = by_scenario(args.second, args.b, args.metric)
    diffs = defaultdict(list)
    for key in sorted(a.keys() & b.keys()):
        diffs[key[0]].append(a[key] - b[key])
    if not diffs:
        raise SystemExit(f"no scenario holds both {args.a} and {args.b}")
    for condition, d in diffs.items():
        d = np.array(d)
        half = 1.96 * d.std(ddof=1) / np.sqrt(len(d)) if len(d) > 1 else float("nan")
        print(
            f"{condition}: {args.a} - {args.b} {args.metric} {d.mean():+.3f} per episode "
            f"(95 % {d.mean() - half:+.3f} to {d.mean() + half:+.3f}), {len(d)} scenarios"
        )


if __name__ == "__main__":
    main()
