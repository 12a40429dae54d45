"""POST /v1/act and /v1/act/batch: grids in, the best feasible actions out (shield.decide).

``?model=NAME`` picks one of the served models (``GET /v1/models``); without it, the default.
``?shield=true`` (with the road's values, :mod:`service.shielding`) puts rl-shield's supervisor
over it: the action may then be 7, the emergency brake, or 8-13, its lighter steps
(``GET /v1/model``'s ``supervisor_actions``), and the answer adds the network's own choice
(``proposed``).
"""

from collections.abc import Callable, Coroutine
from typing import Any

import numpy as np
from fastapi import APIRouter, Request, Response
from fastapi.concurrency import run_in_threadpool
from fastapi.routing import APIRoute
from pydantic import BaseModel

from agent.contract import ACTION_NAMES
from agent.contract.actions import SUPERVISOR_ACTION_NAMES
from agent.contract.road import RoadContext
from agent.contract.sensing import SensedScene
from agent.policy.policies import QPolicy
from agent.policy.shield import ShieldConfig, decide
from service.deps import REQUIRES_API_KEY, action_call
from service.errors import ERROR_RESPONSES, NumpyJSONResponse
from service.grids import SIZE, grid_from_body, grids_from_body, grids_from_octets
from service.schemas import ActRequest, ActResponse, BatchActRequest, BatchActResponse
from service.shielding import QUERY_PARAMETERS, query_road, scene_from

OCTET_STREAM = "application/octet-stream"
#: Bodies above this are decoded and evaluated in a worker thread, keeping the event loop free.
INLINE_BODY_BYTES = 64 * 1024


class RawRoute(APIRoute):
    """A route whose endpoint takes the bare ``Request`` and returns its own ``Response``.

    FastAPI still documents it (body, answers, key: ``openapi_extra``); ``get_route_handler``,
    FastAPI's hook for custom request handling, hands the endpoint to Starlette as it is,
    skipping the dependency solving and response-model plumbing that such an endpoint never
    uses, a sizeable share of a single-grid request.
    """

    def get_route_handler(self) -> Callable[[Request], Coroutine[Any, Any, Response]]:
        return self.endpoint


router = APIRouter(
    prefix="/v1/act",
    tags=["act"],
    responses=ERROR_RESPONSES,
    route_class=RawRoute,
)


def _body_doc(model: type[BaseModel], binary: bool = False) -> dict[str, Any]:
    """OpenAPI for a route that reads raw bytes (FastAPI cannot infer the body) behind the key."""
    content: dict[str, Any] = {"application/json": {"schema": model.model_json_schema()}}
    if binary:
        content[OCTET_STREAM] = {
            "schema": {
                "type": "string",
                "format": "binary",
                "description": f"N x {SIZE} little-endian float32, grid after grid (row-major)",
            }
        }
    return {
        "parameters": [MODEL_PARAMETER, *QUERY_PARAMETERS],
        "requestBody": {"required": True, "content": content},
        **REQUIRES_API_KEY,
    }


#: ``?model=NAME``, as the OpenAPI document shows it (the raw routes read it themselves).
MODEL_PARAMETER: dict[str, Any] = {
    "name": "model",
    "in": "query",
    "required": False,
    "schema": {"type": "string"},
    "description": "the served model to ask (GET /v1/models); default: the service's default "
    "(freeway unless it was started with another)",
}


@router.post(
    "",
    response_model=ActResponse,
    summary="The best feasible action for one grid, with the Q-values of all seven",
    openapi_extra=_body_doc(ActRequest),
)
async def act(request: Request) -> NumpyJSONResponse:
    call = await action_call(request)
    grids = grid_from_body(call.body)[None]
    d = decide(
        call.policy, grids, _road(request, 1), call.settings.shield, scene=_scene(request, 1)
    )
    action = int(d.actions[0])
    if d.safe is None:  # the best *feasible* action, as in-process
        return NumpyJSONResponse(
            {"action": action, "name": ACTION_NAMES[action], "q_values": d.q_values[0]}
        )
    return NumpyJSONResponse(
        {
            "action": action,
            "name": SUPERVISOR_ACTION_NAMES[action],
            "q_values": d.q_values[0],
            "proposed": int(d.proposed[0]),
            "safe": d.safe[0].tolist(),
        }
    )


def _road(request: Request, n: int) -> RoadContext | None:
    """The supervisor's context from the query (``?shield=true&...``), None without it."""
    if not request.scope.get("query_string"):
        return None
    return query_road(request.query_params, n)


def _scene(request: Request, n: int) -> SensedScene | None:
    """The list sensor's scene from the query (with ``shield=true``: :func:`_road` refuses it
    without), None without it."""
    if not request.scope.get("query_string"):
        return None
    return scene_from(request.query_params, n, "query")


def _batch_actions(
    body: bytes, binary: bool, limit: int, policy: QPolicy, shield: ShieldConfig, request: Request
) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """The actions, and where the supervisor decided the network's proposals and which
    decisions found no safe high-level action."""
    grids = grids_from_octets(body, limit) if binary else grids_from_body(body, limit)
    n = len(grids)
    d = decide(policy, grids, _road(request, n), shield, scene=_scene(request, n))
    if d.safe is None:
        return d.actions, {}
    return d.actions, {"proposed": d.proposed, "emergency": d.emergency}


@router.post(
    "/batch",
    response_model=BatchActResponse,
    summary="Greedy actions for many grids (JSON, or float32 as application/octet-stream)",
    openapi_extra=_body_doc(BatchActRequest, binary=True),
)
async def act_batch(request: Request) -> NumpyJSONResponse:
    call = await action_call(request)
    binary = call.content_type.startswith(OCTET_STREAM)
    settings = call.settings
    job = (call.body, binary, settings.max_batch_grids, call.policy, settings.shield, request)
    if len(call.body) <= INLINE_BODY_BYTES:
        actions, why = _batch_actions(*job)
    else:
        actions, why = await run_in_threadpool(_batch_actions, *job)
    call.metrics.batch_grids.observe(len(actions))
    names = [SUPERVISOR_ACTION_NAMES[a] for a in actions.tolist()]
    return NumpyJSONResponse({"actions": actions, "names": names, **why})
