"""The paired difference of one metric between two policies on the same scenarios, with its
95 % interval (1.96 standard errors of the per-scenario differences): whether one changes
lanes more often than another beyond chance, for instance.

    .venv/bin/python scripts/paired_difference.py docs/results/mpc/episodes.jsonl \
        docs/results/table1/episodes.jsonl --a mpc --b dp

Each file is a run's ``episodes.jsonl``; ``--a`` is read from the first, ``--b`` from the
second (they may be the same file). Scenarios pair by condition and episode number.
``--pooled`` adds one line over every pair of the cells whose condition has the given values
(``--pooled entry_interval_s=1``: every noise level at 1 veh./s); given twice as many files
(``first second first2 second2 ...``), the pairs of each two files are pooled too (seed 0's
run and seed 1's):

    .venv/bin/python scripts/paired_difference.py NEW0 OLD0 NEW1 OLD1 --a rl-shield \
        --b rl-shield --metric collisions --pooled entry_interval_s=1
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
            if metric not in r:
                raise SystemExit(
                    f"{path}: {r['episode']} has no {metric!r}; its fields: {sorted(r)}"
                )
            condition = json.dumps(r["condition"], sort_keys=True)
            out[(condition, r["episode"].rsplit("-e", 1)[-1])] = float(r[metric])
    return out


def condition_value(text: str) -> tuple[str, float]:
    """``FIELD=VALUE`` of ``--pooled``: a condition's field and its number."""
    field, sep, value = text.partition("=")
    try:
        if not (sep and field):
            raise ValueError(text)
        return field, float(value)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"{text!r}: give FIELD=NUMBER, e.g. entry_interval_s=1"
        ) from None


def line(where: str, d: list[float], args: argparse.Namespace) -> str:
    d = np.array(d)
    half = 1.96 * d.std(ddof=1) / np.sqrt(len(d)) if len(d) > 1 else float("nan")
    return (
        f"{where}: {args.a} - {args.b} {args.metric} {d.mean():+.3f} per episode "
        f"(95 % {d.mean() - half:+.3f} to {d.mean() + half:+.3f}), {len(d)} scenarios"
    )


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("files", type=Path, nargs="+", help="first second [first2 second2 ...]")
    p.add_argument("--a", required=True, help="policy read from the first file")
    p.add_argument("--b", required=True, help="policy read from the second file")
    p.add_argument("--metric", default="lane_changes")
    p.add_argument(
        "--pooled", metavar="FIELD=VALUE", action="append", default=[], type=condition_value
    )
    args = p.parse_args()
    if len(args.files) % 2:
        p.error(f"give the files in pairs (first second ...); got {len(args.files)}")
    want = dict(args.pooled)
    pooled = []
    for first, second in zip(args.files[::2], args.files[1::2], strict=True):
        a = by_scenario(first, args.a, args.metric)
        b = by_scenario(second, args.b, args.metric)
        diffs = defaultdict(list)
        for key in sorted(a.keys() & b.keys()):
            diffs[key[0]].append(a[key] - b[key])
        if not diffs:
            raise SystemExit(f"no scenario holds both {args.a} in {first} and {args.b} in {second}")
        for condition, d in diffs.items():
            print(line(f"{first}: {condition}", d, args))
            cond = json.loads(condition)
            if want and all(cond.get(k) == v for k, v in want.items()):
                pooled += d
    if want:
        if not pooled:
            raise SystemExit(f"no cell's condition has {want}")
        print(line(f"pooled over every {want} cell", pooled, args))


if __name__ == "__main__":
    main()
