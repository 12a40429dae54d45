"""Every relative link of the README and the docs resolves: the file exists, and its #anchor is
a heading of the page it names."""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)\)")
FENCE = re.compile(r"^```.*?^```", flags=re.S | re.M)


def slug(heading: str) -> str:
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"[`*_]|<[^>]+>", "", heading).strip().lower()
    return re.sub(r"[^\w\- ]", "", text).replace(" ", "-")


def anchors(page: Path) -> set[str]:
    seen: dict[str, int] = {}
    out = set()
    for heading in re.findall(r"^#{1,6} (.+)$", FENCE.sub("", page.read_text()), flags=re.M):
        base = slug(heading)
        n = seen.get(base, 0)
        seen[base] = n + 1
        out.add(base if n == 0 else f"{base}-{n}")
    return out


def links(page: Path) -> list[str]:
    return LINK.findall(FENCE.sub("", page.read_text()))


def broken(page: Path) -> list[str]:
    bad = []
    for target in links(page):
        if "://" in target or target.startswith("mailto:"):
            continue
        path, _, anchor = target.partition("#")
        file = (page.parent / path).resolve() if path else page
        if not file.exists():
            bad.append(f"{target}: no such file")
        elif anchor and file.suffix == ".md" and anchor not in anchors(file):
            bad.append(f"{target}: no heading #{anchor} in {file.name}")
    return bad


def test_the_slug_is_githubs():
    assert slug("Start-up after `make setup`") == "start-up-after-make-setup"
    assert slug("The supervisor (rl-shield)") == "the-supervisor-rl-shield"
    assert slug("Tables 1-3") == "tables-1-3"


def test_a_broken_link_is_found(tmp_path):
    (tmp_path / "a.md").write_text("# Top\n\n## Two words\n")
    page = tmp_path / "p.md"
    page.write_text(
        "[ok](a.md#two-words) [x](a.md#nope) ![y](gone.png) [z](#top) [w](https://x.org/#q)\n"
        "```\n[in a code block](no.md)\n```\n"
    )
    assert broken(page) == [
        "a.md#nope: no heading #nope in a.md",
        "gone.png: no such file",
        "#top: no heading #top in p.md",
    ]


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_link_resolves(page):
    assert broken(page) == []


def test_the_readme_links_the_results_and_the_rest():
    """The README keeps one table; the rest of the results are one link away."""
    readme = (ROOT / "README.md").read_text()
    assert "docs/results.md" in links(ROOT / "README.md")
    assert len(readme.splitlines()) <= 250


#: A test file named in a page's text, e.g. `tests/policy/test_search.py`.
TEST_FILE = re.compile(r"\btests/[a-z0-9_/]+\.py\b")  # a pattern (tests/WING/...) is not one


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_every_test_file_a_page_names_exists(page):
    """A page that sends the reader to a test sends them to one that is there."""
    missing = sorted({t for t in TEST_FILE.findall(page.read_text()) if not (ROOT / t).is_file()})
    assert missing == []


def _layout_sections(text: str) -> dict[str, str]:
    """The layout block of docs/architecture.md by folder: "agent/cli" -> the lines under
    ``  cli/`` in the ``agent/`` part (a top-level folder's own lines under its name)."""
    sections: dict[str, str] = {}
    top = key = ""
    for line in text.split("```")[1].splitlines():
        if m := re.match(r"^([\w.]+)/\s", line):
            top = key = m.group(1)
        elif (m := re.match(r"^  (\w+)/", line)) and top:
            key = f"{top}/{m.group(1)}"
        sections[key] = sections.get(key, "") + line + "\n"
    return sections


def test_the_architecture_page_names_every_module_and_script():
    """docs/architecture.md maps the modules: each module, script and benchmark is named (its
    file's stem, e.g. `cosim` for agent/cli/cosim.py) in the part of the layout for its folder,
    so that one `config` does not stand for three."""
    sections = _layout_sections((ROOT / "docs" / "architecture.md").read_text())
    files = [*(ROOT / "agent").rglob("*.py"), *(ROOT / "service").rglob("*.py")]
    files += [*(ROOT / "scripts").glob("*.py"), *(ROOT / "bench").glob("*.py")]
    missing = []
    for f in files:
        if f.stem in {"__init__", "__main__"}:
            continue
        folder = f.parent.relative_to(ROOT).as_posix()
        text = "".join(t for k, t in sections.items() if k == folder or k.startswith(folder + "/"))
        if not re.search(rf"\b{f.stem}\b", text):
            missing.append(f.relative_to(ROOT).as_posix())
    assert sorted(missing) == []
