"""The command line: outputs in the documented format, and bad input -> exit code 2."""

import json
import re
import subprocess
import sys

import pytest
import torch

from agent.cli import main
from agent.contract import ACTION_NAMES
from agent.policy.checkpoint import save_checkpoint
from agent.policy.model import QNetwork


@pytest.fixture
def model(tmp_path):
    torch.manual_seed(0)
    path = tmp_path / "model.pt"
    save_checkpoint(path, QNetwork(), {"command": "test"})
    return path


def test_evaluate_writes_summary_episodes_and_trajectories(tmp_path, model):
    out = tmp_path / "out"
    code = main(
        [
            "evaluate",
            "--policy",
            "rl",
            "--model",
            str(model),
            "--entry-interval",
            "4",
            "--noise",
            "0.05",
            "--episodes",
            "3",
            "--seed",
            "9",
            "--out",
            str(out),
            "--trajectories",
        ]
    )
    assert code == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["seed"] == 9 and summary["command"].startswith("freeway evaluate")
    (row,) = summary["rows"]
    assert row["policy"] == "rl" and row["episodes"] == 3
    assert row["condition"] == {"entry_interval_s": 4.0, "noise": 0.05}
    for key in (
        "collisions",
        "collision_rate_pct",
        "lane_changes",
        "lane_changes_per_episode",
        "desired_speed_pct",
        "mean_speed_mps",
    ):
        assert key in row
    episodes = [json.loads(line) for line in (out / "episodes.jsonl").read_text().splitlines()]
    assert len(episodes) == 3 and all("return" in e and e["seed"] == 9 for e in episodes)
    traj = json.loads((out / "trajectories" / f"{episodes[0]['episode']}.json").read_text())
    header = traj["header"]
    assert header["vehicle_length_m"] == 5.0 and header["delta"] == "gap"
    assert header["weights"] == [1, 0.5, 20, 0.01, 0.01] and header["step_s"] == 1.0
    step = traj["steps"][0]
    assert step["t"] == 0.0 and step["ego"]["x"] == 0.0
    assert step["ego"]["action"] in ACTION_NAMES
    assert all({"id", "x", "lane", "v", "length"} <= set(v) for v in step["vehicles"])


def test_table1_and_table2_write_their_four_outputs_with_intervals(tmp_path, model):
    for table, policies, rows in (("table1", "rl,dp", 8), ("table2", "rl", 12)):
        out = tmp_path / table
        argv = [table, "--episodes", "2", "--policies", policies, "--model", str(model)]
        assert main([*argv, "--out", str(out)]) == 0
        summary = json.loads((out / "summary.json").read_text())
        assert len(summary["rows"]) == rows and summary["table"] == table
        for row in summary["rows"]:
            low, high = row["collision_rate_ci95_pct"]
            assert 0.0 <= low <= row["collision_rate_pct"] <= high <= 100.0
        assert len((out / "episodes.jsonl").read_text().splitlines()) == rows * 2
        assert (out / "chart.png").stat().st_size > 0
        md = (out / "table.md").read_text()
        if table == "table1":  # the DP never crashes: no collision in 2 still allows 65.8 %
            assert all(r["collisions"] == 0 for r in summary["rows"] if r["policy"] == "dp")
            assert md.count("| dp | 0.0 (0.0-65.8) |") == 4
        assert "95 % interval (Wilson)" in md and "per 100 scenarios, the paper's unit" in md
        for link in re.findall(r"\]\((plots/[^)]+)\)", md):
            assert (out / link).is_file()


def test_same_seed_same_scenarios_for_every_policy(tmp_path, model):
    main(
        [
            "evaluate",
            "--policy",
            "keep",
            "--episodes",
            "2",
            "--out",
            str(tmp_path / "k"),
            "--trajectories",
        ]
    )
    main(
        [
            "evaluate",
            "--policy",
            "rl",
            "--model",
            str(model),
            "--episodes",
            "2",
            "--out",
            str(tmp_path / "r"),
            "--trajectories",
        ]
    )
    first = {}
    for name in ("k", "r"):
        (path, *_) = sorted((tmp_path / name / "trajectories").glob("*e0000.json"))
        first[name] = json.loads(path.read_text())["steps"][0]
    assert first["k"]["vehicles"] == first["r"]["vehicles"]
    assert first["k"]["ego"]["v"] == first["r"]["ego"]["v"]


@pytest.mark.parametrize(
    "argv,message",
    [
        (["evaluate", "--episodes", "-3"], "--episodes: must be >= 1"),
        (["evaluate", "--episodes", "zero"], "--episodes: expected an integer"),
        (["evaluate", "--policy", "fast"], "--policy: invalid choice"),
        (["evaluate", "--entry-interval", "0"], "--entry-interval: must be in (0"),
        (["evaluate", "--noise", "1.0"], "--noise: must be in [0, 1)"),
        (["evaluate", "--noise", "nan"], "--noise: must be in [0, 1)"),
        (["evaluate", "--out", "/etc/passwd/x"], "--out: cannot create"),
        (["table1", "--episodes", "0"], "--episodes: must be >= 1"),
        (["scenario", "--sumo-port", "70000"], "--sumo-port: a TCP port is 1..65535, got 70000"),
        (["table3", "--sumo-port", "0"], "--sumo-port: a TCP port is 1..65535, got 0"),
        (["scenario", "--sumo-port", "http"], "--sumo-port: expected a TCP port, got 'http'"),
        (["table1", "--policies", "rl,fast"], "--policies: unknown 'fast'"),
        (["table2", "--policies", "rl,keep,rl"], "--policies: 'rl' given twice"),
        (["train", "--steps", "-1"], "--steps: must be >= 1"),
        (["train", "--sim", "carla"], "--sim: invalid choice"),
        (["train", "--n-step", "0"], "--n-step: must be >= 1"),
        (["train", "--gamma", "1"], "--gamma: must be in (0, 1), got 1.0"),
        (["train", "--input-encoding", "polar"], "--input-encoding: invalid choice"),
        (["train", "--config", "none.toml"], "--config: none.toml does not exist"),
        (["scenario", "--net", "missing.net.xml"], "network file not found: missing.net.xml"),
        (["scenario", "--policy", "fast"], "--policy: invalid choice: 'fast'"),
        (["table3", "--policies", "rl,fast"], "--policies: unknown 'fast'"),
    ],
)
def test_bad_options_exit_2_with_a_message(argv, message, capsys):
    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == 2
    assert message in capsys.readouterr().err


def test_missing_and_corrupt_models_exit_2_without_traceback(tmp_path):
    bad = tmp_path / "bad.pt"
    bad.write_text("garbage")
    for model, message in ((tmp_path / "none.pt", "does not exist"), (bad, "not a readable")):
        proc = subprocess.run(
            [
                sys.executable,
                "-m",
                "agent.cli",
                "evaluate",
                "--model",
                str(model),
                "--episodes",
                "1",
                "--out",
                str(tmp_path / "o"),
            ],
            capture_output=True,
            text=True,
            timeout=120,
        )
        assert proc.returncode == 2
        assert message in proc.stderr and "Traceback" not in proc.stderr


def test_every_command_has_help():
    for command in ("train", "evaluate", "table1", "table2", "plot"):
        with pytest.raises(SystemExit) as exc:
            main([command, "--help"])
        assert exc.value.code == 0


def test_plot_draws_a_png_by_default_and_an_animation_on_request(tmp_path, capsys):
    out = tmp_path / "ev"
    argv = ["evaluate", "--policy", "keep", "--episodes", "1", "--out", str(out)]
    assert main([*argv, "--trajectories"]) == 0
    (traj,) = (out / "trajectories").glob("*.json")
    steps = json.loads(traj.read_text())["steps"]
    assert main(["plot", str(traj)]) == 0
    assert traj.with_suffix(".png").is_file()
    gif = tmp_path / "anim" / "ep.gif"
    assert main(["plot", str(traj), "--animate", str(gif), "--fps", "5"]) == 0
    from PIL import Image

    assert Image.open(gif).n_frames == len(steps) > 1
    with pytest.raises(SystemExit) as exc:
        main(["plot", str(traj), "--animate", str(tmp_path / "ep.avi")])
    assert exc.value.code == 2 and "--animate" in capsys.readouterr().err
