"""The camber surface of a wing or blade on the compute pool, in parallel: one worker reads and
cuts the mesh (or the given sections), the stations are spread over every worker the caller
holds, and one worker assembles the answer. ``POST /v1/camber/surface`` and ``camber surface``
run it.

The tasks are the core's three steps of :func:`camberline.camber_surface`
(:func:`camberline.cut_surface`, :func:`camberline.camber_station`,
:func:`camberline.assemble_surface`); what crosses between the processes is small: the
stations' outlines, their results without the grid arrays, the answer's JSON.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace

import numpy as np
import orjson

import camberline

# What the tasks run, imported with this module rather than at its first use (see .task).
from camberline import (
    Cut,
    MeshFormat,
    assemble_surface,
    camber_station,
    cut_surface,
    plan_extraction,
    read_mesh,
)

from ..answer import MeshFile, SurfaceExtraction, surface_answer
from .cost import surface_refusal
from .errors import TooCostlyError, TooManyPointsError, TooManyTrianglesError
from .pool import ComputePool, in_lanes
from .task import Blade, Limits, admission, ms_since

__all__ = [
    "NO_SURFACE_LIMITS",
    "Surface",
    "SurfaceLimits",
    "SurfaceOptions",
    "assemble",
    "compute_station",
    "compute_surface",
    "cut",
]


@dataclass(frozen=True)
class SurfaceOptions:
    """How to cut and extract a surface: the ``options`` of ``POST /v1/camber/surface``,
    already validated (the contract's ``SurfaceOptions`` documents each; a test keeps the two
    alike).

    Examples
    --------
    >>> SurfaceOptions(stations=20).cut
    <Cut.PLANE: 'plane'>
    """

    extraction: camberline.Options = field(default_factory=camberline.Options)
    stations: int | Sequence[float] | None = None
    span_axis: Sequence[float] | None = None
    cut: Cut = Cut.PLANE
    axis_point: Sequence[float] | None = None
    blade: Blade | None = None
    export: MeshFormat | None = None


@dataclass(frozen=True)
class Surface:
    """One surface to compute: the bytes of a mesh file and its format, or the sections'
    points, and the options."""

    mesh: bytes | None = None
    file_type: str | None = None
    sections: Sequence[Sequence[Sequence[float]]] | None = None
    options: SurfaceOptions = field(default_factory=SurfaceOptions)

    @property
    def station_count(self) -> int:
        """How many stations it asks for.

        Examples
        --------
        >>> Surface(mesh=b"", options=SurfaceOptions(stations=[0.5, 1.0])).station_count
        2
        """
        if self.sections is not None:
            return len(self.sections)
        stations = self.options.stations
        if stations is None:
            return camberline.DEFAULT_STATIONS
        return stations if isinstance(stations, int) else len(stations)


@dataclass(frozen=True)
class SurfaceLimits(Limits):
    """The service's limits on a surface, besides those on each section."""

    max_stations: int = sys.maxsize
    max_triangles: int = sys.maxsize


NO_SURFACE_LIMITS = SurfaceLimits(max_points=sys.maxsize, max_resolution=sys.maxsize)
"""A local run has no service limits: only the core's own ranges apply."""


async def compute_surface(pool: ComputePool, surface: Surface, limits: SurfaceLimits,
                          lanes: int, on_station: Callable[[], None] | None = None) -> bytes:
    """The answer of ``POST /v1/camber/surface`` for ``surface``, as JSON, computed on
    ``pool`` with up to ``lanes`` tasks at once: the caller holds that many of its slots
    (:meth:`ComputePool.reserve`).

    Parameters
    ----------
    on_station : callable, optional
        Called as each station is done (a progress bar's update).

    Raises
    ------
    CamberError
        The core's refusals of the whole surface (``not_a_mesh``, ``invalid_option``...);
        ``too_many_stations`` and ``invalid_option`` also past the service's limits.
    TooManyPointsError, TooManyTrianglesError
        A section or the mesh over the service's limits.
    TooCostlyError
        The stations' work, over ``lanes`` workers, would not end within the time limit
        (:func:`~.cost.surface_refusal`); refused once cut, before any station.
    PoolError
        A task timed out or lost its worker.
    """
    _check(surface, limits)
    began = time.perf_counter()
    # Every task of a surface is background work, on all workers but one at most: a single
    # request still finds one as soon as the single requests before it are done.
    found, plans, timings = await pool.call(cut, surface, limits, background=True)
    method = surface.options.extraction.method
    if limits.budget is not None and (reason := surface_refusal(
            [plan for plan in plans if plan is not None] or [], method, limits.budget, lanes,
            limits.cost, spent_s=time.perf_counter() - began)) is not None:
        raise TooCostlyError(reason)
    started = time.perf_counter()
    # Read as the cut advises (a mesh's as polygons) unless the options say otherwise.
    options = replace(surface.options, extraction=found.read(surface.options.extraction))
    stations = await _stations(pool, lanes, found.outlines, options, limits, on_station)
    timings["stations"] = ms_since(started)
    return await pool.call(assemble, found, stations, surface.options, timings,
                           background=True)


def _check(surface: Surface, limits: SurfaceLimits) -> None:
    """The limits that the request itself shows, before any work."""
    limits.check_resolution(surface.options.extraction.resolution)
    count = surface.station_count
    if count > limits.max_stations:
        raise camberline.SurfaceError(camberline.ErrorCode.TOO_MANY_STATIONS,
                                      f"{count} stations; this service computes at most "
                                      f"{limits.max_stations} at once")
    for index, points in enumerate(surface.sections or ()):
        if len(points) > limits.max_points:
            raise TooManyPointsError(f"section {index}: {len(points)} points; this service "
                                     f"accepts at most {limits.max_points}")


async def _stations(pool: ComputePool, lanes: int,
                    outlines: Sequence[np.ndarray | camberline.CamberError],
                    options: SurfaceOptions, limits: Limits,
                    on_station: Callable[[], None] | None) -> list[camberline.SurfaceStation]:
    """Each outline's station, ``lanes`` of them computing at once, in the outlines' order."""
    done: list[camberline.SurfaceStation | None] = [None] * len(outlines)

    async def run_station(index: int, outline: np.ndarray | camberline.CamberError) -> None:
        # A station the cut already failed needs no worker: the core answers it here.
        done[index] = (camber_station(outline)
                       if isinstance(outline, camberline.CamberError)
                       else await pool.call(compute_station, outline, options, limits,
                                            background=True))
        if on_station is not None:
            on_station()

    try:
        await in_lanes(outlines, max(1, lanes), run_station)
    except ExceptionGroup as failed:
        # The first failure says why (an option every station refuses, a pool failure): the
        # other lanes were stopped.
        raise failed.exceptions[0] from None
    return [station for station in done if station is not None]  # every one, by now


def cut(surface: Surface, limits: SurfaceLimits
        ) -> tuple[camberline.SurfaceCut, list[camberline.GridPlan | None], dict[str, float]]:
    """Task: the surface's stations cut into outlines (the mesh read first), the grid each
    station's extraction would lay out (None where it has no outline), and the time each
    phase took.

    Examples
    --------
    >>> import trimesh
    >>> box = trimesh.creation.box(extents=(1.0, 2.0, 4.0)).export(file_type="stl")
    >>> found, plans, timings = cut(Surface(mesh=box, file_type="stl"), NO_SURFACE_LIMITS)
    >>> len(found.stations), sorted(timings)
    (20, ['cut', 'plan', 'read'])
    >>> plans[0] is None  # its four corners are too few points for a section
    True
    """
    options, timings = surface.options, {}
    started = time.perf_counter()
    if surface.mesh is not None:
        source = read_mesh(surface.mesh, surface.file_type or "")
        if len(source.faces) > limits.max_triangles:
            raise TooManyTrianglesError(f"{len(source.faces)} triangles; this service accepts "
                                        f"at most {limits.max_triangles}")
        timings["read"] = ms_since(started)
        started = time.perf_counter()
    else:
        source = surface.sections
    found = cut_surface(source, stations=options.stations, span_axis=options.span_axis,
                                   cut=options.cut, axis_point=options.axis_point)
    timings["cut"] = ms_since(started)
    started = time.perf_counter()
    plans = [_plan(outline, found.read(options.extraction)) for outline in found.outlines]
    timings["plan"] = ms_since(started)
    return found, plans, timings


def _plan(outline: np.ndarray | camberline.CamberError, options: camberline.Options
          ) -> camberline.GridPlan | None:
    if isinstance(outline, camberline.CamberError):
        return None
    try:
        return plan_extraction(outline, options)
    except camberline.CamberError:  # the station will say why
        return None


def compute_station(outline: np.ndarray, options: SurfaceOptions, limits: Limits
                    ) -> camberline.SurfaceStation:
    """Task: one station's camber line (and blade parameters), its result without the grid
    arrays, which only pictures need.

    Raises
    ------
    TooCostlyError
        The station would not fit the limits' budget, as a single section would not: every
        other station, cut alike, would not either.
    """
    blade = None if options.blade is None else {"axial": options.blade.axial,
                                                "pitch": options.blade.pitch}
    station = camber_station(
        outline, options.extraction, blade=blade,
        admit=admission(limits, options.extraction.method, time.perf_counter()))
    if station.section is None:
        return station
    return replace(station, section=station.section.without_fields())


def assemble(found: camberline.SurfaceCut, stations: Sequence[camberline.SurfaceStation],
             options: SurfaceOptions, timings: dict[str, float]) -> bytes:
    """Task: the surface from its stations, with its mesh if asked for, as the answer's JSON
    (encoded here, in a worker, as the section tasks do)."""
    started = time.perf_counter()
    surface = assemble_surface(
        found, stations, n_points=options.extraction.n_points or camberline.DEFAULT_N_POINTS)
    timings["assemble"] = ms_since(started)
    mesh = None
    if options.export is not None:
        started = time.perf_counter()
        mesh = _mesh_file(surface, options.export)
        timings["export"] = ms_since(started)
    return orjson.dumps(surface_answer(SurfaceExtraction(
        surface, timings, blade=options.blade is not None, mesh=mesh)))


def _mesh_file(surface: camberline.CamberSurface, file_type: MeshFormat) -> MeshFile:
    mesh = surface.to_mesh()
    data = mesh.export(file_type=file_type)
    return MeshFile(format=file_type, data=data.encode() if isinstance(data, str) else data,
                    vertices=len(mesh.vertices), faces=len(mesh.faces))
