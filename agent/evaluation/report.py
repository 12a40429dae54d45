"""Refresh the README's Results section from the tables' own ``table.md`` files."""

import os
import re
from pathlib import Path

START = "<!-- results:start -->"
END = "<!-- results:end -->"


def results_markdown(table_dirs: list[Path], readme: Path) -> str:
    """Each table.md with its links made relative to the README's folder (wherever the command
    runs: the folders may be given relative to the current one)."""
    parts = []
    for folder in table_dirs:
        md = (folder / "table.md").read_text()
        # relpath, not relative_to: a table folder outside the README's folder gets "../" links.
        rel = Path(os.path.relpath(folder.resolve(), readme.resolve().parent)).as_posix()

        def fix(match: re.Match, rel: str = rel) -> str:
            target = match.group(2)
            if "://" in target or target.startswith("/"):
                return match.group(0)
            return f"{match.group(1)}({rel}/{target})"

        md = re.sub(r"(!?\[[^\]]*\])\(([^)]+)\)", fix, md)
        parts.append(md.replace("\n# ", "\n### ").replace("# ", "### ", 1).strip())
    return "\n\n".join(parts)


def update_readme(readme: Path, table_dirs: list[Path]) -> None:
    """Replace the text between the results markers (they must exist once each)."""
    text = readme.read_text()
    if text.count(START) != 1 or text.count(END) != 1:
        raise ValueError(f"{readme} needs exactly one {START} and one {END}")
    head, rest = text.split(START)
    _, tail = rest.split(END)
    body = results_markdown(table_dirs, readme)
    readme.write_text(f"{head}{START}\n{body}\n{END}{tail}")
