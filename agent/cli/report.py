"""``freeway report``: put the tables' results into docs/results.md and the README's headline
table (used by ``make tables``)."""

import argparse
from pathlib import Path

from agent.cli.common import add_command
from agent.contract.errors import UsageError

#: The repository, wherever the command is run from (the package lives in it).
REPO = Path(__file__).resolve().parents[2]
#: The pages refreshed by default: every table into docs/results.md, Table 3 into the README.
REPO_PAGES = (REPO / "docs" / "results.md", REPO / "README.md")


def register(sub: argparse._SubParsersAction) -> None:
    p = add_command(sub, "report")
    p.add_argument("tables", nargs="+", type=Path, help="folders holding a table.md")
    p.add_argument(
        "--page",
        "--readme",
        dest="pages",
        metavar="PATH",
        type=Path,
        action="append",
        help="a page to update, repeatable (default: the repository's docs/results.md and "
        "README.md); its links to the tables are made relative to its folder",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from agent.evaluation.report import update_page

    missing = [str(t) for t in args.tables if not (t / "table.md").is_file()]
    if missing:
        raise UsageError(f"no table.md in {', '.join(missing)}")
    pages = args.pages or list(REPO_PAGES)
    absent = [str(p) for p in pages if not p.is_file()]
    if absent:
        raise UsageError(f"page not found: {', '.join(absent)}; name one with --page PATH")
    for page in pages:
        try:
            replaced = update_page(page, args.tables)
        except (OSError, ValueError) as exc:
            raise UsageError(str(exc)) from None
        print(f"updated {page}: {len(replaced)} block(s)" if replaced else f"{page}: no block")
    return 0
