"""The Prometheus endpoint and the request-counting middleware."""

from __future__ import annotations

import httpx
import pytest
from fastapi import APIRouter

from camberline.service.api.app import create_app
from support.sections import naca_points

from ..helpers import serve

pytestmark = pytest.mark.anyio

NACA4412 = naca_points("4412")


async def test_metrics(client: httpx.AsyncClient) -> None:
    await client.post("/v1/camber", json={"points": NACA4412})
    await client.post("/v1/camber", json={"points": NACA4412[:2]})
    await client.get("/wp-login.php")
    response = await client.get("/metrics")
    assert response.headers["content-type"].startswith("text/plain")
    text = response.text
    assert 'camber_http_requests_total{method="POST",route="/v1/camber",status="200"} 1.0' in text
    assert 'camber_http_requests_total{method="POST",route="/v1/camber",status="422"} 1.0' in text
    assert 'camber_http_requests_total{method="GET",route="unmatched",status="404"} 1.0' in text
    assert ('camber_http_request_duration_seconds_count{method="POST",route="/v1/camber"} 2.0'
            in text)
    assert "camber_pool_queue_depth 0.0" in text
    assert "# TYPE camber_worker_restarts_total counter" in text


async def test_answers_before_routing_keep_their_route() -> None:
    async with serve(max_body_bytes=100) as (_, client):
        await client.post("/v1/camber", json={"points": NACA4412})
        text = (await client.get("/metrics")).text
    assert 'camber_http_requests_total{method="POST",route="/v1/camber",status="413"} 1.0' in text


async def test_each_app_has_its_own_registry() -> None:
    async with serve() as (_, first), serve() as (_, second):
        await first.get("/healthz")
        text = (await second.get("/metrics")).text
    assert 'route="/healthz"' not in text


async def test_routes_are_read_from_the_app() -> None:
    # A router included after the app was made, with a path parameter: labelled all the same.
    app = create_app()
    extra = APIRouter(prefix="/v2")

    @extra.get("/items/{item}")
    async def item(item: int) -> int:
        return item

    app.include_router(extra)
    transport = httpx.ASGITransport(app=app)
    async with httpx.AsyncClient(transport=transport, base_url="http://test") as client:
        assert (await client.get("/v2/items/7")).json() == 7
        await client.get("/static/style.css")
        await client.get("/docs")
        text = (await client.get("/metrics")).text
    assert 'route="/v2/items/{item}",status="200"' in text
    assert 'route="/static",status="200"' in text
    assert 'route="/docs",status="200"' in text
    assert "unmatched" not in text
