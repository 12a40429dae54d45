"""make tables refreshes docs/results.md (every table) and the README (Table 3) in place, from
any folder."""

import re
from pathlib import Path

import pytest

import agent
from agent.cli import build_parser, main
from agent.cli.report import REPO_PAGES
from agent.evaluation.report import END, START, markers, refreshed, update_page

ROOT = Path(agent.__file__).resolve().parents[1]
TABLES = [ROOT / "docs" / "results" / name for name in ("table1", "table2", "table3")]


def _table(folder: Path, title: str) -> Path:
    folder.mkdir(parents=True)
    md = f"# {title}\n\n| a |\n\n![chart](chart.png) [rl](plots/x.png)\n"
    (folder / "table.md").write_text(md)
    (folder / "chart.png").write_bytes(b"png")
    return folder


def test_results_block_is_replaced_and_links_rebased(tmp_path):
    table = _table(tmp_path / "docs" / "results" / "table1", "Table 1")
    page = tmp_path / "docs" / "results.md"
    page.write_text(f"intro\n{START}\nold numbers\n{END}\noutro\n")
    assert update_page(page, [table]) == [START]
    text = page.read_text()
    assert "old numbers" not in text and text.startswith("intro\n") and text.endswith("outro\n")
    assert "### Table 1" in text and "\n# " not in text
    # from docs/, the table's folder is results/table1
    assert "(results/table1/chart.png)" in text and "(results/table1/plots/x.png)" in text
    update_page(page, [table])  # idempotent
    assert page.read_text() == text


def test_a_named_block_takes_its_table_alone_and_is_left_when_not_given(tmp_path):
    t1 = _table(tmp_path / "docs" / "results" / "table1", "Table 1")
    t3 = _table(tmp_path / "docs" / "results" / "table3", "Table 3")
    start, end = markers("table3")
    readme = tmp_path / "README.md"
    readme.write_text(f"head\n{start}\nold 3\n{end}\ntail\n")
    assert update_page(readme, [t1]) == []
    assert readme.read_text() == f"head\n{start}\nold 3\n{end}\ntail\n"
    assert update_page(readme, [t1, t3]) == [start]
    text = readme.read_text()
    assert "### Table 3" in text and "Table 1" not in text and "old 3" not in text
    assert "(docs/results/table3/chart.png)" in text  # relative to the README's folder


@pytest.mark.parametrize(
    "text",
    ["no markers\n", f"{START}\n{END}\n{START}\n{END}\n", f"{END}\n{START}\n", f"{START}\nonly\n"],
)
def test_unpaired_or_missing_markers_are_an_error(tmp_path, text):
    page = tmp_path / "results.md"
    page.write_text(text)
    with pytest.raises(ValueError, match="needs exactly one|has no"):
        update_page(page, [])
    assert page.read_text() == text


def test_report_from_another_folder_keeps_links_right(tmp_path, monkeypatch):
    """``freeway report DIR`` run elsewhere: folders relative to here, links to the page's."""
    repo, elsewhere = tmp_path / "repo", tmp_path / "elsewhere"
    _table(repo / "docs" / "results" / "table1", "Table 1")
    _table(tmp_path / "outside" / "t2", "Table 2")  # not under the page's folder at all
    page = repo / "docs" / "results.md"
    page.write_text(f"intro\n{START}\nold\n{END}\n")
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    tables = ["../repo/docs/results/table1", "../outside/t2"]
    assert main(["report", *tables, "--page", "../repo/docs/results.md"]) == 0
    chart_links = re.findall(r"!\[chart\]\(([^)]+)\)", page.read_text())
    assert chart_links == ["results/table1/chart.png", "../../outside/t2/chart.png"]
    assert all((page.parent / link).is_file() for link in chart_links)  # each resolves


def test_report_refreshes_the_repository_pages_by_default(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)  # no README.md or docs/ here
    args = build_parser().parse_args(["report", "docs/results/table1"])
    assert args.pages is None  # the default: REPO_PAGES
    assert REPO_PAGES == (ROOT / "docs" / "results.md", ROOT / "README.md")
    _table(tmp_path / "t", "T")
    with pytest.raises(SystemExit) as exc:
        main(["report", "t", "--readme", "nope/README.md"])  # the old name still works
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert "page not found: nope/README.md; name one with --page PATH" in err


@pytest.mark.parametrize("page", REPO_PAGES, ids=lambda p: p.name)
def test_the_committed_pages_hold_the_committed_tables(page):
    """docs/results.md carries Tables 1-3 and the README Table 3, each as ``freeway report``
    writes it from docs/results/: a table run again without the report fails here."""
    text = page.read_text()
    again, replaced = refreshed(text, page, TABLES)
    assert replaced == ([START] if page.name == "results.md" else [markers("table3")[0]])
    assert again == text, f"{page} is stale: run `freeway report` on docs/results/table1-3"
    for folder in TABLES if page.name == "results.md" else TABLES[2:]:
        produced = re.search(r"^Produced by `[^`]+`", (folder / "table.md").read_text(), re.M)
        assert produced and produced.group(0) in text  # each table names its command
