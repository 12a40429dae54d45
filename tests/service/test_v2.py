"""The Open Inference Protocol (KServe v2) with a real client of it, tritonclient's HTTP client,
over a real socket: JSON and binary tensors, one grid and a batch, each equal to what the
in-process policy gives, and the protocol's errors."""

import gzip
import json
from collections.abc import Callable, Iterator
from pathlib import Path

import httpx2 as httpx
import numpy as np
import pytest
import tritonclient.http as triton
from tritonclient.utils import InferenceServerException

from agent.contract.feasible import ego_speed, feasible_actions
from agent.policy.policies import QPolicy
from agent.policy.registry import SHIPPED_MODELS, model_name
from service.app import create_app
from service.settings import Settings
from tests.service.conftest import serving

POLICIES = {name: QPolicy.from_checkpoint(path) for name, path in SHIPPED_MODELS.items()}
OUTPUT_NAMES = ("action", "q_values", "feasible")


@pytest.fixture(scope="module")
def address(model_path: Path) -> Iterator[str]:
    app = create_app(Settings(model_path=model_path, max_batch_grids=300, api_key=None))
    with serving(app) as address:
        yield address


@pytest.fixture(scope="module")
def client(address: str) -> Iterator[triton.InferenceServerClient]:
    client = triton.InferenceServerClient(address, network_timeout=30.0)
    yield client
    client.close()


def _grid_input(grids: np.ndarray, binary: bool) -> triton.InferInput:
    tensor = triton.InferInput("grid", list(grids.shape), "FP32")
    tensor.set_data_from_numpy(grids.astype(np.float32), binary_data=binary)
    return tensor


def _check(result: triton.InferResult, policy: QPolicy, grids: np.ndarray) -> None:
    flat = grids.reshape(len(grids), -1).astype(np.float32)
    action, q, feasible = (result.as_numpy(n) for n in OUTPUT_NAMES)
    assert action.dtype == np.int64 and action.shape == (len(grids),)
    assert q.dtype == np.float32 and q.shape == (len(grids), 7)
    assert feasible.dtype == np.bool_ and feasible.shape == (len(grids), 7)
    np.testing.assert_array_equal(action, policy.act(flat))
    np.testing.assert_array_equal(q, policy.q_values(flat))
    np.testing.assert_array_equal(feasible, feasible_actions(flat))


def test_health_and_metadata(client: triton.InferenceServerClient, model_path: Path) -> None:
    assert client.is_server_live() and client.is_server_ready()
    assert "binary_tensor_data" in client.get_server_metadata()["extensions"]
    for name in (*SHIPPED_MODELS, model_name(model_path)):
        assert client.is_model_ready(name)
        meta = client.get_model_metadata(name)
        assert meta["name"] == name and meta["platform"] == "numpy"
        assert meta["inputs"] == [{"name": "grid", "datatype": "FP32", "shape": [-1, 3, 175]}]
        assert meta["outputs"] == [
            {"name": "action", "datatype": "INT64", "shape": [-1]},
            {"name": "q_values", "datatype": "FP32", "shape": [-1, 7]},
            {"name": "feasible", "datatype": "BOOL", "shape": [-1, 7]},
            {"name": "proposed", "datatype": "INT64", "shape": [-1]},  # with parameters.shield
            {"name": "safe", "datatype": "BOOL", "shape": [-1, 8]},
        ]
    sumo = client.get_model_metadata("sumo")["versions"]
    assert sumo == [POLICIES["sumo"].meta["checksum"][:12]]
    assert client.is_model_ready("sumo", model_version=sumo[0])
    assert not client.is_model_ready("sumo", model_version="0" * 12)
    assert not client.is_model_ready("nope")
    with pytest.raises(InferenceServerException, match="no model 'nope'"):
        client.get_model_metadata("nope")


@pytest.mark.parametrize("binary", [False, True], ids=["json", "binary"])
@pytest.mark.parametrize("n", [1, 256], ids=["single", "batch"])
def test_infer_equals_the_in_process_policy(
    client: triton.InferenceServerClient,
    random_grids: Callable[..., np.ndarray],
    binary: bool,
    n: int,
) -> None:
    grids = random_grids(n, seed=n)
    for name, policy in POLICIES.items():
        for shape in ((n, 3, 175), (n, 525)):
            outputs = [triton.InferRequestedOutput(o, binary_data=binary) for o in OUTPUT_NAMES]
            sent = grids.reshape(shape)
            result = client.infer(name, [_grid_input(sent, binary)], outputs=outputs)
            _check(result, policy, grids)
            assert result.get_response()["model_name"] == name
    if n > 1:  # the feasible mask matters: somewhere the best Q is infeasible
        flat = grids.reshape(n, -1).astype(np.float32)
        raw = POLICIES["sumo"].raw_q(flat)
        assert (raw.argmax(axis=1) != POLICIES["sumo"].act(flat)).any()


def test_infer_mixes_binary_and_json_and_the_defaults(
    client: triton.InferenceServerClient,
    random_grids: Callable[..., np.ndarray],
    model_path: Path,
) -> None:
    grids = random_grids(9, seed=5)
    policy = POLICIES["freeway"]
    # no outputs named: all three, binary (tritonclient asks binary_data_output)
    _check(client.infer("freeway", [_grid_input(grids, binary=False)]), policy, grids)
    # binary input, JSON outputs; one output only, in the order asked
    outputs = [triton.InferRequestedOutput("feasible", binary_data=False)]
    result = client.infer("freeway", [_grid_input(grids, binary=True)], outputs=outputs)
    assert [o["name"] for o in result.get_response()["outputs"]] == ["feasible"]
    np.testing.assert_array_equal(result.as_numpy("feasible"), feasible_actions(grids))
    # a version, an id, parameters (shield off), a gzip body
    version = client.get_model_metadata("freeway")["versions"][0]
    result = client.infer(
        "freeway",
        [_grid_input(grids, binary=True)],
        model_version=version,
        request_id="r-1",
        parameters={"shield": False},
        request_compression_algorithm="gzip",
    )
    assert result.get_response()["id"] == "r-1"
    _check(result, policy, grids)
    own = QPolicy.from_checkpoint(model_path)
    _check(client.infer(model_name(model_path), [_grid_input(grids, True)]), own, grids)


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"datatype": "FP64"}, 'input grid has datatype "FP64"; the model takes FP32'),
        ({"shape": [1, 3, 174]}, "input grid has shape [1, 3, 174]; the model takes"),
        ({"name": "grids"}, 'unknown input "grids"; the model\'s input is grid'),
        ({"data": [0.0] * 524}, "input grid's data has shape [524]; it must be 525 numbers"),
        ({"data": [75.0] + [0.0] * 524}, "grid[0][0] = 75.0 is outside [-1, 60]"),
        ({"data": [True] + [0.0] * 524}, "input grid's data holds values that are not numbers"),
        ({"data": ["1"] + [0.0] * 524}, "input grid's data holds values that are not numbers"),
        ({"shape": [0, 525], "data": []}, "the batch is empty"),
    ],
)
def test_bad_requests_are_a_400_naming_the_problem(
    address: str, change: dict, message: str
) -> None:
    body = {"inputs": [{"name": "grid", "shape": [1, 525], "datatype": "FP32", **change}]}
    body["inputs"][0].setdefault("data", [0.0] * 525)
    r = httpx.post(f"http://{address}/v2/models/sumo/infer", json=body)
    assert r.status_code == 400, r.text
    assert set(r.json()) == {"error"} and message in r.json()["error"], r.json()


#: A scene on the wire (agent.contract.wire.scene_to_wire): the ego in the middle lane, a car
#: 20 m ahead of it in the lane to its left.
SCENE = {
    "ego_lane": 1,
    "ego_speed_mps": 15.0,
    "n_lanes": 3,
    "steps_left": 30,
    "vehicles": [[2, 20.0, 14.0, 5.0]],
}


def test_protocol_errors_over_the_socket(address: str, client: triton.InferenceServerClient):
    base = f"http://{address}/v2/models"
    one = {"inputs": [{"name": "grid", "shape": [1, 525], "datatype": "FP32", "data": [0] * 525}]}
    # the shield's road values: checked, and only with the shield on
    for parameters, problem in (
        ({"shield": True, "speed_limit_mps": -3}, "speed_limit_mps is -3; it must"),
        ({"shield": True, "position_error": 1.5}, "position_error is 1.5; it must"),
        ({"shield": True, "feasible": [True] * 6}, "feasible is"),
        ({"speed_limit_mps": 13.9}, "speed_limit_mps need parameters.shield = true"),
        ({"shield": True, "scene": [1]}, "parameters scene is [1]; it must be a JSON object"),
        ({"shield": True, "scene": {**SCENE, "vehicles": [[3, 10.0, 14.0, 5.0]]}}, "lane is 3"),
        ({"shield": True, "scene": {**SCENE, "steps_left": 0}}, "scene.steps_left is 0"),
        ({"scene": SCENE}, "scene need parameters.shield = true"),
    ):
        r = httpx.post(f"{base}/sumo/infer", json={**one, "parameters": parameters})
        assert r.status_code == 400 and problem in r.json()["error"], r.text
    unshielded = {**one, "outputs": [{"name": "proposed"}]}
    r = httpx.post(f"{base}/sumo/infer", json=unshielded)
    assert r.status_code == 400 and "needs parameters.shield" in r.json()["error"], r.text
    assert httpx.post(f"{base}/nope/infer", json=one).status_code == 404
    wrong_version = httpx.post(f"{base}/sumo/versions/0/infer", json=one)
    assert (
        wrong_version.status_code == 404 and "has no version '0'" in wrong_version.json()["error"]
    )
    big = {"inputs": [{**one["inputs"][0], "shape": [301, 525]}]}
    assert httpx.post(f"{base}/sumo/infer", json=big).status_code == 413
    assert httpx.post(f"{base}/sumo/infer", content=b"{").status_code == 400
    # the binary extension: the header's length must fit, the sizes must add up
    header = json.dumps(
        {"inputs": [{**one["inputs"][0], "data": None, "parameters": {"binary_data_size": 2100}}]}
    ).replace(', "data": null', "")
    raw = np.zeros(525, "<f4").tobytes()
    for length, extra, problem in (
        (len(header), b"", "the body has 0 bytes after its JSON header"),
        (len(header), raw + b"x", "inputs' binary_data_size add up to 2100"),
        (10**6, raw, "Inference-Header-Content-Length is '1000000'"),
    ):
        r = httpx.post(
            f"{base}/sumo/infer",
            content=header.encode() + extra,
            headers={"Inference-Header-Content-Length": str(length)},
        )
        assert r.status_code == 400 and problem in r.json()["error"], r.text
    ok = httpx.post(
        f"{base}/sumo/infer",
        content=gzip.compress(header.encode() + raw),
        headers={"Inference-Header-Content-Length": str(len(header)), "Content-Encoding": "gzip"},
    )
    assert ok.status_code == 200, ok.text
    assert ok.headers["content-type"] == "application/json"
    with pytest.raises(InferenceServerException, match="position_error"):
        client.infer(
            "sumo",
            [_grid_input(np.zeros((1, 525)), True)],
            parameters={"shield": True, "position_error": -1},
        )


def test_the_key_guards_infer_but_not_health(model_path: Path) -> None:
    app = create_app(Settings(model_path=model_path, api_key="k" * 16, shipped_models=False))
    with serving(app) as address:
        client = triton.InferenceServerClient(address)
        try:
            assert client.is_server_live() and client.is_model_ready(model_name(model_path))
            grids = [_grid_input(np.zeros((1, 525)), True)]
            with pytest.raises(InferenceServerException, match="missing or wrong X-API-Key"):
                client.infer(model_name(model_path), grids)
            result = client.infer(model_name(model_path), grids, headers={"X-API-Key": "k" * 16})
            assert result.as_numpy("action").shape == (1,)
        finally:
            client.close()
        metrics = httpx.get(f"http://{address}/metrics").text
        assert 'route="/v2/models/{name}/infer",status="401"' in metrics
        assert 'freeway_v2_infer_grids_bucket{le="1.0"} 1.0' in metrics


def test_shielded_infer_equals_the_in_process_supervisor(
    client: triton.InferenceServerClient, random_grids: Callable[..., np.ndarray]
) -> None:
    """parameters.shield: the service's action, proposal and safe options are the supervisor's
    in-process (SUMO's model of the others, a speed limit, the route's lanes)."""
    from agent.contract.road import RoadContext
    from agent.policy.shield import ShieldConfig, supervise

    grids = random_grids(6, seed=3).reshape(6, -1).astype(np.float32)
    feasible = [True, False, True, True, True, True, True]
    parameters = {
        "shield": True,
        "speed_limit_mps": 13.9,
        "others_decel_mps2": 4.5,
        "feasible": feasible,
    }
    result = client.infer("sumo", [_grid_input(grids, True)], parameters=parameters)
    policy = POLICIES["sumo"]
    road = RoadContext(
        np.full(6, 13.9), np.full(6, 4.5), np.zeros(6), np.tile(np.array(feasible), (6, 1))
    )
    d = supervise(grids, policy.q_values(grids), road, ShieldConfig())
    np.testing.assert_array_equal(result.as_numpy("action"), d.actions)
    np.testing.assert_array_equal(result.as_numpy("proposed"), d.proposed)
    np.testing.assert_array_equal(result.as_numpy("safe"), d.safe)
    assert result.as_numpy("safe").shape == (6, 8)
    # lawful: no acceleration past the limit, no change to the right the route forbids
    speeds, chosen = ego_speed(grids), result.as_numpy("action")
    assert not np.any(chosen == 1)
    gain = np.array([0, 0, 1, 2, -1, -2, 0, -4])[chosen]
    below = speeds <= 13.9
    assert below.any() and (~below).any()
    assert np.all(speeds[below] + gain[below] <= 13.9 + 1e-3)
    assert np.all(gain[~below] < 0)  # above the limit already: it brakes
