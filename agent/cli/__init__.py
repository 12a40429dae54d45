"""The ``freeway`` command line: one subcommand per module, each with ``register``."""

import argparse
import copy
import importlib
import importlib.metadata
import signal
import subprocess
import sys
import threading
from pathlib import Path
from typing import Any, NoReturn

from agent.cli.common import set_argv
from agent.contract.errors import IncompleteRun, UsageError

#: Modules under agent.cli that each add one or more subcommands.
COMMANDS = (
    "train",
    "evaluate",
    "tables",
    "plot",
    "report",
    "sumo",
    "serve",
    "cosim",
    "export",
    "warmup",
)
#: Commands whose module of the same name adds them alone: ``freeway serve ...`` parses with that
#: module only, so that the service starts without importing the other commands (torch, SUMO)
#: and runs where only ``pip install .[serve]``'s list is installed.
STANDALONE = ("serve",)
#: Commands that run our simulator, SUMO or the supervisor: with numba's cache cold (after
#: ``make clean``, or an install without ``freeway warm-up``) they compile it first, saying so.
SIMULATING = ("evaluate", "table1", "table2", "table3", "scenario", "train", "cosim")


class DefaultsHelpFormatter(argparse.ArgumentDefaultsHelpFormatter):
    """``--help`` shows every option's default, also where the option has no help text.

    Left out: a default of None (the help says what "not given" means), a flag's (store_true
    and the like: off unless given), and a help that already names its default.
    """

    def _format_action(self, action: argparse.Action) -> str:
        if not action.help and _shows_default(action):
            action = copy.copy(action)
            action.help = "(default: %(default)s)"
        return super()._format_action(action)

    def _get_help_string(self, action: argparse.Action) -> str | None:
        if not _shows_default(action) or "default" in (action.help or "").lower():
            return action.help
        return super()._get_help_string(action)


def _shows_default(action: argparse.Action) -> bool:
    if action.default is None or action.default is argparse.SUPPRESS:
        return False
    if action.nargs == 0 and not isinstance(action, argparse.BooleanOptionalAction):
        return False  # a flag (store_true, store_const, count, help, version)
    return bool(action.option_strings) or action.nargs in (argparse.OPTIONAL, argparse.ZERO_OR_MORE)


class Parser(argparse.ArgumentParser):
    """``freeway``'s parser: ``DefaultsHelpFormatter`` unless told otherwise. Subcommands are made
    by ``add_subparsers``, whose parsers are of the parent's class, so every command of every
    module (and a command's own subcommands) gets it without naming it."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs.setdefault("formatter_class", DefaultsHelpFormatter)
        super().__init__(*args, **kwargs)


def version() -> str:
    """``freeway 0.1.0 (commit abc1234)``: the installed package's version, and the commit of
    the code where it runs from a git checkout (an editable install, as ``make setup`` makes)."""
    try:
        text = f"freeway {importlib.metadata.version('freeway-ddqn')}"
    except importlib.metadata.PackageNotFoundError:
        text = "freeway (not installed)"
    try:
        commit = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"],
            capture_output=True,
            text=True,
            cwd=Path(__file__).parent,
            timeout=5,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        commit = ""
    return f"{text} (commit {commit})" if commit else text


class _Version(argparse.Action):
    """``--version``: prints :func:`version` and exits; git runs only when asked."""

    def __init__(self, option_strings: list[str], dest: str = argparse.SUPPRESS, **kw: Any):
        super().__init__(option_strings, dest, nargs=0, default=argparse.SUPPRESS, **kw)

    def __call__(self, parser: argparse.ArgumentParser, *_: Any) -> NoReturn:
        sys.stdout.write(version() + "\n")  # on stdout, as argparse's own version action
        parser.exit(0)


def build_parser(modules: tuple[str, ...] = COMMANDS) -> argparse.ArgumentParser:
    parser = Parser(
        prog="freeway",
        description="Double-DQN driving policy for a freeway, co-simulated with SUMO.",
    )
    parser.add_argument(
        "--version", action=_Version, help="print the version (and git commit) and exit"
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in modules:
        importlib.import_module(f"agent.cli.{name}").register(sub)
    return parser


def _terminate(signum: int, frame: object) -> None:
    raise KeyboardInterrupt  # SIGTERM cleans up as Ctrl-C does: workers, temporary folders


def main(argv: list[str] | None = None) -> int:
    given = sys.argv[1:] if argv is None else argv
    if given[:1] == ["--version"]:  # no command module needed (nor torch, nor SUMO)
        build_parser(()).parse_args(given)
    parser = build_parser((given[0],) if given[:1] and given[0] in STANDALONE else COMMANDS)
    args = parser.parse_args(argv)
    set_argv(argv)
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGTERM, _terminate)
    try:
        if args.command in SIMULATING:  # cold, it compiles first and says so
            from agent.cli.warmup import ensure_warm

            ensure_warm(lambda line: print(line, file=sys.stderr, flush=True))
        return int(args.func(args) or 0)
    except UsageError as exc:
        parser.exit(2, f"freeway {args.command}: error: {exc}\n")
    except IncompleteRun as exc:
        parser.exit(1, f"freeway {args.command}: {exc}\n")
    except KeyboardInterrupt:
        parser.exit(130, "interrupted: finished episodes are kept; rerun with --resume\n")


if __name__ == "__main__":
    sys.exit(main())
