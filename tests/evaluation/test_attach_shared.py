"""Attach mode with a folder shared with SUMO (``--sumo-shared``): every file SUMO reads or
writes lies there, the episodes are those of an in-process run, and SUMO's collision files end
up in the results' ``collisions/``."""

import subprocess

import pytest
import sumolib

from agent.cli import main
from agent.cli.cosim import free_port
from agent.evaluation.batch import BatchConfig, Worker, make_tasks
from agent.evaluation.conditions import SumoCondition
from agent.policy.policies import KeepPolicy
from agent.sumo.config import RunnerConfig, SumoMode
from agent.sumo.runner import SumoError, SumoRunner, files_outside
from agent.sumo.scenario import SCENARIO_DIR

# Episode 2 of seed 0: the keep ego (safety off, 21 m/s) runs into a slow car.
TASKS = make_tasks(["rl"], [SumoCondition(18.0, 0.0)], 3, seed=0)


def _run(cfg: BatchConfig) -> list[dict]:
    """The records and trajectory steps of TASKS, the ego keeping speed and lane."""
    worker = Worker(cfg, sources={"rl": KeepPolicy(name="rl")})
    try:
        msgs = [worker.run(t, 1) for t in TASKS]
    finally:
        worker.close()
    return [
        {"record": r.to_json(), "steps": t["steps"]}
        for m in msgs
        for r, t in zip(m["records"], m["trajectories"], strict=True)
    ]


@pytest.fixture
def remote_sumo():
    """``sumo --remote-port P`` as the compose file starts it; yields P."""
    port = free_port()
    cfg = SCENARIO_DIR / "freeway.sumocfg"
    cmd = [sumolib.checkBinary("sumo"), "-c", str(cfg), "--remote-port", str(port)]
    proc = subprocess.Popen([*cmd, "--num-clients", "1"], stdout=subprocess.DEVNULL)
    try:
        yield port
    finally:
        proc.kill()
        proc.wait()


def test_a_sumo_that_sees_only_the_shared_folder_drives_the_same_episodes(tmp_path, remote_sumo):
    shared = tmp_path / "shared"
    shared.mkdir()
    runner = RunnerConfig(mode=SumoMode.ATTACH, port=remote_sumo, shared_dir=shared)
    attached = BatchConfig(out=tmp_path / "attached", runner=runner, trajectories=True)
    local = BatchConfig(out=tmp_path / "local", trajectories=True)
    # the runner refuses any path outside the shared folder, so this ran on copies in it
    episodes = _run(attached)
    assert episodes == _run(local)
    assert [m["record"]["collisions"] for m in episodes] == [0, 0, 1]
    kept = sorted(p.name for p in (attached.out / "collisions").iterdir())
    assert kept == [f"{TASKS[2].episode_id}.xml"]
    collisions = [
        [
            line.strip()
            for line in (cfg.out / "collisions" / kept[0]).read_text().splitlines()
            if "<collision " in line
        ]
        for cfg in (attached, local)
    ]
    assert collisions[0] == collisions[1] and collisions[0]
    assert list(shared.iterdir()) == []  # the worker's scenario files went with it


def test_the_runner_names_what_lies_outside_the_shared_folder(tmp_path):
    args = ["-n", str(tmp_path / "a.net.xml"), "-a", f"{tmp_path}/s/v.xml,/etc/x.xml"]
    args += ["--collision-output", str(tmp_path / "s" / "c.xml"), "--seed", "/not/a/file"]
    assert files_outside(args, tmp_path / "s") == [str(tmp_path / "a.net.xml"), "/etc/x.xml"]
    with pytest.raises(SumoError, match="attach mode"):
        SumoRunner(RunnerConfig(mode=SumoMode.LIBSUMO, shared_dir=tmp_path))


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--sumo-shared", "."], "--sumo-shared is the folder shared with the SUMO of --sumo-port"),
        (["--sumo-port", "1", "--sumo-shared", "missing"], "is not a folder this process can"),
    ],
)
def test_sumo_shared_is_checked_before_any_sumo_starts(
    tmp_path, monkeypatch, capsys, extra, message
):
    monkeypatch.chdir(tmp_path)
    cmd = ["scenario", "--policy", "sumo-manual", "--episodes", "1"]
    with pytest.raises(SystemExit) as exc:
        main([*cmd, "--out", "out", *extra])
    assert exc.value.code == 2
    assert message in capsys.readouterr().err


def test_sumo_v0_on_a_sumo_that_sees_only_the_shared_folder(tmp_path, remote_sumo):
    """``Sumo-v0(sumo_port=, sumo_shared_dir=)`` gives the in-process env's observations."""
    import numpy as np

    from agent.sumo.env import SumoEnv

    shared = tmp_path / "shared"
    shared.mkdir()
    runs = []
    for kwargs in ({"sumo_port": remote_sumo, "sumo_shared_dir": shared}, {}):
        env = SumoEnv(**kwargs)
        try:
            obs, _ = env.reset(seed=3)
            seen = [obs]
            for action in (4, 4, 0, 6, 6):
                seen.append(env.step(action)[0])
            runs.append(np.stack(seen))
        finally:
            env.close()
    assert np.array_equal(runs[0], runs[1]) and runs[0].any()
    assert list(shared.iterdir()) == []  # the env's scenario files went with it
    with pytest.raises(ValueError, match="sumo_shared_dir is the folder shared"):
        SumoEnv(sumo_shared_dir=shared)
