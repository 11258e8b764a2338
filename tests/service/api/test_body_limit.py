"""413 before the body is read whole: declared Content-Length, and chunked streams."""

from __future__ import annotations

import json
from collections.abc import AsyncIterator

import pytest

from support.sections import naca_points

from ..helpers import problem, serve

pytestmark = pytest.mark.anyio

LIMIT = 4000
NACA4412 = naca_points("4412", 60)  # about 2.4 kB of JSON
BIG = json.dumps({"points": naca_points("4412", 400)}).encode()  # about 16 kB


async def test_a_body_within_the_limit_passes() -> None:
    body = json.dumps({"points": NACA4412}).encode()
    assert len(body) < LIMIT
    async with serve(max_body_bytes=LIMIT) as (_, client):
        response = await client.post("/v1/camber", content=body,
                                     headers={"content-type": "application/json"})
    assert response.status_code == 200


async def test_declared_length_over_the_limit() -> None:
    async with serve(max_body_bytes=LIMIT) as (_, client):
        response = await client.post("/v1/camber", content=BIG,
                                     headers={"content-type": "application/json"})
        body = problem(response, 413, "body_too_large")
        assert str(LIMIT) in body["detail"]
        # Checked before routing: any path, any method with a body.
        problem(await client.post("/nowhere", content=BIG), 413, "body_too_large")


async def test_chunked_body_is_cut_off_while_streaming() -> None:
    sent = 0

    async def chunks() -> AsyncIterator[bytes]:
        nonlocal sent
        for start in range(0, len(BIG), 500):
            sent += 1
            yield BIG[start : start + 500]

    async with serve(max_body_bytes=LIMIT) as (_, client):
        response = await client.post("/v1/camber", content=chunks(),
                                     headers={"content-type": "application/json"})
        problem(response, 413, "body_too_large")
        assert sent == LIMIT // 500 + 1  # not one chunk more than needed to pass the limit
        assert sent < len(BIG) // 500
        # The app still serves afterwards.
        assert (await client.post("/v1/camber", json={"points": NACA4412})).status_code == 200


async def test_chunked_multipart_upload() -> None:
    boundary = "camber-test-boundary"
    payload = (f"--{boundary}\r\nContent-Disposition: form-data; name=\"file\"; "
               f"filename=\"big.dat\"\r\n\r\n").encode() + b"0.5 0.1\n" * 2000

    async def chunks() -> AsyncIterator[bytes]:
        for start in range(0, len(payload), 1000):
            yield payload[start : start + 1000]

    async with serve(max_body_bytes=LIMIT) as (_, client):
        response = await client.post(
            "/v1/camber/file", content=chunks(),
            headers={"content-type": f"multipart/form-data; boundary={boundary}"})
    problem(response, 413, "body_too_large")
