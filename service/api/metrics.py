"""Prometheus metrics: one registry per app, and the middleware that counts requests."""

from __future__ import annotations

import re
import time
from collections.abc import Sequence

from fastapi.routing import iter_route_contexts
from prometheus_client import CollectorRegistry, Counter, Gauge, Histogram, generate_latest
from starlette.routing import BaseRoute
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from ..compute import Restart
from ..problems import ServiceCode

__all__ = ["Metrics", "MetricsMiddleware"]

_LATENCY_BUCKETS = (0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1.0, 2.5, 5.0, 10.0, 30.0)


class Metrics:
    """The service's metrics, in a registry of their own so that apps do not share them."""

    def __init__(self) -> None:
        self.registry = CollectorRegistry()
        self.requests = Counter(
            "camber_http_requests", "HTTP requests answered.", ["method", "route", "status"],
            registry=self.registry,
        )
        self.latency = Histogram(
            "camber_http_request_duration_seconds", "Time to answer an HTTP request.",
            ["method", "route"], buckets=_LATENCY_BUCKETS, registry=self.registry,
        )
        self.queue_depth = Gauge(
            "camber_pool_queue_depth", "Admitted computations waiting for a free worker.",
            registry=self.registry,
        )
        self.worker_restarts = Counter(
            "camber_worker_restarts",
            "Workers replaced, by reason: timeout, lost (died during a task), cancelled "
            "(client went away), rebuilt (died while idle).",
            ["reason"], registry=self.registry,
        )
        self.refused = Counter(
            "camber_http_refused",
            "Connections answered and closed below the app, by code: headers_too_large, "
            "header_timeout, too_many_connections.",
            ["code"], registry=self.registry,
        )

    def connection_refused(self, code: ServiceCode) -> None:
        """Count one connection refused below the app (the protocol's ``on_refusal`` hook)."""
        self.refused.labels(code=code).inc()

    def worker_restarted(self, reason: Restart) -> None:
        """Count one worker replaced (the pool's ``on_restart`` hook)."""
        self.worker_restarts.labels(reason=reason).inc()

    def render(self) -> bytes:
        """The Prometheus text exposition of every metric."""
        return generate_latest(self.registry)


class MetricsMiddleware:
    """Count and time every HTTP request, labelled by route.

    ``routes`` are the app's, read when the middleware is built, that is when the app starts
    serving: every router included by then counts. A path none of them matches is labelled
    ``unmatched``, so that scanners cannot blow up the label cardinality. The label comes
    from the request path rather than from routing, so requests answered before routing
    (413) keep their route.
    """

    def __init__(self, app: ASGIApp, metrics: Metrics, routes: Sequence[BaseRoute]) -> None:
        self.app = app
        self.metrics = metrics
        self._paths: set[str] = set()
        # Paths with parameters, and mounted apps: labelled by their template or prefix.
        self._patterns: list[tuple[re.Pattern[str], str]] = []
        # FastAPI keeps an included router as one entry; its contexts are the routes in it.
        for route in iter_route_contexts(routes):
            if route.param_convertors:
                self._patterns.append((route.path_regex, route.path))
            else:
                self._paths.add(route.path)

    def route(self, path: str) -> str:
        """The label of a request for ``path``."""
        if path in self._paths:
            return path
        return next((label for pattern, label in self._patterns if pattern.match(path)),
                    "unmatched")

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        started = time.perf_counter()
        status = 500  # what the client sees if the app raises before answering

        async def record_status(message: Message) -> None:
            nonlocal status
            if message["type"] == "http.response.start":
                status = message["status"]
            await send(message)

        try:
            await self.app(scope, receive, record_status)
        finally:
            route = self.route(scope["path"])
            self.metrics.requests.labels(scope["method"], route, str(status)).inc()
            self.metrics.latency.labels(scope["method"], route).observe(
                time.perf_counter() - started
            )
