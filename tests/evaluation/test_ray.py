"""Batches on a real Ray cluster (a head this module starts in-process on loopback, two CPUs):
the same episodes as the local pool, a killed worker's episode retried, resume, a bad address."""

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from agent.evaluation.batch import BatchConfig, make_tasks, run_batch
from agent.evaluation.conditions import SumoCondition
from agent.evaluation.schedulers import RayPool

COND = SumoCondition(16.0, 0.5)


def _holders(path: Path) -> list[int]:
    """The processes that hold ``path`` open (a SUMO writing an episode's collision output)."""
    pids = []
    for fd_dir in Path("/proc").glob("[0-9]*/fd"):
        try:
            if any(os.readlink(fd) == str(path) for fd in fd_dir.iterdir()):
                pids.append(int(fd_dir.parent.name))
        except OSError:  # gone, or not ours to read
            continue
    return pids


def _kill_the_worker_running(episode_file: Path, timeout_s: float = 60.0) -> None:
    """SIGKILL the worker whose SUMO has ``episode_file`` (its collision output) open: a worker
    process dies mid-episode."""
    deadline = time.time() + timeout_s
    while time.time() < deadline:
        pids = _holders(episode_file) if episode_file.exists() else []
        if pids:
            for pid in pids:
                os.kill(pid, signal.SIGKILL)
            return
        time.sleep(0.01)


def _without_attempts(records) -> list[dict]:
    rows = [{k: v for k, v in r.to_json().items() if k != "attempts"} for r in records]
    return sorted(rows, key=lambda r: r["episode"])


def test_a_ray_batch_gives_the_local_episodes_and_retries_a_killed_worker(
    ray_head, tmp_path, model_path
):
    tasks = make_tasks(["rl", "sumo-manual"], [COND], 2, seed=1)
    local = run_batch(tasks, BatchConfig(out=tmp_path / "local", model=model_path), workers=2)
    cfg = BatchConfig(out=tmp_path / "ray", model=model_path)
    victim = cfg.out.resolve() / "collisions" / f"{tasks[1].episode_id}.xml"
    killer = threading.Thread(target=_kill_the_worker_running, args=(victim,), daemon=True)
    killer.start()
    remote = run_batch(tasks, cfg, workers=2, scheduler=RayPool(ray_head, 2))
    killer.join()
    assert _without_attempts(remote.records) == _without_attempts(local.records)
    assert [f["episode"] for f in remote.failures] == [tasks[1].episode_id]
    assert "worker died" in remote.failures[0]["errors"][0]
    retried = next(r for r in remote.records if r.episode == tasks[1].episode_id)
    assert retried.extra["attempts"] == 2
    ids = [json.loads(line)["episode"] for line in (cfg.out / "episodes.jsonl").open()]
    assert sorted(ids) == sorted(t.episode_id for t in tasks)  # every episode exactly once


def _scenario(out: Path, model: Path, episodes: int, *extra: str) -> subprocess.CompletedProcess:
    command = [sys.executable, "-m", "agent.cli", "scenario", "--model", str(model)]
    command += ["--slow-speed", "16", "--sigma", "0.5", "--seed", "3", "--out", str(out)]
    return subprocess.run(
        [*command, "--episodes", str(episodes), *extra],
        capture_output=True,
        text=True,
        timeout=180,
    )


def _numbers(out: Path) -> list[dict]:
    rows = json.loads((out / "summary.json").read_text())["rows"]
    return [{k: v for k, v in r.items() if k != "command"} for r in rows]


@pytest.mark.slow
def test_scenario_on_ray_resumes_as_locally(ray_head, tmp_path, model_path):
    local, remote = tmp_path / "local", tmp_path / "ray"
    assert _scenario(local, model_path, 3, "--workers", "2").returncode == 0
    first = _scenario(remote, model_path, 2, "--ray", ray_head)
    assert first.returncode == 0, first.stderr
    summary = json.loads((remote / "summary.json").read_text())
    assert summary["scheduler"] == f"ray {ray_head}" and summary["workers"] == 2
    done = _scenario(remote, model_path, 3, "--ray", ray_head, "--resume")
    assert done.returncode == 0, done.stderr
    assert json.loads((remote / "summary.json").read_text())["episodes_resumed"] == 2
    assert _numbers(remote) == _numbers(local)


@pytest.mark.parametrize(
    ("address", "says"),
    [("127.0.0.1:9", "cannot reach a Ray cluster there"), ("nowhere", "expected auto or HOST")],
)
def test_a_cluster_that_cannot_be_reached_fails_fast_naming_it(tmp_path, address, says):
    t0 = time.perf_counter()
    done = subprocess.run(
        [sys.executable, "-m", "agent.cli", "scenario", "--policy", "sumo-manual"]
        + ["--ray", address, "--episodes", "1", "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode == 2 and address in done.stderr and says in done.stderr
    assert time.perf_counter() - t0 < 30
    assert not (tmp_path / "episodes.jsonl").exists()


def _episodes(out: Path) -> list[dict]:
    rows = [json.loads(line) for line in (out / "episodes.jsonl").open()]
    return sorted(({k: v for k, v in r.items() if k != "command"} for r in rows), key=str)


@pytest.mark.slow
def test_evaluate_on_ray_and_on_local_workers_gives_the_in_process_episodes(ray_head, tmp_path):
    def evaluate(out: Path, *extra: str) -> None:
        command = [sys.executable, "-m", "agent.cli", "evaluate", "--policy", "rl"]
        command += ["--entry-interval", "1", "--noise", "0.1", "--episodes", "24", "--seed", "4"]
        done = subprocess.run(
            [*command, "--trajectories", "--out", str(out), *extra],
            capture_output=True,
            text=True,
            timeout=180,
        )
        assert done.returncode == 0, done.stderr

    evaluate(tmp_path / "here")
    evaluate(tmp_path / "pool", "--workers", "2")
    evaluate(tmp_path / "ray", "--ray", ray_head)
    expected = _episodes(tmp_path / "here")
    assert len(expected) == 24
    for other in ("pool", "ray"):
        assert _episodes(tmp_path / other) == expected, other
        for traj in (tmp_path / "here" / "trajectories").glob("*.json"):
            assert (tmp_path / other / "trajectories" / traj.name).read_text() == traj.read_text()
