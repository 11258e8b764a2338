"""HTTP endpoints: validate, hand the work to the pool, answer. No geometry here."""

from __future__ import annotations

import asyncio
from collections.abc import Awaitable, Iterable
from typing import Annotated, Any, TypeVar

import orjson
from fastapi import APIRouter, File, Form, Request, UploadFile
from fastapi.responses import Response
from prometheus_client import CONTENT_TYPE_LATEST
from pydantic import BeforeValidator, Json
from pydantic_core import PydanticCustomError
from starlette.datastructures import FormData

import camberline

from ..compute import ComputePool, in_lanes
from ..compute.task import Limits, compute_elements_json, compute_json
from ..problems import (
    FAILURES,
    MAX_LISTED_ERRORS,
    ClientClosedError,
    Failure,
    InvalidRequestError,
    ServiceCode,
    TooManyItemsError,
    problem,
)
from .json_route import JSONRoute
from .metrics import Metrics
from .schemas import (
    BatchRequest,
    BatchResponse,
    CamberOptions,
    CamberRequest,
    CamberResponse,
    ElementsRequest,
    ElementsResponse,
    Problem,
    Status,
    file_part,
)
from .settings import Settings

__all__ = ["CAMBER_PATH", "PROBE_PATHS", "problem_responses", "refuse_repeated", "router",
           "unless_disconnected"]

CAMBER_PATH = "/v1/camber"
"""The hot endpoint: also answered by :mod:`.fast_path`."""
HEALTH_PATH, READY_PATH = "/healthz", "/readyz"
PROBE_PATHS = frozenset({HEALTH_PATH, READY_PATH})
"""The probes' paths: the connection cap keeps a reserve for them (:mod:`.protocol`)."""

T = TypeVar("T")

router = APIRouter(route_class=JSONRoute)


def problem_responses(*statuses: int) -> dict[int | str, dict[str, Any]]:
    """The ``responses`` of a route for these error statuses, each described once here.

    Examples
    --------
    >>> sorted(problem_responses(413, 422))
    [413, 422]
    """
    # Declared with the Problem model; the OpenAPI export files them under
    # application/problem+json, the media type actually served.
    descriptions = {
        400: f"The body cannot be decoded ({ServiceCode.BAD_REQUEST}): not UTF-8, nested "
             "deeper than the JSON parser allows, an integer of over 4300 digits, a broken "
             "multipart form. JSON text that is merely malformed is 422 "
             f"{ServiceCode.INVALID_REQUEST}.",
        408: f"The body took longer than the service waits ({ServiceCode.BODY_TIMEOUT}).",
        413: f"Request body too large ({ServiceCode.BODY_TOO_LARGE}).",
        415: f"The body is not of the endpoint's media type "
             f"({ServiceCode.UNSUPPORTED_MEDIA_TYPE}).",
        422: "The request or the section cannot be processed; see code. "
             f"{ServiceCode.TOO_COSTLY}: the computation would not finish within the time "
             "limit (or fit in memory), estimated from its grid before it starts; the detail "
             "names the resolution (or method) that would.",
        503: "Overloaded or worker lost; retry after Retry-After seconds.",
        504: f"The computation ran past the time limit ({ServiceCode.TIMEOUT}).",
    }
    return {status: {"model": Problem, "description": descriptions[status]}
            for status in statuses}


def _pool(request: Request) -> ComputePool:
    return request.app.state.pool


def _limits(request: Request) -> Limits:
    return request.app.state.limits


async def unless_disconnected(request: Request, work: Awaitable[T]) -> T:
    """Await ``work`` in this handler's task, cancelling it (and so its pool task) if the
    client goes away first; the pool has let go of the task once this raises."""
    handler = asyncio.current_task()
    assert handler is not None
    waiting, left = True, False

    def on_disconnect(watch: asyncio.Task[None]) -> None:
        nonlocal left
        if waiting and not watch.cancelled() and watch.exception() is None:
            left = True
            handler.cancel()

    watch = asyncio.ensure_future(_disconnected(request))
    watch.add_done_callback(on_disconnect)
    try:
        return await work
    except asyncio.CancelledError:
        if not left or handler.uncancel():  # cancelled (also) from elsewhere: server stopping
            raise
        raise ClientClosedError("the client disconnected before the answer was ready") from None
    finally:
        waiting = False
        watch.cancel()


async def _disconnected(request: Request) -> None:
    # The body has been read, so the next ASGI message can only be the disconnect.
    while (await request.receive())["type"] != "http.disconnect":
        pass


async def _compute(request: Request, body: CamberRequest) -> Response:
    # The worker's JSON goes out as it is: response_model documents it, and a Response
    # return skips FastAPI's re-validation and re-encoding in this single process.
    answer = await unless_disconnected(
        request, _pool(request).run(compute_json, body.to_section(), _limits(request))
    )
    return Response(answer, media_type="application/json")


@router.post(
    CAMBER_PATH,
    operation_id="extract_camber",
    summary="Mean camber line of one airfoil",
    response_model=CamberResponse,
    responses=problem_responses(400, 408, 413, 415, 422, 503, 504),
    tags=["camber"],
)
async def extract_camber(body: CamberRequest, request: Request) -> Response:
    """Extract the mean camber line and section parameters from coordinates or .dat text."""
    return await _compute(request, body)


@router.post(
    "/v1/camber/elements",
    operation_id="extract_elements",
    summary="Camber lines of a multi-element section (slat, main element, flaps)",
    response_model=ElementsResponse,
    responses=problem_responses(400, 408, 413, 415, 422, 503, 504),
    tags=["camber"],
)
async def extract_elements(body: ElementsRequest, request: Request) -> Response:
    """Each element as ``/v1/camber`` answers it, front to back, and how they stand: each
    chord's angle to the main element's, and for each element and the next, the gap from its
    trailing edge and the overlap along the main chord. The elements come as one array each,
    as a ``.dat`` file with a block per element, or as one set of points (a cloud of several
    bodies); one computation in one worker, within the time limit of a single request."""
    answer = await unless_disconnected(request, _pool(request).run(
        compute_elements_json, body.to_elements(), _limits(request)))
    return Response(answer, media_type="application/json")


_FORM_PARTS = ("file", "options")


def refuse_repeated(form: FormData, names: Iterable[str]) -> None:
    """Refuse a multipart form that holds a part of one of ``names`` more than once:
    whoever reads it (FastAPI, :meth:`FormData.get`) would take the last, the others unseen.

    Raises
    ------
    InvalidRequestError
        An error for each name repeated.

    Examples
    --------
    >>> refuse_repeated(FormData([("file", "a"), ("options", "{}")]), ("file", "options"))
    >>> refuse_repeated(FormData([("file", "a"), ("file", "b")]), ("file", "options"))
    Traceback (most recent call last):
    ...
    camberline.service.problems.InvalidRequestError: the request does not match the schema ...
    """
    if repeated := [name for name in names if len(form.getlist(name)) > 1]:
        raise InvalidRequestError([
            {"loc": ["body", name], "msg": f"Expected one {name} part, got "
             f"{len(form.getlist(name))}", "type": "too_long"} for name in repeated])


def _text_part(value: Any) -> Any:
    if not isinstance(value, str):  # pydantic's own message names Python's types
        raise PydanticCustomError("json_type", "Expected a text field holding JSON, not a file "
                                  "part")
    return value


@router.post(
    "/v1/camber/file",
    operation_id="extract_camber_file",
    summary="Mean camber line of an uploaded .dat file",
    response_model=CamberResponse,
    responses=problem_responses(400, 408, 413, 415, 422, 503, 504),
    tags=["camber"],
)
async def extract_camber_file(
    request: Request,
    file: Annotated[UploadFile, BeforeValidator(file_part),
                    File(description="A Selig or Lednicer .dat file.")],
    # A default factory rather than "| None = None": a multipart field cannot be null, and
    # the JSON text "null" is no options object, so the contract offers no null either.
    options: Annotated[
        Json[CamberOptions], BeforeValidator(_text_part),
        Form(default_factory=CamberOptions,
             description='The options object of /v1/camber as JSON text, e.g. '
                         '{"method": "heat", "stations": [0.25, 0.5]}.'),
    ],
) -> Response:
    """Same answer as ``/v1/camber`` for a multipart upload.

    ``curl -F file=@naca4412.dat -F 'options={"images": ["ridge"]}' <host>/v1/camber/file``
    """
    # As FastAPI read it: its last part of a name would win.
    refuse_repeated(await request.form(), _FORM_PARTS)
    # As files come: a byte-order mark names UTF-16 or UTF-32, else UTF-8, else cp1252.
    text = camberline.decode_text(await file.read())
    return await _compute(request, CamberRequest(dat=text, options=options))


@router.post(
    "/v1/camber/batch",
    operation_id="extract_camber_batch",
    summary="Mean camber lines of several airfoils",
    response_model=BatchResponse,
    responses=problem_responses(400, 408, 413, 415, 422, 503),
    tags=["camber"],
)
async def extract_camber_batch(body: BatchRequest, request: Request) -> Response:
    """One result or one problem per item, in request order.

    The batch is admitted (or refused with 503) as a whole and then runs on all workers but
    one (on the one of a single-worker service), so items never fail with ``overloaded`` and
    single requests always find a worker; each item has the time limit (and the cost
    admission) of a single request and waits behind single requests for a worker. The
    answer lists at most as many field errors as a single one, its first items' first; each
    item counts its own.
    """
    settings: Settings = request.app.state.settings
    if len(body.items) > settings.batch_limit:
        raise TooManyItemsError(f"a batch holds at most {settings.batch_limit} items")
    pool, limits = _pool(request), _limits(request)
    results: list[bytes] = [b""] * len(body.items)
    unlisted = MAX_LISTED_ERRORS  # field errors the answer may still list

    def failed(error: Failure) -> bytes:
        return orjson.dumps({"result": None, "error": problem(error)})

    for index, one in enumerate(body.items):
        if isinstance(one, InvalidRequestError):
            listed = one.errors[:unlisted]
            unlisted -= len(listed)
            results[index] = failed(InvalidRequestError(listed, one.count))

    async def item(index: int, one: CamberRequest | InvalidRequestError) -> None:
        if not isinstance(one, CamberRequest):
            return  # answered above
        try:
            # The worker's JSON is spliced in as it is, as for a single request.
            answer = await pool.call(compute_json, one.to_section(), limits, background=True)
            results[index] = b'{"result":' + answer + b',"error":null}'
        except FAILURES as error:
            results[index] = failed(error)

    async with pool.reserve_background(len(body.items)) as count:
        # Should a lane fail (a bug), the others stop before the slots go.
        await unless_disconnected(request, in_lanes(body.items, count, item))
    return Response(b'{"items":[' + b",".join(results) + b"]}", media_type="application/json")


# HEAD too, as load balancers probe; the contract describes GET, whose headers they are.
@router.head(HEALTH_PATH, include_in_schema=False)
@router.get(HEALTH_PATH, operation_id="healthz", summary="Liveness", response_model=Status,
            tags=["operations"])
async def healthz() -> Status:
    """The process answers HTTP (does not touch the pool)."""
    return Status(status="ok")


@router.head(READY_PATH, include_in_schema=False)
@router.get(READY_PATH, operation_id="readyz", summary="Readiness", response_model=Status,
            responses=problem_responses(503, 504), tags=["operations"])
async def readyz(request: Request) -> Status:
    """A worker runs a tiny task; 503 when overloaded or no worker answers."""
    await _pool(request).ping()
    return Status(status="ready")


@router.get(
    "/metrics",
    operation_id="metrics",
    summary="Prometheus metrics",
    response_class=Response,
    responses={200: {"content": {"text/plain": {"schema": {"type": "string"}}},
                     "description": "Prometheus text exposition format."}},
    tags=["operations"],
)
async def metrics(request: Request) -> Response:
    """Requests, latency, pool queue depth and worker restarts."""
    registry: Metrics = request.app.state.metrics
    return Response(registry.render(), media_type=CONTENT_TYPE_LATEST)

