"""``freeway train --sim sumo`` with ``ray`` set (``--config``): the SUMO envs as Ray actors
on a head this module starts in-process on loopback (two CPUs), the learner in the driver: the
same transitions, so the same log and weights as with local subprocesses; a cluster that cannot
be reached is exit 2."""

import csv
import subprocess
import sys
from pathlib import Path

import pytest

from agent.policy.checkpoint import load_checkpoint

#: A short run: two envs, two validations of one episode each, updates in the second half.
SHORT = ["--sim", "sumo", "--steps", "200", "--learning-starts", "100", "--eval-every", "100"]
SHORT += ["--eval-episodes", "1", "--num-envs", "2", "--seed", "3"]

#: The log's wall-time columns, which differ from run to run.
TIMINGS = ("steps_per_s", "wall_s")


def _train(out: Path, *extra: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "agent.cli", "train", *SHORT, "--out", str(out), *extra],
        capture_output=True,
        text=True,
        timeout=300,
    )


def _on_ray(folder: Path, address: str) -> list[str]:
    """``--config`` of a file that sets ``ray`` to ``address``."""
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "ray.toml").write_text(f'ray = "{address}"\n')
    return ["--config", str(folder / "ray.toml")]


def _run(out: Path) -> tuple[list[dict], str]:
    with (out / "train_log.csv").open() as f:
        rows = [{k: v for k, v in r.items() if k not in TIMINGS} for r in csv.DictReader(f)]
    return rows, load_checkpoint(out / "model.pt")[1]["checksum"]


@pytest.mark.slow
def test_training_on_ray_actors_learns_what_it_learns_locally(tmp_path):
    ray = pytest.importorskip("ray")
    local = _train(tmp_path / "local")
    assert local.returncode == 0, local.stderr
    ray.init(address="local", num_cpus=2, include_dashboard=False, logging_level="WARNING")
    try:
        address = ray.get_runtime_context().gcs_address
        remote = _train(tmp_path / "ray", *_on_ray(tmp_path, address))
    finally:
        ray.shutdown()
    assert remote.returncode == 0, remote.stderr
    rows, checksum = _run(tmp_path / "ray")
    assert [int(r["env_steps"]) for r in rows] == [100, 200] and float(rows[-1]["loss"]) > 0
    assert (rows, checksum) == _run(tmp_path / "local")  # the same transitions, the same weights
    meta = load_checkpoint(tmp_path / "ray" / "model.pt")[1]
    assert meta["train_config"]["ray"] and meta["train_config"]["num_envs"] == 2


@pytest.mark.parametrize(
    ("address", "extra", "says"),
    [
        ("127.0.0.1:9", [], "127.0.0.1:9: cannot reach a Ray cluster there"),
        ("auto", ["--sim", "freeway"], "ray with sim freeway"),
    ],
)
def test_training_on_a_cluster_that_is_not_there_exits_2_naming_it(tmp_path, address, extra, says):
    done = _train(tmp_path, *_on_ray(tmp_path, address), *extra)
    assert done.returncode == 2 and says in done.stderr, done.stderr
    assert not (tmp_path / "train_log.csv").exists()
