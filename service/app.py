"""The app factory: settings in, a FastAPI app out; the models are loaded once, at start-up.

Importing this loads neither torch nor SUMO nor numba (``tests/test_imports.py``): the models
are read from their ``.npz`` exports with numpy, and numba's code loads at start-up.
"""

import logging
import time
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager

from fastapi import FastAPI

from agent.policy.policies import QPolicy
from agent.policy.shield import warm_up as warm_up_shield
from service.deps import document_api_key
from service.errors import InternalErrorMiddleware, install_error_handlers
from service.metrics import Metrics, MetricsMiddleware
from service.models import ServedModels, load_models
from service.routes import act, health, model, v2
from service.routes.docs import DOCS_URL, REDOC_URL, install_docs
from service.settings import Settings, get_settings

DESCRIPTION = """The Double-DQN freeway policy over HTTP: POST a 3 x 175 tile grid, get one of the
seven actions. Every shipped model is served by name (`?model=NAME`, `GET /v1/models`), and the
same through the Open Inference Protocol (KServe v2) under `/v2`. Bad input is answered with a
4xx whose `detail` (v2: `error`) names the problem; a bug of the service with a 500 and a
`request_id`, the same as in its log and the `X-Request-ID` header."""

#: uvicorn's own lifecycle logger: these lines come between its "Waiting for application
#: startup." and "Application startup complete.", in its format.
startup_log = logging.getLogger("uvicorn.error")


def compile_or_load() -> None:
    """The JSON parser and the supervisor's search and plan of the lane ahead compiled, or
    loaded from numba's cache (0.1-0.3 s), before any request. Cold (the first start after an
    install that did not run ``freeway warm-up``, or after ``make clean``) it compiles for tens
    of seconds: it says so.
    numba loads here, at start-up, not when the app is imported."""
    from agent.jitcache import cached_functions, cold
    from agent.policy import search
    from agent.policy.shield import plan_kernels
    from service import fastjson

    compiling = cold([*cached_functions([fastjson, search]), *plan_kernels()])
    if compiling:
        startup_log.info(
            "compiling the JSON parser and the supervisor's search into numba's cache (first "
            "start after an install, `make clean` or an edit of what it compiles; `freeway "
            "warm-up` does it ahead), "
            "~30 s on 2 busy cores"
        )
    t0 = time.perf_counter()
    fastjson.warm_up()
    warm_up_shield()
    if compiling:
        startup_log.info("compiled in %.1f s; the next start loads it", time.perf_counter() - t0)


def create_app(
    settings: Settings | None = None,
    policy: QPolicy | None = None,
    models: ServedModels | None = None,
) -> FastAPI:
    """``models`` lets a caller that already loaded them (``freeway serve``, which must report a
    bad model before uvicorn starts) hand them over instead of loading them twice; ``policy``
    stands for ``settings.model_path``'s (the shipped models are loaded beside it).

    For ``uvicorn --factory service.app:create_app`` the settings come from ``FREEWAY_*``.
    """
    settings = settings or get_settings()

    @asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        from threadpoolctl import threadpool_limits

        app.state.models = models or load_models(settings, policy)
        app.state.policy = app.state.models.default.policy  # the default model's
        compile_or_load()  # not per request
        # OpenBLAS's default threads stall a batch badly beside a busy core.
        with threadpool_limits(limits=settings.blas_threads, user_api="blas"):
            yield

    app = FastAPI(
        title="freeway-ddqn policy",
        description=DESCRIPTION,
        lifespan=lifespan,
        docs_url=None,  # install_docs: the same pages, their assets served here (offline)
        redoc_url=None,
    )
    app.state.settings = settings
    app.state.metrics = Metrics()
    # The action routes go straight into the app's route list: an included router is matched
    # twice per request in FastAPI 0.16x, a noticeable share of a single-grid request.
    app.router.routes.extend(act.router.routes)
    app.router.routes.extend(v2.infer_router.routes)
    for router in (model.router, health.router, v2.router):
        app.include_router(router)
    install_docs(app)
    install_error_handlers(app)
    document_api_key(app)
    # Included routers are resolved lazily by FastAPI, so their paths come from the schema.
    routes = frozenset(app.openapi()["paths"]) | {app.openapi_url or "", DOCS_URL, REDOC_URL}
    # Added first, so it runs inside the metrics middleware, which then counts its 500s.
    app.add_middleware(InternalErrorMiddleware)
    app.add_middleware(MetricsMiddleware, metrics=app.state.metrics, routes=routes)
    return app
