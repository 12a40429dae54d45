"""Batches on the real SUMO: libsumo = traci, resume after a kill, retry after a worker death."""

import json
import multiprocessing
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import pytest

from agent.evaluation.batch import BatchConfig, Worker, make_tasks, run_batch
from agent.evaluation.conditions import SumoCondition
from agent.sumo.config import RunnerConfig, SumoMode

COND = SumoCondition(16.0, 0.5)


def _records(mode: SumoMode, tmp: Path, model: Path) -> list[dict]:
    cfg = BatchConfig(out=tmp, model=model, runner=RunnerConfig(mode=mode), trajectories=True)
    worker = Worker(cfg)
    try:
        tasks = make_tasks(["rl", "sumo-default", "sumo-manual"], [COND], 2, seed=5)
        msgs = [worker.run(t, 1) for t in tasks]
    finally:
        worker.close()
    return [
        {"record": r.to_json(), "steps": t["steps"]}
        for m in msgs
        for r, t in zip(m["records"], m["trajectories"], strict=True)
    ]


def test_libsumo_and_traci_give_identical_episodes(tmp_path, model_path):
    lib = _records(SumoMode.LIBSUMO, tmp_path / "lib", model_path)
    tra = _records(SumoMode.TRACI, tmp_path / "traci", model_path)
    assert lib == tra
    assert {r["record"]["steps"] for r in lib} <= set(range(1, 61))


def _scenario_cmd(out: Path, model: Path, *extra: str) -> list[str]:
    return [
        sys.executable,
        "-m",
        "agent.cli",
        "scenario",
        "--policy",
        "rl",
        "--model",
        str(model),
        "--slow-speed",
        "16",
        "--sigma",
        "0.5",
        "--episodes",
        "8",
        "--seed",
        "3",
        "--out",
        str(out),
        *extra,
    ]


def _rows(out: Path) -> list[dict]:
    return json.loads((out / "summary.json").read_text())["rows"]


def test_resume_after_kill_gives_the_uninterrupted_numbers(tmp_path, model_path):
    full, cut = tmp_path / "full", tmp_path / "cut"
    subprocess.run(_scenario_cmd(full, model_path), check=True, capture_output=True, timeout=120)
    proc = subprocess.Popen(
        _scenario_cmd(cut, model_path),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    episodes = cut / "episodes.jsonl"
    deadline = time.time() + 60
    while time.time() < deadline:
        if episodes.exists() and len(episodes.read_text().splitlines()) >= 2:
            break
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    done = len(episodes.read_text().splitlines())
    assert 2 <= done < 8, "the kill came too late to test anything"
    subprocess.run(
        _scenario_cmd(cut, model_path, "--resume"), check=True, capture_output=True, timeout=120
    )
    ids = [json.loads(line)["episode"] for line in episodes.read_text().splitlines() if line]
    assert sorted(ids) == sorted(set(ids)) and len(ids) == 8  # every episode exactly once

    def numbers(rows: list[dict]) -> list[dict]:
        return [{k: v for k, v in r.items() if k != "command"} for r in rows]

    assert numbers(_rows(cut)) == numbers(_rows(full))
    # Provenance: the row names both commands that produced its episodes.
    (row,) = _rows(cut)
    assert len(row["command"]) == 2 and "--resume" in row["command"][1]
    assert row["stream"] == "evaluate" and len(row["model_sha256"]) == 64


def _kill_workers_once_they_load(episode_file: Path, timeout_s: float = 60.0) -> None:
    """SIGKILL this process's worker children once SUMO has opened ``episode_file`` (its
    collision output, created when the episode loads): a worker dies mid-episode."""
    deadline = time.time() + timeout_s
    while time.time() < deadline and not episode_file.exists():
        time.sleep(0.01)
    for child in multiprocessing.active_children():
        os.kill(child.pid, signal.SIGKILL)


def test_a_dying_worker_is_replaced_and_the_episode_retried(tmp_path, monkeypatch):
    tasks = make_tasks(["sumo-manual"], [COND], 3, seed=1)
    scratch = tmp_path / "tmp"
    scratch.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(scratch))
    monkeypatch.setenv("TMPDIR", str(scratch))  # and in the spawned workers
    cfg = BatchConfig(out=tmp_path / "out")
    victim = cfg.out / "collisions" / f"{tasks[1].episode_id}.xml"
    killer = threading.Thread(target=_kill_workers_once_they_load, args=(victim,), daemon=True)
    killer.start()
    result = run_batch(tasks, cfg, workers=1)
    killer.join()
    assert list(scratch.iterdir()) == []  # the dead worker's scenario files went too
    assert sorted(r.episode for r in result.records) == sorted(t.episode_id for t in tasks)
    assert [f["episode"] for f in result.failures] == [tasks[1].episode_id]
    assert "worker died" in result.failures[0]["errors"][0]
    retried = next(r for r in result.records if r.episode == tasks[1].episode_id)
    assert retried.extra["attempts"] == 2
    assert (cfg.out / "failures.jsonl").read_text().count(tasks[1].episode_id) == 1


@pytest.mark.slow
def test_table3_end_to_end(tmp_path, model_path):
    out = tmp_path / "t3"
    subprocess.run(
        [
            sys.executable,
            "-m",
            "agent.cli",
            "table3",
            "--episodes",
            "3",
            "--model",
            str(model_path),
            "--workers",
            "2",
            "--trajectories",
            "--out",
            str(out),
        ],
        check=True,
        capture_output=True,
        timeout=300,
    )
    rows = _rows(out)
    assert len(rows) == 16  # rl, rl-shield and SUMO's two drivers, 4 conditions
    assert {r["condition"]["net"] for r in rows} == {"freeway.net.xml"}
    shielded = [r for r in rows if r["policy"] == "rl-shield"]
    assert len(shielded) == 4 and all("interventions_per_episode" in r for r in shielded)
    assert all(r["lane_changes"] == 0 for r in rows if r["policy"] == "sumo-manual")
    assert (out / "table3.png").stat().st_size > 0
    # sumo-manual never crashes; no collision in 3 episodes still allows 56.1 % (Wilson).
    manual = "| sumo-manual | 18 | 0 | 3 | 0.0 (0.0-56.1) | 0.0 | 0.00 |"
    assert manual in (out / "table.md").read_text()
    traj = json.loads(next((out / "trajectories").glob("rl-*.json")).read_text())
    assert traj["header"]["delta"] == "gap" and traj["steps"][0]["ego"]["action"] is not None
