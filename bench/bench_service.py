"""Our HTTP service against the plainest FastAPI server a user would write, on loopback, and our
two hand-written parts against the well-kept libraries they stand in for.

Servers, each its own uvicorn process with the same options and one BLAS thread (OpenBLAS's
default threads stall beside a busy core; our service limits them itself):

- ``ours``: the service (``service.app``); ``/v1`` JSON bodies are read by the one-pass parser
  (``service/fastjson.py``);
- ``ours-orjson``: the same service with that parser switched off, so that every body takes the
  general path (``orjson.loads`` + ``np.array``, ``service/grids.py``);
- ``plain``: pydantic lists in, a numpy MLP of the served net's shape, a dict out.

Clients, keep-alive, the same on every server: ``remote`` (``agent.policy.remote.Connection``,
``http.client`` with one deadline per exchange and a size limit: what ``freeway scenario
--service`` uses), plain ``http.client`` and ``urllib3`` (the cost of the deadline, and the other
well-kept library), ``httpx`` and a bare socket that trusts the answer's content-length (the
least a client can add).

Single-grid requests alternate between the servers in blocks, so that a noisy machine slows all
alike; each rate is the best of ``--rounds`` rounds of ``--seconds``, the servers alternating;
bodies are encoded once, before timing. Besides: ``?model=sumo`` and v2's infer (the product's
client), ``ServicePolicy.act`` (what ``--service`` waits for per decision), the two JSON parsers
alone and the forward pass alone (the ceiling of any batch figure), in this process. Prints the
figures as markdown and, beside them, issue 22's targets for ``/v1`` (one grid p50 <= 1 ms and no
slower than plain; a batch of 256 in JSON >= 20,000 grids/s); asserts nothing.
Usage: ``python bench/bench_service.py [--requests N] [--seconds S] [--rounds R]``.
"""

import argparse
import http.client
import os
import socket
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Protocol
from urllib.parse import urlsplit

import httpx2 as httpx  # the maintained httpx (starlette moved to it)
import numpy as np
import orjson
import urllib3

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # run as a script from anywhere

from agent.contract import ACTION_NAMES, GridSpec  # noqa: E402
from agent.policy.remote import Connection, ServicePolicy  # noqa: E402

SPEC = GridSpec()
JSON = {"content-type": "application/json"}
OCTETS = {"content-type": "application/octet-stream"}
SERVERS = ("ours", "ours-orjson", "plain")
#: Issue 22's targets for /v1.
P50_TARGET_MS, JSON_TARGET_PER_S = 1.0, 20_000


# -- the servers -----------------------------------------------------------------------------
def plain_app(encoding: str, seed: int = 0):
    """What a user writes first: pydantic lists in and out, a numpy MLP of the served net's
    shape (the grid encoded as the model encodes it, then 256-128-7)."""
    from fastapi import FastAPI
    from pydantic import BaseModel

    from agent.policy.encoding import encode, n_features

    rng = np.random.default_rng(seed)
    sizes = (n_features(SPEC.size, encoding), 256, 128, len(ACTION_NAMES))
    pairs = list(zip(sizes, sizes[1:], strict=False))
    weights = [rng.standard_normal(pair).astype(np.float32) * 0.05 for pair in pairs]
    biases = [np.zeros(b, np.float32) for _, b in pairs]

    def mlp(grids: np.ndarray) -> np.ndarray:
        x = encode(grids, encoding)
        for i, (w, b) in enumerate(zip(weights, biases, strict=True)):
            x = x @ w + b
            if i < len(weights) - 1:
                x = np.maximum(x, 0)
        return x

    class Grid(BaseModel):
        grid: list[list[float]]

    class Grids(BaseModel):
        grids: list[list[list[float]]]

    app = FastAPI()

    @app.post("/v1/act")
    async def act(req: Grid) -> dict:
        q = mlp(np.asarray(req.grid, dtype=np.float32).reshape(1, -1))[0]
        action = int(q.argmax())
        return {"action": action, "name": ACTION_NAMES[action], "q_values": q.tolist()}

    @app.post("/v1/act/batch")
    async def act_batch(req: Grids) -> dict:
        x = np.asarray(req.grids, dtype=np.float32).reshape(len(req.grids), -1)
        actions = mlp(x).argmax(axis=1).tolist()
        return {"actions": actions, "names": [ACTION_NAMES[a] for a in actions]}

    return app


def serve(which: str, port: int, model: Path) -> None:
    """Child process: one server, the same uvicorn options for all."""
    import uvicorn

    from agent.policy.policies import QPolicy

    policy = QPolicy.from_checkpoint(model)
    if which == "plain":
        app = plain_app(policy.encoding)
    else:
        if which == "ours-orjson":
            import service.grids

            service.grids.read_grids = lambda *args, **kwargs: None  # "not for the fast path"
        from service.app import create_app
        from service.settings import Settings

        app = create_app(Settings(model_path=model, port=port), policy)
    uvicorn.run(app, host="127.0.0.1", port=port, access_log=False, log_level="warning")


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start(which: str, model: Path) -> tuple[subprocess.Popen, str]:
    port = free_port()
    cmd = [sys.executable, __file__, "--serve", which, "--port", str(port), "--model", str(model)]
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"}
    proc = subprocess.Popen(cmd, cwd=ROOT, env=env)
    url = f"http://127.0.0.1:{port}"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        try:
            httpx.get(url + "/openapi.json", timeout=1)
            return proc, url
        except httpx.TransportError:
            if proc.poll() is not None:
                raise SystemExit(f"{which} server exited with {proc.returncode}") from None
            time.sleep(0.2)
    proc.terminate()
    raise SystemExit(f"{which} server did not start")


def model_path(tmp: Path) -> Path:
    """The shipped model if it loads, else random weights of the same shape (same speed)."""
    from agent.policy.policies import QPolicy
    from agent.policy.registry import SHIPPED_MODELS
    from agent.policy.weights import CheckpointError

    shipped = SHIPPED_MODELS["freeway"]
    try:
        QPolicy.from_checkpoint(shipped)
        return shipped
    except CheckpointError as exc:
        print(f"using random weights: {str(exc)[:120]}")
    import torch

    from agent.policy.checkpoint import save_checkpoint
    from agent.policy.model import QNetwork

    torch.manual_seed(0)
    save_checkpoint(tmp / "model.pt", QNetwork(), {"command": "bench_service (random weights)"})
    return tmp / "model.pt"


# -- the clients -----------------------------------------------------------------------------
class Client(Protocol):
    """A keep-alive client: POST a body, get the answer's body (an error unless 200)."""

    def post(self, path: str, body: bytes, headers: dict[str, str]) -> bytes: ...

    def close(self) -> None: ...


def _ok(status: int, body: bytes) -> bytes:
    if status != 200:
        raise RuntimeError(f"HTTP {status}: {body[:200]!r}")
    return body


class ProductClient:
    """``agent.policy.remote.Connection``: ``http.client`` read through a deadline."""

    def __init__(self, url: str):
        self.conn = Connection(url, timeout_s=30)

    def post(self, path: str, body: bytes, headers: dict[str, str]) -> bytes:
        return _ok(*self.conn.request("POST", path, body, headers))

    def close(self) -> None:
        self.conn.close()


class StdlibClient:
    """``http.client.HTTPConnection`` (TCP_NODELAY; head and body in two sends), reopened once
    when the server has closed it while idle (uvicorn: after 5 s)."""

    def __init__(self, url: str):
        parts = urlsplit(url)
        self.conn = http.client.HTTPConnection(parts.hostname, parts.port, timeout=30)

    def post(self, path: str, body: bytes, headers: dict[str, str]) -> bytes:
        for attempt in (0, 1):
            try:
                self.conn.request("POST", path, body, headers)
                response = self.conn.getresponse()
                return _ok(response.status, response.read())
            except (http.client.RemoteDisconnected, ConnectionError):
                self.conn.close()
                if attempt:
                    raise
        raise AssertionError("unreachable")

    def close(self) -> None:
        self.conn.close()


class Urllib3Client:
    """``urllib3.HTTPConnectionPool`` of one connection (it reopens a stale one itself)."""

    def __init__(self, url: str):
        parts = urlsplit(url)
        self.pool = urllib3.HTTPConnectionPool(parts.hostname, parts.port, maxsize=1, timeout=30)

    def post(self, path: str, body: bytes, headers: dict[str, str]) -> bytes:
        response = self.pool.request("POST", path, body=body, headers=headers)
        return _ok(response.status, response.data)

    def close(self) -> None:
        self.pool.close()


class HttpxClient:
    def __init__(self, url: str):
        self.url, self.client = url, httpx.Client(timeout=30)

    def post(self, path: str, body: bytes, headers: dict[str, str]) -> bytes:
        response = self.client.post(self.url + path, content=body, headers=headers)
        return _ok(response.status_code, response.content)

    def close(self) -> None:
        self.client.close()


class RawClient:
    """HTTP/1.1 keep-alive over a bare socket: the least a client can add to a round trip."""

    def __init__(self, url: str):
        parts = urlsplit(url)
        self.address = (parts.hostname, parts.port)
        self.host = f"{parts.hostname}:{parts.port}"
        self.connect()

    def connect(self) -> None:
        self.sock = socket.create_connection(self.address)
        self.sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self.buffer = b""

    def recv(self) -> bytes:
        data = self.sock.recv(65536)
        if not data:
            raise ConnectionError("the server closed the connection")
        return data

    def post(self, path: str, body: bytes, headers: dict[str, str]) -> bytes:
        head = "".join(f"{k}: {v}\r\n" for k, v in headers.items())
        request = (
            f"POST {path} HTTP/1.1\r\nHost: {self.host}\r\n{head}"
            f"Content-Length: {len(body)}\r\n\r\n"
        ).encode() + body
        try:
            self.sock.sendall(request)
            self.buffer += self.recv()
        except ConnectionError:  # uvicorn closes a keep-alive connection idle for 5 s
            self.sock.close()
            self.connect()
            self.sock.sendall(request)
        while b"\r\n\r\n" not in self.buffer:
            self.buffer += self.recv()
        head_bytes, _, rest = self.buffer.partition(b"\r\n\r\n")
        status = int(head_bytes.split(b" ", 2)[1])
        length = int(head_bytes.lower().split(b"content-length:")[1].split(b"\r\n")[0])
        while len(rest) < length:
            rest += self.recv()
        self.buffer = rest[length:]
        return _ok(status, rest[:length])

    def close(self) -> None:
        self.sock.close()


CLIENTS: dict[str, Callable[[str], Client]] = {
    "remote": ProductClient,
    "http.client": StdlibClient,
    "urllib3": Urllib3Client,
    "httpx": HttpxClient,
    "raw socket": RawClient,
}


# -- timing ----------------------------------------------------------------------------------
Call = Callable[[], object]


def percentiles(calls: dict[str, Call], n: int) -> dict[str, tuple[float, float]]:
    """(p50, p99) ms per key, alternating blocks of calls between the keys after a warm-up."""
    times: dict[str, list[float]] = {key: [] for key in calls}
    block = max(n // 8, 1)
    for call in calls.values():
        for _ in range(100):
            call()
    for _ in range(0, n, block):
        for key, call in calls.items():
            for _ in range(block):
                t = time.perf_counter()
                call()
                times[key].append(time.perf_counter() - t)
    return {k: tuple(np.percentile(np.array(ts) * 1e3, [50, 99])) for k, ts in times.items()}


def throughput(call: Call, grids_per_call: int, seconds: float) -> float:
    """Grids per second for back-to-back requests over about ``seconds``."""
    call()
    done, start_s = 0, time.perf_counter()
    while done < 3 or time.perf_counter() - start_s < seconds:
        call()
        done += 1
    return done * grids_per_call / (time.perf_counter() - start_s)


def best_rates(calls: dict[str, Call], per_call: int, seconds: float, rounds: int) -> dict:
    """The best of ``rounds`` rates per key, the keys alternating within each round."""
    best = dict.fromkeys(calls, 0.0)
    for _ in range(rounds):
        for key, call in calls.items():
            best[key] = max(best[key], throughput(call, per_call, seconds))
    return best


def poster(client: Client, path: str, body: bytes, headers: dict[str, str]) -> Call:
    return lambda: client.post(path, body, headers)


# -- bodies ----------------------------------------------------------------------------------
def grids(n: int, seed: int = 1) -> np.ndarray:
    """Mostly free tiles, cars 5 tiles long at unrounded speeds, sometimes no lane on one side."""
    rng = np.random.default_rng(seed)
    out = np.zeros((n, *SPEC.shape), np.float32)
    for g in out:
        for row in g:
            for start_tile in rng.choice(SPEC.tiles - 5, size=6, replace=False):
                row[start_tile : start_tile + 5] = rng.uniform(12.0, 25.0)
        if rng.random() < 0.3:  # the ego drives on the leftmost or rightmost lane
            g[rng.choice([0, SPEC.rows - 1])] = SPEC.off_road_value
    return out


def v2_binary(batch: np.ndarray) -> tuple[bytes, dict[str, str]]:
    """A v2 infer request with the binary tensor extension, outputs asked binary too."""
    raw = batch.reshape(len(batch), -1).astype("<f4").tobytes()
    header = orjson.dumps(
        {
            "inputs": [
                {
                    "name": "grid",
                    "shape": [len(batch), SPEC.size],
                    "datatype": "FP32",
                    "parameters": {"binary_data_size": len(raw)},
                }
            ],
            "parameters": {"binary_data_output": True},
        }
    )
    return header + raw, {**OCTETS, "Inference-Header-Content-Length": str(len(header))}


def v2_json(batch: np.ndarray) -> bytes:
    flat = batch.reshape(-1).astype(np.float64).tolist()
    tensor = {"name": "grid", "shape": [len(batch), SPEC.size], "datatype": "FP32", "data": flat}
    return orjson.dumps({"inputs": [tensor]})


# -- in this process -------------------------------------------------------------------------
def parse_ms(body: bytes, n: int, calls: int = 50) -> dict[str, float]:
    """Median ms to turn a JSON batch body into checked float32 grids: the one-pass parser
    (``grids_from_body``) and the general path it stands in for (orjson + numpy)."""
    from service.fastjson import warm_up
    from service.grids import field, grids_from_body, grids_from_json, only_numbers, parse_json

    warm_up()
    ways = {
        "one-pass (service/fastjson.py)": lambda: grids_from_body(body, n),
        "orjson + numpy (the general path)": lambda: grids_from_json(
            field(parse_json(body), "grids"), n, numbers=only_numbers(body)
        ),
    }
    out = {}
    for name, way in ways.items():
        way()
        times = []
        for _ in range(calls):
            t = time.perf_counter()
            way()
            times.append(time.perf_counter() - t)
        out[name] = float(np.median(times) * 1e3)
    return out


def forward_rate(model: Path, batch: np.ndarray, seconds: float) -> float:
    """Grids per second of the policy alone, in this process, one BLAS thread."""
    from threadpoolctl import threadpool_limits

    from agent.policy.policies import QPolicy

    policy, flat = QPolicy.from_checkpoint(model), batch.reshape(len(batch), -1)
    with threadpool_limits(limits=1, user_api="blas"):
        return throughput(lambda: policy.act(flat), len(batch), seconds)


# -- the run ---------------------------------------------------------------------------------
def measure(args: argparse.Namespace, urls: dict[str, str], batch: np.ndarray) -> dict:
    """Every figure over HTTP; clients are opened per server and closed at the end."""
    single = orjson.dumps({"grid": batch[0].astype(np.float64).tolist()})
    batch_json = orjson.dumps({"grids": batch.astype(np.float64).tolist()})
    one_octets, batch_octets = (
        g.astype("<f4").tobytes() for g in (batch[:1].reshape(1, -1), batch)
    )
    clients = {(c, s): make(urls[s]) for c, make in CLIENTS.items() for s in SERVERS}
    fig: dict = {"bodies": (len(single), len(batch_json), len(batch_octets))}
    try:
        for c in CLIENTS:
            calls = {s: poster(clients[c, s], "/v1/act", single, JSON) for s in SERVERS}
            for s, p in percentiles(calls, args.requests).items():
                fig["one", c, s] = p
        octets = {c: clients[c, "ours"] for c in CLIENTS}
        calls = {c: poster(o, "/v1/act/batch", one_octets, OCTETS) for c, o in octets.items()}
        for c, p in percentiles(calls, args.requests).items():
            fig["one-octets", c] = p
        for c in CLIENTS:
            calls = {s: poster(clients[c, s], "/v1/act/batch", batch_json, JSON) for s in SERVERS}
            for s, rate in best_rates(calls, len(batch), args.seconds, args.rounds).items():
                fig["json", c, s] = rate
        calls = {c: poster(o, "/v1/act/batch", batch_octets, OCTETS) for c, o in octets.items()}
        for c, rate in best_rates(calls, len(batch), args.seconds, args.rounds).items():
            fig["octets", c] = rate
        ours = clients["remote", "ours"]
        v2_one, v2_one_headers = v2_binary(batch[:1])
        v2_many, v2_many_headers = v2_binary(batch)
        fig["sumo"] = percentiles(
            {"x": poster(ours, "/v1/act?model=sumo", single, JSON)}, args.requests
        )["x"]
        fig["v2 one"] = percentiles(
            {"x": poster(ours, "/v2/models/freeway/infer", v2_one, v2_one_headers)}, args.requests
        )["x"]
        v2_calls = {
            "binary": poster(ours, "/v2/models/freeway/infer", v2_many, v2_many_headers),
            "json": poster(ours, "/v2/models/freeway/infer", v2_json(batch), JSON),
        }
        for k, rate in best_rates(v2_calls, len(batch), args.seconds, args.rounds).items():
            fig["v2", k] = rate
        with ServicePolicy(urls["ours"]) as policy:
            one = batch[:1].reshape(1, -1)
            fig["policy"] = percentiles({"x": lambda: policy.act(one)}, args.requests)["x"]
    finally:
        for client in clients.values():
            client.close()
    fig["parse"] = parse_ms(batch_json, len(batch))
    return fig


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--requests", type=int, default=2000, help="single-grid requests each")
    parser.add_argument("--batch", type=int, default=256, help="grids per batch request")
    parser.add_argument("--seconds", type=float, default=3.0, help="time per throughput round")
    parser.add_argument("--rounds", type=int, default=2, help="throughput rounds (the best)")
    parser.add_argument("--serve", choices=SERVERS, help=argparse.SUPPRESS)
    parser.add_argument("--port", type=int, help=argparse.SUPPRESS)
    parser.add_argument("--model", type=Path, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.serve:
        serve(args.serve, args.port, args.model)
        return

    batch = grids(args.batch)
    with tempfile.TemporaryDirectory() as tmp:
        model = model_path(Path(tmp))
        servers = {name: start(name, model) for name in SERVERS}
        try:
            fig = measure(args, {name: url for name, (_, url) in servers.items()}, batch)
        finally:
            for proc, _ in servers.values():
                proc.terminate()
                proc.wait(10)
        fig["forward"] = forward_rate(model, batch, args.seconds)
    report(args, model, fig)


def _table(head: list[str], rows: list[list[str]]) -> None:
    print("| " + " | ".join(head) + " |")
    print("| " + " | ".join(["---"] + ["---:"] * (len(head) - 1)) + " |")
    for row in rows:
        print("| " + " | ".join(row) + " |")
    print()


def report(args: argparse.Namespace, model: Path, fig: dict) -> None:
    one, many, octets = fig["bodies"]
    n = args.batch
    print(
        f"\nmodel {model}; {args.requests} single-grid requests per client and server, body "
        f"{one} B; batch of {n}: JSON {many / 1e3:.0f} kB, float32 {octets / 1e3:.0f} kB; "
        f"rates the best of {args.rounds} x {args.seconds:g} s\n"
    )
    ms = "{0[0]:.3f} / {0[1]:.3f}".format
    print("`/v1/act`, one grid (JSON), p50 / p99 ms:\n")
    _table(["client", *SERVERS], [[c, *(ms(fig["one", c, s]) for s in SERVERS)] for c in CLIENTS])
    print(f"`/v1/act/batch`, {n} grids in JSON, grids/s:\n")
    rows = [[c, *(f"{fig['json', c, s]:,.0f}" for s in SERVERS)] for c in CLIENTS]
    _table(["client", *SERVERS], rows)
    print("`/v1/act/batch` in float32 (`ours`): one grid p50 / p99 ms, and grids/s for a batch:\n")
    rows = [[c, ms(fig["one-octets", c]), f"{fig['octets', c]:,.0f}"] for c in CLIENTS]
    _table(["client", "one grid", f"{n} grids"], rows)
    print("`ours`, the product's client (`remote`):\n")
    parse = fig["parse"]
    v2 = "`/v2/models/freeway/infer`"
    rows = [
        ["`/v1/act?model=sumo`, one grid (`speed-relative` net), p50 / p99 ms", ms(fig["sumo"])],
        [f"{v2}, one grid, binary in and out, p50 / p99 ms", ms(fig["v2 one"])],
        [f"{v2}, {n} grids, binary in and out, grids/s", f"{fig['v2', 'binary']:,.0f}"],
        [f"{v2}, {n} grids, JSON `data`, grids/s", f"{fig['v2', 'json']:,.0f}"],
        ["`ServicePolicy.act`, one grid (`--service`), p50 / p99 ms", ms(fig["policy"])],
        *[[f"{name}, {n} grids, ms (in this process)", f"{t:.2f}"] for name, t in parse.items()],
        [f"forward pass alone, {n} grids, grids/s (in this process)", f"{fig['forward']:,.0f}"],
    ]
    _table(["figure", "value"], rows)
    print(
        f"Targets (issue 22, /v1): one grid p50 <= {P50_TARGET_MS:g} ms and no slower than "
        f"plain with the same client; {n} grids in JSON >= {JSON_TARGET_PER_S:,} grids/s.\n"
    )
    rows = []
    for c in CLIENTS:
        for s in ("ours", "ours-orjson"):
            p50, plain = fig["one", c, s][0], fig["one", c, "plain"][0]
            rate = fig["json", c, s]
            rows.append(
                [
                    f"{s}, {c}",
                    "yes" if p50 <= P50_TARGET_MS else "no",
                    "yes" if p50 <= plain else "no",
                    "yes" if rate >= JSON_TARGET_PER_S else "no",
                ]
            )
    _table(["server, client", "p50 <= 1 ms", "p50 <= plain's", "JSON >= 20,000/s"], rows)


if __name__ == "__main__":
    main()
