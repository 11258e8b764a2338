"""``POST /v1/camber/surface``: the camber surface of a wing or blade, its stations computed in
parallel on the pool. No geometry here.

One path takes two bodies: stacked sections as JSON, read and validated as FastAPI reads any
JSON body (and documented so), or a mesh file as ``multipart/form-data``, read here and
validated against :class:`~.surface_schemas.SurfaceUpload` with the same field errors.
"""

from __future__ import annotations

from pathlib import PurePath

from fastapi import APIRouter, Request
from fastapi.responses import Response

from ..compute.surface import Surface, SurfaceLimits, compute_surface
from .multipart import multipart_body, multipart_route, read_form
from .routes import problem_responses, unless_disconnected
from .surface_schemas import SurfaceRequest, SurfaceResponse, SurfaceUpload

__all__ = ["SURFACE_PATH", "router"]

SURFACE_PATH = "/v1/camber/surface"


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
    upload, names = await read_form(request, SurfaceUpload, ("file",))
    return await _compute(request, Surface(mesh=upload.file,
                                           file_type=PurePath(names.get("file") or "").suffix,
                                           options=upload.options.to_options()))


router = APIRouter(route_class=multipart_route(_upload))


@router.post(
    SURFACE_PATH,
    operation_id="camber_surface",
    summary="Camber surface of a wing or blade",
    response_model=SurfaceResponse,
    responses=problem_responses(400, 408, 413, 415, 422, 503, 504),
    openapi_extra=multipart_body(SurfaceUpload),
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
