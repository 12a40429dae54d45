"""make tables refreshes the README's Results section in place."""

import pytest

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
