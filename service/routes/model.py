"""GET /v1/model and /v1/models: what is served, so that clients can check they talk to the
right model (``?model=NAME``; the default without it)."""

import math
from typing import Any

from fastapi import APIRouter

from agent.contract import ACTION_NAMES, GridSpec
from agent.contract.actions import SUPERVISOR_ACTION_NAMES
from service.deps import ModelDep, ModelsDep, SettingsDep
from service.errors import ERROR_RESPONSES
from service.routes.act import MODEL_PARAMETER
from service.schemas import GridInfo, Limits, ModelInfo, ModelList, ModelSummary

router = APIRouter(prefix="/v1", tags=["model"])

#: Meta keys shown in their own fields; the rest is training provenance.
_OWN_FIELDS = {"format", "grid", "actions", "checksum", "git_commit", "input_encoding"}


@router.get(
    "/model",
    response_model=ModelInfo,
    summary="Grid, actions, checksum and provenance of one served model (?model=NAME)",
    responses={404: ERROR_RESPONSES[404]},
    openapi_extra={"parameters": [MODEL_PARAMETER]},
)
async def model_info(model: ModelDep, models: ModelsDep, settings: SettingsDep) -> ModelInfo:
    policy = model.policy
    meta, spec = policy.meta, GridSpec()
    return ModelInfo(
        name=model.name,
        version=model.version,
        default=model.name == models.default_name,
        grid=GridInfo(shape=spec.shape, size=spec.size, **spec.as_dict()),
        actions=list(ACTION_NAMES),
        supervisor_actions=list(SUPERVISOR_ACTION_NAMES),
        checksum=model.checksum,
        format=str(meta.get("format", "")),
        git_commit=meta.get("git_commit"),
        input_encoding=policy.encoding,
        provenance={k: _json_safe(v) for k, v in meta.items() if k not in _OWN_FIELDS},
        limits=Limits(
            max_batch_grids=settings.max_batch_grids, max_body_bytes=settings.max_body_bytes
        ),
    )


@router.get("/models", response_model=ModelList, summary="Every served model, by name")
async def model_list(models: ModelsDep) -> ModelList:
    return ModelList(
        default=models.default_name,
        models=[
            ModelSummary(
                name=m.name,
                version=m.version,
                checksum=m.checksum,
                input_encoding=m.policy.encoding,
                source=m.source,
                default=m.name == models.default_name,
            )
            for m in models
        ],
    )


def _json_safe(value: Any) -> Any:
    """Checkpoint meta may hold tensors or NaN; JSON gets plain values (or their text)."""
    if isinstance(value, dict):
        return {str(k): _json_safe(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_json_safe(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if value is None or isinstance(value, str | int | float | bool):
        return value
    return str(value)
