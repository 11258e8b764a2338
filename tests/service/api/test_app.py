"""The app factory: lifespan, middleware configuration."""

from __future__ import annotations

import asyncio

import httpx
import pytest

from camberline.service.api.app import create_app
from camberline.service.api.settings import Settings
from support.processes import alive
from support.sections import naca_points

from ..helpers import problem, serve, worker_pids

pytestmark = pytest.mark.anyio

NACA4412 = naca_points("4412")


async def test_lifespan_starts_and_stops_the_pool() -> None:
    async with serve(workers=3) as (app, client):
        pids = await worker_pids(app.state.pool)
        assert len(set(pids)) == 3
        assert (await client.get("/readyz")).status_code == 200
    await asyncio.sleep(0.2)
    assert not any(alive(pid) for pid in pids)


def test_creating_the_app_starts_nothing() -> None:
    app = create_app(Settings(workers=1))
    assert not hasattr(app.state, "pool")
    assert app.state.settings.workers == 1


async def test_cors() -> None:
    async with serve(cors_origins=["https://ui.example"]) as (_, client):
        preflight = await client.options("/v1/camber", headers={
            "origin": "https://ui.example", "access-control-request-method": "POST",
            "access-control-request-headers": "content-type"})
        assert preflight.status_code == 200
        assert preflight.headers["access-control-allow-origin"] == "https://ui.example"
        assert "POST" in preflight.headers["access-control-allow-methods"]
        refused = await client.options("/v1/camber", headers={
            "origin": "https://evil.example", "access-control-request-method": "POST"})
        assert refused.status_code == 400
        assert "access-control-allow-origin" not in refused.headers
        failed = await client.post("/v1/camber", json={"points": NACA4412[:2]},
                                   headers={"origin": "https://ui.example"})
        assert failed.headers["access-control-allow-origin"] == "https://ui.example"
        assert "retry-after" in failed.headers["access-control-expose-headers"].lower()


async def test_no_cors_by_default(client: httpx.AsyncClient) -> None:
    preflight = await client.options("/v1/camber", headers={
        "origin": "https://ui.example", "access-control-request-method": "POST"})
    problem(preflight, 405, "method_not_allowed")
