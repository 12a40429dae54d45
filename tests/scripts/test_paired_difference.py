"""scripts/paired_difference.py: per cell, and pooled over the cells (and files) asked for."""

import json
import subprocess
import sys
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "paired_difference.py"


def _records(path: Path, policy: str, values: dict[float, list[int]]) -> Path:
    lines = []
    for interval, counts in values.items():
        for e, c in enumerate(counts):
            condition = {"entry_interval_s": interval, "noise": 0.1}
            episode = f"{policy}-s0-e{e:04d}"
            lines.append(
                {"policy": policy, "condition": condition, "episode": episode, "collisions": c}
            )
    path.write_text("".join(json.dumps(r) + "\n" for r in lines))
    return path


def _run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(SCRIPT), *args], capture_output=True, text=True)


def test_cells_and_the_pool_over_two_pairs_of_files(tmp_path):
    new = _records(tmp_path / "new.jsonl", "x", {1.0: [0, 0, 1, 0], 2.0: [0, 0, 0, 0]})
    old = _records(tmp_path / "old.jsonl", "x", {1.0: [1, 1, 1, 0], 2.0: [0, 0, 0, 1]})
    done = _run(
        str(new),
        str(old),
        str(new),
        str(old),
        "--a",
        "x",
        "--b",
        "x",
        "--metric",
        "collisions",
        "--pooled",
        "entry_interval_s=1",
    )
    assert done.returncode == 0, done.stderr
    cells = [ln for ln in done.stdout.splitlines() if not ln.startswith("pooled")]
    assert len(cells) == 4 and "-0.500 per episode" in cells[0] and "4 scenarios" in cells[0]
    (pooled,) = [ln for ln in done.stdout.splitlines() if ln.startswith("pooled")]
    assert "-0.500 per episode" in pooled and "8 scenarios" in pooled  # the 1 s cells only


def test_files_come_in_pairs_and_a_pool_must_match_a_cell(tmp_path):
    new = _records(tmp_path / "new.jsonl", "x", {1.0: [0, 1]})
    odd = _run(str(new), str(new), str(new), "--a", "x", "--b", "x")
    assert odd.returncode == 2 and "give the files in pairs" in odd.stderr
    pool = ["--a", "x", "--b", "x", "--metric", "collisions", "--pooled", "entry_interval_s=8"]
    none = _run(str(new), str(new), *pool)
    assert none.returncode == 1 and "no cell's condition has" in none.stderr
    missing = _run(str(new), str(new), "--a", "x", "--b", "x", "--metric", "lane_changes")
    assert missing.returncode == 1 and "has no 'lane_changes'" in missing.stderr
