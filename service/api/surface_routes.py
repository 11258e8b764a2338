"""``POST /v1/camber/surface``: the camber surface of a wing or blade, its stations computed in
parallel on the pool. No geometry here.

One path takes two bodies: stacked sections as JSON, read and validated as FastAPI reads any
JSON body (and documented so), or a mesh file as ``multipart/form-data``, read here and
validated against :class:`~.surface_schemas.SurfaceUpload` with the same field errors.
"""

from __future__ import annotations

from collections.abc import Callable, Coroutine
from pathlib import PurePath
from typing import Any

from fastapi import APIRouter, Request
from fastapi.responses import Response
from pydantic import ValidationError
from starlette.datastructures import UploadFile
from starlette.exceptions import HTTPException

from ..compute.surface import Surface, SurfaceLimits, compute_surface
from .json_route import JSONRoute, accepts, body_error
from .openapi import MULTIPART
from .routes import problem_responses, refuse_repeated, unless_disconnected
from .surface_schemas import SurfaceRequest, SurfaceResponse, SurfaceUpload

__all__ = ["SURFACE_PATH", "router"]

SURFACE_PATH = "/v1/camber/surface"


def _upload_schema() -> dict[str, Any]:
    """The multipart body's schema, its models referred to where the JSON body puts them."""
    schema = SurfaceUpload.model_json_schema(ref_template="#/components/schemas/{model}")
    schema.pop("$defs", None)
    return schema


class _SurfaceRoute(JSONRoute):
    """A route whose multipart bodies go to :func:`_upload`; JSON ones to its endpoint."""

    def get_route_handler(self) -> Callable[[Request], Coroutine[Any, Any, Response]]:
        handler = super().get_route_handler()

        async def route_handler(request: Request) -> Response:
            if accepts(MULTIPART, request.headers.get("content-type")):
                return await _upload(request)
            return await handler(request)

        return route_handler


router = APIRouter(route_class=_SurfaceRoute)


async def _compute(request: Request, surface: Surface) -> Response:
    pool = request.app.state.pool
    # Each station is admitted by its cost as a single section is.
    limits: SurfaceLimits = request.app.state.limits
    # Admitted (or refused with 503) as a whole, its stations then run as a batch's items do:
    # on every worker but one, behind single requests.
    async with pool.reserve_background(surface.station_count) as lanes:
        answer = await unless_disconnected(
            request, compute_surface(pool, surface, limits, lanes))
    return Response(answer, media_type="application/json")


async def _upload(request: Request) -> Response:
    try:
        # Closes the form's spooled files on the way out.
        async with request.form() as form:
            file = form.get("file")
            name = file.filename if isinstance(file, UploadFile) else None
            fields = {key: form[key] for key in ("options",) if key in form}
            if isinstance(file, UploadFile):
                fields["file"] = await file.read()
            elif file is not None:
                fields["file"] = file
    except Exception as error:  # a broken form, answered as FastAPI answers one
        raise HTTPException(400, "There was an error parsing the body") from error
    try:
        upload = SurfaceUpload.model_validate(fields)
    except ValidationError as error:
        raise body_error(error) from None
    refuse_repeated(form, SurfaceUpload.model_fields)  # as /v1/camber/file, after the fields
    return await _compute(request, Surface(mesh=upload.file,
                                           file_type=PurePath(name or "").suffix,
                                           options=upload.options.to_options()))


@router.post(
    SURFACE_PATH,
    operation_id="camber_surface",
    summary="Camber surface of a wing or blade",
    response_model=SurfaceResponse,
    responses=problem_responses(400, 408, 413, 415, 422, 503, 504),
    openapi_extra={"requestBody": {"content": {MULTIPART: {"schema": _upload_schema()}}}},
    tags=["surface"],
)
async def camber_surface(body: SurfaceRequest, request: Request) -> Response:
    """The camber line of every span station of a wing or blade, in 3D, with the spanwise
    section parameters; the stations are computed in parallel.

    The wing or blade is either stacked sections (JSON) or a triangle mesh file, uploaded as
    ``multipart/form-data`` (its format told by the file name's suffix), cut at the stations
    by planes normal to the span axis or by cylinders about it. A station whose cut gives no
    single closed outline, or whose outline the 2D pipeline refuses, is reported in
    ``errors`` with its code; the others are answered all the same.

    ``curl -F file=@wing.stl -F 'options={"stations": 20, "export": "obj"}'
    <host>/v1/camber/surface``
    """
    return await _compute(request, body.to_surface())
