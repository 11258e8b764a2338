"""``POST /v1/camber/compare``: a measured section against its nominal. No geometry here.

One path takes two bodies, as ``/v1/camber/surface`` does: both sections as JSON (points or
``.dat`` text each), or two ``.dat`` files as ``multipart/form-data`` (parts ``nominal`` and
``measured``), validated against :class:`~.compare_schemas.CompareUpload` with the same field
errors.
"""

from __future__ import annotations

from fastapi import APIRouter, Request
from fastapi.responses import Response

import camberline

from ..compute.compare import Comparison, compare_json
from ..compute.task import Section
from .compare_schemas import CompareRequest, CompareResponse, CompareUpload
from .multipart import multipart_body, multipart_route, read_form
from .routes import problem_responses, unless_disconnected

__all__ = ["COMPARE_PATH", "router"]

COMPARE_PATH = "/v1/camber/compare"


async def _compute(request: Request, comparison: Comparison) -> Response:
    # One worker reads both sections: a comparison costs two single requests.
    answer = await unless_disconnected(
        request, request.app.state.pool.run(compare_json, comparison, request.app.state.limits))
    return Response(answer, media_type="application/json")


async def _upload(request: Request) -> Response:
    upload, _ = await read_form(request, CompareUpload, ("nominal", "measured"))
    # As files come: a byte-order mark names UTF-16 or UTF-32, else UTF-8, else cp1252.
    nominal, measured = (Section(dat=camberline.decode_text(data))
                         for data in (upload.nominal, upload.measured))
    return await _compute(request, upload.options.to_task(nominal, measured))


router = APIRouter(route_class=multipart_route(_upload))


@router.post(
    COMPARE_PATH,
    operation_id="compare_sections",
    summary="A measured section against its nominal",
    response_model=CompareResponse,
    responses=problem_responses(400, 408, 413, 415, 422, 503, 504),
    openapi_extra=multipart_body(CompareUpload),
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
