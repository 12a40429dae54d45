"""``make cosim``: three real processes end to end; docker-compose.yml is the same plan."""

import os
import re
import socket
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import pytest
import yaml

from agent.cli.cosim import COMPOSE_FILE, REPO, CosimPlan, compose_text, free_port, port_in_use


@pytest.mark.slow  # ~15 s idle, over 20 s beside a training run: three processes start
def test_cosim_runs_three_processes_and_stops_them(tmp_path, model_path):
    out = tmp_path / "cosim"
    cmd = [sys.executable, "-m", "agent.cli", "cosim", "--episodes", "1"]
    cmd += ["--model", str(model_path)]
    cmd += ["--health-timeout", "150"]  # a loaded machine once took over 60 s to start one
    done = subprocess.run([*cmd, "--out", str(out)], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    assert re.search(r"^\| rl \| 18 \| 0 \| 1 \|", done.stdout, re.M), done.stdout
    assert "actions from http://127.0.0.1:" in done.stdout
    pids = [int(p) for p in re.findall(r"\(pid (\d+),", done.stdout)]
    assert len(pids) == 2  # SUMO and the service; the bridge ran in the foreground
    for pid in pids:
        assert not Path(f"/proc/{pid}").exists() or _zombie(pid), f"process {pid} outlived cosim"
    assert {p.name for p in (out / "logs").iterdir()} == {"sumo.log", "service.log", "bridge.log"}


def _zombie(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().split()[2] == "Z"
    except OSError:
        return True


def test_cosim_fails_clearly_when_the_service_cannot_start(tmp_path):
    bad = tmp_path / "missing.pt"
    cmd = [sys.executable, "-m", "agent.cli", "cosim", "--model", str(bad), "--out", str(tmp_path)]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
    assert done.returncode == 1
    assert "cosim: error: service exited with code 2 before it was healthy" in done.stderr
    assert "does not exist" in done.stderr and "Traceback" not in done.stderr


def test_out_is_relative_to_the_current_folder(tmp_path, monkeypatch):
    """``--out rel`` from another folder lands there, and the bridge is told the absolute path."""
    from agent.cli import cosim, main

    started = []

    class Recorded:
        def __init__(self, log_dir: Path):
            self.log_dir = log_dir

        def __enter__(self):
            return self

        def __exit__(self, *exc: object) -> None:
            pass

        def start(self, spec, show_stderr=False):
            started.append(spec)
            return SimpleNamespace(pid=0, wait=lambda: 3)  # the bridge "fails": no table read

        def wait_healthy(self, *args: object) -> None:
            pass

        def log_path(self, spec) -> Path:
            return self.log_dir / f"{spec.name}.log"

    monkeypatch.setattr(cosim, "Processes", Recorded)
    monkeypatch.setattr(cosim.signal, "signal", lambda *args: None)
    monkeypatch.chdir(tmp_path)
    assert main(["cosim", "--out", "rel/run", "--episodes", "1"]) == 3
    bridge = list(started[-1].argv)
    assert bridge[bridge.index("--out") + 1] == str(tmp_path / "rel" / "run")
    assert (tmp_path / "rel" / "run" / "logs").is_dir()
    assert not (REPO / "rel").exists()


def test_relative_out_of_a_real_run_lands_in_the_current_folder(tmp_path):
    cmd = [sys.executable, "-m", "agent.cli", "cosim", "--model", str(tmp_path / "missing.pt")]
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    done = subprocess.run(
        [*cmd, "--out", "here"], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=60
    )
    assert done.returncode == 1, done.stderr[-2000:]
    assert (tmp_path / "here" / "logs" / "service.log").is_file()
    assert not (REPO / "here").exists()


def test_compose_file_is_the_plan_make_cosim_runs():
    committed = yaml.safe_load(COMPOSE_FILE.read_text())
    assert committed == yaml.safe_load(compose_text()), "rerun: freeway cosim compose"
    services = committed["services"]
    plan = CosimPlan()
    assert list(services) == [p.name for p in plan.processes()]
    for spec in plan.processes():
        assert services[spec.name]["command"] == list(spec.argv)
        if spec.health is not None:
            assert services[spec.name]["healthcheck"]["test"][1:] == spec.health.argv()
    # The ports: SUMO's in its command, the bridge's --sumo-port and the health check agree.
    bridge = services["bridge"]["command"]
    assert bridge[bridge.index("--sumo-port") + 1] == str(plan.sumo_port)
    assert bridge[bridge.index("--service") + 1] == f"http://127.0.0.1:{plan.service_port}"
    assert services["service"]["command"][-2:] == ["--port", str(plan.service_port)]
    assert services["sumo"]["expose"] == [str(plan.sumo_port), str(plan.service_port)]
    # SUMO and the bridge share one folder, the volume where the bridge puts SUMO's files; the
    # image makes its mount point writable for any user (compose runs it as the host's).
    volume = f"{list(committed['volumes'])[0]}:{plan.shared}"
    assert bridge[bridge.index("--sumo-shared") + 1] == plan.shared
    assert services["sumo"]["volumes"] == [volume] and volume in services["bridge"]["volumes"]
    assert "volumes" not in services["service"]
    dockerfile = (REPO / "Dockerfile").read_text()
    assert f"mkdir -m 1777 {plan.shared}" in dockerfile
    assert "NUMBA_CACHE_DIR=/tmp/" in dockerfile  # no home for a user the image does not know
    # What the commands read exists in the repository and is copied into the image.
    for path in (plan.sumocfg, plan.model):
        assert f"COPY {Path(path).parts[0]} " in dockerfile
    assert (REPO / plan.sumocfg).is_file()
    assert "$(BIN)/freeway cosim" in (REPO / "Makefile").read_text()


def test_listen_check_sees_a_listening_port_without_connecting():
    port = free_port()
    assert not port_in_use(port)
    with socket.socket() as s:
        s.bind(("127.0.0.1", port))
        s.listen()
        assert port_in_use(port)
    health = [
        sys.executable,
        "-m",
        "agent.cli",
        "cosim",
        "health",
        "http",
        f"http://127.0.0.1:{port}",
    ]
    assert subprocess.run(health, env={**os.environ, "PYTHONPATH": str(REPO)}).returncode == 1
