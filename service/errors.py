"""The JSON response class and the exception handlers: bad input is always a 4xx, never a 5xx."""

import logging
from typing import Any

import orjson
from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from starlette.responses import Response

from service.grids import InputError
from service.schemas import ErrorResponse

log = logging.getLogger("service")

#: Documented on every route that reads a body.
ERROR_RESPONSES: dict[int | str, dict[str, Any]] = {
    code: {"model": ErrorResponse, "description": text}
    for code, text in {
        400: "the body is not JSON",
        401: "missing or wrong X-API-Key",
        413: "body or batch over its limit",
        422: "wrong shape, type or value; detail names the position",
    }.items()
}


class NumpyJSONResponse(Response):
    """orjson straight from numpy arrays: no ``tolist`` and no pydantic pass on the hot path."""

    media_type = "application/json"

    def render(self, content: Any) -> bytes:
        return orjson.dumps(content, option=orjson.OPT_SERIALIZE_NUMPY)


def error(status_code: int, detail: str) -> NumpyJSONResponse:
    return NumpyJSONResponse({"detail": detail}, status_code=status_code)


async def _input_error(_: Request, exc: Exception) -> Response:
    assert isinstance(exc, InputError)
    return error(exc.status_code, exc.message)


async def _validation_error(_: Request, exc: Exception) -> Response:
    assert isinstance(exc, RequestValidationError)
    parts = [
        f"{'.'.join(str(p) for p in e.get('loc', ()))}: {e.get('msg', 'invalid')}"
        for e in exc.errors()
    ]
    return error(422, "; ".join(parts) or "invalid request")


async def _unexpected(request: Request, exc: Exception) -> Response:
    """Last resort: whatever a request managed to break is answered as its fault, and logged."""
    log.exception("unexpected error on %s %s", request.method, request.url.path)
    return error(400, f"the request could not be processed: {type(exc).__name__}: {exc}"[:500])


def install_error_handlers(app: FastAPI) -> None:
    app.add_exception_handler(InputError, _input_error)
    app.add_exception_handler(RequestValidationError, _validation_error)
    app.add_exception_handler(Exception, _unexpected)
