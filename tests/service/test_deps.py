"""Clients that misbehave, over a real socket: one that hangs up mid-body, one that trickles.

A hang-up is the client's doing: logged at info, counted under 499 in /metrics, never a 5xx.
A body that has not all arrived ``body_timeout_s`` after its headers is answered 408 and its
connection closed, on /v1 and /v2 alike.
"""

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

from service.app import create_app
from service.settings import Settings
from tests.service.conftest import serving

TIMEOUT_S = 1.0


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
