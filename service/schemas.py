"""Request and response bodies as the OpenAPI document shows them.

The action routes parse bodies with orjson and check them with numpy (``service.grids``), which is
several times faster than validating 525 floats per grid with pydantic; these models are the
documented contract, and clients (the SUMO bridge) may use them to build or read messages.
"""

from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from agent.contract import ACTION_NAMES
from agent.contract.actions import SUPERVISOR_ACTION_NAMES
from agent.contract.wire import HIGH, LOW, ROWS, SIZE, SPEC, TILES

Tile = Annotated[float, Field(ge=LOW, le=HIGH)]
Row = Annotated[list[Tile], Field(min_length=TILES, max_length=TILES)]
Grid = (
    Annotated[list[Row], Field(min_length=ROWS, max_length=ROWS)]
    | Annotated[list[Tile], Field(min_length=SIZE, max_length=SIZE)]
)
ActionName = Literal[ACTION_NAMES]  # type: ignore[valid-type]
#: With ``shield=true``: the 7, the supervisor's emergency brake, or one of its lighter steps.
SupervisedName = Literal[SUPERVISOR_ACTION_NAMES]  # type: ignore[valid-type]


def example_grid() -> list[list[float]]:
    """Left lane free, a car 5 m ahead at 19 m/s in the ego's lane, no lane to the right."""
    middle = [0.0] * TILES
    ahead = SPEC.behind_m + 5
    middle[ahead : ahead + int(5 / SPEC.tile_m)] = [19.0] * 5
    return [[SPEC.free_value] * TILES, middle, [SPEC.off_road_value] * TILES]


GRID_DOC = (
    f"{ROWS} x {TILES} tiles (row 0 = the lane to the ego's left) or the same {SIZE} numbers "
    f"flat; each tile is {LOW:g} (off road), {SPEC.free_value:g} (free) or the "
    f"speed (m/s, at most {HIGH:g}) of the vehicle on it"
)


class ActRequest(BaseModel):
    """One tile grid."""

    grid: Grid = Field(description=GRID_DOC)
    model_config = ConfigDict(
        extra="forbid", json_schema_extra={"examples": [{"grid": example_grid()}]}
    )


class ActResponse(BaseModel):
    """The best feasible action (``agent.contract.feasible``) and the Q-values of all seven;
    with ``shield=true`` the supervisor's action (7: the emergency brake, 8-13 its lighter
    steps at 3-8 m/s^2), the network's own choice and which of the 8 options it found safe."""

    action: int = Field(
        ge=0, lt=len(SUPERVISOR_ACTION_NAMES), description="index into the action names"
    )
    name: SupervisedName
    q_values: list[float] = Field(
        min_length=len(ACTION_NAMES), max_length=len(ACTION_NAMES), description="one per action"
    )
    proposed: int | None = Field(None, description="shield=true: the network's best action")
    safe: list[bool] | None = Field(
        None, description="shield=true: each of the 7 actions and the emergency brake is safe"
    )
    model_config = ConfigDict(
        json_schema_extra={
            "examples": [
                {
                    "action": 6,
                    "name": "keep",
                    "q_values": [-3.1, -9.7, -2.4, -2.9, -2.2, -2.6, -1.8],
                }
            ]
        }
    )


class BatchActRequest(BaseModel):
    """Many grids, each as in ``ActRequest``; also sent as ``application/octet-stream``."""

    grids: list[Grid] = Field(
        min_length=1, description="1 to max_batch_grids grids (see GET /v1/model)"
    )
    model_config = ConfigDict(
        extra="forbid", json_schema_extra={"examples": [{"grids": [example_grid()]}]}
    )


class BatchActResponse(BaseModel):
    """One action per grid, in request order (``shield=true``: and the network's own)."""

    actions: list[int]
    names: list[SupervisedName]
    proposed: list[int] | None = Field(None, description="shield=true: the network's actions")
    emergency: list[bool] | None = Field(
        None, description="shield=true: no high-level action was safe"
    )
    model_config = ConfigDict(
        json_schema_extra={"examples": [{"actions": [6, 2], "names": ["keep", "accelerate_1"]}]}
    )


class GridInfo(BaseModel):
    """The contract's tile grid (``agent.contract.GridSpec``)."""

    shape: tuple[int, int]
    size: int
    rows: int
    tiles: int
    behind_m: int
    ahead_m: int
    tile_m: float
    free_value: float
    off_road_value: float
    max_value: float


class Limits(BaseModel):
    """What one request may carry."""

    max_batch_grids: int
    max_body_bytes: int


class ModelInfo(BaseModel):
    """The model being served and where it came from."""

    name: str = Field(description="the name it is served under (?model=NAME, /v2/models/NAME)")
    version: str = Field(description="the first 12 hex digits of the checksum (its v2 version)")
    default: bool = Field(description="whether requests without ?model= get this model")
    grid: GridInfo
    actions: list[ActionName]
    supervisor_actions: list[SupervisedName] = Field(
        description="with shield=true, what an answer's action indexes: the 7, the emergency "
        "brake (7), its lighter steps (8-13, only where the others keep their speed)"
    )
    checksum: str = Field(
        description="sha256 of the weights (agent.policy.checkpoint.weights_checksum)"
    )
    format: str
    git_commit: str | None = None
    input_encoding: str = Field(
        description="how the net encodes a grid before its first layer (model.ENCODINGS)"
    )
    provenance: dict[str, Any] = Field(
        description="the checkpoint's remaining metadata: training command, seed, steps, ..."
    )
    limits: Limits


_EXAMPLE_CHECKSUM = "20c18984df54af39359e7ee37f43c7c6a3cb301c4633ad063fb7f3ca3ad53cd7"


class ModelSummary(BaseModel):
    """One served model."""

    name: str
    version: str
    checksum: str = Field(description="sha256 of the weights")
    input_encoding: str
    source: str = Field(description="the checkpoint it was loaded from")
    default: bool


class ModelList(BaseModel):
    """Every served model; ``default`` answers requests that name none."""

    default: str
    models: list[ModelSummary]
    model_config = ConfigDict(
        json_schema_extra={
            "examples": [
                {
                    "default": "freeway",
                    "models": [
                        {
                            "name": "freeway",
                            "version": _EXAMPLE_CHECKSUM[:12],
                            "checksum": _EXAMPLE_CHECKSUM,
                            "input_encoding": "speed-detail",
                            "source": "/srv/models/freeway/tuned/model.pt",
                            "default": True,
                        }
                    ],
                }
            ]
        }
    )


class HealthModel(BaseModel):
    """A served model, as the health check names it."""

    name: str
    checksum: str = Field(description="sha256 of the weights")


class Health(BaseModel):
    """Liveness: the models are loaded and the service answers."""

    status: Literal["ok"] = "ok"
    model_checksum: str = Field(description="the default model's checksum")
    default: str = Field(description="the model requests that name none get")
    models: list[HealthModel] = Field(description="every served model")


class ErrorResponse(BaseModel):
    """Every 4xx: ``detail`` names the problem (shape, position of a bad value, limit)."""

    detail: str
    model_config = ConfigDict(
        json_schema_extra={"examples": [{"detail": "grid[1][17] = 75.0 is outside [-1, 60]"}]}
    )


class InternalErrorResponse(BaseModel):
    """A 500: a bug of the service, never the request's fault; the log line has the same id."""

    error: Literal["internal error"] = "internal error"
    request_id: str = Field(description="also in the X-Request-ID header and the service's log")
    model_config = ConfigDict(
        json_schema_extra={
            "examples": [{"error": "internal error", "request_id": "3f2c9a0e8b7d4c1f"}]
        }
    )


# -- v2: the Open Inference Protocol (service.inference) ---------------------------------------
class V2Error(BaseModel):
    """Every v2 error: 400 (a request to fix), 401, 404 (no such model or version), 413."""

    error: str
    model_config = ConfigDict(
        json_schema_extra={
            "examples": [{"error": "input grid has datatype 'FP64'; the model takes FP32"}]
        }
    )


class ServerMetadata(BaseModel):
    name: str
    version: str
    extensions: list[str]


class ServerLive(BaseModel):
    live: bool


class ServerReady(BaseModel):
    ready: bool


class ModelReady(BaseModel):
    name: str
    ready: bool


class TensorMetadata(BaseModel):
    name: str
    datatype: str
    shape: list[int] = Field(description="-1: the batch dimension, any size")


class ModelMetadata(BaseModel):
    """``GET /v2/models/{name}``: one input ``grid``, five outputs (``proposed`` and ``safe``
    only with ``parameters.shield``)."""

    name: str
    versions: list[str] = Field(description="the first 12 hex digits of the weights' checksum")
    platform: str
    inputs: list[TensorMetadata]
    outputs: list[TensorMetadata]


class InferInput(BaseModel):
    """The one input: ``grid``, FP32, ``[N, 3, 175]`` or ``[N, 525]``; ``data`` flat or nested
    (row-major), or ``parameters.binary_data_size`` bytes after the JSON header."""

    name: Literal["grid"]
    shape: list[int] = Field(min_length=2, max_length=3, examples=[[1, ROWS, TILES]])
    datatype: Literal["FP32"]
    parameters: dict[str, Any] | None = None
    data: list[Any] | None = None
    model_config = ConfigDict(extra="forbid")


class InferRequestedOutput(BaseModel):
    name: Literal["action", "q_values", "feasible", "proposed", "safe"] = Field(
        description="proposed and safe need parameters.shield"
    )
    parameters: dict[str, Any] | None = Field(
        None, description='{"binary_data": true}: this output as raw bytes after the header'
    )
    model_config = ConfigDict(extra="forbid")


class InferRequestBody(BaseModel):
    """A v2 infer request. ``parameters``: ``binary_data_output`` (bool, every output as binary
    data), ``shield`` (bool: rl-shield's supervisor decides) and, with it, the road's values
    (``speed_limit_mps``, ``others_decel_mps2``, ``position_error``, ``feasible``:
    :mod:`service.shielding`); other parameters are ignored."""

    id: str | None = None
    parameters: dict[str, Any] | None = None
    inputs: list[InferInput] = Field(min_length=1, max_length=1)
    outputs: list[InferRequestedOutput] | None = Field(
        None,
        description="the outputs to give, in this order (default: action, q_values, "
        "feasible, and with parameters.shield proposed and safe)",
    )
    model_config = ConfigDict(
        extra="forbid",
        json_schema_extra={
            "examples": [
                {
                    "inputs": [
                        {
                            "name": "grid",
                            "shape": [1, ROWS, TILES],
                            "datatype": "FP32",
                            "data": example_grid(),
                        }
                    ]
                }
            ]
        },
    )


class InferOutput(BaseModel):
    name: str
    datatype: str
    shape: list[int]
    parameters: dict[str, Any] | None = None
    data: list[Any] | None = None


class InferResponseBody(BaseModel):
    """``action`` INT64 [N] (the best feasible action), ``q_values`` FP32 [N, 7] (reward units),
    ``feasible`` BOOL [N, 7] (``agent.contract.feasible``); with ``parameters.shield`` also
    ``proposed`` INT64 [N] and ``safe`` BOOL [N, 8]."""

    model_name: str
    model_version: str
    id: str | None = None
    outputs: list[InferOutput]
