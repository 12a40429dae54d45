"""GET /v1/model: what is being served, so that clients can check they talk to the right model."""

import math
from typing import Any

from fastapi import APIRouter

from agent.contract import ACTION_NAMES, GridSpec
from service.deps import PolicyDep, SettingsDep
from service.schemas import GridInfo, Limits, ModelInfo

router = APIRouter(prefix="/v1/model", tags=["model"])

#: Meta keys shown in their own fields; the rest is training provenance.
_OWN_FIELDS = {"format", "grid", "actions", "checksum", "git_commit", "input_encoding"}


@router.get("", response_model=ModelInfo, summary="Grid, actions, checksum and provenance")
async def model_info(policy: PolicyDep, settings: SettingsDep) -> ModelInfo:
    meta, spec = policy.meta, GridSpec()
    return ModelInfo(
        grid=GridInfo(shape=spec.shape, size=spec.size, **spec.as_dict()),
        actions=list(ACTION_NAMES),
        checksum=str(meta.get("checksum", "")),
        format=str(meta.get("format", "")),
        git_commit=meta.get("git_commit"),
        input_encoding=policy.encoding,
        provenance={k: _json_safe(v) for k, v in meta.items() if k not in _OWN_FIELDS},
        limits=Limits(
            max_batch_grids=settings.max_batch_grids, max_body_bytes=settings.max_body_bytes
        ),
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
