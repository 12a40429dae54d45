"""The ``freeway`` command line: one subcommand per :data:`~agent.cli.common.COMMANDS` entry.

``freeway NAME ...`` imports the module of NAME alone, and that module imports what its command
runs only when it runs, so that ``--help`` and a refused command cost a fraction of a second.
"""

import argparse
import copy
import importlib
import importlib.metadata
import os
import signal
import subprocess
import sys
import threading
from collections.abc import Iterable
from pathlib import Path
from typing import Any, NoReturn

from agent.cli.common import COMMANDS, set_argv


class DefaultsHelpFormatter(argparse.ArgumentDefaultsHelpFormatter):
    """``--help`` shows every option's default, also where the option has no help text.

    Left out: a default of None (the help says what "not given" means), a flag's (store_true
    and the like: off unless given), and a help that already names its default. A help may be
    a function, called only when the help is shown.
    """

    def _format_action(self, action: argparse.Action) -> str:
        if callable(action.help):  # a help that names what only the command's modules know
            action = copy.copy(action)
            action.help = action.help()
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


def build_parser(commands: Iterable[str] | None = None) -> argparse.ArgumentParser:
    """``freeway``'s parser, with the options of ``commands`` (default: every command's, as the
    tests and the docs read them); the other commands are listed by name and help only."""
    parser = Parser(
        prog="freeway",
        description="Double-DQN driving policy for a freeway, co-simulated with SUMO.",
    )
    parser.add_argument(
        "--version", action=_Version, help="print the version (and git commit) and exit"
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    loaded = {COMMANDS[c].module for c in (COMMANDS if commands is None else commands)}
    registered: set[str] = set()
    for name, command in COMMANDS.items():
        if command.module not in loaded:
            sub.add_parser(name, help=command.help)
        elif command.module not in registered:  # a module adds all of its commands at once
            importlib.import_module(f"agent.cli.{command.module}").register(sub)
            registered.add(command.module)
    return parser


def _terminate(signum: int, frame: object) -> None:
    raise KeyboardInterrupt  # SIGTERM cleans up as Ctrl-C does: workers, temporary folders


def main(argv: list[str] | None = None) -> int:
    """Run ``freeway ARGV``: parsed with the named command's options alone; what is the user's
    to fix exits 2 with a message, a run with failed episodes 1, an interrupt 130."""
    given = sys.argv[1:] if argv is None else argv
    parser = build_parser([c for c in given[:1] if c in COMMANDS])
    args = parser.parse_args(given)
    set_argv(argv)
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGTERM, _terminate)
    from agent.contract.errors import IncompleteRun, UsageError  # the command runs now

    try:
        return int(args.func(args) or 0)
    except UsageError as exc:
        parser.exit(2, f"freeway {args.command}: error: {exc}\n")
    except IncompleteRun as exc:  # what finished is kept and reported: a result, not an error
        print(f"freeway {args.command}: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        parser.exit(130, interrupt_message(args))


def interrupt_message(args: argparse.Namespace) -> str:
    """What Ctrl-C leaves: for the commands that run episodes into ``--out``, where they are
    and the flag that finishes the run; under ``freeway cosim`` (``FREEWAY_PARENT``), which
    says that itself, and for the rest, only that it stopped."""
    if not hasattr(args, "resume") or os.environ.get("FREEWAY_PARENT") == "cosim":
        return "interrupted\n"
    flag = "--resume in place of --overwrite" if args.overwrite else "--resume"
    return (
        f"interrupted: the finished episodes are kept in {args.out}; rerun the same command "
        f"with {flag} to finish the run\n"
    )


if __name__ == "__main__":
    sys.exit(main())
