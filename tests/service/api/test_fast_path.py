"""The hot endpoint's fast path answers as the route does: every kind of body, sent to an app
with it and to one without, gets the same status, media type and document."""

from __future__ import annotations

from collections.abc import AsyncIterator
from typing import Any

import httpx
import orjson
import pytest

from camberline.service.api.fast_path import CamberFastPath
from support.sections import naca_points

from ..helpers import serve

pytestmark = pytest.mark.anyio

POINTS = naca_points("4412", 60)
BODIES: list[tuple[str, Any]] = [
    ("points", {"points": POINTS}),
    ("dat", {"dat": "NACA 4412\n" + "".join(f"{x} {y}\n" for x, y in POINTS)}),
    ("options", {"points": POINTS, "options": {"convention": "chord-normal", "stations": [0.5],
                                               "images": ["ridge"], "contour": True}}),
    ("blade", {"points": POINTS, "options": {"blade": {"pitch": 0.9}}}),
    ("few points", {"points": POINTS[:3]}),
    ("integers", {"points": [[int(x > 0.5), 0] for x, _ in POINTS]}),
    ("strings", {"points": [[str(x), y] for x, y in POINTS]}),
    ("ragged", {"points": [*POINTS[:-1], [1.0]]}),
    ("both sources", {"points": POINTS, "dat": "x"}),
    ("no source", {}),
    ("unknown field", {"points": POINTS, "colour": "red"}),
    ("a list", [POINTS]),
    ("out of range", {"points": POINTS, "options": {"resolution": 8}}),
    ("plain chord-normal", {"points": POINTS,
                            "options": {"plain": True, "convention": "chord-normal"}}),
    ("bad choice", {"points": POINTS, "options": {"method": "exact"}}),
    ("self-crossing", {"points": [[0, 0], [1, 1], [1, 0], [0, 1]] * 3}),
]
RAW: list[tuple[str, bytes, str]] = [
    ("NaN", b'{"points": [[NaN, 0.0]]}', "application/json"),
    ("not JSON", b'{"points": [[0.0, 0.0]', "application/json"),
    ("null", b"null", "application/json"),
    ("suffix media type", orjson.dumps({"points": POINTS}), "application/merge-patch+json"),
    ("text", orjson.dumps({"points": POINTS}), "text/plain"),
]


@pytest.fixture(scope="module")
def anyio_backend() -> str:
    return "asyncio"


@pytest.fixture(scope="module")
async def clients() -> AsyncIterator[tuple[httpx.AsyncClient, httpx.AsyncClient]]:
    async with serve() as (_, fast), serve() as (route_app, route):
        # The other app without its fast path: every request goes to the route.
        route_app.user_middleware = [middleware for middleware in route_app.user_middleware
                                     if middleware.cls is not CamberFastPath]
        route_app.middleware_stack = None
        yield fast, route


def alike(fast: httpx.Response, route: httpx.Response) -> None:
    assert (fast.status_code, fast.headers["content-type"]) == (
        route.status_code, route.headers["content-type"])
    ours, theirs = fast.json(), route.json()
    for answer in (ours, theirs):
        if isinstance(answer, dict) and "timings_ms" in answer:
            answer["timings_ms"] = sorted(answer["timings_ms"])  # the stages, not the times
    assert ours == theirs


@pytest.mark.parametrize("body", [body for _, body in BODIES], ids=[name for name, _ in BODIES])
async def test_a_json_body_is_answered_as_the_route_answers_it(clients, body) -> None:
    fast, route = clients
    alike(*[await client.post("/v1/camber", json=body) for client in (fast, route)])


@pytest.mark.parametrize("content, media_type", [(content, kind) for _, content, kind in RAW],
                         ids=[name for name, _, _ in RAW])
async def test_other_bodies_are_answered_as_the_route_answers_them(clients, content,
                                                                   media_type) -> None:
    fast, route = clients
    alike(*[await client.post("/v1/camber", content=content,
                              headers={"content-type": media_type})
            for client in (fast, route)])
