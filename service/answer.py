"""The JSON answers for one section and for one surface, built from the core's types: the one
place their keys are spelled.

``POST /v1/camber`` serves the first (the contract's ``CamberResponse`` describes it, and a
test holds each to the other), ``camber FILE --json`` prints it and ``camber batch`` writes
one a line; ``POST /v1/camber/surface`` serves the second (``SurfaceResponse``) and ``camber
surface --json`` writes it; ``POST /v1/camber/compare`` and ``camber compare --json`` give a
measured section against its nominal (``CompareResponse``). Plain dicts, lists and numbers,
ready for orjson.
"""

from __future__ import annotations

import base64
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

import camberline

__all__ = ["PNG_DATA_URL", "ElementsExtraction", "Extraction", "MeshFile", "SurfaceExtraction",
           "camber_answer", "comparison_answer", "elements_answer", "surface_answer"]

PNG_DATA_URL = "data:image/png;base64,"
"""How an image starts in the answer."""


@dataclass(frozen=True)
class Extraction:
    """One section's computation as the core gave it: what an answer is made of.

    Attributes
    ----------
    result : camberline.CamberResult
    timings_ms : mapping of str to float
        Wall time per stage: the core's, and the service's own (``parse``, ``images``).
    stations : camberline.Stations or None
        The line read at the chord fractions asked for, if any were.
    images : mapping of camberline.ImageKind to bytes, or None
        The PNG images asked for, if any were.
    contour : bool
        Whether the answer carries the outline used.
    blade : camberline.BladeParameters or None
        The blade parameters, if they were asked for.
    """

    result: camberline.CamberResult
    timings_ms: Mapping[str, float]
    stations: camberline.Stations | None = None
    images: Mapping[camberline.ImageKind, bytes] | None = None
    contour: bool = False
    blade: camberline.BladeParameters | None = None


def camber_answer(extraction: Extraction) -> dict[str, Any]:
    """The answer of ``POST /v1/camber`` for ``extraction``.

    Examples
    --------
    >>> result = camberline.extract_camber(camberline.naca("4412"))
    >>> answer = camber_answer(Extraction(result, result.timings_ms))
    >>> answer["max_camber"]["value"] == result.max_camber, answer["contour"]
    (True, None)
    >>> blade = camberline.blade_parameters(result, pitch=0.8)
    >>> answer = camber_answer(Extraction(result, result.timings_ms, blade=blade))
    >>> answer["blade"]["te_circle"], round(answer["blade"]["solidity"], 2)
    (None, 1.25)
    """
    result = extraction.result
    return {
        "camber": result.camber.tolist(),
        "leading_edge": result.leading_edge.tolist(),
        "trailing_edge": result.trailing_edge.tolist(),
        "chord": result.chord,
        "angle_deg": result.angle_deg,
        "max_camber": {"value": result.max_camber, "at": result.max_camber_at},
        "max_thickness": {"value": result.max_thickness, "at": result.max_thickness_at},
        "thickness": {"chord_fraction": result.chord_fraction.tolist(),
                      "thickness": result.thickness.tolist()},
        "le_radius": result.le_radius,
        "te_thickness": result.te_thickness,
        "input_kind": result.input_kind,
        "points_used": result.points_used,
        "method": result.method,
        "resolution": result.resolution,
        "plain": result.plain,
        "convention": result.convention,
        "outline": result.outline,
        "noise": result.noise,
        "warnings": _warnings(result),
        "stations": None if extraction.stations is None else _stations(extraction.stations),
        "images": None if extraction.images is None else {
            kind.value: PNG_DATA_URL + base64.b64encode(png).decode("ascii")
            for kind, png in extraction.images.items()},
        "contour": result.contour.tolist() if extraction.contour else None,
        "blade": None if extraction.blade is None else _blade(extraction.blade),
        "timings_ms": dict(extraction.timings_ms),
    }


@dataclass(frozen=True)
class ElementsExtraction:
    """A multi-element section's computation as the core gave it.

    Attributes
    ----------
    result : camberline.MultiElementResult
    elements : tuple of Extraction
        Each element's, front to back (its result is ``result.elements[k]``).
    timings_ms : mapping of str to float
        Wall time of the whole: the core's phases and the total.
    """

    result: camberline.MultiElementResult
    elements: tuple[Extraction, ...]
    timings_ms: Mapping[str, float]


def elements_answer(extraction: ElementsExtraction) -> dict[str, Any]:
    """The answer of ``POST /v1/camber/elements``: each element as ``POST /v1/camber``
    answers it, and the configuration.

    Examples
    --------
    >>> flap = 0.3 * camberline.naca("4412") + [1.05, -0.08]
    >>> found = camberline.extract_elements([camberline.naca("2412"), flap])
    >>> answer = elements_answer(ElementsExtraction(
    ...     found, tuple(Extraction(e, e.timings_ms) for e in found.elements), {}))
    >>> answer["main"], [round(e["chord"], 3) for e in answer["elements"]]
    (0, [1.0, 0.3])
    >>> round(answer["overlap"][0], 3), len(answer["gap_points"][0])
    (-0.05, 2)
    """
    found = extraction.result
    return {
        "elements": [camber_answer(element) for element in extraction.elements],
        "names": list(found.names),
        "main": found.main,
        "angle_deg": found.angle_deg.tolist(),
        "gap": found.gap.tolist(),
        "gap_points": found.gap_points.tolist(),
        "overlap": found.overlap.tolist(),
        "timings_ms": dict(extraction.timings_ms),
    }


@dataclass(frozen=True)
class MeshFile:
    """A mesh written in a file format.

    Attributes
    ----------
    format : camberline.MeshFormat
    data : bytes
        The file's content.
    vertices, faces : int
        How many the mesh has.
    """

    format: camberline.MeshFormat
    data: bytes
    vertices: int
    faces: int


@dataclass(frozen=True)
class SurfaceExtraction:
    """One surface's computation as the core gave it: what a surface answer is made of.

    Attributes
    ----------
    surface : camberline.CamberSurface
    timings_ms : mapping of str to float
        Wall time per phase of the computation.
    blade : bool
        Whether blade parameters were asked for (the answer's ``blades`` is then a list).
    mesh : MeshFile or None
        The camber surface's mesh, if it was asked for.
    """

    surface: camberline.CamberSurface
    timings_ms: Mapping[str, float]
    blade: bool = False
    mesh: MeshFile | None = None


def surface_answer(extraction: SurfaceExtraction) -> dict[str, Any]:
    """The answer of ``POST /v1/camber/surface`` for ``extraction``: the spanwise arrays of
    :class:`camberline.CamberSurface` under its names, null at failed stations.

    Examples
    --------
    >>> sections = [np.column_stack([camberline.naca("2412", 80), np.full(80, z)]) for z in (0, 1)]
    >>> answer = surface_answer(SurfaceExtraction(camberline.camber_surface(sections), {}))
    >>> answer["stations"], [round(c, 4) for c in answer["chord"]], answer["errors"]
    ([0.0, 1.0], [1.0, 1.0], [None, None])
    >>> answer["warnings"]
    [[], []]
    >>> len(answer["camber"][1]), answer["camber"][1][0][2], answer["blades"]
    (101, 1.0, None)
    """
    surface, mesh = extraction.surface, extraction.mesh
    return {
        "cut": surface.cut,
        "span_axis": surface.span_axis.tolist(),
        "axis_point": surface.axis_point.tolist(),
        "reference_axis": surface.reference_axis.tolist(),
        "stations": surface.stations.tolist(),
        "chord": _nullable(surface.chord),
        "twist_deg": _nullable(surface.twist_deg),
        "max_camber": _nullable(surface.max_camber),
        "max_camber_at": _nullable(surface.max_camber_at),
        "max_thickness": _nullable(surface.max_thickness),
        "max_thickness_at": _nullable(surface.max_thickness_at),
        "leading_edge": _nullable_points(surface.leading_edge),
        "trailing_edge": _nullable_points(surface.trailing_edge),
        "camber": [_nullable_points(line) if ok else None
                   for line, ok in zip(surface.camber, surface.ok, strict=True)],
        "errors": [None if error is None else {"code": error.code, "detail": error.message}
                   for error in surface.errors],
        "warnings": [[] if section is None else _warnings(section)
                     for section in surface.sections],
        "blades": [None if blade is None else _blade(blade) for blade in surface.blades]
        if extraction.blade else None,
        "mesh": None if mesh is None else {
            "format": mesh.format, "data": base64.b64encode(mesh.data).decode("ascii"),
            "vertices": mesh.vertices, "faces": mesh.faces},
        "timings_ms": dict(extraction.timings_ms),
    }


def comparison_answer(comparison: camberline.SectionComparison,
                      timings_ms: Mapping[str, float]) -> dict[str, Any]:
    """The answer of ``POST /v1/camber/compare``: the deviations of
    :class:`camberline.SectionComparison` under its names (null where a station's cut
    misses a surface), and each section's answer as ``POST /v1/camber`` gives it, with the
    outline used.

    Examples
    --------
    >>> nominal = camberline.extract_camber(camberline.naca("2412", 120))
    >>> answer = comparison_answer(camberline.compare_readings(nominal, nominal, stations=5), {})
    >>> answer["twist_deg"], answer["camber_deviation"], len(answer["measured"]["contour"])
    (0.0, [0.0, 0.0, 0.0, 0.0, 0.0], 119)
    """
    def section(result: camberline.CamberResult) -> dict[str, Any]:
        return camber_answer(Extraction(result, result.timings_ms, contour=True))

    return {
        "chord_fraction": comparison.chord_fraction.tolist(),
        "camber_deviation": _nullable(comparison.camber_deviation),
        "thickness_deviation": _nullable(comparison.thickness_deviation),
        "upper_deviation": _nullable(comparison.upper_deviation),
        "lower_deviation": _nullable(comparison.lower_deviation),
        "le_shift": comparison.le_shift.tolist(),
        "te_shift": comparison.te_shift.tolist(),
        "twist_deg": comparison.twist_deg,
        "chord_ratio": comparison.chord_ratio,
        "max_camber_delta": comparison.max_camber_delta,
        "max_thickness_delta": comparison.max_thickness_delta,
        "warnings": [{"code": warning.code, "detail": warning.detail}
                     for warning in comparison.warnings],
        "nominal": section(comparison.nominal),
        "measured": section(comparison.measured),
        "timings_ms": dict(timings_ms),
    }


def _warnings(result: camberline.CamberResult) -> list[dict[str, str]]:
    return [{"code": warning.code, "detail": warning.detail} for warning in result.warnings]


def _stations(found: camberline.Stations) -> dict[str, list[Any]]:
    # NaN (a station beyond the plain line's ends) is null: JSON has no NaN.
    return {
        "chord_fraction": found.chord_fraction.tolist(),
        "point": _nullable_points(found.camber),
        "camber": _nullable(found.height),
        "thickness": _nullable(found.thickness),
    }


def _blade(blade: camberline.BladeParameters) -> dict[str, Any]:
    # The field names of camberline.BladeParameters, one for one.
    return {
        "inlet_angle_deg": blade.inlet_angle_deg,
        "outlet_angle_deg": blade.outlet_angle_deg,
        "camber_angle_deg": blade.camber_angle_deg,
        "stagger_deg": blade.stagger_deg,
        "le_circle": _circle(blade.le_circle),
        "te_circle": _circle(blade.te_circle),
        "le_wedge_deg": blade.le_wedge_deg,
        "te_wedge_deg": blade.te_wedge_deg,
        "chord": blade.chord,
        "axial_chord": blade.axial_chord,
        "camber_length": blade.camber_length,
        "max_thickness": blade.max_thickness,
        "max_thickness_at": blade.max_thickness_at,
        "area": blade.area,
        "centroid": blade.centroid.tolist(),
        "ixx": blade.ixx,
        "iyy": blade.iyy,
        "ixy": blade.ixy,
        "throat": blade.throat,
        "throat_points": None if blade.throat_points is None else blade.throat_points.tolist(),
        "solidity": blade.solidity,
    }


def _circle(circle: camberline.EdgeCircle | None) -> dict[str, Any] | None:
    if circle is None:
        return None
    return {"centre": circle.centre.tolist(), "radius": circle.radius,
            "residual": circle.residual}


def _nullable(values: np.ndarray) -> list[float | None]:
    return [None if math.isnan(v) else v for v in values.tolist()]


def _nullable_points(points: np.ndarray) -> list[list[float] | None]:
    # A point with a NaN (a failed station, the ends of a plain line) is null.
    finite = np.isfinite(points).all(axis=-1)
    return [point if ok else None for point, ok in zip(points.tolist(), finite, strict=True)]
