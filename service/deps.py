"""Dependencies as ``Annotated`` aliases: the loaded models, the settings, the metrics.

The action routes are the hot path and take the bare ``Request`` instead, calling
``action_call``: FastAPI's solving of even one dependency with a security header is a sizeable
share of a single-grid request. ``document_api_key`` puts the key back into the OpenAPI schema.
"""

import asyncio
import secrets
from dataclasses import dataclass
from typing import Annotated

from fastapi import Depends, FastAPI, HTTPException, Request

from agent.contract.wire import WIRE_FIELDS
from agent.policy.policies import QPolicy
from service.grids import InputError
from service.metrics import Metrics
from service.models import ServedModel, ServedModels
from service.settings import Settings

API_KEY_HEADER = "X-API-Key"
API_KEY_SCHEME = "APIKeyHeader"
#: ``openapi_extra`` of a route that ``action_call`` guards.
REQUIRES_API_KEY = {"security": [{API_KEY_SCHEME: []}]}
#: The query parameters a route reads; any other, or one given twice, is a 400 naming it.
MODEL_QUERY = frozenset({"model"})
ACT_QUERY = frozenset({"model", "shield", *WIRE_FIELDS})
NO_QUERY: frozenset[str] = frozenset()


async def get_app_settings(request: Request) -> Settings:
    return request.app.state.settings


async def get_policy(request: Request) -> QPolicy:
    """The default model's policy."""
    return request.app.state.models.default.policy


async def get_models(request: Request) -> ServedModels:
    return request.app.state.models


async def get_model(request: Request) -> ServedModel:
    """The model ``?model=NAME`` names, else the default."""
    return model_of(request)


async def get_metrics(request: Request) -> Metrics:
    return request.app.state.metrics


SettingsDep = Annotated[Settings, Depends(get_app_settings)]
PolicyDep = Annotated[QPolicy, Depends(get_policy)]
ModelsDep = Annotated[ServedModels, Depends(get_models)]
ModelDep = Annotated[ServedModel, Depends(get_model)]
MetricsDep = Annotated[Metrics, Depends(get_metrics)]


@dataclass(frozen=True, slots=True)
class ActionCall:
    """Everything an action route needs, gathered by ``action_call``."""

    policy: QPolicy
    settings: Settings
    metrics: Metrics
    body: bytes
    content_type: str
    model: ServedModel


def model_of(request: Request, allowed: frozenset[str] = MODEL_QUERY) -> ServedModel:
    """``?model=NAME``'s model (404 for a name not served), the default without one; the
    query may hold only the ``allowed`` parameters, each once."""
    models: ServedModels = request.app.state.models
    if not request.scope.get("query_string"):  # the usual request: no parsing at all
        return models.default
    check_query(request, allowed)
    return models.get(request.query_params.get("model"))


def check_query(request: Request, allowed: frozenset[str]) -> None:
    """A 400 naming a query parameter the route does not read, or one given more than once
    (``shield=true&shield=false`` would otherwise mean whichever the parser kept)."""
    if not request.scope.get("query_string"):
        return
    names = [name for name, _ in request.query_params.multi_items()]
    unknown = sorted({name for name in names if name not in allowed})
    if unknown:
        takes = ", ".join(sorted(allowed)) if allowed else "none"
        raise InputError(
            f"unknown query parameter {', '.join(repr(n[:40]) for n in unknown[:5])}; "
            f"this route takes {takes}",
            400,
        )
    repeated = sorted({name for name in names if names.count(name) > 1})
    if repeated:
        raise InputError(
            f"query parameter {', '.join(map(repr, repeated))} is given more than once; "
            "give each once",
            400,
        )


def check_encoding(request: Request, accepted: tuple[str, ...] = ()) -> str | None:
    """The body's ``Content-Encoding`` (None for none or ``identity``); one not in ``accepted``
    is a 415 that names it, rather than its bytes being read as JSON."""
    encoding = request.headers.get("content-encoding")
    if encoding is None or encoding.strip().lower() in ("", "identity"):
        return None
    if encoding.strip().lower() not in accepted:
        takes = (
            f"this route takes {', '.join(accepted)} or none"
            if accepted
            else (
                "send the body uncompressed (POST /v2/models/{name}/infer takes gzip and deflate)"
            )
        )
        raise InputError(f"Content-Encoding {encoding[:20]!r} is not supported: {takes}", 415)
    return encoding.strip().lower()


async def action_call(request: Request) -> ActionCall:
    """Check the key, pick the model, then read the body within its limit."""
    state = request.app.state
    check_api_key(state.settings, request.headers.get(API_KEY_HEADER))
    model = model_of(request, ACT_QUERY)
    check_encoding(request)
    body = await read_body(request, state.settings.max_body_bytes, state.settings.body_timeout_s)
    content_type = request.headers.get("content-type", "")
    return ActionCall(model.policy, state.settings, state.metrics, body, content_type, model)


def document_api_key(app: FastAPI) -> None:
    """Declare the key's scheme in the app's (cached) OpenAPI schema."""
    components = app.openapi().setdefault("components", {})
    components.setdefault("securitySchemes", {})[API_KEY_SCHEME] = {
        "type": "apiKey",
        "in": "header",
        "name": API_KEY_HEADER,
        "description": "required on /v1/act* and /v2/models/*/infer when the service has "
        "FREEWAY_API_KEY set",
    }


def check_api_key(settings: Settings, key: str | None) -> None:
    """Constant-time comparison; no key configured means an open (loopback) service."""
    if settings.api_key is None:
        return
    expected = settings.api_key.get_secret_value().encode()
    if key is None or not secrets.compare_digest(key.encode(), expected):
        raise HTTPException(
            401,
            f"missing or wrong {API_KEY_HEADER} header",
            headers={"WWW-Authenticate": API_KEY_HEADER},
        )


async def read_body(request: Request, limit: int, timeout_s: float) -> bytes:
    """The body, refused once it passes ``limit`` bytes (declared or streamed), or 408 when it
    has not all arrived ``timeout_s`` seconds after the route began to read it (a client that
    stops sending, or trickles, would otherwise hold its connection and its memory for ever).

    A client that hangs up meanwhile raises starlette's ``ClientDisconnect``, which
    ``InternalErrorMiddleware`` logs at info as the client's doing.
    """
    declared = request.headers.get("content-length", "")
    if declared.isdigit() and int(declared) > limit:
        raise InputError(f"the body has {declared} bytes; the limit is {limit}", 413)
    chunks, size = [], 0
    try:
        async with asyncio.timeout(timeout_s):
            async for chunk in request.stream():
                size += len(chunk)
                if size > limit:
                    raise InputError(f"the body exceeds the limit of {limit} bytes", 413)
                chunks.append(chunk)
    except TimeoutError:
        raise InputError(
            f"the body did not arrive within {timeout_s:g} s ({size} bytes came); "
            "the limit is FREEWAY_BODY_TIMEOUT_S",
            408,
            headers={"Connection": "close"},
        ) from None
    return b"".join(chunks)
