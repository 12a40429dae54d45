"""scripts/compare_checkpoints.py drives the real freeway table3 and resumes what it finished."""

import json
import subprocess
import sys
from pathlib import Path

import pytest
import torch

from agent.policy.checkpoint import save_checkpoint
from agent.policy.model import QNetwork

SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "compare_checkpoints.py"


@pytest.mark.slow
def test_compare_checkpoints_prints_each_rows_figures_and_resumes(tmp_path):
    torch.manual_seed(0)
    model = tmp_path / "run" / "checkpoints" / "step-00000000.pt"
    save_checkpoint(model, QNetwork(), {"command": "test"})
    out = tmp_path / "cmp"
    cmd = [sys.executable, str(SCRIPT), str(model), "--episodes", "1", "--seed", "3"]
    cmd += ["--out", str(out)]
    first = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    summary = out / "run" / "step-00000000" / "summary.json"
    rows = json.loads(summary.read_text())["rows"]
    assert len(rows) == 4 and {r["policy"] for r in rows} == {"rl"}
    (line,) = [x for x in first.splitlines() if x.startswith("| run/step-00000000 |")]
    cells = [c.strip() for c in line.strip("|").split("|")]
    assert len(cells) == 6  # name, four rows, worst margin
    speeds = [float(c.split("/")[1]) for c in cells[1:5]]
    assert speeds == [round(r["mean_speed_mps"], 2) for r in rows]
    stamp = summary.stat().st_mtime_ns
    again = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    assert again == first and summary.stat().st_mtime_ns == stamp  # finished: not rerun
