"""``freeway cosim`` (``make cosim``): SUMO, the policy service and the bridge as three processes.

One module holds both this runner and ``docker-compose.yml`` so that the three command lines
and their health checks are defined once (:meth:`CosimPlan.processes`): ``make cosim`` runs
them here, ``freeway cosim compose`` writes the compose file from them, and a test compares it
with the committed file, so the two cannot drift. SUMO counts as healthy once its port
listens, because a probe that connected would take its one client slot. The processes, their
health checks and the commands: docs/service.md.
"""

import argparse
import ctypes
import json
import os
import shlex
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Literal

from agent.cli.common import add_command, add_sumo_options, int_at_least
from agent.cli.warmup import compile_cold
from agent.policy.registry import DEFAULT_SUMO_MODEL, MODEL_POLICIES

REPO = Path(__file__).resolve().parents[2]
COMPOSE_FILE = REPO / "docker-compose.yml"
#: The image every compose service runs (built from the repository's ``Dockerfile``).
IMAGE = "freeway-ddqn:latest"
#: Programs named in the plan; resolved by :func:`resolve` here and found on PATH in the image.
SUMO, FREEWAY = "sumo", "freeway"
#: The image's working directory (``Dockerfile``'s WORKDIR): the plan's relative paths are in it.
IMAGE_WORKDIR = "/app"
#: The named volume SUMO and the bridge both mount: the scenario files, SUMO's collision output.
VOLUME = "sumo-shared"
#: Who the containers run as: the host user (FREEWAY_UID, FREEWAY_GID), who owns ./runs.
COMPOSE_USER = "${FREEWAY_UID:-1000}:${FREEWAY_GID:-1000}"


@dataclass(frozen=True)
class Health:
    """A health check: a TCP port that listens, or an HTTP URL that answers 200."""

    kind: Literal["listen", "http"]
    target: str

    def argv(self) -> list[str]:
        """The same check as a command (compose's ``healthcheck.test``)."""
        return ["freeway", "cosim", "health", self.kind, self.target]

    def ok(self) -> bool:
        return port_in_use(int(self.target)) if self.kind == "listen" else http_ok(self.target)


@dataclass(frozen=True)
class ProcessSpec:
    """One of the three processes: its command (a program name first) and its health check."""

    name: str
    argv: tuple[str, ...]
    health: Health | None = None
    port: int | None = None
    #: Seconds between SIGINT and SIGKILL when stopping it.
    stop_grace_s: float = 5.0


@dataclass(frozen=True)
class CosimPlan:
    """The parameters of a co-simulation run; defaults are the compose file's (inside the image,
    working directory = repository root)."""

    sumo_port: int = 8813
    service_port: int = 8000
    model: str = str(DEFAULT_SUMO_MODEL.relative_to(REPO))
    sumocfg: str = "sumo_scenarios/freeway.sumocfg"
    out: str = "runs/cosim"
    policy: str = "rl"
    episodes: int = 2
    seed: int = 0
    #: The folder SUMO and the bridge both see (``--sumo-shared``): the volume's mount point.
    shared: str = "/shared"
    extra: tuple[str, ...] = field(default=())

    @property
    def service_url(self) -> str:
        return f"http://127.0.0.1:{self.service_port}"

    def processes(self) -> list[ProcessSpec]:
        """SUMO, the service and the bridge, in start order."""
        sumo = ProcessSpec(
            "sumo",
            (SUMO, "-c", self.sumocfg, "--remote-port", str(self.sumo_port), "--num-clients", "1"),
            Health("listen", str(self.sumo_port)),
            self.sumo_port,
            # It ends when the bridge disconnects; one still waiting for a client ignores
            # SIGINT and SIGTERM (it sits in accept), so it is killed after a second.
            stop_grace_s=1.0,
        )
        service = ProcessSpec(
            "service",
            (FREEWAY, "serve", "--model", self.model, "--port", str(self.service_port)),
            Health("http", f"{self.service_url}/healthz"),
            self.service_port,
        )
        bridge = ProcessSpec(
            "bridge",
            (
                FREEWAY,
                "scenario",
                "--policy",
                self.policy,
                "--sumo-port",
                str(self.sumo_port),
                # every file SUMO reads or writes goes there: SUMO sees nothing else of ours
                "--sumo-shared",
                self.shared,
                "--service",
                self.service_url,
                # the service must serve this model: the bridge refuses another one's weights
                "--model",
                self.model,
                "--episodes",
                str(self.episodes),
                "--seed",
                str(self.seed),
                "--out",
                self.out,
                "--overwrite",
                *self.extra,
            ),
        )
        return [sumo, service, bridge]


# -- health checks ---------------------------------------------------------------------------
def port_in_use(port: int) -> bool:
    """A local TCP socket on ``port`` listens or is connected (Linux ``/proc/net/tcp*``).

    Connected counts too: SUMO with ``--num-clients 1`` may stop listening once the bridge is in.
    """
    hex_port = f"{port:04X}"
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        try:
            lines = Path(table).read_text().splitlines()[1:]
        except OSError:
            continue
        for line in lines:
            cols = line.split()
            if cols[1].rsplit(":", 1)[1] == hex_port and cols[3] in ("0A", "01"):
                return True
    return False


def http_ok(url: str, timeout_s: float = 2.0) -> bool:
    opener = urllib.request.build_opener(urllib.request.ProxyHandler({}))  # loopback: no proxy
    try:
        with opener.open(url, timeout=timeout_s) as response:
            return response.status == 200
    except (urllib.error.URLError, OSError, ValueError):
        return False


def free_port() -> int:
    """A TCP port free on loopback right now (the OS picks it)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


# -- running the three processes -------------------------------------------------------------
class CosimError(RuntimeError):
    """A process did not start or become healthy; the message says which and why."""


def resolve(argv: Sequence[str]) -> list[str]:
    """Plan program names to what runs here: SUMO's binary, and ``freeway`` of this Python."""
    head, rest = argv[0], list(argv[1:])
    if head == SUMO:
        import sumolib

        return [sumolib.checkBinary("sumo"), *rest]
    if head == FREEWAY:
        return [sys.executable, "-m", "agent.cli", *rest]
    return [head, *rest]


def _die_with_parent() -> None:
    """Linux: the child gets SIGTERM if this process dies, even by SIGKILL (no orphans)."""
    try:
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
    except OSError:
        pass


class Processes:
    """Started processes, stopped in reverse order on exit, whatever happened."""

    def __init__(self, log_dir: Path):
        self.log_dir = log_dir
        self.running: list[tuple[ProcessSpec, subprocess.Popen]] = []

    def start(self, spec: ProcessSpec, show_stderr: bool = False) -> subprocess.Popen:
        """Output goes to ``LOG_DIR/NAME.log``; ``show_stderr``: errors and progress bar here."""
        out = self.log_path(spec).open("wb")
        proc = subprocess.Popen(
            resolve(spec.argv),
            cwd=REPO,
            stdout=out,
            stderr=None if show_stderr else subprocess.STDOUT,
            stdin=subprocess.DEVNULL,
            env={**os.environ, "FREEWAY_PARENT": "cosim"},  # its Ctrl-C message is ours to say
            start_new_session=True,  # Ctrl-C reaches us only; we stop the children in order
            preexec_fn=_die_with_parent if sys.platform == "linux" else None,
        )
        out.close()
        self.running.append((spec, proc))
        return proc

    def log_path(self, spec: ProcessSpec) -> Path:
        return self.log_dir / f"{spec.name}.log"

    def wait_healthy(self, spec: ProcessSpec, proc: subprocess.Popen, timeout_s: float) -> None:
        assert spec.health is not None
        deadline = time.monotonic() + timeout_s
        while not spec.health.ok():
            if proc.poll() is not None:
                raise CosimError(
                    f"{spec.name} exited with code {proc.returncode} before it was healthy:\n"
                    + self.tail(spec)
                )
            if time.monotonic() > deadline:
                raise CosimError(
                    f"{spec.name} was not healthy after {timeout_s:g} s:\n" + self.tail(spec)
                )
            time.sleep(0.1)

    def tail(self, spec: ProcessSpec, lines: int = 15) -> str:
        try:
            text = self.log_path(spec).read_text(errors="replace")
        except OSError:
            return ""
        return "\n".join(f"  {spec.name}| {line}" for line in text.splitlines()[-lines:])

    def stop_all(self) -> None:
        """Last started first, each with SIGINT (the bridge keeps its finished episodes and
        closes SUMO, uvicorn shuts down cleanly), then SIGKILL after its grace."""
        for spec, proc in reversed(self.running):
            if proc.poll() is None:
                proc.send_signal(signal.SIGINT)
            try:
                proc.wait(timeout=spec.stop_grace_s)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
        self.running.clear()

    def __enter__(self) -> "Processes":
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop_all()


def run(plan: CosimPlan, health_timeout_s: float = 60.0) -> int:
    """Start SUMO and the service, wait until both are healthy, run the bridge; print the table.

    Returns the bridge's exit code; the three processes are stopped on every way out. A relative
    ``plan.out`` is the caller's, resolved against the current folder like every other command's
    ``--out``; the bridge, which runs in the repository, is handed it absolute.
    """
    out = Path(plan.out).resolve()
    log_dir = out / "logs"
    log_dir.mkdir(parents=True, exist_ok=True)
    # the compose file's volume: every file SUMO reads or writes is put there by the bridge
    with tempfile.TemporaryDirectory(prefix="freeway-cosim-") as shared:
        plan = replace(plan, out=str(out), shared=shared)
        sumo, service, bridge = plan.processes()
        with Processes(log_dir) as procs:
            for spec in (sumo, service):
                t0 = time.perf_counter()
                proc = procs.start(spec)
                procs.wait_healthy(spec, proc, health_timeout_s)
                print(
                    f"cosim: {spec.name} (pid {proc.pid}, port {spec.port}) healthy after "
                    f"{time.perf_counter() - t0:.1f} s; log {procs.log_path(spec)}",
                    flush=True,
                )
            code = procs.start(bridge, show_stderr=True).wait()
            if code != 0:
                print(f"cosim: the bridge exited with code {code}", file=sys.stderr)
                return code
    print_table(out)
    return 0


def print_table(out: Path) -> None:
    from agent.evaluation.table3 import markdown

    summary: dict[str, Any] = json.loads((out / "summary.json").read_text())
    print(markdown(summary["rows"], summary["seed"]), end="")
    service = summary.get("service") or {}
    print(f"\nactions from {service.get('url')} (model {service.get('model_checksum', '')[:12]})")


# -- docker-compose.yml ----------------------------------------------------------------------
def compose_spec(plan: CosimPlan | None = None) -> dict[str, Any]:
    """The compose file as a dict: the plan's three processes, one image, one network namespace.

    The service and the bridge share SUMO's network namespace (``network_mode: service:sumo``),
    like containers of one pod: the bridge's TraCI attach connects to localhost, and the
    service keeps its loopback address, so it needs no API key and publishes no port. SUMO and
    the bridge share one file folder only, the volume at ``plan.shared`` (``--sumo-shared``);
    the bridge alone mounts ``./runs``. All three run as the host user who owns ``./runs``.
    """
    plan = plan or CosimPlan()
    services: dict[str, Any] = {}
    specs = plan.processes()
    for spec in specs:
        entry: dict[str, Any] = {"image": IMAGE, "user": COMPOSE_USER, "command": list(spec.argv)}
        if spec.name == "sumo":
            entry["build"] = "."
            entry["expose"] = [str(s.port) for s in specs if s.port is not None]
        else:
            entry["network_mode"] = "service:sumo"
        if spec.health is not None:
            entry["healthcheck"] = {
                "test": ["CMD", *spec.health.argv()],
                "interval": "2s",
                "timeout": "5s",
                "retries": 30,
                "start_period": "5s",
            }
        services[spec.name] = entry
    services["service"]["depends_on"] = {"sumo": {"condition": "service_started"}}
    services["bridge"]["depends_on"] = {
        "sumo": {"condition": "service_healthy"},
        "service": {"condition": "service_healthy"},
    }
    shared = f"{VOLUME}:{plan.shared}"
    runs = Path(plan.out).parts[0]  # the bridge writes its results there: the user's ./runs
    services["sumo"]["volumes"] = [shared]
    services["bridge"]["volumes"] = [shared, f"./{runs}:{IMAGE_WORKDIR}/{runs}"]
    services["bridge"]["restart"] = "no"
    return {"name": "freeway-cosim", "services": services, "volumes": {VOLUME: {}}}


COMPOSE_HEADER = """\
# SUMO, the policy service and the bridge as three containers (what `make cosim` runs).
# Generated by `freeway cosim compose` from agent/cli/cosim.py; a test compares the two.
# Run, as the user who owns ./runs (the containers run as FREEWAY_UID:FREEWAY_GID, default 1000):
#   mkdir -p runs && export FREEWAY_UID=$(id -u) FREEWAY_GID=$(id -g)
#   docker compose up --build --abort-on-container-exit --exit-code-from bridge
# Results: ./runs/cosim (summary.json, episodes.jsonl, collisions/). SUMO and the bridge share
# only the volume sumo-shared (the scenario files the bridge writes, SUMO's collision output).
"""


def compose_text(plan: CosimPlan | None = None) -> str:
    import yaml

    return COMPOSE_HEADER + yaml.safe_dump(
        compose_spec(plan), sort_keys=False, width=100, default_flow_style=None
    )


# -- command line ----------------------------------------------------------------------------
def _interrupt(signum: int, frame: object) -> None:
    raise KeyboardInterrupt


def register(sub: argparse._SubParsersAction) -> None:
    p = add_command(
        sub,
        "cosim",
        description="SUMO, the policy service and the bridge as three processes, then the table",
    )
    p.add_argument("--episodes", type=int_at_least(1), default=2)
    p.add_argument("--seed", type=int_at_least(0), default=0)
    p.add_argument("--model", default=None, help="checkpoint (default: the shipped SUMO model)")
    p.add_argument(
        "--policy",
        choices=MODEL_POLICIES,
        default="rl",
        help="rl, or rl-shield: the service's supervisor, told the bridge's road (docs/shield.md)",
    )
    p.add_argument("--out", default="runs/cosim", help="results and logs (relative: to here)")
    p.add_argument("--health-timeout", type=float, default=60.0, help="seconds")
    add_sumo_options(p)
    inner = p.add_subparsers(dest="cosim_command")
    h = inner.add_parser("health", help="exit 0 when healthy (the compose health checks)")
    h.add_argument("kind", choices=["listen", "http"])
    h.add_argument("target", help="port (listen) or URL (http)")
    c = inner.add_parser("compose", help="write docker-compose.yml from the plan")
    c.add_argument("--out", dest="compose_out", default=str(COMPOSE_FILE))
    p.set_defaults(func=main)


def bridge_sumo_args(args: argparse.Namespace) -> tuple[str, ...]:
    """The bridge's share of ``--instant-lane-changes`` and ``--sumo-args``: SUMO itself is
    started with the scenario's .sumocfg and reloaded by the bridge with the episode's options."""
    extra: tuple[str, ...] = ("--instant-lane-changes",) if args.instant_lane_changes else ()
    if args.sumo_args:
        extra += (f"--sumo-args={shlex.join(args.sumo_args)}",)
    return extra


def main(args: argparse.Namespace) -> int:
    if args.cosim_command == "health":
        return 0 if Health(args.kind, args.target).ok() else 1
    if args.cosim_command == "compose":
        Path(args.compose_out).write_text(compose_text())
        return 0
    compile_cold()  # before the service and the bridge start, each of which would compile it
    plan = CosimPlan(
        sumo_port=free_port(),
        service_port=free_port(),
        model=str(Path(args.model).resolve() if args.model else DEFAULT_SUMO_MODEL),
        sumocfg=str(REPO / CosimPlan().sumocfg),
        out=args.out,
        policy=args.policy,
        episodes=args.episodes,
        seed=args.seed,
        extra=bridge_sumo_args(args),
    )
    signal.signal(signal.SIGTERM, _interrupt)  # `kill` and `docker stop` clean up like Ctrl-C
    try:
        return run(plan, args.health_timeout)
    except CosimError as exc:
        print(f"cosim: error: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(
            f"cosim: interrupted; all three processes stopped; the finished episodes are in "
            f"{plan.out}/episodes.jsonl (the next cosim run into it replaces them)",
            file=sys.stderr,
        )
        return 130
