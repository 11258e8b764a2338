"""Problem responses: status, media type, Retry-After, and the catch-all."""

from __future__ import annotations

import httpx
import pytest

from camberline import CamberError, ContourError, OptionError
from camberline.service.api.app import create_app
from camberline.service.api.errors import error_response
from camberline.service.api.settings import Settings
from camberline.service.compute import (
    OverloadedError,
    TaskTimeoutError,
    TooManyPointsError,
    WorkerLostError,
)
from camberline.service.problems import (
    PROBLEM_JSON,
    BodyTooLargeError,
    ClientClosedError,
    TooManyItemsError,
    problem,
)

from ..helpers import problem as assert_problem


@pytest.mark.parametrize(
    "error, status, code, retry",
    [(BodyTooLargeError("x"), 413, "body_too_large", False),
     (TooManyItemsError("x"), 422, "too_many_items", False),
     (TooManyPointsError("x"), 422, "too_many_points", False),
     (OverloadedError("x"), 503, "overloaded", True),
     (WorkerLostError("x"), 503, "worker_lost", True),
     (TaskTimeoutError("x"), 504, "timeout", False),
     (ClientClosedError("x"), 499, "client_closed", False),
     (ContourError("self_intersecting", "x"), 422, "self_intersecting", False),
     (OptionError("x"), 422, "invalid_option", False),
     (CamberError("too_many_points", "x"), 422, "too_many_points", False)],
)
def test_status_code_and_retry(error: Exception, status: int, code: str, retry: bool) -> None:
    response = error_response(error)  # type: ignore[arg-type]
    assert response.status_code == status
    assert response.media_type == PROBLEM_JSON
    assert response.headers.get("retry-after") == ("1" if retry else None)
    assert problem(error)["code"] == code  # type: ignore[arg-type]


@pytest.mark.anyio
async def test_unexpected_exceptions_are_500_internal() -> None:
    app = create_app(Settings())

    @app.get("/boom")
    async def boom() -> None:
        raise RuntimeError("secret internals")

    transport = httpx.ASGITransport(app=app, raise_app_exceptions=False)
    async with httpx.AsyncClient(transport=transport, base_url="http://test") as client:
        response = await client.get("/boom")
    body = assert_problem(response, 500, "internal")
    assert "secret" not in body["detail"]
