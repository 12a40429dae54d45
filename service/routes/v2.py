"""The Open Inference Protocol (KServe v2) beside /v1: health, metadata and infer, per model.

``GET /v2``, ``GET /v2/health/live``, ``GET /v2/health/ready``, ``GET /v2/models/{name}``,
``GET /v2/models/{name}/ready``, ``POST /v2/models/{name}/infer`` (each model path also under
``/versions/{version}``); the protocol itself is in :mod:`service.inference`. Errors are
``{"error": "..."}``: 400 for a request to fix, 404 for a model (or version) not served, 401
without the key, 408 for a body that did not arrive in time, 413 over a limit.
"""

import zlib
from importlib import metadata as package_metadata
from typing import Any

from fastapi import APIRouter, HTTPException, Request
from fastapi.concurrency import run_in_threadpool
from starlette.responses import Response

from service.deps import (
    API_KEY_HEADER,
    NO_QUERY,
    REQUIRES_API_KEY,
    check_api_key,
    check_encoding,
    check_query,
    read_body,
)
from service.errors import NumpyJSONResponse
from service.grids import InputError
from service.inference import HEADER_LENGTH, encode_response, infer, metadata, parse_request
from service.models import ServedModel, ServedModels
from service.routes.act import INLINE_BODY_BYTES, RawRoute
from service.schemas import (
    InferRequestBody,
    InferResponseBody,
    ModelMetadata,
    ModelReady,
    ServerLive,
    ServerMetadata,
    ServerReady,
    V2Error,
)
from service.settings import Settings

router = APIRouter(prefix="/v2", tags=["v2 (Open Inference Protocol)"])
infer_router = APIRouter(prefix="/v2", tags=["v2 (Open Inference Protocol)"], route_class=RawRoute)

NOT_FOUND = {404: {"model": V2Error, "description": "no served model (or version) of that name"}}
INFER_ERRORS: dict[int | str, dict[str, Any]] = {
    400: {"model": V2Error, "description": "a request to fix: the error names the problem"},
    401: {"model": V2Error, "description": "missing or wrong X-API-Key"},
    408: {"model": V2Error, "description": "the body did not all arrive within body_timeout_s"},
    413: {"model": V2Error, "description": "body or batch over its limit"},
    **NOT_FOUND,
}
_PATH_PARAMETERS = {
    "name": {"name": "name", "in": "path", "required": True, "schema": {"type": "string"}},
    "version": {"name": "version", "in": "path", "required": True, "schema": {"type": "string"}},
}
_DECOMPRESS = {"gzip": 16 + zlib.MAX_WBITS, "deflate": zlib.MAX_WBITS}


def v2_error(status_code: int, message: str, headers: dict[str, str] | None = None):
    return NumpyJSONResponse({"error": message}, status_code=status_code, headers=headers)


def _model(request: Request) -> ServedModel:
    """The path's model (and version, if the path names one); :class:`InputError` 404 if not."""
    models: ServedModels = request.app.state.models
    params = request.path_params
    model = models.get(str(params["name"]))
    version = params.get("version")
    if version is not None and version != model.version:
        raise InputError(
            f"model {model.name} has no version {str(version)[:40]!r}; it has {model.version}",
            404,
        )
    return model


# -- server ----------------------------------------------------------------------------------
@router.get("", response_model=ServerMetadata, summary="Server metadata and extensions")
async def server_metadata() -> dict[str, Any]:
    try:
        version = package_metadata.version("freeway-ddqn")
    except package_metadata.PackageNotFoundError:
        version = "unknown"
    return {"name": "freeway-ddqn", "version": version, "extensions": ["binary_tensor_data"]}


@router.get("/health/live", response_model=ServerLive, summary="The server answers")
async def live() -> dict[str, bool]:
    return {"live": True}


@router.get("/health/ready", response_model=ServerReady, summary="Every model is loaded")
async def ready() -> dict[str, bool]:
    return {"ready": True}  # the models load before the server accepts a request


# -- a model ---------------------------------------------------------------------------------
def _metadata(request: Request) -> Any:
    try:
        model = _model(request)
    except InputError as exc:
        return v2_error(exc.status_code, exc.message)
    return metadata(model.name, model.version)


def _ready(request: Request) -> Any:
    try:
        model = _model(request)
    except InputError as exc:
        return v2_error(exc.status_code, exc.message)
    return {"name": model.name, "ready": True}


_METADATA = {
    "response_model": ModelMetadata,
    "summary": "The model's input and outputs",
    "responses": NOT_FOUND,
}
_READY = {
    "response_model": ModelReady,
    "summary": "The model is loaded and answers",
    "responses": NOT_FOUND,
}


@router.get("/models/{name}", **_METADATA)
async def model_metadata(request: Request, name: str) -> Any:
    return _metadata(request)


@router.get("/models/{name}/versions/{version}", **_METADATA)
async def model_version_metadata(request: Request, name: str, version: str) -> Any:
    return _metadata(request)


@router.get("/models/{name}/ready", **_READY)
async def model_ready(request: Request, name: str) -> Any:
    return _ready(request)


@router.get("/models/{name}/versions/{version}/ready", **_READY)
async def model_version_ready(request: Request, name: str, version: str) -> Any:
    return _ready(request)


def _infer_route(path: str) -> None:
    params = [_PATH_PARAMETERS[p] for p in ("name", "version") if "{" + p + "}" in path]
    content = {"application/json": {"schema": InferRequestBody.model_json_schema()}}
    content["application/octet-stream"] = {
        "schema": {
            "type": "string",
            "format": "binary",
            "description": "the JSON header (Inference-Header-Content-Length bytes), then the "
            "inputs' raw little-endian bytes",
        }
    }
    infer_router.add_api_route(
        path,
        infer_endpoint,
        methods=["POST"],
        response_model=InferResponseBody,
        summary="Actions, Q-values and the feasible mask for a batch of grids",
        responses=INFER_ERRORS,
        openapi_extra={
            "parameters": [
                *params,
                {
                    "name": "Inference-Header-Content-Length",
                    "in": "header",
                    "required": False,
                    "schema": {"type": "integer"},
                    "description": "binary tensor extension: the JSON header's length",
                },
            ],
            "requestBody": {"required": True, "content": content},
            **REQUIRES_API_KEY,
        },
    )


async def infer_endpoint(request: Request) -> Response:
    state = request.app.state
    settings = state.settings
    try:
        check_api_key(settings, request.headers.get(API_KEY_HEADER))
        model = _model(request)
        check_query(request, NO_QUERY)
        encoding = check_encoding(request, tuple(_DECOMPRESS))
        body = await read_body(request, settings.max_body_bytes, settings.body_timeout_s)
        body = _decoded(body, encoding, settings.max_body_bytes)
        job = (model, body, request.headers.get(HEADER_LENGTH), settings)
        if len(body) <= INLINE_BODY_BYTES:
            content, header_length, n = _infer(*job)
        else:
            content, header_length, n = await run_in_threadpool(_infer, *job)
    except InputError as exc:
        status = 400 if exc.status_code == 422 else exc.status_code
        return v2_error(status, exc.message, exc.headers)
    except HTTPException as exc:  # the key
        return v2_error(exc.status_code, str(exc.detail), exc.headers)
    state.metrics.infer_grids.observe(n)
    if header_length is None:
        return Response(content, media_type="application/json")
    return Response(
        content,
        media_type="application/octet-stream",
        headers={"Inference-Header-Content-Length": str(header_length)},
    )


def _infer(
    model: ServedModel, body: bytes, header_length: str | None, settings: Settings
) -> tuple[bytes, int | None, int]:
    request = parse_request(body, header_length, settings.max_batch_grids)
    results = infer(model.policy, request.grids, request.road, settings.shield, request.scene)
    content, length = encode_response(model.name, model.version, request, results)
    return content, length, len(request.grids)


def _decoded(body: bytes, encoding: str | None, limit: int) -> bytes:
    """A gzip or deflate body (tritonclient's ``request_compression_algorithm``), bounded;
    ``encoding`` as ``check_encoding`` gives it (None: as it came)."""
    if encoding is None:
        return body
    decompressor = zlib.decompressobj(_DECOMPRESS[encoding])
    try:
        out = decompressor.decompress(body, limit + 1)
    except zlib.error as exc:
        raise InputError(f"the {encoding} body does not decompress: {exc}", 400) from None
    if len(out) > limit or decompressor.unconsumed_tail:
        raise InputError(f"the decompressed body exceeds the limit of {limit} bytes", 413)
    if not decompressor.eof:
        raise InputError(f"the {encoding} body is truncated", 400)
    return out


_infer_route("/models/{name}/infer")
_infer_route("/models/{name}/versions/{version}/infer")
