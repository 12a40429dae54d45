"""Every class of bad input gets a 4xx whose detail names the problem; a bug of ours a 500."""

import json
import logging
from collections.abc import Callable

import numpy as np
import orjson
import pytest
from fastapi.testclient import TestClient

ZEROS = [[0.0] * 175 for _ in range(3)]
OCTETS = {"content-type": "application/octet-stream"}


def grid_with(row: int, col: int, value: object) -> list[list[object]]:
    grid: list[list[object]] = [list(r) for r in ZEROS]
    grid[row][col] = value
    return grid


SINGLE_CASES = [
    (
        "out of range",
        {"grid": grid_with(1, 17, 75.0)},
        422,
        "grid[1][17] = 75.0 is outside [-1, 60]",
    ),
    ("below range", {"grid": grid_with(2, 0, -1.5)}, 422, "grid[2][0] = -1.5 is outside [-1, 60]"),
    (
        "big int",
        {"grid": grid_with(0, 3, 10**30)},
        422,
        "grid[0][3] = 1e+30 is outside [-1, 60]",
    ),
    ("too few rows", {"grid": ZEROS[:2]}, 422, "grid must be 3 x 175 or 525 numbers, got 2 items"),
    (
        "short row",
        {"grid": [ZEROS[0], ZEROS[1], ZEROS[2][:174]]},
        422,
        "grid[2] has 174 numbers; each row needs 175",
    ),
    ("flat too short", {"grid": [0.0] * 524}, 422, "got 524 items"),
    ("3-d", {"grid": [ZEROS]}, 422, "grid must be 3 x 175 or 525 numbers"),
    (
        "string",
        {"grid": grid_with(0, 5, "1.5")},
        422,
        'grid[0][5] = "1.5" is not a number (string)',
    ),
    (
        "boolean",
        {"grid": grid_with(1, 9, True)},
        422,
        "grid[1][9] = true is not a number (boolean)",
    ),
    ("null", {"grid": grid_with(2, 174, None)}, 422, "grid[2][174] = null is not a number (null)"),
    ("nested", {"grid": grid_with(0, 0, [1.0])}, 422, "grid[0][0] = [1.0] is not a number (array)"),
    (
        "grid is a string",
        {"grid": "zeros"},
        422,
        "grid must be an array of 3 x 175 or 525 numbers, got string",
    ),
    ("no grid key", {"grids": [ZEROS]}, 422, "body has no key 'grid'"),
    ("not an object", [ZEROS], 422, "body must be a JSON object with key 'grid', got array"),
]


@pytest.mark.parametrize(
    ("body", "status", "message"),
    [case[1:] for case in SINGLE_CASES],
    ids=[case[0] for case in SINGLE_CASES],
)
def test_bad_single_grid(client: TestClient, body: object, status: int, message: str) -> None:
    r = client.post("/v1/act", content=json.dumps(body))
    assert r.status_code == status and message in r.json()["detail"], r.text


@pytest.mark.parametrize(
    ("value", "message"),
    [(float("nan"), "grid[1][2] = nan is not finite"), (float("inf"), "= inf is not finite")],
)
def test_nan_and_infinity_are_named(client: TestClient, value: float, message: str) -> None:
    body = json.dumps({"grid": grid_with(1, 2, value)})  # Python writes NaN / Infinity
    r = client.post("/v1/act", content=body, headers={"content-type": "application/json"})
    assert r.status_code == 422 and message in r.json()["detail"], r.text
    overflow = b'{"grid": [1e999' + b", 0" * 524 + b"]}"
    assert "grid[0] = inf is not finite" in client.post("/v1/act", content=overflow).text


@pytest.mark.parametrize("body", [b"", b"not json", b'{"grid": [1, 2', b"\xff\xfe"])
def test_not_json(client: TestClient, body: bytes) -> None:
    r = client.post("/v1/act", content=body)
    assert r.status_code == 400 and "JSON" in r.json()["detail"], r.text


BATCH_CASES = [
    ("empty", {"grids": []}, 422, "the batch is empty; send 1 to 8 grids"),
    ("oversized", {"grids": [ZEROS] * 9}, 413, "the batch has 9 grids; the limit is 8"),
    (
        "bad grid",
        {"grids": [ZEROS, grid_with(0, 7, 61.0)]},
        422,
        "grids[1][0][7] = 61.0 is outside",
    ),
    ("short grid", {"grids": [ZEROS, [0.0] * 10]}, 422, "grids[1] must be 3 x 175 or 525 numbers"),
    ("bool in batch", {"grids": [grid_with(2, 2, False)]}, 422, "grids[0][2][2] = false is not"),
    ("grids not a list", {"grids": {"a": 1}}, 422, "grids must be an array of grids, got object"),
]


@pytest.mark.parametrize(
    ("body", "status", "message"),
    [case[1:] for case in BATCH_CASES],
    ids=[case[0] for case in BATCH_CASES],
)
def test_bad_batch(
    make_client: Callable[..., TestClient], body: object, status: int, message: str
) -> None:
    r = make_client(max_batch_grids=8).post("/v1/act/batch", content=json.dumps(body))
    assert r.status_code == status and message in r.json()["detail"], r.text


def test_mixed_shapes_in_one_batch_are_fine(client: TestClient) -> None:
    r = client.post("/v1/act/batch", json={"grids": [ZEROS, [0.0] * 525]})
    assert r.status_code == 200 and len(r.json()["actions"]) == 2


def test_bad_octet_stream(make_client: Callable[..., TestClient]) -> None:
    client = make_client(max_batch_grids=2)
    cases = {
        b"": "the batch is empty",
        b"\x00" * 100: "binary body has 100 bytes, not a multiple of 2100",
        bytes(2100 * 3): "the batch has 3 grids; the limit is 2",
    }
    for body, message in cases.items():
        r = client.post("/v1/act/batch", content=body, headers=OCTETS)
        assert 400 <= r.status_code < 500 and message in r.json()["detail"], r.text
    grids = np.zeros((2, 525), "<f4")
    grids[1, 300] = np.nan
    r = client.post("/v1/act/batch", content=grids.tobytes(), headers=OCTETS)
    assert r.status_code == 422 and r.json()["detail"] == "grids[1][300] = nan is not finite"


def test_body_over_the_limit(make_client: Callable[..., TestClient]) -> None:
    client = make_client(max_body_bytes=4096)
    body = orjson.dumps({"grid": [[12.345678901234567] * 175] * 3})
    r = client.post("/v1/act", content=body)
    assert r.status_code == 413
    assert r.json()["detail"] == f"the body has {len(body)} bytes; the limit is 4096"


def test_a_bug_of_ours_is_a_500_with_a_request_id(
    make_client: Callable[..., TestClient],
    monkeypatch: pytest.MonkeyPatch,
    caplog: pytest.LogCaptureFixture,
) -> None:
    """A valid request that breaks the service is not the client's fault: 500, logged, an id."""
    client = make_client()

    def broken(_: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        raise RuntimeError("boom")

    monkeypatch.setattr(client.app.state.policy, "decide", broken)  # type: ignore[attr-defined]
    with caplog.at_level(logging.ERROR, logger="service"):
        r = client.post("/v1/act", json={"grid": ZEROS})
    assert r.status_code == 500, r.text
    request_id = r.headers["X-Request-ID"]
    assert r.json() == {"error": "internal error", "request_id": request_id}
    assert "boom" not in r.text  # the client gets the id, the log gets the details
    (record,) = [rec for rec in caplog.records if request_id in rec.getMessage()]
    assert "POST /v1/act" in record.getMessage()
    assert record.exc_info is not None and isinstance(record.exc_info[1], RuntimeError)
    assert "Traceback" in caplog.text and "boom" in caplog.text
    # A caller's own request id (a proxy's, say) is the one answered and logged.
    r = client.post("/v1/act", json={"grid": ZEROS}, headers={"X-Request-ID": "trace-42.a"})
    assert r.status_code == 500 and r.json()["request_id"] == "trace-42.a"
    assert r.headers["X-Request-ID"] == "trace-42.a" and "trace-42.a" in caplog.text
    odd = client.post("/v1/act", json={"grid": ZEROS}, headers={"X-Request-ID": "a b\tc"})
    assert odd.json()["request_id"] != "a b\tc"  # not a plain token: a fresh id instead
    # Bad input is still the client's 4xx, and the 500s are counted as such.
    assert client.post("/v1/act", content=b"not json").status_code == 400
    metrics = client.get("/metrics").text
    assert 'freeway_http_requests_total{route="/v1/act",status="500"} 3.0' in metrics
    monkeypatch.undo()
    assert client.post("/v1/act", json={"grid": ZEROS}).status_code == 200
