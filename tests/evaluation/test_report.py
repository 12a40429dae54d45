"""make tables refreshes the README's Results section in place, from any folder."""

import re
from pathlib import Path

import pytest

import agent
from agent.cli import build_parser, main
from agent.cli.report import REPO_README
from agent.evaluation.report import END, START, update_readme


def test_results_section_is_replaced_and_links_rebased(tmp_path):
    table = tmp_path / "docs" / "results" / "table1"
    table.mkdir(parents=True)
    (table / "table.md").write_text("# Table 1\n\n| a |\n\n![chart](chart.png) [rl](plots/x.png)\n")
    readme = tmp_path / "README.md"
    readme.write_text(f"intro\n{START}\nold numbers\n{END}\noutro\n")
    update_readme(readme, [table])
    text = readme.read_text()
    assert "old numbers" not in text and text.startswith("intro\n") and text.endswith("outro\n")
    assert "### Table 1" in text
    assert "(docs/results/table1/chart.png)" in text and "(docs/results/table1/plots/x.png)" in text
    update_readme(readme, [table])  # idempotent
    assert readme.read_text() == text


def test_missing_markers_are_an_error(tmp_path):
    readme = tmp_path / "README.md"
    readme.write_text("no markers\n")
    with pytest.raises(ValueError, match="needs exactly one"):
        update_readme(readme, [])


def _table(folder: Path, title: str) -> Path:
    folder.mkdir(parents=True)
    (folder / "table.md").write_text(f"# {title}\n\n| a |\n\n![chart](chart.png)\n")
    (folder / "chart.png").write_bytes(b"png")
    return folder


def test_report_from_another_folder_keeps_links_right(tmp_path, monkeypatch):
    """``freeway report DIR`` run elsewhere: folders relative to here, links to the README's."""
    repo, elsewhere = tmp_path / "repo", tmp_path / "elsewhere"
    _table(repo / "docs" / "results" / "table1", "Table 1")
    _table(tmp_path / "outside" / "t2", "Table 2")  # not under the README's folder at all
    readme = repo / "README.md"
    readme.write_text(f"intro\n{START}\nold\n{END}\n")
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    tables = ["../repo/docs/results/table1", "../outside/t2"]
    assert main(["report", *tables, "--readme", "../repo/README.md"]) == 0
    text = readme.read_text()
    links = re.findall(r"!\[chart\]\(([^)]+)\)", text)
    assert links == ["docs/results/table1/chart.png", "../outside/t2/chart.png"]
    assert all((repo / link).is_file() for link in links)  # each resolves from the README


def test_report_finds_the_repository_readme_by_default(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)  # no README.md here
    args = build_parser().parse_args(["report", "docs/results/table1"])
    assert args.readme == REPO_README and REPO_README.parent == Path(agent.__file__).parents[1]
    assert REPO_README.is_file()
    _table(tmp_path / "t", "T")
    with pytest.raises(SystemExit) as exc:
        main(["report", "t", "--readme", "nope/README.md"])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert "README not found: nope/README.md; name one with --readme PATH" in err
