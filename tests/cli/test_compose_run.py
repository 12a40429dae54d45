"""docker-compose.yml run without a Docker engine: its three commands as three processes.

Each process gets what its container would: the image's working folder (``/app``: the files the
``Dockerfile`` copies, read-only, as the image's files are to its non-root user), a private temp
folder (a tmpfs of its own mount namespace, which the others see empty), the image's
environment with a home it cannot write (compose runs the image as a user it does not know),
the compose file's volumes, and nothing else of the others' files: the folders standing for the
host's volume and ``./runs`` are hidden under a tmpfs in every namespace, but where the process
mounts them. They share loopback, as the compose file's one network namespace. The bridge then
runs a batch to its end, and its results land in the host's ``./runs``.

Not checked: user ids and permission bits. The processes run as root of their namespace (here
root, or the tests' user where that is not root): what they must not write is read-only instead.

Where no mount namespace can be made (no ``unshare``, or unprivileged user namespaces off), the
processes still get distinct temp and working folders, but these are not private: the test says
so in a warning.
"""

import json
import os
import re
import shutil
import subprocess
import time
import warnings
from dataclasses import dataclass
from pathlib import Path

import pytest

from agent.cli.cosim import (
    COMPOSE_USER,
    IMAGE_WORKDIR,
    REPO,
    CosimPlan,
    Health,
    compose_spec,
    free_port,
    resolve,
)

DOCKERFILE = REPO / "Dockerfile"


def sandbox_prefix() -> list[str] | None:
    """The ``unshare`` command that gives a process its own mount namespace here, or None."""
    if shutil.which("unshare") is None:
        return None
    # mount(8) wants root: of an unprivileged user namespace where the tests' user is not
    prefix = ["unshare", "--mount"] if os.geteuid() == 0 else ["unshare", "-r", "--mount"]
    if subprocess.run([*prefix, "true"], capture_output=True).returncode != 0:
        return None
    return prefix


def image_layout() -> tuple[list[str], dict[str, str]]:
    """What the ``Dockerfile`` puts in the working folder (the first part of each COPY's
    sources) and its ``ENV`` settings."""
    text = DOCKERFILE.read_text()
    assert f"WORKDIR {IMAGE_WORKDIR}" in text
    copied = {
        Path(src).parts[0]
        for line in re.findall(r"^COPY (.+)$", text, re.M)
        for src in line.split()[:-1]
    }
    env_block = re.search(r"^ENV ((?:.*\\\n)*.*)$", text, re.M)
    assert env_block is not None
    env = dict(re.findall(r"(\w+)=(\S+)", env_block.group(1)))
    return sorted(copied), env


@dataclass
class Container:
    """One compose service as a process: its folders on this machine and the process."""

    name: str
    workdir: Path  # stands for /app
    tmp: Path  # stands for /tmp: a tmpfs of its own namespace
    binds: list[tuple[Path, Path]]  # (this machine's folder, where the process sees it)
    proc: subprocess.Popen | None = None

    @property
    def log(self) -> Path:
        return self.workdir.parent / f"{self.name}.log"


class Sandbox:
    """The compose file's services as processes in private mount namespaces (see above)."""

    def __init__(self, base: Path, spec: dict, prefix: list[str] | None):
        self.base, self.spec, self.prefix = base, spec, prefix
        self.host = base / "host"  # the host's folders: named volumes, ./runs
        self.copied, self.env = image_layout()
        self.containers: dict[str, Container] = {}

    def volume_source(self, source: str) -> Path:
        """A compose volume's folder on this machine: ``./x`` is the host's, else a named one."""
        if source.startswith("./"):
            path = self.host / source[2:]
            path.mkdir(parents=True, exist_ok=True)
        else:
            path = self.host / "volumes" / source
            path.mkdir(parents=True, exist_ok=True)
            path.chmod(0o1777)  # a new volume takes its mount point's mode (the Dockerfile's)
        return path

    def prepare(self, name: str) -> Container:
        service = self.spec["services"][name]
        assert service["user"] == COMPOSE_USER  # the host user, who owns ./runs
        workdir = self.base / name / "app"
        workdir.mkdir(parents=True)
        for entry in self.copied:  # the image's /app: the repository's files, read-only here
            (workdir / entry).symlink_to(REPO / entry)
        tmp = self.base / name / "tmp"
        tmp.mkdir()
        binds = []
        for volume in service.get("volumes", []):
            source, target = volume.split(":")
            inside = Path(target)
            if target.startswith(IMAGE_WORKDIR + "/"):
                inside = workdir / Path(target).relative_to(IMAGE_WORKDIR)
            binds.append((self.volume_source(source), inside))
            if self.prefix is not None:
                inside.mkdir(parents=True, exist_ok=True)  # a mount point
            elif not inside.exists():  # no mounts: a link must do
                inside.symlink_to(binds[-1][0])
        container = Container(name, workdir, tmp, binds)
        self.containers[name] = container
        return container

    def environment(self, c: Container) -> dict[str, str]:
        """The image's ENV (its /tmp the container's own), a PATH, and a home it cannot write
        (the read-only working folder; a user the image does not know has ``/``)."""
        env = {
            k: str(c.tmp) + v[len("/tmp") :] if v.startswith("/tmp") else v
            for k, v in self.env.items()
        }
        extra = {"PATH": os.environ["PATH"], "HOME": str(c.workdir), "TMPDIR": str(c.tmp)}
        return {**env, **extra, "LANG": "C.UTF-8"}

    def start(self, name: str) -> Container:
        c = self.prepare(name)
        argv = resolve(self.spec["services"][name]["command"])
        if self.prefix is None:
            cmd = argv
        else:
            script = [f"mount -t tmpfs -o mode=1777 tmpfs {c.tmp}"]
            for folder in (c.workdir, REPO):  # the image's files: read-only
                script.append(f"mount --bind {folder} {folder}")
                script.append(f"mount -o remount,bind,ro,nosuid,nodev {folder}")
            script += [f"mount --bind {src} {dst}" for src, dst in c.binds]
            script.append(f"mount -t tmpfs -o mode=755 tmpfs {self.host}")  # the rest: hidden
            script.append(f"cd {c.workdir}")  # into the new mounts (the old cwd is beneath them)
            cmd = [*self.prefix, "sh", "-ec", "; ".join(script) + '; exec "$@"', "sh", *argv]
        with c.log.open("wb") as log:
            c.proc = subprocess.Popen(
                cmd,
                cwd=c.workdir,
                env=self.environment(c),
                stdout=log,
                stderr=subprocess.STDOUT,
                stdin=subprocess.DEVNULL,
            )
        return c

    def wait_healthy(self, name: str, timeout_s: float) -> None:
        """The compose health check (``freeway cosim health KIND TARGET``), run from here."""
        test = self.spec["services"][name]["healthcheck"]["test"]
        health = Health(test[-2], test[-1])
        assert test[1:] == health.argv()
        c = self.containers[name]
        deadline = time.monotonic() + timeout_s
        while not health.ok():
            assert c.proc is not None and c.proc.poll() is None, self.tail(name)
            assert time.monotonic() < deadline, f"{name} not healthy\n{self.tail(name)}"
            time.sleep(0.2)

    def tail(self, name: str) -> str:
        return self.containers[name].log.read_text(errors="replace")[-3000:]

    def stop(self) -> None:
        for c in reversed(list(self.containers.values())):
            if c.proc is not None and c.proc.poll() is None:
                c.proc.terminate()
                try:
                    c.proc.wait(10)
                except subprocess.TimeoutExpired:
                    c.proc.kill()
                    c.proc.wait()


@pytest.mark.slow  # ~25 s: SUMO, the service (numba compiles in its fresh cache) and one episode
def test_the_compose_file_runs_a_batch_with_private_folders(tmp_path):
    prefix = sandbox_prefix()
    if prefix is None:
        warnings.warn(
            "no mount namespace here: the three processes get distinct temp and working "
            "folders, but they are not private",
            stacklevel=1,
        )
    plan = CosimPlan(
        sumo_port=free_port(),
        service_port=free_port(),
        shared=str(tmp_path / "shared"),  # the volume's mount point, empty outside
        episodes=1,
    )
    sandbox = Sandbox(tmp_path, compose_spec(plan), prefix)
    try:
        sandbox.start("sumo")
        sandbox.wait_healthy("sumo", 60)
        sandbox.start("service")
        sandbox.wait_healthy("service", 120)
        bridge = sandbox.start("bridge")
        assert bridge.proc is not None
        code = bridge.proc.wait(240)
        assert code == 0, sandbox.tail("bridge") + sandbox.tail("sumo")
        # SUMO ends when its one client has gone
        sumo = sandbox.containers["sumo"].proc
        assert sumo is not None and sumo.wait(30) == 0, sandbox.tail("sumo")
    finally:
        sandbox.stop()
    out = sandbox.host / plan.out  # ./runs/cosim on the host
    records = [json.loads(line) for line in (out / "episodes.jsonl").read_text().splitlines()]
    assert [r["policy"] for r in records] == ["rl"] and records[0]["steps"] > 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["service"]["url"] == plan.service_url
    # nothing left in the volume
    assert list((sandbox.host / "volumes").rglob("*.xml")) == []
    if prefix is not None:  # what each namespace made in its own /tmp stayed there
        for c in sandbox.containers.values():
            assert list(c.tmp.iterdir()) == []
