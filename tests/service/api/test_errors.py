"""Problem documents: shape, codes, statuses, and the catch-all."""

from __future__ import annotations

import pickle

import httpx
import pytest

from core.errors import CamberError, ContourError, OptionError
from service.api.app import create_app
from service.api.errors import (
    PROBLEM_JSON,
    BodyTooLargeError,
    ClientClosedError,
    InvalidRequestError,
    OverloadedError,
    TaskTimeoutError,
    TooManyItemsError,
    WorkerLostError,
    error_response,
    to_problem,
)
from service.api.schemas import FieldError
from service.api.settings import Settings

from ..helpers import problem


@pytest.mark.parametrize(
    "error, status, code, retry",
    [(BodyTooLargeError("x"), 413, "body_too_large", False),
     (TooManyItemsError("x"), 422, "too_many_items", False),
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
    assert ("retry-after" in response.headers) is retry
    assert to_problem(error).model_dump(exclude_none=True) == {  # type: ignore[arg-type]
        "type": f"urn:camberline:problem:{code}", "title": to_problem(error).title,  # type: ignore[arg-type]
        "status": status, "detail": "x", "code": code}


def test_core_errors_keep_their_code_across_processes() -> None:
    error = pickle.loads(pickle.dumps(ContourError("multiple_loops", "two loops")))
    assert to_problem(error).code == "multiple_loops"
    assert to_problem(error).title == "Invalid airfoil outline"
    assert to_problem(error).detail == "two loops"


def test_invalid_request_lists_the_field_errors() -> None:
    errors = [FieldError(loc=["body", "points"], msg="Field required", type="missing")]
    body = to_problem(InvalidRequestError(errors)).model_dump(exclude_none=True)
    assert body["errors"] == [{"loc": ["body", "points"], "msg": "Field required",
                               "type": "missing"}]
    assert body["detail"] == "the request does not match the schema (1 error(s))"


@pytest.mark.anyio
async def test_unexpected_exceptions_are_500_internal() -> None:
    app = create_app(Settings())

    @app.get("/boom")
    async def boom() -> None:
        raise RuntimeError("secret internals")

    transport = httpx.ASGITransport(app=app, raise_app_exceptions=False)
    async with httpx.AsyncClient(transport=transport, base_url="http://test") as client:
        response = await client.get("/boom")
    body = problem(response, 500, "internal")
    assert "secret" not in body["detail"]
