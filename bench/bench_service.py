"""Our HTTP service against the plainest FastAPI server a user would write, on loopback.

Both servers run as their own uvicorn process with the same uvicorn options and one BLAS thread
(OpenBLAS's default threads stall beside a busy core; our service limits them itself). Each
figure is timed with three keep-alive clients, the same for both servers: the product's own
(``remote.Connection``: a socket and httptools, what ``freeway scenario --service`` uses),
httpx (which alone costs more than either server), and a bare socket that trusts the answer's
content-length (the least a client can add). Single-grid requests alternate between the servers
in blocks, so a noisy machine slows both alike; bodies are encoded once, before timing. Last,
what ``--service`` sees per decision (``ServicePolicy.act`` on one grid) and the forward pass
alone (the ceiling of any batch figure). Prints a table, asserts nothing.
Usage: ``python bench/bench_service.py [--requests N] [--seconds S]``.
"""

import argparse
import os
import socket
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from urllib.parse import urlsplit

import httpx2 as httpx  # the maintained httpx (starlette moved to it)
import numpy as np
import orjson

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # run as a script from anywhere

from agent.contract import ACTION_NAMES, GridSpec  # noqa: E402
from agent.policy.remote import Connection, ServicePolicy  # noqa: E402

SPEC = GridSpec()
JSON = {"content-type": "application/json"}
OCTETS = {"content-type": "application/octet-stream"}


def plain_app(encoding: str, seed: int = 0):
    """What a user writes first: pydantic lists in and out, a numpy MLP of the served net's
    shape (the grid encoded as the model encodes it, then 256-128-7)."""
    from fastapi import FastAPI
    from pydantic import BaseModel

    from agent.policy.model import encode, n_features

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
    """Child process: one server, same uvicorn options for both."""
    import uvicorn

    if which == "ours":
        from agent.policy.policies import QPolicy
        from service.app import create_app
        from service.settings import Settings

        app = create_app(Settings(model_path=model, port=port), QPolicy.from_checkpoint(model))
    else:
        from agent.policy.checkpoint import load_checkpoint

        app = plain_app(load_checkpoint(model)[0].encoding)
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


def grids(n: int, seed: int = 1) -> np.ndarray:
    """Mostly free tiles, cars 5 tiles long at unrounded speeds, sometimes no lane on one side."""
    rng = np.random.default_rng(seed)
    out = np.zeros((n, *SPEC.shape), np.float32)
    for g in out:
        for row in g:
            for start in rng.choice(SPEC.tiles - 5, size=6, replace=False):
                row[start : start + 5] = rng.uniform(12.0, 25.0)
        if rng.random() < 0.3:  # the ego drives on the leftmost or rightmost lane
            g[rng.choice([0, SPEC.rows - 1])] = SPEC.off_road_value
    return out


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

    def request(self, path: str, body: bytes, content_type: str) -> bytes:
        head = (
            f"POST {path} HTTP/1.1\r\nHost: {self.host}\r\nContent-Type: {content_type}\r\n"
            f"Content-Length: {len(body)}\r\n\r\n"
        )
        return head.encode() + body

    def roundtrip(self, request: bytes) -> bytes:
        try:
            self.sock.sendall(request)
            self.buffer += self.recv()
        except ConnectionError:  # uvicorn closes a keep-alive connection idle for 5 s
            self.sock.close()
            self.connect()
            self.sock.sendall(request)
        while b"\r\n\r\n" not in self.buffer:
            self.buffer += self.recv()
        head, _, rest = self.buffer.partition(b"\r\n\r\n")
        if not head.startswith(b"HTTP/1.1 200"):
            raise RuntimeError(head.split(b"\r\n", 1)[0].decode())
        length = int(head.lower().split(b"content-length:")[1].split(b"\r\n")[0])
        while len(rest) < length:
            rest += self.recv()
        self.buffer = rest[length:]
        return rest[:length]

    def close(self) -> None:
        self.sock.close()


def percentiles(calls: dict[str, Callable[[], object]], n: int) -> dict[str, np.ndarray]:
    """p50/p99 (ms) per server, alternating blocks of calls between them after a warm-up."""
    times: dict[str, list[float]] = {name: [] for name in calls}
    block = max(n // 8, 1)
    for call in calls.values():
        for _ in range(100):
            call()
    for _ in range(0, n, block):
        for name, call in calls.items():
            for _ in range(block):
                t = time.perf_counter()
                call()
                times[name].append(time.perf_counter() - t)
    return {name: np.percentile(np.array(ts) * 1e3, [50, 99]) for name, ts in times.items()}


def throughput(call: Callable[[], object], grids_per_call: int, seconds: float) -> float:
    """Grids per second for back-to-back batch requests over about ``seconds``."""
    call()
    done, start = 0, time.perf_counter()
    while done < 3 or time.perf_counter() - start < seconds:
        call()
        done += 1
    return done * grids_per_call / (time.perf_counter() - start)


def httpx_call(client: httpx.Client, url: str, body: bytes, headers: dict) -> Callable[[], object]:
    return lambda: client.post(url, content=body, headers=headers).raise_for_status()


def product_call(conn: Connection, path: str, body: bytes, headers: dict) -> Callable[[], object]:
    def call() -> None:
        status, _ = conn.request("POST", path, body, headers)
        if status != 200:
            raise RuntimeError(f"HTTP {status}")

    return call


CLIENTS = ("agent.policy.remote", "httpx", "raw socket")


def calls_for(
    urls: dict[str, str], clients: dict, path: str, body: bytes, headers: dict
) -> dict[str, dict[str, Callable[[], object]]]:
    """client -> server -> a call posting ``body`` to ``path``."""
    out: dict[str, dict[str, Callable[[], object]]] = {c: {} for c in CLIENTS}
    for n, url in urls.items():
        conn, client, raw = (
            clients["agent.policy.remote"][n],
            clients["httpx"],
            clients["raw socket"][n],
        )
        out["agent.policy.remote"][n] = product_call(conn, path, body, headers)
        out["httpx"][n] = httpx_call(client, url + path, body, headers)
        request = raw.request(path, body, headers["content-type"])
        out["raw socket"][n] = lambda raw=raw, request=request: raw.roundtrip(request)
    return out


def model_path(tmp: Path) -> Path:
    """The shipped model if it loads, else random weights of the same shape (same speed)."""
    import torch

    from agent.policy.checkpoint import CheckpointError, load_checkpoint, save_checkpoint
    from agent.policy.model import QNetwork

    shipped = ROOT / "models/freeway/tuned/model.pt"
    try:
        load_checkpoint(shipped)
        return shipped
    except CheckpointError as exc:
        print(f"using random weights: {str(exc)[:120]}")

    torch.manual_seed(0)
    save_checkpoint(tmp / "model.pt", QNetwork(), {"command": "bench_service (random weights)"})
    return tmp / "model.pt"


def forward_rate(model: Path, batch: np.ndarray, seconds: float) -> float:
    """Grids per second of the policy alone, in this process, one BLAS thread."""
    from threadpoolctl import threadpool_limits

    from agent.policy.policies import QPolicy

    policy, flat = QPolicy.from_checkpoint(model), batch.reshape(len(batch), -1)
    with threadpool_limits(limits=1, user_api="blas"):
        return throughput(lambda: policy.act(flat), len(batch), seconds)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--requests", type=int, default=2000, help="single-grid requests per server"
    )
    parser.add_argument("--batch", type=int, default=256, help="grids per batch request")
    parser.add_argument("--seconds", type=float, default=3.0, help="time per throughput figure")
    parser.add_argument("--serve", choices=["ours", "plain"], help=argparse.SUPPRESS)
    parser.add_argument("--port", type=int, help=argparse.SUPPRESS)
    parser.add_argument("--model", type=Path, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.serve:
        serve(args.serve, args.port, args.model)
        return

    batch = grids(args.batch)
    single = orjson.dumps({"grid": batch[0].astype(np.float64).tolist()})
    batch_json = orjson.dumps({"grids": batch.astype(np.float64).tolist()})
    batch_octets = batch.astype("<f4").tobytes()
    latency, rate = {}, {}
    with tempfile.TemporaryDirectory() as tmp:
        model = model_path(Path(tmp))
        servers = {name: start(name, model) for name in ("ours", "plain")}
        urls = {name: url for name, (_, url) in servers.items()}
        clients = {
            "agent.policy.remote": {n: Connection(u, timeout_s=30) for n, u in urls.items()},
            "httpx": httpx.Client(timeout=30),
            "raw socket": {n: RawClient(u) for n, u in urls.items()},
        }
        try:
            for client, calls in calls_for(urls, clients, "/v1/act", single, JSON).items():
                latency[client] = percentiles(calls, args.requests)
            for client, calls in calls_for(
                urls, clients, "/v1/act/batch", batch_json, JSON
            ).items():
                for n, call in calls.items():
                    rate["JSON", client, n] = throughput(call, args.batch, args.seconds)
            octets = calls_for(
                {"ours": urls["ours"]}, clients, "/v1/act/batch", batch_octets, OCTETS
            )
            for client, calls in octets.items():
                rate["octets", client, "ours"] = throughput(calls["ours"], args.batch, args.seconds)
            with ServicePolicy(urls["ours"]) as policy:
                one = batch[:1].reshape(1, -1)
                bridge = percentiles({"ours": lambda: policy.act(one)}, args.requests)["ours"]
        finally:
            clients["httpx"].close()
            for c in (*clients["agent.policy.remote"].values(), *clients["raw socket"].values()):
                c.close()
            for proc, _ in servers.values():
                proc.terminate()
                proc.wait(10)
        forward = forward_rate(model, batch, args.seconds)
    report(args, model, (single, batch_json, batch_octets), latency, rate, bridge, forward)


def report(args, model, bodies, latency, rate, bridge, forward) -> None:
    single, batch_json, batch_octets = bodies
    print(
        f"\nmodel {model.name}; {args.requests} single-grid requests per server and client, "
        f"body {len(single)} B; batch of {args.batch}: JSON {len(batch_json) / 1e3:.0f} kB, "
        f"octet-stream {len(batch_octets) / 1e3:.0f} kB; clients: remote = the product's "
        "(socket + httptools), httpx, raw socket"
    )
    rows = [("", "ours", "plain", "target")]
    for client in CLIENTS:
        lat = latency[client]
        for i, p in enumerate(("p50", "p99")):
            target = "<= 1" if (i, client) == (0, "agent.policy.remote") else ""
            ms = [f"{lat[n][i]:.3f}" for n in ("ours", "plain")]
            rows.append((f"one grid {p} ms, {client}", *ms, target))
    for client in CLIENTS:
        target = ">= 20,000" if client == "agent.policy.remote" else ""
        per_s = [f"{rate['JSON', client, n]:,.0f}" for n in ("ours", "plain")]
        rows.append((f"batch {args.batch} JSON/s, {client}", *per_s, target))
    for client in CLIENTS:
        target = "~200,000" if client == "agent.policy.remote" else ""
        per_s = f"{rate['octets', client, 'ours']:,.0f}"
        rows.append((f"batch {args.batch} float32/s, {client}", per_s, "n/a", target))
    rows.append(("ServicePolicy.act 1 grid p50 ms", f"{bridge[0]:.3f}", "n/a", ""))
    rows.append(("ServicePolicy.act 1 grid p99 ms", f"{bridge[1]:.3f}", "n/a", ""))
    rows.append((f"forward pass alone, batch {args.batch}/s", f"{forward:,.0f}", "", ""))
    for i, row in enumerate(rows):
        print(f"| {row[0]:38} | {row[1]:>10} | {row[2]:>10} | {row[3]:>10} |")
        if i == 0:
            print(f"|{'-' * 40}|{'-' * 12}|{'-' * 12}|{'-' * 12}|")


if __name__ == "__main__":
    main()
