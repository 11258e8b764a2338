"""Every non-result answer as RFC 9457 ``application/problem+json`` with a stable ``code``."""

from __future__ import annotations

from http import HTTPStatus
from typing import ClassVar

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from starlette.exceptions import HTTPException

from core.errors import CamberError, ContourError, OptionError

from .schemas import FieldError, Problem, field_errors

__all__ = [
    "PROBLEM_JSON",
    "BodyTooLargeError",
    "ClientClosedError",
    "InvalidRequestError",
    "OverloadedError",
    "ServiceError",
    "TaskTimeoutError",
    "TooManyItemsError",
    "WorkerLostError",
    "error_response",
    "install_handlers",
    "problem_response",
    "to_problem",
]

PROBLEM_JSON = "application/problem+json"
TYPE_PREFIX = "urn:camberline:problem:"
RETRY_AFTER_S = 1
"""Advised wait before retrying a retryable failure: long enough for a worker to restart."""


class ServiceError(Exception):
    """A failure of the service rather than of the section; subclasses fix status and code."""

    status: ClassVar[int] = 500
    code: ClassVar[str] = "internal"
    title: ClassVar[str] = "Internal error"
    retryable: ClassVar[bool] = False

    def __init__(self, detail: str) -> None:
        super().__init__(detail)
        self.detail = detail


class InvalidRequestError(ServiceError):
    """The request does not match the schema."""

    status, code, title = 422, "invalid_request", "Invalid request"

    def __init__(self, errors: list[FieldError]) -> None:
        super().__init__(f"the request does not match the schema ({len(errors)} error(s))")
        self.errors = errors


class TooManyItemsError(ServiceError):
    status, code, title = 422, "too_many_items", "Too many batch items"


class BodyTooLargeError(ServiceError):
    status, code, title = 413, "body_too_large", "Request body too large"


class OverloadedError(ServiceError):
    status, code, title, retryable = 503, "overloaded", "Service overloaded", True


class WorkerLostError(ServiceError):
    status, code, title, retryable = 503, "worker_lost", "Worker lost", True


class TaskTimeoutError(ServiceError):
    status, code, title = 504, "timeout", "Computation timed out"


class ClientClosedError(ServiceError):
    """The client went away; nobody reads this answer, it only ends the request cleanly."""

    status, code, title = 499, "client_closed", "Client closed the request"


_CAMBER_TITLES: dict[type[CamberError], str] = {
    ContourError: "Invalid airfoil outline",
    OptionError: "Invalid option",
}


def to_problem(error: ServiceError | CamberError) -> Problem:
    """The problem document for a service failure or a pipeline refusal (422)."""
    if isinstance(error, CamberError):
        title = _CAMBER_TITLES.get(type(error), "Cannot extract the camber line")
        return Problem(type=TYPE_PREFIX + error.code, title=title, status=422,
                       detail=error.message, code=error.code)
    return Problem(type=TYPE_PREFIX + error.code, title=error.title, status=error.status,
                   detail=error.detail, code=error.code,
                   errors=error.errors if isinstance(error, InvalidRequestError) else None)


def problem_response(problem: Problem, headers: dict[str, str] | None = None) -> JSONResponse:
    """``problem`` as an ``application/problem+json`` response."""
    return JSONResponse(problem.model_dump(exclude_none=True), status_code=problem.status,
                        headers=headers, media_type=PROBLEM_JSON)


def error_response(error: ServiceError | CamberError) -> JSONResponse:
    """The response for ``error``, with ``Retry-After`` when retrying may succeed."""
    retry = isinstance(error, ServiceError) and error.retryable
    return problem_response(to_problem(error),
                            {"Retry-After": str(RETRY_AFTER_S)} if retry else None)


async def _service_error(_: Request, error: Exception) -> JSONResponse:
    assert isinstance(error, ServiceError | CamberError)
    return error_response(error)


async def _validation_error(_: Request, error: Exception) -> JSONResponse:
    assert isinstance(error, RequestValidationError)
    return error_response(InvalidRequestError(field_errors(error.errors())))


async def _http_error(_: Request, error: Exception) -> JSONResponse:
    # Routing (404, 405) and framework errors: the code is the status phrase in snake case.
    assert isinstance(error, HTTPException)
    phrase = HTTPStatus(error.status_code).phrase
    code = phrase.lower().replace(" ", "_").replace("-", "_")
    problem = Problem(type=TYPE_PREFIX + code, title=phrase, status=error.status_code,
                      detail=str(error.detail), code=code)
    return problem_response(problem, dict(error.headers) if error.headers else None)


async def _unexpected(_: Request, error: Exception) -> JSONResponse:
    # Starlette still re-raises the exception after this answer, so the server logs it.
    return problem_response(Problem(type=TYPE_PREFIX + "internal", title="Internal error",
                                    status=500, detail="unexpected server error",
                                    code="internal"))


def install_handlers(app: FastAPI) -> None:
    """Route every exception the app can raise to a problem+json answer."""
    app.add_exception_handler(ServiceError, _service_error)
    app.add_exception_handler(CamberError, _service_error)
    app.add_exception_handler(RequestValidationError, _validation_error)
    app.add_exception_handler(HTTPException, _http_error)
    app.add_exception_handler(Exception, _unexpected)
