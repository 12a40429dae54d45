"""The commands by name, and argument types that validate ranges, so that every bad option gets
exit code 2 and a clear message. Light: ``freeway --help`` imports this module alone."""

import argparse
import os
import shlex
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from agent.learn.settings import Range, coerce

if TYPE_CHECKING:
    from agent.evaluation.schedulers import Scheduler
    from agent.sumo.config import SumoConfig


@dataclass(frozen=True)
class Command:
    """A subcommand: the module under agent.cli that adds it, and its line in ``freeway --help``."""

    module: str
    help: str


#: Every subcommand; ``freeway NAME`` imports only its own module (and that module, what it runs).
COMMANDS: dict[str, Command] = {
    "train": Command("train", "train the DDQN policy"),
    "evaluate": Command("evaluate", "evaluate a policy on our simulator"),
    "table1": Command("tables", "reproduce the paper's table1: RL vs DP at four densities"),
    "table2": Command("tables", "reproduce the paper's table2: collisions under position errors"),
    "plot": Command("plot", "draw a trajectory file as a space-time diagram (PNG) or an animation"),
    "report": Command(
        "report", "refresh docs/results.md and the README's headline table from table folders"
    ),
    "scenario": Command("sumo", "a batch of SUMO scenarios on any network"),
    "table3": Command("sumo", "the paper's Table 3 in SUMO (12 rows)"),
    "serve": Command(
        "serve", "serve the policy over HTTP (/v1/act, KServe v2 /v2/models/NAME/infer)"
    ),
    "cosim": Command(
        "cosim", "SUMO, the policy service and the bridge as three processes (make cosim)"
    ),
    "export": Command(
        "export", "write MODEL.npz beside each MODEL.pt (the service loads it with numpy alone)"
    ),
    "warm-up": Command(
        "warmup", "compile what numba caches (make setup runs it), so no start compiles"
    ),
}


def add_command(
    sub: argparse._SubParsersAction, name: str, **kwargs: Any
) -> argparse.ArgumentParser:
    """The parser of command ``name``, with its line from :data:`COMMANDS`."""
    return sub.add_parser(name, help=COMMANDS[name].help, **kwargs)


def checked(kind: Any, check: Callable[[Any], None] | None, name: str) -> Callable[[str], Any]:
    """An argument type: text as ``kind`` (:func:`~agent.learn.settings.coerce`), then
    ``check``; a failure says what is wrong with the value."""

    def parse(text: str) -> Any:
        try:
            value = coerce(kind, text)
            if check is not None:
                check(value)
        except ValueError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None
        return value

    parse.__name__ = name
    return parse


def int_at_least(low: int) -> Callable[[str], int]:
    return checked(int, Range(low=low), f"integer >= {low}")


def float_in(
    low: float, high: float, low_open: bool = False, high_open: bool = True
) -> Callable[[str], float]:
    return checked(float, Range(low, high, low_open, high_open), "number")


def tcp_port(text: str) -> int:
    """A TCP port to connect to: 1..65535 (0 is no port to connect to)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a TCP port, got {text!r}") from None
    if not 1 <= value <= 65535:
        raise argparse.ArgumentTypeError(f"a TCP port is 1..65535, got {value}")
    return value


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


def add_resume_overwrite(p: argparse.ArgumentParser) -> None:
    """``--resume`` (finish the run an output folder holds) and ``--overwrite`` (replace it);
    without either, a run refuses a folder that holds results. :func:`resume_or_overwrite`
    checks that at most one is given."""
    p.add_argument(
        "--resume",
        action="store_true",
        help="finish the run --out holds: skip its finished episodes (refused if the policies, "
        "seed, conditions or model differ)",
    )
    p.add_argument(
        "--overwrite",
        action="store_true",
        help="replace the results --out holds (a run into a folder with results refuses "
        "otherwise, so two runs are never mixed)",
    )


def resume_or_overwrite(args: argparse.Namespace) -> tuple[bool, bool]:
    """``(resume, overwrite)``; both given is the user's to fix, said before anything runs."""
    from agent.contract.errors import UsageError

    if args.resume and args.overwrite:
        raise UsageError(
            "--resume keeps the results --out holds, --overwrite replaces them: give one of them"
        )
    return args.resume, args.overwrite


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
