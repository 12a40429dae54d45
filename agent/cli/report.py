"""``freeway report``: put the tables' results into the README (used by ``make tables``)."""

import argparse
from pathlib import Path

from agent.contract.errors import UsageError
from agent.evaluation.report import update_readme

#: The repository's README, wherever the command is run from (the package lives beside it).
REPO_README = Path(__file__).resolve().parents[2] / "README.md"


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("report", help="refresh the README's Results section from table folders")
    p.add_argument("tables", nargs="+", type=Path, help="folders holding a table.md")
    p.add_argument(
        "--readme",
        type=Path,
        default=REPO_README,
        help="the README to update: its links to the tables are made relative to its folder",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    missing = [str(t) for t in args.tables if not (t / "table.md").is_file()]
    if missing:
        raise UsageError(f"no table.md in {', '.join(missing)}")
    if not args.readme.is_file():
        raise UsageError(f"README not found: {args.readme}; name one with --readme PATH")
    try:
        update_readme(args.readme, args.tables)
    except (OSError, ValueError) as exc:
        raise UsageError(str(exc)) from None
    print(f"updated {args.readme}")
    return 0
