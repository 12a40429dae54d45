"""GET /healthz and GET /metrics: for orchestrators and Prometheus, never behind the API key."""

from fastapi import APIRouter
from prometheus_client import CONTENT_TYPE_LATEST, generate_latest
from starlette.responses import Response

from service.deps import MetricsDep, PolicyDep
from service.schemas import Health

router = APIRouter(tags=["health"])


@router.get("/healthz", response_model=Health, summary="The model is loaded and answering")
async def healthz(policy: PolicyDep) -> Health:
    return Health(model_checksum=str(policy.meta.get("checksum", "")))


@router.get(
    "/metrics",
    response_class=Response,
    summary="Prometheus text: requests, latency histogram, batch sizes",
    responses={200: {"content": {CONTENT_TYPE_LATEST: {"schema": {"type": "string"}}}}},
)
async def metrics(metrics: MetricsDep) -> Response:
    return Response(generate_latest(metrics.registry), media_type=CONTENT_TYPE_LATEST)
