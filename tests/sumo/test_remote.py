"""The bridge over HTTP: the service's actions give the in-process policy's episodes exactly;
a service that is gone stops the batch with a message, keeping the finished episodes."""

import json
import socket
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path

import numpy as np
import pytest

from agent.cli import main as freeway
from agent.cli.common import UsageError
from agent.contract import ACTION_NAMES, GridSpec
from agent.cosim import free_port, http_ok
from agent.policies import QPolicy
from agent.remote import ServiceError, ServicePolicy
from agent.results import ResultsDir
from agent.sumo.batch import BatchConfig, Condition, make_tasks, run_batch

SPEC = GridSpec()


def start_service(model: Path) -> tuple[subprocess.Popen, str]:
    """``freeway serve`` on a free loopback port, as its own process, once healthy."""
    port = free_port()
    cmd = [sys.executable, "-m", "agent.cli", "serve", "--model", str(model), "--port", str(port)]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    url = f"http://127.0.0.1:{port}"
    deadline = time.monotonic() + 30
    while not http_ok(f"{url}/healthz"):
        if proc.poll() is not None or time.monotonic() > deadline:
            proc.kill()
            pytest.fail(f"freeway serve did not start: {proc.communicate()[1].decode()[-2000:]}")
        time.sleep(0.1)
    return proc, url


def stop(proc: subprocess.Popen) -> None:
    proc.terminate()
    try:
        proc.wait(timeout=10)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


@pytest.fixture(scope="module")
def service(model_path) -> Iterator[str]:
    proc, url = start_service(model_path)
    yield url
    stop(proc)


def _scenario(out: Path, *source: str) -> list[str]:
    return [
        "scenario",
        "--episodes",
        "2",
        "--seed",
        "4",
        "--trajectories",
        "--out",
        str(out),
        *source,
    ]


def _episodes(out: Path) -> tuple[list[dict], dict[str, list]]:
    records = [r.to_json() for r in ResultsDir(out).load_episodes()]
    actions = {}
    for r in records:
        steps = json.loads((out / "trajectories" / f"{r['episode']}.json").read_text())["steps"]
        actions[r["episode"]] = [s["ego"]["action"] for s in steps]
    return records, actions


def test_service_gives_the_in_process_episodes(tmp_path, model_path, service):
    assert freeway(_scenario(tmp_path / "local", "--model", str(model_path))) == 0
    assert freeway(_scenario(tmp_path / "http", "--service", service)) == 0
    local, http = _episodes(tmp_path / "local"), _episodes(tmp_path / "http")
    assert len(local[0]) == 2 and local == http
    assert any(len(set(a)) > 1 for a in local[1].values()), "the policy never changed its action"
    summary = json.loads((tmp_path / "http" / "summary.json").read_text())
    assert summary["service"]["url"] == service
    assert len(summary["service"]["model_checksum"]) == 64


def test_json_and_binary_bodies_agree_with_the_model(model_path, service):
    grids = np.random.default_rng(0).uniform(-1, 60, (32, SPEC.size)).astype(np.float32)
    expected = QPolicy.from_checkpoint(model_path).act(grids)
    for binary in (True, False):
        with ServicePolicy(service, binary=binary) as policy:
            assert np.array_equal(policy.act(grids), expected)


def test_service_gone_midway_stops_the_batch_keeping_finished_episodes(tmp_path, model_path):
    proc, url = start_service(model_path)
    cfg = BatchConfig(out=tmp_path, service_url=url)
    tasks = make_tasks(["rl"], [Condition(18.0, 0.0)], 3, seed=4)

    def kill_service(record) -> None:
        if proc.poll() is None:
            stop(proc)

    try:
        with pytest.raises(UsageError, match="did not answer") as info:
            run_batch(tasks, cfg, on_episode=kill_service)
    finally:
        stop(proc)
    assert "1 finished episodes are kept" in str(info.value)
    assert len(ResultsDir(tmp_path).load_episodes()) == 1  # --resume runs the other two


def test_unreachable_service_is_a_message_and_exit_code_2(tmp_path):
    url = f"http://127.0.0.1:{free_port()}"
    cmd = [sys.executable, "-m", "agent.cli", "scenario", "--service", url, "--episodes", "1"]
    done = subprocess.run([*cmd, "--out", str(tmp_path)], capture_output=True, text=True)
    assert done.returncode == 2
    assert f"the service at {url} did not answer /v1/model after 4 tries" in done.stderr
    assert "Traceback" not in done.stderr


# -- the client alone, against a stub server on a real socket -----------------------------
MODEL = {"grid": {"shape": list(SPEC.shape)}, "actions": list(ACTION_NAMES), "checksum": "abc"}


@dataclass
class Seen:
    path: str
    headers: dict[str, str]
    body: bytes


class Stub:
    """A keep-alive HTTP/1.1 server answering ``/v1/model`` with ``model`` and every other
    request with the next of ``answers`` (status, JSON); it records what it was sent."""

    def __init__(self, answers: list[tuple[int, object]], model: dict = MODEL):
        self.answers, self.seen = list(answers), []
        stub = self

        class Handler(BaseHTTPRequestHandler):
            protocol_version = "HTTP/1.1"

            def log_message(self, *args: object) -> None:
                pass

            def _answer(self) -> None:
                body = self.rfile.read(int(self.headers.get("content-length") or 0))
                headers = {k.lower(): v for k, v in self.headers.items()}
                stub.seen.append(Seen(self.path, headers, body))
                status, document = (200, model) if self.path == "/v1/model" else stub.answers.pop(0)
                content = json.dumps(document).encode()
                self.send_response(status)
                self.send_header("content-type", "application/json")
                self.send_header("content-length", str(len(content)))
                self.end_headers()
                self.wfile.write(content)

            do_GET = do_POST = _answer

        self.server = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.url = f"http://127.0.0.1:{self.server.server_port}"
        threading.Thread(target=self.server.serve_forever, daemon=True).start()

    def close(self) -> None:
        self.server.shutdown()
        self.server.server_close()


@pytest.fixture
def stub() -> Iterator[Callable[..., Stub]]:
    made: list[Stub] = []

    def make(*args: object, **kwargs: object) -> Stub:
        made.append(Stub(*args, **kwargs))
        return made[-1]

    yield make
    for s in made:
        s.close()


def test_client_retries_a_busy_service_then_succeeds(stub):
    server = stub([(503, {"detail": "busy"}), (200, {"actions": [3]})])
    policy = ServicePolicy(server.url, sleep=lambda s: None)
    assert policy.info.checksum == "abc"
    assert policy.act(np.zeros((1, SPEC.size))).tolist() == [3]
    assert [r.path for r in server.seen] == ["/v1/model", "/v1/act/batch", "/v1/act/batch"]
    assert server.seen[-1].headers["content-type"] == "application/octet-stream"
    assert len(server.seen[-1].body) == SPEC.size * 4


def test_client_does_not_retry_a_refusal(stub):
    server = stub([(401, {"detail": "missing or wrong X-API-Key header"})])
    policy = ServicePolicy(server.url, api_key="k")
    with pytest.raises(ServiceError, match="HTTP 401: missing or wrong X-API-Key"):
        policy.act(np.zeros((1, SPEC.size)))
    assert len(server.seen) == 2 and server.seen[-1].headers["x-api-key"] == "k"


def test_client_refuses_a_service_with_other_actions(stub):
    server = stub([], model={**MODEL, "actions": ["keep"]})
    with pytest.raises(ServiceError, match="has actions"):
        ServicePolicy(server.url)


def test_connection_closed_while_idle_is_reopened_at_once(stub):
    """uvicorn closes idle keep-alive connections after 5 s: no retry, no back-off, no error."""
    server = stub([(200, {"actions": [1]}), (200, {"actions": [2]})])
    sleeps: list[float] = []
    policy = ServicePolicy(server.url, sleep=sleeps.append)
    assert policy.act(np.zeros((1, SPEC.size))).tolist() == [1]
    policy._connection._sock.shutdown(socket.SHUT_RDWR)  # as if the server had closed it
    assert policy.act(np.zeros((1, SPEC.size))).tolist() == [2]
    assert sleeps == []


def test_bad_service_url_or_key_is_a_message():
    with pytest.raises(ServiceError, match="is not http://HOST"):
        ServicePolicy("127.0.0.1:8000")
    with pytest.raises(ServiceError, match="X-API-Key.*line break"):
        ServicePolicy("http://127.0.0.1:1", api_key="k\r\nX-Other: 1")


def test_client_reads_chunked_answers_and_a_server_that_closes(stub):
    """Any HTTP/1.1 server will do: chunked bodies, ``Connection: close`` after each answer."""

    class Chunked(BaseHTTPRequestHandler):
        protocol_version = "HTTP/1.1"

        def log_message(self, *args: object) -> None:
            pass

        def do_GET(self) -> None:
            self._chunks(json.dumps(MODEL).encode())

        def do_POST(self) -> None:
            self.rfile.read(int(self.headers["content-length"]))
            self._chunks(b'{"actions": [5]}')

        def _chunks(self, content: bytes) -> None:
            self.send_response(200)
            self.send_header("transfer-encoding", "chunked")
            self.send_header("connection", "close")
            self.end_headers()
            for part in (content[:3], content[3:]):
                self.wfile.write(b"%x\r\n%s\r\n" % (len(part), part))
            self.wfile.write(b"0\r\n\r\n")
            self.close_connection = True

    server = ThreadingHTTPServer(("127.0.0.1", 0), Chunked)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    try:
        with ServicePolicy(f"http://127.0.0.1:{server.server_port}") as policy:
            assert [policy.act(np.zeros((1, SPEC.size)))[0] for _ in range(3)] == [5, 5, 5]
    finally:
        server.shutdown()
        server.server_close()
