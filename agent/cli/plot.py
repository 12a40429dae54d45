"""``freeway plot``: an episode's trajectory file as a space-time diagram."""

import argparse
import json
from pathlib import Path

from agent.cli.common import existing_file
from agent.contract.errors import UsageError
from agent.evaluation.plots import plot_trajectory


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("plot", help="draw a trajectory file as a space-time diagram (PNG)")
    p.add_argument("trajectory", type=existing_file, help="a DIR/trajectories/EPISODE.json file")
    p.add_argument("--out", type=Path, default=None, help="PNG path (default: beside the JSON)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    out = args.out or args.trajectory.with_suffix(".png")
    try:
        plot_trajectory(args.trajectory, out)
    except (json.JSONDecodeError, KeyError, TypeError, ValueError) as exc:
        raise UsageError(f"{args.trajectory} is not a trajectory file: {exc}") from None
    print(out)
    return 0
