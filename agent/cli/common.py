"""Argument types that validate ranges, so every bad option gets exit code 2 and a clear message."""

import argparse
import os
import shlex
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from agent.evaluation.schedulers import Scheduler
    from agent.sumo.config import SumoConfig


def int_at_least(low: int) -> Callable[[str], int]:
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
        if value < low:
            raise argparse.ArgumentTypeError(f"must be >= {low}, got {value}")
        return value

    parse.__name__ = f"integer >= {low}"
    return parse


def tcp_port(text: str) -> int:
    """A TCP port to connect to: 1..65535 (0 is no port to connect to)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a TCP port, got {text!r}") from None
    if not 1 <= value <= 65535:
        raise argparse.ArgumentTypeError(f"a TCP port is 1..65535, got {value}")
    return value


def float_in(low: float, high: float, low_open: bool = False, high_open: bool = True):
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
        below = value <= low if low_open else value < low
        above = value >= high if high_open else value > high
        if below or above or value != value:
            lo, hi = "(" if low_open else "[", ")" if high_open else "]"
            raise argparse.ArgumentTypeError(f"must be in {lo}{low}, {high}{hi}, got {text}")
        return value

    parse.__name__ = "number"
    return parse


def choice_list(allowed: Sequence[str]) -> Callable[[str], list[str]]:
    """Comma-separated names, each one of ``allowed``."""

    def parse(text: str) -> list[str]:
        names = [n.strip() for n in text.split(",") if n.strip()]
        if not names:
            raise argparse.ArgumentTypeError("expected at least one name")
        bad = [n for n in names if n not in allowed]
        if bad:
            raise argparse.ArgumentTypeError(
                f"unknown {', '.join(map(repr, bad))}; choose from {', '.join(allowed)}"
            )
        twice = sorted({n for n in names if names.count(n) > 1})
        if twice:
            raise argparse.ArgumentTypeError(f"{', '.join(map(repr, twice))} given twice")
        return names

    parse.__name__ = "list"
    return parse


def writable_dir(text: str) -> Path:
    """An output folder that exists or can be made, and can be written."""
    path = Path(text)
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise argparse.ArgumentTypeError(f"cannot create {text}: {exc.strerror}") from None
    if not os.access(path, os.W_OK | os.X_OK):
        raise argparse.ArgumentTypeError(f"{text} is not writable")
    return path


def existing_file(text: str) -> Path:
    path = Path(text)
    if not path.is_file():
        raise argparse.ArgumentTypeError(f"{text} does not exist or is not a file")
    return path


def add_overwrite(p: argparse.ArgumentParser) -> None:
    """``--overwrite``: replace the results an output folder holds (else a run refuses it)."""
    p.add_argument(
        "--overwrite",
        action="store_true",
        help="replace the results --out holds (a run into a folder with results refuses "
        "otherwise, so two runs are never mixed)",
    )


def ray_address(text: str) -> str:
    """``--ray``'s value: ``auto`` or ``HOST:PORT``."""
    from agent.evaluation.schedulers import parse_ray_address

    try:
        return parse_ray_address(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def add_ray(p: argparse.ArgumentParser) -> None:
    """``--ray ADDRESS``: run the episodes as Ray actors on a running cluster (one per worker)."""
    p.add_argument(
        "--ray",
        type=ray_address,
        default=None,
        metavar="ADDRESS",
        help="run the episodes on a running Ray cluster, one actor per worker: auto (the "
        "cluster this machine is part of) or HOST:PORT of its head; needs pip install '.[ray]' "
        "on every node (default: processes on this machine)",
    )


def add_workers(p: argparse.ArgumentParser) -> None:
    """``--workers K`` and ``--ray ADDRESS`` of the commands on our simulator (in-process unless
    told otherwise: one process steps hundreds of scenarios side by side)."""
    p.add_argument(
        "--workers",
        type=int_at_least(1),
        default=None,
        help="processes that share each condition's episodes (default: this process alone; "
        "with --ray, one per CPU of the cluster)",
    )
    add_ray(p)


def chunk_scheduler(args: argparse.Namespace) -> "Scheduler | None":
    """The scheduler :func:`add_workers`'s options ask for (connected, so a cluster that cannot
    be reached is a UsageError now); None: run in this process."""
    from agent.evaluation.schedulers import scheduler

    if args.ray is None and (args.workers or 1) == 1:
        return None
    return scheduler(args.ray, args.workers or 0)


_argv: list[str] | None = None


def set_argv(argv: list[str] | None) -> None:
    """Remember the arguments that :func:`agent.cli.main` was given, for provenance."""
    global _argv
    _argv = None if argv is None else list(argv)


def command_line() -> str:
    """The command line that is running, as recorded in summaries and checkpoints."""
    return "freeway " + shlex.join(sys.argv[1:] if _argv is None else _argv)


def add_sumo_options(p: argparse.ArgumentParser) -> None:
    """``--instant-lane-changes`` and ``--sumo-args``: how SUMO runs, for batches and cosim."""
    p.add_argument(
        "--instant-lane-changes",
        action="store_true",
        help="the paper's SUMO: every lane change is instantaneous (default: SUMO's own "
        "continuous lane change lasting the contract's second, for every vehicle, so that "
        "SUMO's drivers see a changing car in both lanes and SUMO detects its collisions)",
    )
    p.add_argument(
        "--sumo-args",
        type=_sumo_options,
        default=(),
        metavar='"OPTIONS"',
        help="your own SUMO options, appended to every episode's command line, e.g. "
        '--sumo-args="--max-depart-delay 5" (the records name the command that ran)',
    )


def _sumo_options(text: str) -> tuple[str, ...]:
    from agent.sumo.config import check_sumo_options

    try:
        return check_sumo_options(shlex.split(text))
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def sumo_config(args: argparse.Namespace) -> "SumoConfig":
    """The SUMO set-up :func:`add_sumo_options` asked for."""
    from agent.sumo.config import SumoConfig

    return SumoConfig(instant_lane_changes=args.instant_lane_changes, sumo_options=args.sumo_args)
