"""Table 3's rl rows for several checkpoints on one seed, side by side with the paper's.

Validation during training is noisy (one crash in 200 episodes moves the mean return by 74),
so a run kept with ``freeway train --keep-checkpoints`` can have its candidates compared again
here, on a seed that neither the tables (0, 1) nor validation (999983) use:

    .venv/bin/python scripts/compare_checkpoints.py runs/x/checkpoints/*.pt --seed 7 --out runs/cmp

Each checkpoint is one ``freeway table3 --policies rl`` run into ``OUT/<checkpoint name>``;
finished ones are skipped, so an interrupted comparison resumes. Prints a markdown table:
collisions % and average speed per row, and the worst speed margin over the paper's RL.
"""

import argparse
import json
import subprocess
import sys
from pathlib import Path

from agent.evaluation.table3 import SIGMAS, SLOW_SPEEDS_MPS, paper_figures

#: Table 3's rows in the paper's order: (slow drivers' speed, sigma).
CONDITIONS = [(v, s) for v in SLOW_SPEEDS_MPS for s in SIGMAS]


def run_one(model: Path, out: Path, episodes: int, seed: int, workers: int) -> list[dict]:
    summary = out / "summary.json"
    if not summary.exists():
        cmd = [sys.executable, "-m", "agent.cli", "table3", "--policies", "rl"]
        cmd += ["--model", str(model), "--episodes", str(episodes), "--seed", str(seed)]
        cmd += ["--workers", str(workers), "--out", str(out)]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return json.loads(summary.read_text())["rows"]


def line(name: str, rows: list[dict]) -> str:
    by_condition = {(r["condition"]["slow_speed_mps"], r["condition"]["sigma"]): r for r in rows}
    cells, margins = [], []
    for key in CONDITIONS:
        r = by_condition[key]
        paper_collisions, _, paper_speed = paper_figures(r)
        ok = "" if r["collision_rate_pct"] <= paper_collisions else "!"
        cells.append(f"{r['collision_rate_pct']:g}{ok} / {r['mean_speed_mps']:.2f}")
        margins.append(r["mean_speed_mps"] - paper_speed)
    return f"| {name} | " + " | ".join(cells) + f" | {min(margins):+.2f} |"


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("models", nargs="+", type=Path)
    p.add_argument("--episodes", type=int, default=100)
    p.add_argument("--seed", type=int, default=7)
    p.add_argument("--workers", type=int, default=1)
    p.add_argument("--out", type=Path, required=True)
    args = p.parse_args()
    heads = [f"{v:g} m/s, sigma {s:g}" for v, s in CONDITIONS]
    print(f"Seed {args.seed}, {args.episodes} episodes per row; collisions % / speed m/s")
    print("(! = more collisions than the paper's RL)\n")
    print("| checkpoint | " + " | ".join(heads) + " | worst margin |")
    print("| --- " * (len(heads) + 2) + "|")
    for model in args.models:
        name = f"{model.parent.parent.name}/{model.stem}"
        rows = run_one(model, args.out / name, args.episodes, args.seed, args.workers)
        print(line(name, rows), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
