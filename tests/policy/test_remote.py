"""The bridge over HTTP: the service's actions give the in-process policy's episodes exactly;
a service that is gone stops the batch with a message, keeping the finished episodes."""

import http.client
import json
import os
import socket
import ssl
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
from agent.cli.cosim import free_port, http_ok
from agent.contract import ACTION_NAMES, GridSpec
from agent.contract.errors import UsageError
from agent.evaluation.batch import BatchConfig, make_tasks, run_batch
from agent.evaluation.conditions import SumoCondition
from agent.evaluation.results import ResultsDir
from agent.policy.policies import QPolicy
from agent.policy.remote import Connection, ServiceError, ServicePolicy

SPEC = GridSpec()


def start_service(
    model: Path, *options: str, env: dict[str, str] | None = None
) -> tuple[subprocess.Popen, str]:
    """``freeway serve`` on a free loopback port, as its own process, once healthy; ``env``:
    more of its environment (``FREEWAY_*`` settings)."""
    port = free_port()
    cmd = [sys.executable, "-m", "agent.cli", "serve", "--model", str(model), "--port", str(port)]
    cmd += options
    environment = {**os.environ, **(env or {})}
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=environment)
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
    """``--model PATH --service URL``: the service's model with PATH's weights, found by their
    checksum (the service serves it under its folder's name, beside the shipped models)."""
    model = ("--model", str(model_path))
    assert freeway(_scenario(tmp_path / "local", *model)) == 0
    assert freeway(_scenario(tmp_path / "http", "--service", service, *model)) == 0
    local, http = _episodes(tmp_path / "local"), _episodes(tmp_path / "http")

    def where_from(records: list[dict]) -> list[tuple[str, str]]:  # pops what may differ
        assert all("--lanechange.duration 1" in r["sumo_command"] for r in records)
        return [(r.pop("model"), r.pop("command")) for r in records]

    (local_model, _), _ = where_from(local[0])
    (http_model, _), _ = where_from(http[0])
    name = model_path.parent.name  # tests/conftest.py's model is .../modelN/model.pt
    assert local_model == str(model_path.resolve())
    assert http_model == f"{service}/v1/model?model={name}"
    # the same weights (model_sha256 is still in the records), the same episodes
    assert len(local[0]) == 2 and local == http
    assert any(len(set(a)) > 1 for a in local[1].values()), "the policy never changed its action"
    summary = json.loads((tmp_path / "http" / "summary.json").read_text())
    assert summary["service"]["url"] == service and summary["service"]["model"] == name
    assert summary["service"]["model_checksum"] == local[0][0]["model_sha256"]


def test_shielded_service_gives_the_in_process_episodes(tmp_path, model_path, service):
    """``--policy rl-shield --service URL``: the service's supervisor (``?shield=true``, told
    the bridge's road) drives SUMO's episodes exactly as the in-process one (SUMO's model of
    the others needs no memory, so the stateless service decides the same)."""
    shield = ("--model", str(model_path), "--policy", "rl-shield")
    assert freeway(_scenario(tmp_path / "local", *shield)) == 0
    assert freeway(_scenario(tmp_path / "http", "--service", service, *shield)) == 0
    (local, local_actions), (http, http_actions) = (
        _episodes(tmp_path / where) for where in ("local", "http")
    )
    for records in (local, http):
        for r in records:
            r.pop("model"), r.pop("command")
    assert len(local) == 2 and local == http and local_actions == http_actions
    assert all(r["policy"] == "rl-shield" and "interventions" in r for r in local)


def test_scenario_asks_for_the_sumo_model_and_refuses_other_weights(tmp_path, model_path):
    """Without --model the service must serve the shipped ``sumo`` model; a service whose
    ``sumo`` has other weights, or that lacks the weights of --model PATH, is refused (exit 2)
    naming both checksums, before any SUMO starts."""
    from agent.policy.registry import DEFAULT_SUMO_MODEL
    from agent.policy.weights import load_weights

    shipped = load_weights(DEFAULT_SUMO_MODEL).meta["checksum"]
    ours = load_weights(model_path).meta["checksum"]
    proc, url = start_service(model_path, "--model-name", "sumo")  # other weights as "sumo"
    try:
        cmd = [sys.executable, "-m", "agent.cli", "scenario", "--service", url, "--episodes", "1"]
        done = subprocess.run([*cmd, "--out", str(tmp_path / "a")], capture_output=True, text=True)
        assert done.returncode == 2, done.stderr
        assert f"serves model sumo with weights sha256 {ours}, not {shipped}" in done.stderr
        assert str(DEFAULT_SUMO_MODEL) in done.stderr and "Traceback" not in done.stderr
        other = tmp_path / "other" / "model.pt"
        _save_random(other, seed=7)
        done = subprocess.run(
            [*cmd, "--model", str(other), "--out", str(tmp_path / "b")],
            capture_output=True,
            text=True,
        )
        assert done.returncode == 2, done.stderr
        theirs = load_weights(other).meta["checksum"]
        assert f"serves no model with weights sha256 {theirs}" in done.stderr
        assert f"sumo (sha256 {ours})" in done.stderr and "Traceback" not in done.stderr
        # by name: the shipped freeway model is served as it is, so asking for it works
        with ServicePolicy(url, model="freeway") as policy:
            assert policy.info.name == "freeway" and policy.probe().checksum != ours
    finally:
        stop(proc)
    assert not (tmp_path / "a" / "episodes.jsonl").exists()


def _save_random(path: Path, seed: int) -> None:
    import torch

    from agent.policy.checkpoint import save_checkpoint
    from agent.policy.model import QNetwork

    torch.manual_seed(seed)
    save_checkpoint(path, QNetwork(), {"command": "test", "seed": seed})


def test_json_and_binary_bodies_agree_with_the_model(model_path, service):
    grids = np.random.default_rng(0).uniform(-1, 60, (32, SPEC.size)).astype(np.float32)
    expected = QPolicy.from_checkpoint(model_path).act(grids)
    for binary in (True, False):
        with ServicePolicy(service, binary=binary) as policy:
            assert np.array_equal(policy.act(grids), expected)


def test_service_gone_midway_stops_the_batch_keeping_finished_episodes(tmp_path, model_path):
    proc, url = start_service(model_path)
    cfg = BatchConfig(out=tmp_path, service_url=url)
    tasks = make_tasks(["rl"], [SumoCondition(18.0, 0.0)], 3, seed=4)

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
    assert f"the service at {url} did not answer /v1/model?model=sumo after 4 tries" in done.stderr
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
    request with the next of ``answers`` (status, JSON); it records what it was sent.

    ``hang_up``: after each answer but ``/v1/model``'s, close the connection without saying so
    (the answer still advertises keep-alive), as uvicorn does to an idle one; ``hung_up`` is set
    once the socket is closed.
    """

    def __init__(self, answers: list[tuple[int, object]], model: dict = MODEL, hang_up=False):
        self.answers, self.seen = list(answers), []
        self.hung_up = threading.Event()
        stub = self

        class Handler(BaseHTTPRequestHandler):
            protocol_version = "HTTP/1.1"

            def log_message(self, *args: object) -> None:
                pass

            def _answer(self) -> None:
                body = self.rfile.read(int(self.headers.get("content-length") or 0))
                headers = {k.lower(): v for k, v in self.headers.items()}
                stub.seen.append(Seen(self.path, headers, body))
                path = self.path.split("?")[0]
                if path == "/v1/models":
                    status, document = 200, {"default": model.get("name"), "models": [model]}
                elif path == "/v1/model":
                    status, document = 200, model
                else:
                    status, document = stub.answers.pop(0)
                content = json.dumps(document).encode()
                self.send_response(status)
                self.send_header("content-type", "application/json")
                self.send_header("content-length", str(len(content)))
                self.send_header("connection", "keep-alive")
                self.end_headers()
                self.wfile.write(content)
                self.close_connection = hang_up and path != "/v1/model"

            do_GET = do_POST = _answer

        class Server(ThreadingHTTPServer):
            def shutdown_request(self, request: socket.socket) -> None:
                super().shutdown_request(request)
                stub.hung_up.set()

        self.server = Server(("127.0.0.1", 0), Handler)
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


def test_client_names_its_model_on_every_request_and_checks_its_weights(stub):
    named = {**MODEL, "name": "sumo"}
    server = stub([(200, {"actions": [3]}), (200, {"actions": [4]})], model=named)
    policy = ServicePolicy(server.url, model="sumo", checksum="abc")
    assert policy.info.name == "sumo" and policy.info.as_dict()["model"] == "sumo"
    assert [policy.act(np.zeros((1, SPEC.size)))[0] for _ in range(2)] == [3, 4]
    paths = [r.path for r in server.seen]
    assert paths == ["/v1/model?model=sumo", "/v1/act/batch?model=sumo", "/v1/act/batch?model=sumo"]
    assert policy.provenance()["model"] == f"{server.url}/v1/model?model=sumo"
    # the same through the URL (how a batch hands the choice to its workers)
    from agent.policy.remote import service_url

    url = service_url(server.url, "sumo", "abc")
    assert url == f"{server.url}?model=sumo&sha256=abc"
    assert ServicePolicy(url).info.name == "sumo"
    # found by its checksum alone; then named on every request too
    assert ServicePolicy(server.url, checksum="abc").info.name == "sumo"
    assert server.seen[-2].path == "/v1/models" and server.seen[-1].path == "/v1/model?model=sumo"
    with pytest.raises(ServiceError, match="serves model sumo with weights sha256 abc, not def"):
        ServicePolicy(server.url, model="sumo", checksum="def", source="m.pt")
    with pytest.raises(ServiceError, match=r"no model with weights sha256 def \(what m.pt holds"):
        ServicePolicy(server.url, checksum="def", source="m.pt")
    with pytest.raises(ServiceError, match="may carry only"):
        ServicePolicy(f"{server.url}?modle=sumo")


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


def test_connection_closed_while_idle_is_reopened_at_once(stub, monkeypatch):
    """uvicorn closes idle keep-alive connections after 5 s: no retry, no back-off, no error.

    The client learns of it only on its next request: writing its body finds the pipe broken,
    or reading finds the end of the stream (``RemoteDisconnected``); either way the request goes
    again on a new connection.
    """
    server = stub([(200, {"actions": [1]}), (200, {"actions": [2]})], hang_up=True)
    sleeps: list[float] = []
    policy = ServicePolicy(server.url, sleep=sleeps.append)
    assert policy.act(np.zeros((1, SPEC.size))).tolist() == [1]
    assert server.hung_up.wait(5), "the stub kept the connection open"
    assert policy._connection.connected  # the answer said keep-alive: the client kept it
    failures: list[BaseException] = []
    exchange = Connection._exchange

    def recorded(self: Connection, *args: object) -> tuple[int, bytes]:
        try:
            return exchange(self, *args)
        except BaseException as exc:
            failures.append(exc)
            raise

    monkeypatch.setattr(Connection, "_exchange", recorded)
    assert policy.act(np.zeros((1, SPEC.size))).tolist() == [2]
    assert sleeps == []
    assert len(failures) == 1
    assert isinstance(failures[0], (http.client.RemoteDisconnected, BrokenPipeError))
    assert [r.path for r in server.seen] == ["/v1/model", "/v1/act/batch", "/v1/act/batch"]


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


def test_a_refused_tls_handshake_closes_each_socket(stub, monkeypatch):
    """A certificate the client refuses fails every try; none of the sockets may be left open."""

    class Refusing(ssl.SSLContext):
        def wrap_socket(self, sock: socket.socket, **kwargs: object) -> ssl.SSLSocket:
            raise ssl.SSLCertVerificationError("certificate verify failed: self-signed")

    opened: list[socket.socket] = []
    create = socket.create_connection

    def recorded(*args: object, **kwargs: object) -> socket.socket:
        opened.append(create(*args, **kwargs))
        return opened[-1]

    monkeypatch.setattr(ssl, "create_default_context", lambda: Refusing(ssl.PROTOCOL_TLS_CLIENT))
    monkeypatch.setattr(socket, "create_connection", recorded)
    server = stub([])
    url = server.url.replace("http://", "https://")
    with pytest.raises(ServiceError, match="after 4 tries.*SSLCertVerificationError.*self-signed"):
        ServicePolicy(url, sleep=lambda s: None)
    assert len(opened) == 4 and [s.fileno() for s in opened] == [-1] * 4


def test_https_with_a_trusted_certificate_and_a_refused_one(stub, tmp_path, monkeypatch):
    """A real TLS server: the client verifies its certificate against the system's trust store
    (``SSL_CERT_FILE`` here), keeps the connection alive, and refuses an untrusted one."""
    import trustme

    authority = trustme.CA()
    server = stub([(200, {"actions": [4]}), (200, {"actions": [6]})])
    context = ssl.SSLContext(ssl.PROTOCOL_TLS_SERVER)
    authority.issue_cert("127.0.0.1").configure_cert(context)
    server.server.socket = context.wrap_socket(server.server.socket, server_side=True)
    url = server.url.replace("http://", "https://")
    trusted = tmp_path / "ca.pem"
    authority.cert_pem.write_to_path(str(trusted))
    monkeypatch.setenv("SSL_CERT_FILE", str(trusted))
    with ServicePolicy(url) as policy:
        assert [policy.act(np.zeros((1, SPEC.size)))[0] for _ in range(2)] == [4, 6]
        assert policy._connection.connected
    monkeypatch.setenv("SSL_CERT_FILE", str(tmp_path / "none.pem"))
    with pytest.raises(ServiceError, match="after 1 try.*CERTIFICATE_VERIFY_FAILED"):
        ServicePolicy(url, retries=0)


def test_an_answer_over_the_size_limit_is_a_service_error(stub, monkeypatch):
    monkeypatch.setattr("agent.policy.remote.MAX_ANSWER_BYTES", 4096)
    server = stub([(200, {"actions": [1] * 3000})], hang_up=True)
    sleeps: list[float] = []
    policy = ServicePolicy(server.url, sleep=sleeps.append)
    with pytest.raises(ServiceError, match=f"{server.url} answered more than 0.00390625 MiB"):
        policy.act(np.zeros((1, SPEC.size)))
    assert sleeps == [] and len(server.seen) == 2  # not retried: another try gets the same
    assert not policy._connection.connected


@pytest.mark.parametrize("part", ["head", "body"])
def test_an_answer_trickling_past_the_timeout_is_cut_at_the_deadline(part):
    """Each byte comes well within the timeout, the answer as a whole does not: in its head
    (``http.client`` reads headers line by line) or in its body."""

    class Trickle(BaseHTTPRequestHandler):
        protocol_version = "HTTP/1.1"

        def log_message(self, *args: object) -> None:
            pass

        def do_GET(self) -> None:
            content = json.dumps(MODEL).encode()
            self.send_response(200)
            self.send_header("content-length", str(len(content)))
            self.end_headers()
            self.wfile.write(content)

        def do_POST(self) -> None:
            self.rfile.read(int(self.headers["content-length"]))
            self.send_response(200)
            if part == "head":
                self.flush_headers()
                self.wfile.write(b"x-padding: ")
            else:
                self.send_header("content-length", "1000")
                self.end_headers()
            try:
                for _ in range(1000):
                    self.wfile.write(b" ")
                    self.wfile.flush()
                    time.sleep(0.02)
            except OSError:  # the client gave up
                self.close_connection = True

    server = ThreadingHTTPServer(("127.0.0.1", 0), Trickle)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    try:
        policy = ServicePolicy(f"http://127.0.0.1:{server.server_port}", timeout_s=0.3, retries=0)
        start = time.perf_counter()
        with pytest.raises(ServiceError, match=r"after 1 try \(TimeoutError: .*within 0.3 s\)"):
            policy.act(np.zeros((1, SPEC.size)))
        assert time.perf_counter() - start < 1.0
    finally:
        server.shutdown()
        server.server_close()


@pytest.mark.parametrize(
    ("actions", "problem"),
    [
        (["keep"], 'not a list of integers: \\["keep"\\]'),
        ([1.0], "not a list of integers: \\[1.0\\]"),
        ([True], "not a list of integers: \\[true\\]"),
        (None, "not a list of integers: null"),
        ([7], "answered 1 actions for 1 grids \\(or an action outside 0..6\\)"),
        ([1, 2], "answered 2 actions for 1 grids"),
    ],
)
def test_an_answer_without_valid_actions_is_a_service_error(stub, actions, problem):
    server = stub([(200, {} if actions is None else {"actions": actions})])
    with ServicePolicy(server.url) as policy, pytest.raises(ServiceError, match=problem):
        policy.act(np.zeros((1, SPEC.size)))


#: Roads for three slots in the wire format: a limit, SUMO's model of the others, the sensor's
#: error, a route that forbids a lane change right on slot 2.
_MASK = np.ones((3, 7), dtype=bool)
_MASK[2, ACTION_NAMES.index("lane_right")] = False


def _sumo_like_road():
    from agent.contract.road import RoadContext

    return RoadContext(
        speed_limit_mps=np.array([np.inf, 13.9, 25.0]),
        others_decel_mps2=np.full(3, 4.5),
        position_error=np.array([0.0, 0.05, 0.0]),
        action_mask=_MASK,
        leaders_decel_mps2=np.array([9.0, np.nan, 9.0]),
        others_accel_mps2=np.array([2.6, np.nan, 0.0]),
    )


def _freeway_grids(n: int, steps: int, entry_interval_s: float) -> list[np.ndarray]:
    """What our simulator shows the shipped model under its supervisor, step by step."""
    from agent.policy.registry import SHIPPED_MODELS
    from agent.policy.shield import ShieldedPolicy
    from agent.sim.env import FreewayVectorEnv

    policy = ShieldedPolicy(QPolicy.from_checkpoint(SHIPPED_MODELS["freeway"]))
    env = FreewayVectorEnv(num_envs=n, stream="evaluate", entry_interval_s=entry_interval_s)
    grids, _ = env.reset(seed=4)
    seen = []
    for _ in range(steps):
        seen.append(np.array(grids, dtype=np.float32))
        grids, *_ = env.step(policy.act(grids))
    return seen


def test_the_service_decides_as_the_in_process_supervisor_step_by_step(service):
    """The same observations and roads, one step after another, through ShieldedPolicy and
    through the service (``ServicePolicy`` named rl-shield): the same actions and counts, each
    slot told its own road in the wire format, the lane-change state the client keeps sent
    with each. With the others braking, the in-process tracker (which the service has not)
    reads no ghosts."""
    from agent.policy.registry import SHIPPED_MODELS
    from agent.policy.shield import ShieldedPolicy
    from agent.sim.env import FreewayVectorEnv

    road = _sumo_like_road()
    local = ShieldedPolicy(QPolicy.from_checkpoint(SHIPPED_MODELS["freeway"]))
    env = FreewayVectorEnv(num_envs=3, stream="evaluate", entry_interval_s=1.0)
    grids, _ = env.reset(seed=4)
    everyone = np.ones(3, dtype=bool)
    local.start(everyone, {})
    seen, chosen = [], []
    for _ in range(25):
        actions = local.act(grids, road)
        seen.append(np.array(grids, dtype=np.float32))
        chosen.append(actions.copy())
        grids, *_ = env.step(actions)
    with ServicePolicy(service, name="rl-shield", model="freeway") as remote:
        remote.start(everyone, {})
        served = [remote.act(g, road) for g in seen]
        counts = [remote.finish(slot) for slot in range(3)]
    np.testing.assert_array_equal(np.array(served), np.array(chosen))
    expected = [local.finish(slot) for slot in range(3)]
    assert counts == expected
    assert sum(c["interventions"] for c in expected) and sum(c["emergencies"] for c in expected)


@pytest.fixture(scope="module")
def short_reversal(model_path) -> Iterator[str]:
    """A service whose supervisor does not reverse a lane change for 2 s only (not 5)."""
    proc, url = start_service(model_path, env={"FREEWAY_SHIELD__REVERSAL_S": "2"})
    yield url
    stop(proc)


def test_the_lane_change_state_is_the_clients_and_its_window_the_services(service, short_reversal):
    """The supervisor's state is an explicit input: a lane change 3 s ago, sent with a grid,
    changes the service's decision where it changes the in-process one, and nowhere else. How
    long it counts is the service's setting (``FREEWAY_SHIELD__REVERSAL_S``): one that lets a
    change count for 2 s only ignores it, as an in-process supervisor of the same setting."""
    from dataclasses import replace

    import httpx2 as httpx

    from agent.contract.road import RoadContext
    from agent.contract.wire import to_wire
    from agent.policy.registry import SHIPPED_MODELS
    from agent.policy.shield import ShieldConfig, decide

    base = QPolicy.from_checkpoint(SHIPPED_MODELS["freeway"])
    grids = np.concatenate(_freeway_grids(8, 16, entry_interval_s=2.0))
    n = len(grids)

    def asked(url: str, road: RoadContext) -> np.ndarray:
        query = {"model": "freeway", "shield": "true", **to_wire(road, 0)}
        body = np.ascontiguousarray(grids, dtype="<f4").tobytes()
        headers = {"content-type": "application/octet-stream"}
        r = httpx.post(f"{url}/v1/act/batch", params=query, content=body, headers=headers)
        assert r.status_code == 200, r.text
        return np.array(r.json()["actions"])

    stateless = decide(base, grids, RoadContext.open_road(n)).actions
    changed = 0
    for direction in (1.0, -1.0):
        road = replace(
            RoadContext.open_road(n),
            recent_lane_change=np.full(n, direction),
            lane_change_age_s=np.full(n, 3.0),
        )
        in_process = decide(base, grids, road).actions
        np.testing.assert_array_equal(asked(service, road), in_process)
        changed += int((in_process != stateless).sum())
        short = decide(base, grids, road, ShieldConfig(reversal_s=2)).actions
        np.testing.assert_array_equal(short, stateless)
        np.testing.assert_array_equal(asked(short_reversal, road), short)
    assert changed >= 5, "the state changed no decision: this test would not see it ignored"


@pytest.mark.parametrize(("noise", "episode"), [(0.0, 36), (0.15, 20)])
def test_the_service_plans_the_lane_ahead_over_the_scene_its_client_sends(service, noise, episode):
    """Our simulator's scenes through the service's supervisor (``ServicePolicy`` named
    rl-shield tracks each grid's scene and sends it, ``?scene=``, with its lane-change state),
    step by step: the decisions of :func:`decide` told the same grid, road and tracked scene,
    the one decision the in-process supervisor makes too (which adds its tracker of hidden
    cars, the state the service has not). A validate scenario at 1 veh./s where the plan of
    the lane ahead changes decisions: told no scene, the service would decide otherwise; under
    Table 2's noise, told the scene untracked, too."""
    from agent.contract.road import RoadContext
    from agent.learn.simulators import VALIDATION_SEED
    from agent.policy.registry import SHIPPED_MODELS
    from agent.policy.shield import LaneChangeMemory, decide
    from agent.policy.tracking import SceneTracker
    from agent.sim.env import FreewayVectorEnv

    base = QPolicy.from_checkpoint(SHIPPED_MODELS["freeway"])
    env = FreewayVectorEnv(num_envs=1, entry_interval_s=1.0, noise=noise, stream="validate")
    grids, info = env.reset(seed=VALIDATION_SEED, options={"episode": episode})
    road, memory, tracker = RoadContext.from_info(info, 1), LaneChangeMemory(), SceneTracker(1.0)
    served, planned, blind, untracked = [], [], [], []
    with ServicePolicy(service, name="rl-shield", model="freeway") as remote:
        remote.start(np.ones(1, dtype=bool), {})
        for _ in range(60):
            scene, context = env.scene(), memory.context(road, 1)
            tracked = tracker.narrow(scene, road.position_error, road.others_keep_speed)
            planned.append(int(decide(base, grids, context, scene=tracked).actions[0]))
            untracked.append(int(decide(base, grids, context, scene=scene).actions[0]))
            blind.append(int(decide(base, grids, context).actions[0]))
            served.append(int(remote.act(grids, road, scene)[0]))
            memory.add(np.array(planned[-1:]))
            grids, _, terminated, truncated, info = env.step(np.array(planned[-1:]))
            road = road.updated(info)
            if terminated[0] or truncated[0]:
                break
    assert served == planned and len(served) == 60  # no collision ended it
    assert planned != blind
    assert (planned != untracked) == (noise > 0)
