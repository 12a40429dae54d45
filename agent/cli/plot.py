"""``freeway plot``: an episode's trajectory file as a space-time diagram, or as an animation."""

import argparse
import json
from pathlib import Path

from agent.cli.common import add_command, existing_file, float_in


def animation_path(text: str) -> Path:
    """A .gif, or an .mp4 where ffmpeg exists."""
    path = Path(text)
    suffix = path.suffix.lower()
    if suffix not in (".gif", ".mp4"):
        raise argparse.ArgumentTypeError(f"{text}: expected a .gif or .mp4 file")
    from agent.evaluation.plots import ffmpeg_binary

    if suffix == ".mp4" and ffmpeg_binary() is None:
        raise argparse.ArgumentTypeError(f"{text}: an MP4 needs ffmpeg, not installed; use .gif")
    return path


def register(sub: argparse._SubParsersAction) -> None:
    p = add_command(sub, "plot")
    p.add_argument("trajectory", type=existing_file, help="a DIR/trajectories/EPISODE.json file")
    p.add_argument(
        "--out",
        type=Path,
        default=None,
        help="PNG path (default: beside the JSON; with --animate only if given)",
    )
    p.add_argument(
        "--animate",
        type=animation_path,
        default=None,
        metavar="FILE.gif",
        help="also (or only) write the episode as an animation, a frame a step: .gif, or .mp4 "
        "where ffmpeg exists",
    )
    p.add_argument(
        "--fps",
        type=float_in(0, 30, low_open=True, high_open=False),
        default=2.0,
        help="frames (steps of 1 s) per second of the animation; 1 is real time",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from agent.contract.errors import UsageError
    from agent.evaluation.plots import animate_trajectory, plot_trajectory

    outs = []
    if args.out is not None or args.animate is None:
        outs.append((plot_trajectory, args.out or args.trajectory.with_suffix(".png"), {}))
    if args.animate is not None:
        outs.append((animate_trajectory, args.animate, {"fps": args.fps}))
    for draw, out, kwargs in outs:
        try:
            draw(args.trajectory, out, **kwargs)
        except (json.JSONDecodeError, KeyError, TypeError, ValueError) as exc:
            raise UsageError(f"{args.trajectory} is not a trajectory file: {exc}") from None
        print(out)
    return 0
