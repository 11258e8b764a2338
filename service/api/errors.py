"""Every non-result answer as an RFC 9457 ``application/problem+json`` response.

The documents themselves are :mod:`camberline.service.problems`'; this module sends them, adds
``Retry-After`` where a retry may succeed, and routes every exception the app can raise to
one.
"""

from __future__ import annotations

from http import HTTPStatus
from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from starlette.exceptions import HTTPException

from ..problems import (
    FAILURES,
    PROBLEM_JSON,
    RETRY_AFTER_S,
    Failure,
    ServiceError,
    problem,
    problem_document,
    retryable,
)
from .schemas import invalid_request

__all__ = ["error_response", "install_handlers", "problem_response"]


def problem_response(document: dict[str, Any], headers: dict[str, str] | None = None
                     ) -> JSONResponse:
    """A problem ``document`` as an ``application/problem+json`` response."""
    return JSONResponse(document, status_code=document["status"], headers=headers,
                        media_type=PROBLEM_JSON)


def error_response(error: Failure) -> JSONResponse:
    """The response for ``error``, with ``Retry-After`` when retrying may succeed."""
    return problem_response(problem(error),
                            {"Retry-After": str(RETRY_AFTER_S)} if retryable(error) else None)


async def _failure(_: Request, error: Exception) -> JSONResponse:
    assert isinstance(error, Failure)
    return error_response(error)


async def _validation_error(_: Request, error: Exception) -> JSONResponse:
    assert isinstance(error, RequestValidationError)
    return error_response(invalid_request(error.errors()))


async def _http_error(_: Request, error: Exception) -> JSONResponse:
    # Routing (404, 405) and framework errors: the code is the status phrase in snake case.
    assert isinstance(error, HTTPException)
    phrase = HTTPStatus(error.status_code).phrase
    code = phrase.lower().replace(" ", "_").replace("-", "_")
    return problem_response(problem_document(code, error.status_code, phrase, str(error.detail)),
                            dict(error.headers) if error.headers else None)


async def _unexpected(_: Request, error: Exception) -> JSONResponse:
    # Starlette still re-raises the exception after this answer, so the server logs it.
    return error_response(ServiceError("unexpected server error"))


def install_handlers(app: FastAPI) -> None:
    """Route every exception the app can raise to a problem+json answer."""
    for failure in FAILURES:
        app.add_exception_handler(failure, _failure)
    app.add_exception_handler(RequestValidationError, _validation_error)
    app.add_exception_handler(HTTPException, _http_error)
    app.add_exception_handler(Exception, _unexpected)
