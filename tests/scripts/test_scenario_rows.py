"""scripts/scenario_rows.py: docs/sumo.md's rows from a batch's summary.json, and a folder
without one named, exit 1."""

import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts"))

import scenario_rows  # noqa: E402

#: The keys the script reads, as `freeway scenario` writes them (one policy, one condition).
ROW = {
    "episodes": 10,
    "collisions": 1,
    "collision_rate_pct": 10.0,
    "at_fault_rate_pct": 10.0,
    "collisions_per_km": 0.0861,
    "lane_changes_per_episode": 1.3,
    "lane_changes_per_km": 1.119,
    "mean_speed_mps": 19.34,
    "mean_speed_ci95_mps": [18.70, 19.98],
    "km": 11.6175,
}


def _batch(folder: Path) -> Path:
    folder.mkdir()
    (folder / "summary.json").write_text(json.dumps({"rows": [ROW]}))
    return folder


def test_a_row_from_a_batch(tmp_path, capsys):
    assert scenario_rows.main([f"{_batch(tmp_path / 'ramp')}=ramp, rl-shield"]) == 0
    header, rule, row = capsys.readouterr().out.splitlines()
    assert header.count("|") == rule.count("|") == row.count("|") == 10
    assert (
        row == "| ramp, rl-shield | 10 | 1 (10 %) | 1 | 0.086 | 1.30 | 1.12 | 19.34 ± 0.64 | 11.6 |"
    )


def test_a_folder_without_a_summary_is_named(tmp_path, capsys):
    missing = tmp_path / "not-run"
    assert scenario_rows.main([str(_batch(tmp_path / "ramp")), str(missing)]) == 1
    captured = capsys.readouterr()
    assert f"{missing}: no summary.json" in captured.err
    assert "| ramp | 10 |" in captured.out  # the others' rows still come


def test_a_run_of_several_rows_one_episode_or_no_route_still_gives_rows(tmp_path, capsys):
    """A table3 folder (a row a policy and condition), a one-episode batch (no speed interval)
    and our simulator's summary (no km, no blame in older files): "—" where a figure is
    missing."""
    one_episode = {**ROW, "policy": "rl", "condition": {"sigma": 0.5}, "mean_speed_ci95_mps": None}
    no_route = {
        k: v for k, v in ROW.items() if k not in {"km", "collisions_per_km", "at_fault_rate_pct"}
    }
    no_route.update(policy="dp", condition={"sigma": 0.0}, lane_changes_per_km=None)
    folder = tmp_path / "t3"
    folder.mkdir()
    (folder / "summary.json").write_text(json.dumps({"rows": [one_episode, no_route]}))
    assert scenario_rows.main([f"{folder}=t3"]) == 0
    first, second = capsys.readouterr().out.splitlines()[2:]
    assert first == "| t3, rl sigma 0.5 | 10 | 1 (10 %) | 1 | 0.086 | 1.30 | 1.12 | 19.34 | 11.6 |"
    assert second == "| t3, dp sigma 0.0 | 10 | 1 (10 %) | — | — | 1.30 | — | 19.34 ± 0.64 | — |"
