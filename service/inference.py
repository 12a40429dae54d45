"""The Open Inference Protocol (KServe v2) for our model: requests in, checked grids out, and
the answer's outputs (three, five with the shield) as JSON or with the binary tensor extension.

The model takes one input, ``grid`` (FP32, ``[N, 3, 175]`` or ``[N, 525]``), and gives
``action`` (INT64 ``[N]``: the best feasible action), ``q_values`` (FP32 ``[N, 7]``, in reward
units, as ``/v1/act`` gives them) and ``feasible`` (BOOL ``[N, 7]``: which actions
``agent.contract.feasible`` allows, so a client sees why the best Q-value was not taken);
with ``parameters.shield`` also ``proposed`` (INT64 ``[N]``: the network's own action) and
``safe`` (BOOL ``[N, 8]``: which of the 7 actions and the emergency brake the supervisor found
clear).

Binary tensor extension: with the ``Inference-Header-Content-Length: H`` header, the body's first
H bytes are the JSON header and the rest the inputs' raw bytes (little-endian), in input order,
each input saying its size in ``parameters.binary_data_size``. Outputs come back the same way
when the request asks for it (``"parameters": {"binary_data": true}`` on an output, or
``"binary_data_output": true`` for all), with the header on the answer.
"""

import json
from dataclasses import dataclass
from typing import Any

import numpy as np
import orjson

from agent.contract import ACTION_NAMES
from agent.contract.road import RoadContext
from agent.contract.sensing import SensedScene
from agent.policy.policies import QPolicy
from agent.policy.shield import ShieldConfig, decide
from service.grids import (
    ROWS,
    SIZE,
    TILES,
    InputError,
    check_count,
    check_range,
    first_bool,
    parse_json,
)
from service.shielding import asks_for_road, road_from, scene_from

HEADER_LENGTH = "inference-header-content-length"
INPUT = "grid"
N_ACTIONS = len(ACTION_NAMES)
#: Output name -> (datatype, shape after the batch dimension, numpy little-endian dtype).
OUTPUTS: dict[str, tuple[str, tuple[int, ...], str]] = {
    "action": ("INT64", (), "<i8"),
    "q_values": ("FP32", (N_ACTIONS,), "<f4"),
    "feasible": ("BOOL", (N_ACTIONS,), "|b1"),
    # with parameters.shield: the network's own action, and which of the 8 options are safe
    "proposed": ("INT64", (), "<i8"),
    "safe": ("BOOL", (N_ACTIONS + 1,), "|b1"),
}
#: The outputs that only a shielded request has.
SHIELD_OUTPUTS = ("proposed", "safe")
INPUT_SHAPES = f"[N, {ROWS}, {TILES}] or [N, {SIZE}]"
#: The keys the protocol gives a request, an input and a requested output; any other is a 400
#: (a misspelt "output" would otherwise be ignored). ``parameters`` stay open: the protocol
#: lets a client send any, and those the model does not read are ignored.
REQUEST_KEYS = ("id", "parameters", "inputs", "outputs")
INPUT_KEYS = ("name", "shape", "datatype", "parameters", "data")
OUTPUT_KEYS = ("name", "parameters")


class ProtocolError(InputError):
    """A request the client must fix; 400 unless said otherwise (413 for a batch over the limit)."""

    def __init__(self, message: str, status_code: int = 400):
        super().__init__(message, status_code)


def metadata(name: str, version: str) -> dict[str, Any]:
    """``GET /v2/models/{name}``: the model's input and outputs."""
    return {
        "name": name,
        "versions": [version],
        "platform": "numpy",
        "inputs": [{"name": INPUT, "datatype": "FP32", "shape": [-1, ROWS, TILES]}],
        "outputs": [
            {"name": out, "datatype": datatype, "shape": [-1, *shape]}
            for out, (datatype, shape, _) in OUTPUTS.items()
        ],
    }


@dataclass(frozen=True)
class InferRequest:
    grids: np.ndarray  # (N, 525) float32
    #: The outputs to give, in order, each with whether it goes as binary data.
    outputs: tuple[tuple[str, bool], ...]
    id: str | None
    #: ``parameters.shield``: the supervisor's context (:mod:`service.shielding`); None: off.
    road: RoadContext | None = None
    #: ``parameters.scene``: the list sensor's scene, for the supervisor's plan of the lane ahead.
    scene: SensedScene | None = None


def parse_request(body: bytes, header_length: str | None, limit: int) -> InferRequest:
    """A v2 infer body (and its ``Inference-Header-Content-Length``, if any) as checked grids."""
    if header_length is None:
        header, binary = body, b""
    else:
        if not header_length.isdigit() or not 0 < int(header_length) <= len(body):
            raise ProtocolError(
                f"Inference-Header-Content-Length is {header_length[:20]!r}; it must be the JSON "
                f"header's length in bytes, 1 to the body's {len(body)}"
            )
        header, binary = body[: int(header_length)], body[int(header_length) :]
    document = parse_json(header)
    if not isinstance(document, dict):
        raise ProtocolError("the body must be a JSON object with key 'inputs'")
    _only_keys(document, REQUEST_KEYS, "the request")
    parameters = _object(document.get("parameters"), "parameters")
    shield = _flag(parameters, "shield", "parameters")
    extra = asks_for_road(parameters)
    if extra and not shield:
        raise ProtocolError(f"parameters {', '.join(extra)} need parameters.shield = true")
    inputs = document.get("inputs")
    if not isinstance(inputs, list) or len(inputs) != 1:
        if inputs is None:
            has = "the request has no 'inputs'"
        elif isinstance(inputs, list):
            has = f"the request has {len(inputs)}"
        else:
            has = f"the request's 'inputs' is {_kind(inputs)}, not an array"
        raise ProtocolError(f"'inputs' must be an array of one input, {INPUT!r}; {has}")
    # numpy reads JSON's true as 1 beside numbers: only a header that holds one is scanned
    bools = b"true" in header or b"false" in header
    grids, used = _input(inputs[0], binary, limit, header_length is not None, bools)
    if used != len(binary):
        raise ProtocolError(
            f"the body has {len(binary)} bytes after its JSON header; the inputs' "
            f"binary_data_size add up to {used}"
        )
    binary_default = _flag(parameters, "binary_data_output", "parameters")
    request_id = document.get("id")
    if request_id is not None and not isinstance(request_id, str):
        raise ProtocolError("'id' must be a string")
    outputs = _outputs(document.get("outputs"), binary_default, shield)
    road = road_from(parameters, len(grids), "parameters") if shield else None
    scene = scene_from(parameters, len(grids), "parameters") if shield else None
    return InferRequest(grids, outputs, request_id, road, scene)


def _object(value: Any, where: str) -> dict[str, Any]:
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise ProtocolError(f"{where} must be a JSON object")
    return value


def _flag(parameters: dict[str, Any], key: str, where: str) -> bool:
    value = parameters.get(key, False)
    if not isinstance(value, bool):
        raise ProtocolError(f"{where}.{key} must be true or false")
    return value


def _input(
    item: Any, binary: bytes, limit: int, has_header: bool, bools: bool
) -> tuple[np.ndarray, int]:
    """The one input as (N, 525) float32, and how many binary bytes it took."""
    if not isinstance(item, dict):
        raise ProtocolError("each input must be a JSON object with name, shape, datatype, data")
    _only_keys(item, INPUT_KEYS, "the input")
    if item.get("name") != INPUT:
        raise ProtocolError(
            f"unknown input {_show(item.get('name'))}; the model's input is {INPUT}"
        )
    if item.get("datatype") != "FP32":
        raise ProtocolError(
            f"input {INPUT} has datatype {_show(item.get('datatype'))}; the model takes FP32"
        )
    shape = item.get("shape")
    if (
        not isinstance(shape, list)
        or not all(type(d) is int for d in shape)
        or tuple(shape[1:]) not in ((ROWS, TILES), (SIZE,))
    ):
        raise ProtocolError(
            f"input {INPUT} has shape {_show(shape)}; the model takes {INPUT_SHAPES}"
        )
    n = shape[0]
    if n < 0:
        raise ProtocolError(f"input {INPUT} has shape {shape}; N must be at least 1")
    check_count(n, limit)
    parameters = _object(item.get("parameters"), f"input {INPUT}'s parameters")
    size = parameters.get("binary_data_size")
    if size is not None:
        if type(size) is not int or size < 0:
            raise ProtocolError(f"input {INPUT}'s binary_data_size must be a whole number")
        if not has_header:
            raise ProtocolError("binary_data_size needs the Inference-Header-Content-Length header")
        if "data" in item:
            raise ProtocolError(f"input {INPUT} has both data and binary_data_size")
        if size != n * SIZE * 4:
            raise ProtocolError(
                f"input {INPUT} has binary_data_size {size}; shape {shape} of FP32 needs "
                f"{n * SIZE * 4} bytes"
            )
        if size > len(binary):
            raise ProtocolError(
                f"input {INPUT} has binary_data_size {size}; the body has {len(binary)} bytes "
                "after its JSON header"
            )
        grids = np.frombuffer(binary, dtype="<f4", count=n * SIZE).reshape(n, SIZE)
        check_range(grids, INPUT)
        return grids.astype(np.float32, copy=False), size
    if "data" not in item:
        raise ProtocolError(f"input {INPUT} has neither data nor binary_data_size")
    return _from_json(item["data"], shape, n, bools), 0


def _from_json(data: Any, shape: list[int], n: int, bools: bool) -> np.ndarray:
    """JSON data, flat or nested as ``shape``, as (N, 525) float32; numbers only."""
    expected = f"{n * SIZE} numbers, flat or nested as the shape {shape}"
    if not isinstance(data, list):
        raise ProtocolError(f"input {INPUT}'s data must be an array of {expected}")
    try:
        array = np.array(data)
    except (ValueError, TypeError, OverflowError):  # ragged
        array = None
    if array is None or array.shape not in ((n * SIZE,), tuple(shape)):
        got = "ragged arrays" if array is None else f"shape {list(array.shape)}"
        raise ProtocolError(f"input {INPUT}'s data has {got}; it must be {expected}")
    found = first_bool(data) if bools and array.dtype.kind in "iuf" else None
    if array.dtype.kind not in "iuf" or found is not None:
        at = f" (data{found[0]} is {str(found[1]).lower()})" if found is not None else ""
        raise ProtocolError(f"input {INPUT}'s data holds values that are not numbers{at}")
    check_range(array.reshape(n, SIZE), INPUT)
    return array.reshape(n, SIZE).astype(np.float32)


def _outputs(requested: Any, binary_default: bool, shield: bool) -> tuple[tuple[str, bool], ...]:
    """The outputs asked for (all the request has by default: the shield's only with it)."""
    if requested is None:
        names = [n for n in OUTPUTS if shield or n not in SHIELD_OUTPUTS]
        return tuple((name, binary_default) for name in names)
    if not isinstance(requested, list) or not requested:
        raise ProtocolError("'outputs' must be a non-empty array of {\"name\": ...} objects")
    chosen: list[tuple[str, bool]] = []
    for item in requested:
        name = item.get("name") if isinstance(item, dict) else None
        if name not in OUTPUTS:
            raise ProtocolError(
                f"unknown output {_show(name)}; the model's outputs are {', '.join(OUTPUTS)}"
            )
        _only_keys(item, OUTPUT_KEYS, f"output {name}")
        if name in SHIELD_OUTPUTS and not shield:
            raise ProtocolError(f"output {name} needs parameters.shield = true")
        if any(name == c for c, _ in chosen):
            raise ProtocolError(f"output {name} is asked for twice")
        parameters = _object(item.get("parameters"), f"output {name}'s parameters")
        if parameters.get("classification"):
            raise ProtocolError("the classification extension is not supported")
        binary = parameters.get("binary_data", binary_default)
        if not isinstance(binary, bool):
            raise ProtocolError(f"output {name}'s binary_data must be true or false")
        chosen.append((name, binary))
    return tuple(chosen)


def infer(
    policy: QPolicy,
    grids: np.ndarray,
    road: RoadContext | None = None,
    shield: ShieldConfig | None = None,
    scene: SensedScene | None = None,
) -> dict[str, np.ndarray]:
    """The outputs of the one decision (:func:`agent.policy.shield.decide`): exactly what the
    policy chooses in-process, or with ``road`` (and ``scene``) what its supervisor chooses
    (rl-shield, without the in-process tracker)."""
    d = decide(policy, grids, road, shield, scene=scene)
    outputs = {
        "action": d.actions.astype(np.int64, copy=False),
        "q_values": d.q_values.astype(np.float32, copy=False),
        "feasible": d.feasible.astype(bool, copy=False),
    }
    if d.safe is not None:
        outputs["proposed"] = d.proposed.astype(np.int64, copy=False)
        outputs["safe"] = d.safe.astype(bool, copy=False)
    return outputs


def encode_response(
    name: str, version: str, request: InferRequest, results: dict[str, np.ndarray]
) -> tuple[bytes, int | None]:
    """The answer's body, and the JSON header's length when binary outputs follow it."""
    outputs, chunks = [], []
    for out, binary in request.outputs:
        datatype, shape, dtype = OUTPUTS[out]
        array = results[out]
        entry: dict[str, Any] = {
            "name": out,
            "datatype": datatype,
            "shape": [len(request.grids), *shape],
        }
        if binary:
            raw = np.ascontiguousarray(array, dtype=dtype).tobytes()
            entry["parameters"] = {"binary_data_size": len(raw)}
            chunks.append(raw)
        else:
            entry["data"] = array.reshape(-1)
        outputs.append(entry)
    document: dict[str, Any] = {"model_name": name, "model_version": version}
    if request.id is not None:
        document["id"] = request.id
    document["outputs"] = outputs
    header = orjson.dumps(document, option=orjson.OPT_SERIALIZE_NUMPY)
    if not chunks:
        return header, None
    return b"".join([header, *chunks]), len(header)


def _only_keys(item: dict[str, Any], keys: tuple[str, ...], where: str) -> None:
    unknown = [key for key in item if key not in keys]
    if unknown:
        names = ", ".join(_show(key) for key in unknown[:5])
        what = "an unknown key" if len(unknown) == 1 else "unknown keys"
        raise ProtocolError(f"{where} has {what} {names}; it may have {', '.join(keys)}")


def _kind(value: Any) -> str:
    kinds = {bool: "a boolean", int: "a number", float: "a number", str: "a string"}
    return "null" if value is None else kinds.get(type(value), "an object")


def _show(value: Any) -> str:
    """A value from the request as JSON, shortened (the stdlib's: any integer, spaced lists)."""
    return json.dumps(value)[:60]
