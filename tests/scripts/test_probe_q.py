"""Trajectory files record each decision with the state it was taken in, in both simulators.

scripts/probe_q.py rebuilds every recorded step's grid and asks the model again: the greedy
action must be the recorded one at every step, which holds only if the file pairs the action
with the state before it (SUMO's files paired it with the state after it until this test).
"""

import importlib.util
import json
import re
from pathlib import Path

import pytest

from agent.cli import main as freeway
from agent.evaluation.results import ResultsDir

SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "probe_q.py"
_spec = importlib.util.spec_from_file_location("probe_q", SCRIPT)
probe_q = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(probe_q)


def _probe(capsys, path: Path, model: Path, *extra: str) -> tuple[int, str, str]:
    """Run the script's main in this process: (exit code, stdout, stderr)."""
    capsys.readouterr()
    try:
        code = probe_q.main([str(path), "--model", str(model), *extra])
    except SystemExit as exc:
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err


def _check_files(capsys, out: Path, model: Path) -> None:
    records = ResultsDir(out).load_episodes()
    assert records
    for r in records:
        path = out / "trajectories" / f"{r.episode}.json"
        steps = json.loads(path.read_text())["steps"]
        assert len(steps) == r.steps + 1  # every decision's state, then the final one
        assert [s["t"] for s in steps] == [float(t) for t in range(r.steps + 1)]
        assert steps[-1]["ego"]["action"] is None
        assert all(s["ego"]["action"] is not None for s in steps[:-1])
        code, stdout, stderr = _probe(capsys, path, model)
        assert code == 0, stderr
        (n, m) = re.search(r"action in (\d+) of (\d+) steps", stdout).groups()
        assert n == m == str(r.steps)


@pytest.mark.slow
def test_sumo_trajectories_pair_each_action_with_the_state_it_was_taken_in(
    tmp_path, model_path, capsys
):
    out = tmp_path / "sumo"
    args = ["scenario", "--policy", "rl", "--model", str(model_path), "--episodes", "2"]
    assert freeway([*args, "--seed", "4", "--trajectories", "--out", str(out)]) == 0
    _check_files(capsys, out, model_path)


def test_freeway_trajectories_pair_each_action_with_the_state_it_was_taken_in(
    tmp_path, model_path, capsys
):
    out = tmp_path / "freeway"
    args = ["evaluate", "--policy", "rl", "--model", str(model_path), "--entry-interval", "2"]
    assert (
        freeway([*args, "--episodes", "3", "--seed", "4", "--trajectories", "--out", str(out)]) == 0
    )
    _check_files(capsys, out, model_path)


def test_probe_prints_every_feasible_action_and_the_speeds_asked_for(tmp_path, model_path, capsys):
    out = tmp_path / "freeway"
    args = ["evaluate", "--policy", "rl", "--model", str(model_path), "--entry-interval", "2"]
    assert (
        freeway([*args, "--episodes", "1", "--seed", "4", "--trajectories", "--out", str(out)]) == 0
    )
    (path,) = (out / "trajectories").glob("*.json")
    code, stdout, _ = _probe(capsys, path, model_path, "--steps", "0", "--speeds", "21")
    rows = [x for x in stdout.splitlines() if x.startswith("| 0 |")]
    assert code == 0
    assert len(rows) == 2  # the recorded speed, then 21 m/s
    at_21 = [c.strip() for c in rows[1].strip("|").split("|")]
    assert at_21[1] == "21 (set)" and at_21[6:8] == ["-", "-"]  # no acceleration at 21 m/s
    assert all(c != "-" for c in at_21[8:])  # braking and keeping are
    code, _, stderr = _probe(capsys, tmp_path / "missing.json", model_path)
    assert code == 2 and "missing.json" in stderr


def test_probe_refuses_a_file_that_is_no_trajectory(tmp_path, model_path, capsys):
    path = tmp_path / "x.json"
    path.write_text(json.dumps({"rows": []}))
    code, _, stderr = _probe(capsys, path, model_path)
    assert code == 2 and "is not a trajectory file" in stderr
