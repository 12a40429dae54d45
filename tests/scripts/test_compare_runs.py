"""scripts/compare_runs.py: the same records are the same, whatever differs by design; a
changed metric, a missing episode or a changed trajectory is named."""

import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts"))

import compare_runs  # noqa: E402


def _run(root: Path, steps: int = 60, commit: str = "a", trajectory: list | None = None) -> None:
    run = root / "table1"
    (run / "trajectories").mkdir(parents=True)
    records = [
        {
            "episode": f"rl-e{i}",
            "steps": steps,
            "commit": commit,
            "model": f"/x{commit}/models/m.pt",
        }
        for i in range(2)
    ]
    (run / "episodes.jsonl").write_text("".join(json.dumps(r) + "\n" for r in records))
    (run / "trajectories" / "rl-e0.json").write_text(json.dumps(trajectory or [1, 2]))


def test_what_differs_by_design_is_the_same(tmp_path):
    _run(tmp_path / "a", commit="a")
    _run(tmp_path / "b", commit="b")
    assert compare_runs.main([str(tmp_path / "a"), str(tmp_path / "b")]) == 0


def test_a_changed_metric_or_trajectory_is_named(tmp_path, capsys):
    _run(tmp_path / "a")
    _run(tmp_path / "b", steps=59, trajectory=[1, 3])
    assert compare_runs.main([str(tmp_path / "a"), str(tmp_path / "b")]) == 1
    out = capsys.readouterr().out
    assert "rl-e0: steps differ" in out and "trajectory rl-e0.json differs" in out


def test_summary_rows_name_the_keys_that_differ(tmp_path, capsys):
    for side, row in (
        ("a", {"episodes": 2}),
        ("b", {"episodes": 2, "desired_speed_ci95_pct": [1, 2]}),
    ):
        _run(tmp_path / side)
        (tmp_path / side / "table1" / "summary.json").write_text(json.dumps({"rows": [row]}))
    assert compare_runs.main([str(tmp_path / "a"), str(tmp_path / "b")]) == 1
    assert "summary rows differ in desired_speed_ci95_pct" in capsys.readouterr().out
