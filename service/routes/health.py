"""GET /healthz and GET /metrics: for orchestrators and Prometheus, never behind the API key."""

from fastapi import APIRouter
from starlette.responses import Response

from service.deps import MetricsDep, ModelsDep
from service.schemas import Health, HealthModel

router = APIRouter(tags=["health"])


@router.get(
    "/healthz", response_model=Health, summary="The models are loaded (each name and checksum)"
)
async def healthz(models: ModelsDep) -> Health:
    return Health(
        model_checksum=models.default.checksum,
        default=models.default_name,
        models=[HealthModel(name=m.name, checksum=m.checksum) for m in models],
    )


@router.get(
    "/metrics",
    response_class=Response,
    summary="Prometheus text: requests, latency histogram, batch sizes",
    responses={200: {"content": {"text/plain": {"schema": {"type": "string"}}}}},
)
async def metrics(metrics: MetricsDep) -> Response:
    text, content_type = metrics.exposition()
    return Response(text, media_type=content_type)
