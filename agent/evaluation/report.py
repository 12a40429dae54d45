"""Refresh the results pages from the tables' own ``table.md`` files.

A page holds blocks between markers: ``<!-- results:start -->`` ... ``<!-- results:end -->``
takes every table given (docs/results.md), ``<!-- results:NAME:start -->`` ...
``<!-- results:NAME:end -->`` the table of the folder named NAME alone (the README's headline).
"""

import os
import re
from pathlib import Path

START = "<!-- results:start -->"
END = "<!-- results:end -->"
_MARKER = re.compile(r"<!-- results(?::([\w.-]+))?:(start|end) -->")


def markers(name: str | None = None) -> tuple[str, str]:
    """The start and end markers of the block of every table (None) or of table ``name``."""
    tag = "results" if name is None else f"results:{name}"
    return f"<!-- {tag}:start -->", f"<!-- {tag}:end -->"


def table_markdown(folder: Path, page: Path) -> str:
    """One table.md with its links made relative to the page's folder (wherever the command
    runs: the folder may be given relative to the current one) and its headings demoted."""
    md = (folder / "table.md").read_text()
    # relpath, not relative_to: a table folder outside the page's folder gets "../" links.
    rel = Path(os.path.relpath(folder.resolve(), page.resolve().parent)).as_posix()

    def fix(match: re.Match) -> str:
        target = match.group(2)
        if "://" in target or target.startswith("/"):
            return match.group(0)
        return f"{match.group(1)}({rel}/{target})"

    md = re.sub(r"(!?\[[^\]]*\])\(([^)]+)\)", fix, md)
    return md.replace("\n# ", "\n### ").replace("# ", "### ", 1).strip()


def results_markdown(table_dirs: list[Path], page: Path) -> str:
    return "\n\n".join(table_markdown(folder, page) for folder in table_dirs)


def refreshed(text: str, page: Path, table_dirs: list[Path]) -> tuple[str, list[str]]:
    """``text`` (the page's) with each block the tables fill replaced, and the blocks replaced.

    The block of every table takes them all; a named block takes the folder of its name and is
    left as it is when no such folder is given. Every marker must be paired, once.
    """
    names = list(dict.fromkeys(m.group(1) for m in _MARKER.finditer(text)))
    if not names:
        raise ValueError(f"{page} has no {START} ... {END} block (or a named one)")
    by_name = {folder.name: folder for folder in table_dirs}
    replaced = []
    for name in names:
        start, end = markers(name)
        if text.count(start) != 1 or text.count(end) != 1 or text.index(start) > text.index(end):
            raise ValueError(f"{page} needs exactly one {start} before one {end}")
        if name is None:
            body = results_markdown(table_dirs, page)
        elif name in by_name:
            body = table_markdown(by_name[name], page)
        else:
            continue
        head, rest = text.split(start)
        _, tail = rest.split(end)
        text = f"{head}{start}\n{body}\n{end}{tail}"
        replaced.append(start)
    return text, replaced


def update_page(page: Path, table_dirs: list[Path]) -> list[str]:
    """Refresh ``page`` in place (see ``refreshed``); return the blocks replaced."""
    text, replaced = refreshed(page.read_text(), page, table_dirs)
    page.write_text(text)
    return replaced
