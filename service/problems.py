"""Every refusal and failure as an RFC 9457 problem document with a stable ``code``.

The codes are the core's :class:`~camberline.ErrorCode` (a section the pipeline refuses) and
:class:`ServiceCode` (the service's own limits and failures), each defined once: the
contract's description of ``Problem.code``, the README's list and the answers take them from
there. The compute layer's errors (:mod:`camberline.service.compute.errors`) get their codes
and statuses here. A document is a plain dict built without any HTTP library, so that
``camber batch`` writes the very documents the service sends.
"""

from __future__ import annotations

from enum import StrEnum
from typing import Any, ClassVar

from camberline import CamberError, ContourError, ErrorCode, OptionError

from .compute import (
    LimitError,
    OverloadedError,
    PoolError,
    TaskTimeoutError,
    TooCostlyError,
    TooManyPointsError,
    TooManyTrianglesError,
    WorkerLostError,
)

__all__ = [
    "CODES",
    "FAILURES",
    "MAX_LISTED_ERRORS",
    "PROBLEM_JSON",
    "RETRY_AFTER_S",
    "BodyTimeoutError",
    "BodyTooLargeError",
    "ClientClosedError",
    "Failure",
    "InvalidRequestError",
    "ServiceCode",
    "ServiceError",
    "TooManyItemsError",
    "UnsupportedMediaTypeError",
    "problem",
    "problem_document",
    "retryable",
]

PROBLEM_JSON = "application/problem+json"
TYPE_PREFIX = "urn:camberline:problem:"
RETRY_AFTER_S = 1
"""Advised wait before retrying a retryable failure: long enough for a worker to restart."""
MAX_LISTED_ERRORS = 20
"""Field errors an ``invalid_request`` answer lists at most (``error_count`` has them all):
an answer stays a few kilobytes whatever the request."""

_REFUSED = "Cannot extract the camber line"


class ServiceCode(StrEnum):
    """The service's own problem codes: HTTP status, title, a sentence, and whether a retry
    may succeed (the answer then carries ``Retry-After``).

    Examples
    --------
    >>> ServiceCode.OVERLOADED.status, ServiceCode.OVERLOADED.retryable
    (503, True)
    """

    status: int
    title: str
    description: str
    retryable: bool

    def __new__(cls, value: str, status: int, title: str, description: str,
                retryable: bool = False) -> ServiceCode:
        member = str.__new__(cls, value)
        member._value_ = value
        member.status, member.title = status, title
        member.description, member.retryable = description, retryable
        return member

    TOO_MANY_POINTS = ("too_many_points", 422, _REFUSED,
                       "more outline points than the service accepts")
    TOO_MANY_ITEMS = ("too_many_items", 422, "Too many batch items",
                      "a batch of more items than the service accepts")
    TOO_COSTLY = ("too_costly", 422, "Too costly",
                  "the computation would not finish within the time limit, or not fit in "
                  "memory; the detail says what to lower")
    TOO_MANY_TRIANGLES = ("too_many_triangles", 422, "Mesh too large",
                          "a mesh of more triangles than the service accepts")
    INVALID_REQUEST = ("invalid_request", 422, "Invalid request",
                       "the request does not match the schema; errors says where")
    BAD_REQUEST = ("bad_request", 400, "Bad Request",
                   "the request cannot be parsed (a malformed request line or header, HTTP/2) "
                   "or its body decoded (not UTF-8, nested too deep, a broken form)")
    BODY_TOO_LARGE = ("body_too_large", 413, "Request body too large",
                      "the body is over the service's size limit")
    UNSUPPORTED_MEDIA_TYPE = ("unsupported_media_type", 415, "Unsupported Media Type",
                              "the body is not of the media type the endpoint takes")
    HEADERS_TOO_LARGE = ("headers_too_large", 431, "Request Header Fields Too Large",
                         "the request line and headers are over the service's size limit; "
                         "the connection is closed")
    HEADER_TIMEOUT = ("header_timeout", 408, "Request Timeout",
                      "the request line and headers took longer than the service waits; the "
                      "connection is closed")
    BODY_TIMEOUT = ("body_timeout", 408, "Request Timeout",
                    "the body took longer than the service waits; the connection is closed")
    TOO_MANY_CONNECTIONS = ("too_many_connections", 503, "Too many connections",
                            "the service holds as many connections open as it takes; the "
                            "connection is closed", True)
    OVERLOADED = ("overloaded", 503, "Service overloaded",
                  "every worker and queue slot is taken", True)
    TIMEOUT = ("timeout", 504, "Computation timed out",
               "the computation ran past the service's time limit")
    WORKER_LOST = ("worker_lost", 503, "Worker lost",
                   "the worker computing it died, or the service is stopping", True)
    NOT_FOUND = "not_found", 404, "Not Found", "no such path"
    METHOD_NOT_ALLOWED = ("method_not_allowed", 405, "Method Not Allowed",
                          "the path does not take this method (see Allow)")
    INTERNAL = "internal", 500, "Internal error", "a bug, logged by the server"
    CLIENT_CLOSED = ("client_closed", 499, "Client closed the request",
                     "the client left before the answer: counted in the metrics, sent to no one")


CODES: tuple[str, ...] = (*ErrorCode, *(code for code in ServiceCode
                                       if code is not ServiceCode.CLIENT_CLOSED))
"""Every code a client can receive: the core's refusals, then the service's own."""


class ServiceError(Exception):
    """A failure of the service rather than of the section; a subclass names its code."""

    code: ClassVar[ServiceCode] = ServiceCode.INTERNAL

    def __init__(self, detail: str) -> None:
        super().__init__(detail)
        self.detail = detail


class InvalidRequestError(ServiceError):
    """The request does not match the schema: ``errors`` are the first field errors (at most
    :data:`MAX_LISTED_ERRORS`), ``count`` how many there are in all."""

    code = ServiceCode.INVALID_REQUEST

    def __init__(self, errors: list[dict[str, Any]], count: int | None = None) -> None:
        count = len(errors) if count is None else count
        listed = "" if count <= len(errors) else f", the first {len(errors)} listed"
        super().__init__(f"the request does not match the schema ({count} error(s){listed})")
        self.errors, self.count = errors, count


class TooManyItemsError(ServiceError):
    code = ServiceCode.TOO_MANY_ITEMS


class UnsupportedMediaTypeError(ServiceError):
    code = ServiceCode.UNSUPPORTED_MEDIA_TYPE


class BodyTimeoutError(ServiceError):
    code = ServiceCode.BODY_TIMEOUT


class BodyTooLargeError(ServiceError):
    code = ServiceCode.BODY_TOO_LARGE


class ClientClosedError(ServiceError):
    """The client went away; nobody reads this answer, it only ends the request cleanly."""

    code = ServiceCode.CLIENT_CLOSED


Failure = CamberError | ServiceError | PoolError | LimitError
"""What a problem document can tell: a refusal of the section, a failure of the service, of
its pool, or a limit a task ran into."""
FAILURES = (CamberError, ServiceError, PoolError, LimitError)
""":data:`Failure`'s classes, for ``except`` clauses."""

_COMPUTE_CODES: dict[type[PoolError | LimitError], ServiceCode] = {
    OverloadedError: ServiceCode.OVERLOADED,
    TaskTimeoutError: ServiceCode.TIMEOUT,
    WorkerLostError: ServiceCode.WORKER_LOST,
    TooManyPointsError: ServiceCode.TOO_MANY_POINTS,
    TooManyTrianglesError: ServiceCode.TOO_MANY_TRIANGLES,
    TooCostlyError: ServiceCode.TOO_COSTLY,
}
_CAMBER_TITLES: dict[type[CamberError], str] = {
    ContourError: "Invalid airfoil outline",
    OptionError: "Invalid option",
}


def problem_document(code: str, status: int, title: str, detail: str) -> dict[str, Any]:
    """The members every problem document has, in the contract's order.

    Examples
    --------
    >>> problem_document("not_found", 404, "Not Found", "no /v2")["type"]
    'urn:camberline:problem:not_found'
    """
    return {"type": TYPE_PREFIX + code, "title": title, "status": status, "detail": detail,
            "code": code}


def problem(error: Failure) -> dict[str, Any]:
    """The problem document of ``error``: a pipeline refusal is a 422 with the core's code.

    Examples
    --------
    >>> problem(OptionError("resolution must be at least 16"))["title"]
    'Invalid option'
    >>> problem(OverloadedError("all 6 request slots are busy"))["status"]
    503
    """
    if isinstance(error, CamberError):
        return problem_document(error.code, 422, _CAMBER_TITLES.get(type(error), _REFUSED),
                                error.message)
    code = _service_code(error)
    document = problem_document(code, code.status, code.title, str(error))
    if isinstance(error, InvalidRequestError):
        document["errors"], document["error_count"] = error.errors, error.count
    return document


def retryable(error: Failure) -> bool:
    """Whether trying again later may succeed.

    Examples
    --------
    >>> retryable(WorkerLostError("the worker died")), retryable(TaskTimeoutError("10 s"))
    (True, False)
    """
    return not isinstance(error, CamberError) and _service_code(error).retryable


def _service_code(error: ServiceError | PoolError | LimitError) -> ServiceCode:
    return error.code if isinstance(error, ServiceError) else _COMPUTE_CODES[type(error)]
