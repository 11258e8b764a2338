"""``POST /v1/camber/compare``: a measured section against its nominal. No geometry here.

One path takes two bodies, as ``/v1/camber/surface`` does: both sections as JSON (points or
``.dat`` text each), or two ``.dat`` files as ``multipart/form-data`` (parts ``nominal`` and
``measured``), validated against :class:`~.compare_schemas.CompareUpload` with the same field
errors.
"""

from __future__ import annotations

from collections.abc import Callable, Coroutine
from typing import Any

from fastapi import APIRouter, Request
from fastapi.responses import Response
from pydantic import ValidationError
from starlette.datastructures import UploadFile
from starlette.exceptions import HTTPException

import camberline

from ..compute.compare import Comparison, compare_json
from ..compute.task import Section
from .compare_schemas import CompareRequest, CompareResponse, CompareUpload
from .json_route import JSONRoute, accepts, body_error
from .openapi import MULTIPART
from .routes import problem_responses, refuse_repeated, unless_disconnected

__all__ = ["COMPARE_PATH", "router"]

COMPARE_PATH = "/v1/camber/compare"


def _upload_schema() -> dict[str, Any]:
    """The multipart body's schema, its models referred to where the JSON body puts them."""
    schema = CompareUpload.model_json_schema(ref_template="#/components/schemas/{model}")
    schema.pop("$defs", None)
    return schema


class _CompareRoute(JSONRoute):
    """A route whose multipart bodies go to :func:`_upload`; JSON ones to its endpoint."""

    def get_route_handler(self) -> Callable[[Request], Coroutine[Any, Any, Response]]:
        handler = super().get_route_handler()

        async def route_handler(request: Request) -> Response:
            if accepts(MULTIPART, request.headers.get("content-type")):
                return await _upload(request)
            return await handler(request)

        return route_handler


router = APIRouter(route_class=_CompareRoute)


async def _compute(request: Request, comparison: Comparison) -> Response:
    # One worker reads both sections: a comparison costs two single requests.
    answer = await unless_disconnected(
        request, request.app.state.pool.run(compare_json, comparison, request.app.state.limits))
    return Response(answer, media_type="application/json")


async def _upload(request: Request) -> Response:
    try:
        async with request.form() as form:
            fields: dict[str, Any] = {key: form[key] for key in ("options",) if key in form}
            for name in ("nominal", "measured"):
                part = form.get(name)
                if isinstance(part, UploadFile):
                    fields[name] = await part.read()
                elif part is not None:
                    fields[name] = part
    except Exception as error:  # a broken form, answered as FastAPI answers one
        raise HTTPException(400, "There was an error parsing the body") from error
    try:
        upload = CompareUpload.model_validate(fields)
    except ValidationError as error:
        raise body_error(error) from None
    refuse_repeated(form, CompareUpload.model_fields)
    # As files come: a byte-order mark names UTF-16 or UTF-32, else UTF-8, else cp1252.
    nominal, measured = (Section(dat=camberline.decode_text(data))
                         for data in (upload.nominal, upload.measured))
    return await _compute(request, upload.options.to_task(nominal, measured))


@router.post(
    COMPARE_PATH,
    operation_id="compare_sections",
    summary="A measured section against its nominal",
    response_model=CompareResponse,
    responses=problem_responses(400, 408, 413, 415, 422, 503, 504),
    openapi_extra={"requestBody": {"content": {MULTIPART: {"schema": _upload_schema()}}}},
    tags=["camber"],
)
async def compare_sections(body: CompareRequest, request: Request) -> Response:
    """Camber, thickness and surface deviations of a measured section from its nominal, each
    read in its own chord frame (measured minus nominal, fractions of the nominal chord), and
    how the measured one sits: leading- and trailing-edge shifts, twist, chord ratio.

    Both sections as JSON (each its points or its ``.dat`` text), or two ``.dat`` files as
    ``multipart/form-data``:

    ``curl -F nominal=@naca4412.dat -F measured=@scan.dat -F 'options={"stations": 51}'
    <host>/v1/camber/compare``
    """
    return await _compute(request, body.to_task())
