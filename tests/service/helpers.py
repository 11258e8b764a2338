"""Test helpers of the service: an in-process app with its lifespan, problem documents, the
pool's worker ids, and the installed ``camber`` command."""

from __future__ import annotations

import asyncio
import json
import subprocess
import sys
import time
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from pathlib import Path
from typing import Any

import httpx
from fastapi import FastAPI

from camberline.service.api.app import create_app
from camberline.service.api.settings import Settings
from camberline.service.compute import ComputePool
from camberline.service.problems import PROBLEM_JSON
from support.processes import pid_after


@asynccontextmanager
async def serve(**settings: Any) -> AsyncIterator[tuple[FastAPI, httpx.AsyncClient]]:
    """The app with ``settings`` overrides, started (pool up) and a client talking to it."""
    app = create_app(Settings(**settings))
    transport = httpx.ASGITransport(app=app)
    async with (
        app.router.lifespan_context(app),
        httpx.AsyncClient(transport=transport, base_url="http://test", timeout=60) as client,
    ):
        yield app, client


def problem(response: httpx.Response, status: int, code: str) -> dict[str, Any]:
    """Assert ``response`` is an RFC 9457 problem with ``status`` and ``code``; return it."""
    assert response.status_code == status, response.text
    assert response.headers["content-type"] == PROBLEM_JSON
    body = response.json()
    assert body["status"] == status
    assert body["code"] == code
    assert body["type"] == f"urn:camberline:problem:{code}"
    assert body["title"] and body["detail"]
    return body


async def worker_pids(pool: ComputePool, within_s: float = 10.0) -> list[int]:
    """Process ids of every worker: one task on each at once, each holding its worker long
    enough for the others to be handed theirs; asked again while a worker is being replaced
    (one worker then answers twice)."""
    deadline = time.monotonic() + within_s
    async with pool.reserve(pool.size):
        while True:
            pids = await asyncio.gather(
                *(pool.call(pid_after, 0.05) for _ in range(pool.size)))
            if len(set(pids)) == pool.size or time.monotonic() > deadline:
                return list(pids)


CAMBER = str(Path(sys.executable).with_name("camber"))


def camber(*args: str | Path) -> subprocess.CompletedProcess[str]:
    """Run the installed ``camber`` command."""
    return subprocess.run([CAMBER, *map(str, args)], capture_output=True, text=True,
                          timeout=120, check=False)


def result_lines(path: Path) -> dict[str, dict]:
    """The output's lines by file name (asserting each name appears once)."""
    parsed = [json.loads(line) for line in path.read_text().splitlines()]
    by_name = {line["file"]: line for line in parsed}
    assert len(by_name) == len(parsed)
    return by_name
