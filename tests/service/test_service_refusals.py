"""What a request may not carry: a body encoding /v1 does not read, query parameters a route
does not take (or one given twice), keys the body should not have; each a 4xx naming it."""

import gzip

import orjson
import pytest
from fastapi.testclient import TestClient

GRID = [0.0] * 525
ONE = {"inputs": [{"name": "grid", "shape": [1, 525], "datatype": "FP32", "data": GRID}]}
V2 = "/v2/models/freeway/infer"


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
