"""What a request may not carry, and clients that misbehave (``service.deps``).

A body encoding /v1 does not read, query parameters a route does not take (or one given twice),
keys the body should not have: each a 4xx naming it. Over a real socket: a client that hangs up
mid-body, one that trickles.

A hang-up is the client's doing: logged at info, counted under 499 in /metrics, never a 5xx.
A body that has not all arrived ``body_timeout_s`` after its headers is answered 408 and its
connection closed, on /v1 and /v2 alike.
"""

import gzip
import logging
import re
import select
import socket
import time
from collections.abc import Iterator
from pathlib import Path

import httpx2 as httpx
import orjson
import pytest
from fastapi import FastAPI
from fastapi.testclient import TestClient

from service.app import create_app
from service.settings import Settings
from tests.service.conftest import serving

TIMEOUT_S = 1.0
GRID = [0.0] * 525
ONE = {"inputs": [{"name": "grid", "shape": [1, 525], "datatype": "FP32", "data": GRID}]}
V2 = "/v2/models/freeway/infer"


@pytest.fixture(scope="module")
def served_app(model_path: Path) -> FastAPI:
    return create_app(Settings(model_path=model_path, port=0, body_timeout_s=TIMEOUT_S))


@pytest.fixture(scope="module")
def address(served_app: FastAPI) -> Iterator[tuple[str, int]]:
    with serving(served_app) as where:
        host, port = where.split(":")
        yield host, int(port)


def _headers(path: str, length: int) -> bytes:
    return (
        f"POST {path} HTTP/1.1\r\nHost: test\r\nContent-Type: application/json\r\n"
        f"Content-Length: {length}\r\n\r\n"
    ).encode()


def _read_to_eof(sock: socket.socket, deadline: float) -> bytes:
    """Everything the server sends until it closes the connection (which the test requires)."""
    data = b""
    while True:
        left = deadline - time.monotonic()
        assert left > 0, f"the server kept the connection open; it sent {data[:200]!r}"
        sock.settimeout(left)
        try:
            chunk = sock.recv(65536)
        except ConnectionResetError:
            return data
        if not chunk:
            return data
        data += chunk


def _count(metrics: str, route: str, status: str) -> float:
    match = re.search(
        rf'freeway_http_requests_total\{{route="{re.escape(route)}",status="{status}"\}} (\S+)',
        metrics,
    )
    return float(match.group(1)) if match else 0.0


def _fivexx(metrics: str) -> list[str]:
    return re.findall(r'freeway_http_requests_total\{route="[^"]*",status="5\d\d"\} \S+', metrics)


def test_clients_that_hang_up_mid_body_leave_no_error(
    address: tuple[str, int], caplog: pytest.LogCaptureFixture
) -> None:
    base = f"http://{address[0]}:{address[1]}"
    paths = ("/v1/act", "/v1/act/batch", "/v2/models/freeway/infer")
    routes = ("/v1/act", "/v1/act/batch", "/v2/models/{name}/infer")  # as /metrics labels them
    with caplog.at_level(logging.INFO):
        for path in paths:
            with socket.create_connection(address, timeout=5) as sock:
                sock.sendall(_headers(path, 5000) + b'{"grid": [[0, 0, 0')
                time.sleep(0.05)  # the route is reading the body when the client goes
        deadline = time.monotonic() + 10
        while True:  # the server notices each hang-up on its own time
            text = httpx.get(f"{base}/metrics", timeout=5).text
            if all(_count(text, route, "499") == 1 for route in routes):
                break
            assert time.monotonic() < deadline, text
            time.sleep(0.05)
    assert _fivexx(text) == []
    problems = [r for r in caplog.records if r.levelno >= logging.WARNING]
    assert problems == [], [r.getMessage() for r in problems]
    hung_up = [r for r in caplog.records if "hung up" in r.getMessage()]
    assert len(hung_up) == 3 and all(r.levelno == logging.INFO for r in hung_up)
    assert httpx.get(f"{base}/healthz", timeout=5).status_code == 200


@pytest.mark.parametrize(
    ("path", "key"), [("/v1/act", "detail"), ("/v2/models/freeway/infer", "error")]
)
def test_a_body_that_stops_arriving_is_cut_off(
    address: tuple[str, int], path: str, key: str
) -> None:
    with socket.create_connection(address, timeout=5) as sock:
        start = time.monotonic()
        sock.sendall(_headers(path, 5000) + b'{"grid": [[0, 0')
        answer = _read_to_eof(sock, start + TIMEOUT_S + 5)
        waited = time.monotonic() - start
    head, _, body = answer.partition(b"\r\n\r\n")
    assert head.startswith(b"HTTP/1.1 408 "), answer[:300]
    assert b"connection: close" in head.lower()
    message = orjson.loads(body)[key]
    assert f"did not arrive within {TIMEOUT_S:g} s" in message and "15 bytes came" in message
    assert TIMEOUT_S - 0.1 < waited < TIMEOUT_S + 3


def test_a_trickling_client_is_cut_off_though_it_keeps_sending(address: tuple[str, int]) -> None:
    """A byte every 50 ms never lets the connection idle, yet the whole body is late."""
    with socket.create_connection(address, timeout=5) as sock:
        start = time.monotonic()
        sock.sendall(_headers("/v1/act/batch", 20_000))
        sent = 0
        while not select.select([sock], [], [], 0.05)[0]:  # until the server answers
            assert time.monotonic() - start < TIMEOUT_S + 5, "never cut off"
            sock.sendall(b" ")
            sent += 1
        answer = _read_to_eof(sock, start + TIMEOUT_S + 5)
        waited = time.monotonic() - start
    assert answer.startswith(b"HTTP/1.1 408 "), answer[:300]
    assert sent > 5 and TIMEOUT_S - 0.1 < waited < TIMEOUT_S + 3


def test_a_slow_body_within_the_limit_is_served(address: tuple[str, int]) -> None:
    body = orjson.dumps({"grid": [0.0] * 525})
    half = len(body) // 2
    with socket.create_connection(address, timeout=5) as sock:
        sock.sendall(_headers("/v1/act", len(body)) + body[:half])
        time.sleep(TIMEOUT_S / 3)
        sock.sendall(body[half:])
        head = sock.recv(65536)
    assert head.startswith(b"HTTP/1.1 200 "), head[:300]


def test_the_body_timeout_is_a_checked_setting() -> None:
    assert Settings().body_timeout_s == 30.0
    for bad in (0, -1, 3601):
        with pytest.raises(ValueError, match="body_timeout_s"):
            Settings(body_timeout_s=bad)


@pytest.mark.parametrize("encoding", ["gzip", "deflate", "br"])
@pytest.mark.parametrize("path", ["/v1/act", "/v1/act/batch"])
def test_v1_refuses_an_encoded_body_with_415(client: TestClient, path: str, encoding: str) -> None:
    key = "grids" if path.endswith("batch") else "grid"
    body = orjson.dumps({key: [GRID] if key == "grids" else GRID})
    r = client.post(path, content=gzip.compress(body), headers={"content-encoding": encoding})
    assert r.status_code == 415, r.text
    assert r.json()["detail"].startswith(f"Content-Encoding {encoding!r} is not supported")
    assert "uncompressed" in r.json()["detail"]
    # identity is no encoding at all
    ok = client.post(path, content=body, headers={"content-encoding": "identity"})
    assert ok.status_code == 200, ok.text


def test_v2_takes_gzip_and_refuses_other_encodings_with_415(client: TestClient) -> None:
    body = orjson.dumps(ONE)
    ok = client.post(V2, content=gzip.compress(body), headers={"content-encoding": "gzip"})
    assert ok.status_code == 200, ok.text
    r = client.post(V2, content=body, headers={"content-encoding": "br"})
    assert r.status_code == 415
    assert r.json() == {
        "error": "Content-Encoding 'br' is not supported: this route takes gzip, deflate or none"
    }


@pytest.mark.parametrize(
    ("path", "query", "message"),
    [
        ("/v1/act", "sheild=true", "unknown query parameter 'sheild'; this route takes "),
        ("/v1/act/batch", "model=freeway&x=1&y=2", "unknown query parameter 'x', 'y'"),
        ("/v1/act", "shield=true&shield=false", "query parameter 'shield' is given more than once"),
        ("/v1/act/batch", "model=freeway&model=sumo", "'model' is given more than once"),
        ("/v1/act", "shield=true&feasible=1111111&feasible=1111111", "'feasible' is given more"),
        (V2, "shield=true", "unknown query parameter 'shield'; this route takes none"),
    ],
)
def test_query_parameters_a_route_does_not_take_are_refused(
    client: TestClient, path: str, query: str, message: str
) -> None:
    body = ONE if path == V2 else {"grids": [GRID]} if path.endswith("batch") else {"grid": GRID}
    r = client.post(f"{path}?{query}", json=body)
    assert r.status_code == 400, r.text
    assert message in r.json()["error" if path == V2 else "detail"]


def test_the_model_route_takes_only_model(client: TestClient) -> None:
    assert client.get("/v1/model?model=sumo").status_code == 200
    r = client.get("/v1/model?model=sumo&shield=true")
    assert r.status_code == 400 and "unknown query parameter 'shield'" in r.json()["detail"]
    r = client.get("/v1/model?model=sumo&model=freeway")
    assert r.status_code == 400 and "'model' is given more than once" in r.json()["detail"]


def test_every_known_query_parameter_once_is_served(client: TestClient) -> None:
    query = (
        "model=sumo&shield=true&speed_limit_mps=13.9&others_decel_mps2=4.5&position_error=0.05"
        "&feasible=1011111"
    )
    r = client.post(f"/v1/act?{query}", json={"grid": GRID})
    assert r.status_code == 200, r.text
    assert {"proposed", "safe"} <= set(r.json())


@pytest.mark.parametrize(
    ("path", "body", "message"),
    [
        ("/v1/act", {"grid": GRID, "grids": [GRID]}, "body has keys besides 'grid': \"grids\""),
        ("/v1/act/batch", {"grids": [GRID], "model": "sumo"}, "besides 'grids': \"model\""),
        ("/v1/act", {"grid": GRID, "a": 1, "b": 2}, 'besides \'grid\': "a", "b"; send'),
    ],
)
def test_v1_bodies_with_other_keys_are_refused(
    client: TestClient, path: str, body: dict, message: str
) -> None:
    r = client.post(path, json=body)
    assert r.status_code == 422, r.text
    assert message in r.json()["detail"]


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (
            lambda b: {**b, "output": [{"name": "action"}]},
            'the request has an unknown key "output"; it may have id, parameters, inputs, outputs',
        ),
        (
            lambda b: {"inputs": [{**b["inputs"][0], "contents": {}}]},
            'the input has an unknown key "contents"; it may have name, shape, datatype, '
            "parameters, data",
        ),
        (
            lambda b: {**b, "outputs": [{"name": "action", "binary_data": True}]},
            'output action has an unknown key "binary_data"; it may have name, parameters',
        ),
    ],
)
def test_v2_requests_with_other_keys_are_refused(client: TestClient, change, message: str) -> None:
    r = client.post(V2, json=change(ONE))
    assert r.status_code == 400, r.text
    assert r.json() == {"error": message}


def test_v2_parameters_stay_open_as_the_protocol_says(client: TestClient) -> None:
    r = client.post(V2, json={**ONE, "parameters": {"priority": 1, "timeout": 5}})
    assert r.status_code == 200, r.text


@pytest.mark.parametrize(
    ("body", "message"),
    [
        ({}, "'inputs' must be an array of one input, 'grid'; the request has no 'inputs'"),
        ({"inputs": []}, "'inputs' must be an array of one input, 'grid'; the request has 0"),
        (
            {"inputs": "grid"},
            "'inputs' must be an array of one input, 'grid'; the request's 'inputs' is a "
            "string, not an array",
        ),
    ],
)
def test_v2_says_what_is_wrong_with_inputs(client: TestClient, body: dict, message: str) -> None:
    r = client.post(V2, json=body)
    assert r.status_code == 400 and r.json() == {"error": message}


def test_v2_feasible_is_shown_as_json_not_python(client: TestClient) -> None:
    parameters = {"shield": True, "feasible": [True, False, True]}
    r = client.post(V2, json={**ONE, "parameters": parameters})
    assert r.status_code == 400
    message = r.json()["error"]
    assert message.startswith("parameters feasible is [true, false, true]; it must be 7 flags")
    assert "True" not in message
    r = client.post(V2, json={**ONE, "parameters": {"shield": True, "speed_limit_mps": [1]}})
    assert r.json()["error"].startswith("parameters speed_limit_mps is [1]; it must be a number")
    # the query's text stays quoted as it came
    r = client.post("/v1/act?shield=true&feasible=11", json={"grid": GRID})
    assert r.json()["detail"].startswith("query feasible is '11'; it must be 7 flags")
