"""Prometheus metrics, one registry per app so that several apps can live in one process.

prometheus_client (33 modules, its HTTP servers among them) loads with the first app made, not
when ``service.app`` is imported.
"""

import re
import time
from typing import Any

from starlette.types import ASGIApp, Message, Receive, Scope, Send

LATENCY_BUCKETS_S = (0.0002, 0.0005, 0.001, 0.002, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 1.0, 5.0)
BATCH_BUCKETS = tuple(float(2**k) for k in range(13))
#: The scope key ``service.errors.InternalErrorMiddleware`` sets when the client hung up before
#: its answer; the request is then counted under status ``CLIENT_CLOSED``.
CLIENT_GONE = "freeway.client_gone"
#: nginx's code for "the client closed the request": nothing was answered, and it is no 5xx.
CLIENT_CLOSED = "499"


class Metrics:
    """One app's requests, latency and batch sizes, in a registry of its own."""

    def __init__(self) -> None:
        from prometheus_client import CollectorRegistry, Counter, Histogram

        self.registry = CollectorRegistry()
        self.requests = Counter(
            "freeway_http_requests",
            "HTTP requests by route and status code",
            ["route", "status"],
            registry=self.registry,
        )
        self.latency = Histogram(
            "freeway_http_request_duration_seconds",
            "time from request to the end of the response, by route",
            ["route"],
            buckets=LATENCY_BUCKETS_S,
            registry=self.registry,
        )
        self._children: dict[tuple[str, str], tuple[Any, Any]] = {}
        self.batch_grids = Histogram(
            "freeway_batch_grids",
            "grids per accepted POST /v1/act/batch",
            buckets=BATCH_BUCKETS,
            registry=self.registry,
        )
        self.infer_grids = Histogram(
            "freeway_v2_infer_grids",
            "grids per accepted POST /v2/models/{name}/infer",
            buckets=BATCH_BUCKETS,
            registry=self.registry,
        )

    def exposition(self) -> tuple[bytes, str]:
        """The registry in Prometheus' text format, and its content type."""
        from prometheus_client import CONTENT_TYPE_LATEST, generate_latest

        return generate_latest(self.registry), CONTENT_TYPE_LATEST

    def observe(self, route: str, status: str, seconds: float) -> None:
        """Label lookups take a lock and a tuple hash each: keep the children once made."""
        children = self._children.get((route, status))
        if children is None:
            children = self.requests.labels(route, status), self.latency.labels(route)
            self._children[(route, status)] = children
        children[0].inc()
        children[1].observe(seconds)


#: A v2 model path, labelled by its template so that model names do not grow the label set.
_V2_MODEL_PATH = re.compile(r"/v2/models/[^/]+(/versions/[^/]+)?(/ready|/infer)?")


def route_label(path: str, routes: frozenset[str]) -> str:
    """The route a path belongs to: itself if the app has it, a v2 model path's template, or
    ``other``."""
    if path in routes:
        return path
    match = _V2_MODEL_PATH.fullmatch(path)
    if match is None:
        return "other"
    version = "/versions/{version}" if match.group(1) else ""
    return f"/v2/models/{{name}}{version}{match.group(2) or ''}"


class MetricsMiddleware:
    """Pure ASGI (no per-request task, unlike BaseHTTPMiddleware): counts and times every request.

    Unknown paths are counted as ``other`` so that scanners cannot grow the label set.
    """

    def __init__(self, app: ASGIApp, metrics: Metrics, routes: frozenset[str]):
        self.app, self.metrics, self.routes = app, metrics, routes

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        start = time.perf_counter()
        status = "error"

        async def send_and_record(message: Message) -> None:
            nonlocal status
            if message["type"] == "http.response.start":
                status = str(message["status"])
            await send(message)

        route = route_label(scope["path"], self.routes)
        try:
            await self.app(scope, receive, send_and_record)
        finally:
            if scope.get(CLIENT_GONE) and status == "error":
                status = CLIENT_CLOSED
            self.metrics.observe(route, status, time.perf_counter() - start)
