"""The application factory: routes, error handlers, middleware, and the pool's lifespan."""

from __future__ import annotations

from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from importlib.metadata import version

from fastapi import FastAPI
from fastapi.middleware.cors import CORSMiddleware
from fastapi_offline import FastAPIOffline

from ..compute import ComputePool, worker
from ..problems import ServiceCode
from . import demo
from .body_limit import BodyLimitMiddleware
from .compare_page import install_compare_page
from .compare_routes import router as compare_router
from .errors import install_handlers
from .fast_path import CamberFastPath
from .json_route import large_bodies
from .metrics import Metrics, MetricsMiddleware
from .openapi import install_openapi
from .routes import router
from .settings import Settings
from .surface_page import install_surface_page
from .surface_routes import SURFACE_PATH
from .surface_routes import router as surface_router

__all__ = ["DOCS_ASSETS", "create_app"]

DOCS_ASSETS = "/docs/static"
"""Where the scripts and styles of ``/docs`` are served."""

_RETRYABLE = ", ".join(f"`{code}`" for code in ServiceCode if code.retryable)
DESCRIPTION = f"""\
Mean camber line (medial axis) of an airfoil by the distance-field method, with its section
parameters: chord, maximum camber and thickness and where they occur, thickness
distribution, leading edge radius and trailing edge thickness; and for a wing or blade
(stacked sections or a triangle mesh) the camber surface, with the section parameters along
the span; and a measured section (a scan: its scatter estimated and fitted) against its
nominal.

Errors are `application/problem+json` (RFC 9457) with a stable `code`. Codes 503
({_RETRYABLE}) carry `Retry-After` and may be retried.

Every request is bounded before it reaches an endpoint: a request line and headers over the
service's limit are answered 431 `{ServiceCode.HEADERS_TOO_LARGE}`, headers that take too long
408 `{ServiceCode.HEADER_TIMEOUT}`, a body that takes too long 408
`{ServiceCode.BODY_TIMEOUT}`, a connection past the service's limit of open ones 503
`{ServiceCode.TOO_MANY_CONNECTIONS}`, and a request that is not valid HTTP/1.1 (a bad header
byte, a `Content-Length` beside chunked encoding) 400 `{ServiceCode.BAD_REQUEST}`; each of
these closes the connection.
"""


def create_app(settings: Settings | None = None) -> FastAPI:
    """A ready-to-serve app; the compute pool starts and stops with its lifespan."""
    settings = settings or Settings()
    metrics = Metrics()

    @asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        pool = ComputePool(settings.workers, capacity=settings.capacity,
                           timeout=settings.task_timeout_s, initializer=worker.initialize,
                           preload=worker.PRELOAD, on_restart=metrics.worker_restarted)
        metrics.queue_depth.set_function(lambda: pool.queue_depth)
        async with pool:
            app.state.pool = pool
            yield

    # The docs page's scripts and styles are served from a package, not fetched from a CDN:
    # /docs works where the service has no internet. (ReDoc's page would still fetch its
    # logo from its makers: it is not served.)
    app = FastAPIOffline(title="Camber line service", version=version("camberline"),
                         description=DESCRIPTION, lifespan=lifespan, static_url=DOCS_ASSETS,
                         redoc_url=None)
    app.state.settings = settings
    app.state.limits = settings.limits()
    app.state.metrics = metrics
    app.state.large_bodies = large_bodies()
    app.include_router(router)
    app.include_router(surface_router)
    app.include_router(compare_router)
    demo.install_demo(app, settings.max_resolution)
    install_surface_page(app, settings.max_resolution)
    install_compare_page(app)
    install_handlers(app)
    install_openapi(app)
    # Added innermost first: metrics see every answer, CORS headers reach the 413s too, and
    # the hot endpoint's common requests are answered below the body limit, without routing.
    app.add_middleware(CamberFastPath)
    app.add_middleware(BodyLimitMiddleware, max_bytes=settings.max_body_bytes,
                       timeout_s=settings.body_timeout_s,
                       path_limits={SURFACE_PATH: settings.max_mesh_bytes})
    if settings.cors_origins:
        app.add_middleware(CORSMiddleware, allow_origins=settings.cors_origins,
                           allow_methods=["GET", "POST"], allow_headers=["*"],
                           expose_headers=["Retry-After"])
    app.add_middleware(MetricsMiddleware, metrics=metrics, routes=app.routes)
    return app
