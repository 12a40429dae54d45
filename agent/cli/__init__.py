"""The ``freeway`` command line: one subcommand per module, each with ``register``."""

import argparse
import importlib
import sys

from agent.cli.common import set_argv
from agent.contract.errors import UsageError

#: Modules under agent.cli that each add one or more subcommands.
COMMANDS = ("train", "evaluate", "tables", "plot", "report", "sumo", "serve", "cosim")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="freeway",
        description="Double-DQN driving policy for a freeway, co-simulated with SUMO.",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in COMMANDS:
        importlib.import_module(f"agent.cli.{name}").register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    set_argv(argv)
    try:
        return int(args.func(args) or 0)
    except UsageError as exc:
        parser.exit(2, f"freeway {args.command}: error: {exc}\n")
    except KeyboardInterrupt:
        parser.exit(130, "interrupted: finished episodes are kept; rerun with --resume\n")


if __name__ == "__main__":
    sys.exit(main())
