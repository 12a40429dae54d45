"""The JSON response class and the error handling: bad input is a 4xx, a bug of ours a 500.

A request the client must fix (``InputError``, a body FastAPI could not validate, a missing key)
is answered with a 4xx whose ``detail`` names the problem. Anything else that escapes a route is
ours: ``InternalErrorMiddleware`` logs it with its traceback and a request id, and answers 500
with ``{"error": "internal error", "request_id": ...}`` and the same id in ``X-Request-ID``, so
that a client's report can be matched with the log line. It never passes a bug off as bad input.
"""

import logging
import re
import uuid
from typing import Any

import orjson
from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from starlette.requests import ClientDisconnect
from starlette.responses import Response
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from service.grids import InputError
from service.metrics import CLIENT_GONE
from service.schemas import ErrorResponse, InternalErrorResponse

log = logging.getLogger("service")

REQUEST_ID_HEADER = "X-Request-ID"
#: A client's (or a proxy's) own request id is kept when it looks like one; else one is made.
_CLIENT_REQUEST_ID = re.compile(r"[A-Za-z0-9._:-]{1,128}")

#: Documented on every route that reads a body.
ERROR_RESPONSES: dict[int | str, dict[str, Any]] = {
    code: {"model": ErrorResponse, "description": text}
    for code, text in {
        400: "the body is not JSON",
        401: "missing or wrong X-API-Key",
        404: "no served model of that name (GET /v1/models lists them)",
        408: "the body did not all arrive within body_timeout_s (the connection is closed)",
        413: "body or batch over its limit",
        422: "wrong shape, type or value; detail names the position",
    }.items()
}
ERROR_RESPONSES[500] = {
    "model": InternalErrorResponse,
    "description": f"a bug of the service, logged under request_id (also in {REQUEST_ID_HEADER})",
}


class NumpyJSONResponse(Response):
    """orjson straight from numpy arrays: no ``tolist`` and no pydantic pass on the hot path."""

    media_type = "application/json"

    def render(self, content: Any) -> bytes:
        return orjson.dumps(content, option=orjson.OPT_SERIALIZE_NUMPY)


def error(
    status_code: int, detail: str, headers: dict[str, str] | None = None
) -> NumpyJSONResponse:
    return NumpyJSONResponse({"detail": detail}, status_code=status_code, headers=headers)


async def _input_error(_: Request, exc: Exception) -> Response:
    assert isinstance(exc, InputError)
    return error(exc.status_code, exc.message, exc.headers)


async def _validation_error(_: Request, exc: Exception) -> Response:
    assert isinstance(exc, RequestValidationError)
    parts = [
        f"{'.'.join(str(p) for p in e.get('loc', ()))}: {e.get('msg', 'invalid')}"
        for e in exc.errors()
    ]
    return error(422, "; ".join(parts) or "invalid request")


def request_id(scope: Scope) -> str:
    """The client's ``X-Request-ID`` when it is a plain token, else a fresh one."""
    for name, value in scope.get("headers", ()):
        if name == b"x-request-id":
            text = value.decode("latin-1")
            if _CLIENT_REQUEST_ID.fullmatch(text):
                return text
            break
    return uuid.uuid4().hex


def _peer(scope: Scope) -> str:
    client = scope.get("client")
    return f"{client[0]}:{client[1]}" if client else "an unknown peer"


class InternalErrorMiddleware:
    """Pure ASGI, inside the metrics middleware (which then counts the 500): an exception that
    no handler claimed is a bug of ours, logged with its traceback and answered 500.

    The 4xx handlers run further in (Starlette's ``ExceptionMiddleware``), so what reaches this
    is never the client's fault. Once a response has started it cannot be replaced: the bug is
    logged and re-raised, and the server drops the connection.

    Except starlette's ``ClientDisconnect``: the client hung up before its body had all come,
    which is its own doing, not a bug. It is logged at info, nothing is answered (no one is
    there), and ``/metrics`` counts it under ``499``, never as a 5xx.
    """

    def __init__(self, app: ASGIApp):
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        started = False

        async def send_and_note(message: Message) -> None:
            nonlocal started
            if message["type"] == "http.response.start":
                started = True
            await send(message)

        try:
            await self.app(scope, receive, send_and_note)
        except ClientDisconnect:
            scope[CLIENT_GONE] = True
            log.info(
                "client hung up before its request was read, on %s %s from %s",
                scope["method"],
                scope["path"],
                _peer(scope),
            )
        except Exception:
            rid = request_id(scope)
            log.exception(
                "internal error, request_id=%s, on %s %s", rid, scope["method"], scope["path"]
            )
            if started:
                raise
            response = NumpyJSONResponse(
                {"error": "internal error", "request_id": rid},
                status_code=500,
                headers={REQUEST_ID_HEADER: rid},
            )
            await response(scope, receive, send)


def install_error_handlers(app: FastAPI) -> None:
    """The 4xx handlers; ``create_app`` adds ``InternalErrorMiddleware`` for everything else."""
    app.add_exception_handler(InputError, _input_error)
    app.add_exception_handler(RequestValidationError, _validation_error)
