"""The service over a real socket: uvicorn on a free loopback port, httpx2 as the client."""

import logging
from collections.abc import Callable, Iterator
from pathlib import Path

import httpx2 as httpx
import numpy as np
import pytest
from fastapi import FastAPI

from agent.contract import ACTION_NAMES
from agent.policy.policies import QPolicy
from service.app import create_app
from service.settings import Settings
from tests.service.conftest import serving


@pytest.fixture(scope="module")
def served_app(model_path: Path) -> FastAPI:
    return create_app(Settings(model_path=model_path, port=0))


@pytest.fixture(scope="module")
def base_url(served_app: FastAPI) -> Iterator[str]:
    with serving(served_app) as address:
        yield f"http://{address}"


@pytest.fixture(scope="module")
def http(base_url: str) -> Iterator[httpx.Client]:
    with httpx.Client(base_url=base_url, timeout=10) as client:
        yield client


def test_act_returns_the_policy_q_values(
    http: httpx.Client, policy: QPolicy, random_grids: Callable[..., np.ndarray]
) -> None:
    grids = random_grids(3)
    for grid in grids:
        for sent in (grid.tolist(), grid.ravel().tolist()):
            r = http.post("/v1/act", json={"grid": sent})
            assert r.status_code == 200, r.text
            body = r.json()
            expected = policy.q_values(grid[None])[0]
            np.testing.assert_array_equal(np.float32(body["q_values"]), expected)
            assert body["action"] == int(policy.act(grid[None])[0])  # the best feasible one
            assert body["name"] == ACTION_NAMES[body["action"]]


def test_batch_json_and_octets_match_the_policy(
    http: httpx.Client, policy: QPolicy, random_grids: Callable[..., np.ndarray]
) -> None:
    grids = random_grids(40, seed=1)
    expected = policy.act(grids).tolist()
    as_json = http.post("/v1/act/batch", json={"grids": grids.tolist()})
    assert as_json.status_code == 200, as_json.text
    assert as_json.json() == {"actions": expected, "names": [ACTION_NAMES[a] for a in expected]}
    octets = grids.astype("<f4").tobytes()
    binary = http.post(
        "/v1/act/batch", content=octets, headers={"content-type": "application/octet-stream"}
    )
    assert binary.status_code == 200, binary.text
    assert binary.json()["actions"] == policy.act(grids.astype(np.float32)).tolist()


def test_model_health_and_metrics(
    http: httpx.Client, policy: QPolicy, random_grids: Callable[..., np.ndarray]
) -> None:
    info = http.get("/v1/model").json()
    assert info["checksum"] == policy.meta["checksum"]
    assert info["grid"]["shape"] == [3, 175] and info["actions"] == list(ACTION_NAMES)
    brakes = ["emergency_brake", *(f"brake_{d}" for d in range(3, 9))]  # 7, then 8-13
    assert info["supervisor_actions"] == [*ACTION_NAMES, *brakes]
    assert info["provenance"] == {"command": "test", "seed": 0}
    assert info["input_encoding"] == "speed-detail"
    served = http.get("/v1/models").json()
    assert http.get("/healthz").json() == {
        "status": "ok",
        "model_checksum": info["checksum"],
        "default": served["default"],
        "models": [{"name": m["name"], "checksum": m["checksum"]} for m in served["models"]],
    }
    assert len(served["models"]) > 1  # every served model, not only the default
    http.post("/v1/act/batch", json={"grids": random_grids(5).tolist()})
    http.post("/v1/act", content=b"not json")
    text = http.get("/metrics").text
    assert 'freeway_http_requests_total{route="/v1/act",status="400"}' in text
    assert 'freeway_http_request_duration_seconds_bucket{le="0.001",route="/v1/act/batch"}' in text
    assert 'freeway_batch_grids_bucket{le="8.0"}' in text


def test_streamed_body_over_the_limit_is_refused(http: httpx.Client) -> None:
    def chunks() -> Iterator[bytes]:  # no Content-Length: the limit must hold while streaming
        for _ in range(40):
            yield b" " * (1024 * 1024)

    r = http.post("/v1/act/batch", content=chunks())
    assert r.status_code == 413 and "limit of 33554432 bytes" in r.json()["detail"]
    assert http.get("/healthz").status_code == 200


def test_a_bug_of_ours_is_a_500_over_the_socket(
    http: httpx.Client,
    served_app: FastAPI,
    monkeypatch: pytest.MonkeyPatch,
    caplog: pytest.LogCaptureFixture,
    random_grids: Callable[..., np.ndarray],
) -> None:
    """Also from the worker thread a large batch runs in; the server keeps serving after it."""

    def broken(_: np.ndarray) -> np.ndarray:
        raise ZeroDivisionError("a bug")

    monkeypatch.setattr(served_app.state.policy, "decide", broken)
    grids = {"grids": random_grids(40).tolist()}  # over 64 KiB: decoded in a worker thread
    with caplog.at_level(logging.ERROR, logger="service"):
        r = http.post("/v1/act/batch", json=grids)
    assert r.status_code == 500, r.text
    assert r.json() == {"error": "internal error", "request_id": r.headers["x-request-id"]}
    assert f"request_id={r.headers['x-request-id']}" in caplog.text
    assert "ZeroDivisionError: a bug" in caplog.text
    monkeypatch.undo()
    assert http.post("/v1/act/batch", json=grids).status_code == 200
