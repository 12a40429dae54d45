"""The Ray commands of docs/cluster.md as a new user runs them: a fresh HOME, `ray get-auth-token
--generate`, `ray start --head`, then `freeway evaluate --ray HEAD:PORT`, which gives the local
run's episodes; a driver without the token is refused at once, naming the address.

Ray 2.61 turns on token authentication by default: without a token `ray start --head` exits 1.
The head is stopped through its own process group, not `ray stop`, which stops every Ray
process on the machine, other people's clusters included.
"""

import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow

BIN = Path(sys.executable).parent
RAY = str(BIN / "ray")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _fresh_env(home: Path) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith("RAY_")}
    env["HOME"] = str(home)
    return env


@pytest.fixture(scope="module")
def head() -> Iterator[tuple[str, dict[str, str]]]:
    """A head started as docs/cluster.md says, in a fresh HOME; its address and that environment."""
    # short paths: Ray's unix sockets live under the temp dir (at most 107 characters)
    root = Path(tempfile.mkdtemp(prefix="rayh"))
    home = root / "home"
    home.mkdir()
    env = _fresh_env(home)
    env["RAY_TMPDIR"] = str(root)  # nothing of this head in /tmp/ray (ray_current_cluster, ...)
    port = _free_port()
    start = [RAY, "start", "--head", "--port", str(port), "--num-cpus", "2"]
    # test-only flags: its own temp dir, no dashboard (port 8265 may be taken), no usage report
    start += ["--temp-dir", str(root / "ray"), "--include-dashboard=false"]
    start += ["--disable-usage-stats", "--node-ip-address", "127.0.0.1"]
    refused = subprocess.run(start, env=env, capture_output=True, text=True, timeout=120)
    assert refused.returncode != 0, "Ray started without a token: docs/cluster.md's step is moot"
    assert "no authentication token was found" in refused.stdout + refused.stderr
    token = subprocess.run(
        [RAY, "get-auth-token", "--generate"], env=env, capture_output=True, timeout=60
    )
    assert token.returncode == 0 and (home / ".ray" / "auth_token").is_file(), token
    started = subprocess.Popen(
        start, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, start_new_session=True
    )
    group = started.pid  # the head's daemons stay in this process group after `ray start` ends
    try:
        out, _ = started.communicate(timeout=120)
        assert started.returncode == 0, out.decode()[-2000:]
        yield f"127.0.0.1:{port}", env
    finally:
        for sig, wait_s in ((signal.SIGTERM, 3.0), (signal.SIGKILL, 5.0)):
            try:
                os.killpg(group, sig)
            except ProcessLookupError:
                break
            deadline = time.monotonic() + wait_s
            while time.monotonic() < deadline and _alive(group):
                time.sleep(0.2)
        shutil.rmtree(root, ignore_errors=True)


def _alive(group: int) -> bool:
    """Whether a process of ``group`` is still running (zombies do not count)."""
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[2]) == group and fields[0] != "Z":
            return True
    return False


def _evaluate(out: Path, env: dict[str, str], model: Path, *extra: str):
    command = [sys.executable, "-m", "agent.cli", "evaluate", "--model", str(model)]
    command += ["--episodes", "4", "--seed", "3", "--out", str(out), *extra]
    return subprocess.run(command, env=env, capture_output=True, text=True, timeout=300)


def _rows(out: Path) -> list[dict]:
    rows = json.loads((out / "summary.json").read_text())["rows"]
    return [{k: v for k, v in row.items() if k != "command"} for row in rows]


def test_the_readme_head_runs_a_batch_that_gives_the_local_episodes(
    head: tuple[str, dict[str, str]], tmp_path: Path, model_path: Path
) -> None:
    address, env = head
    local = _evaluate(tmp_path / "local", env, model_path)
    assert local.returncode == 0, local.stderr[-2000:]
    remote = _evaluate(tmp_path / "ray", env, model_path, "--ray", address, "--workers", "2")
    assert remote.returncode == 0, remote.stderr[-2000:]
    assert _rows(tmp_path / "ray") == _rows(tmp_path / "local")
    episodes = [json.loads(line) for line in (tmp_path / "ray" / "episodes.jsonl").open()]
    assert len(episodes) == 4
    summary = json.loads((tmp_path / "ray" / "summary.json").read_text())
    assert f"--ray {address}" in summary["command"]


def test_a_driver_without_the_token_is_refused_naming_the_address(
    head: tuple[str, dict[str, str]], tmp_path: Path, model_path: Path
) -> None:
    address, _ = head
    other_home = tmp_path / "home"
    other_home.mkdir()
    start = time.monotonic()
    done = _evaluate(tmp_path / "out", _fresh_env(other_home), model_path, "--ray", address)
    assert done.returncode == 2, done.stderr[-2000:]
    assert f"--ray {address}: the cluster wants its auth token on this machine" in done.stderr
    assert time.monotonic() - start < 60
