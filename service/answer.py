"""The JSON answer for one section, built from the core's types: the one place its keys are
spelled.

``POST /v1/camber`` serves it (the contract's ``CamberResponse`` describes it, and a test
holds each to the other), ``camber FILE --json`` prints it and ``camber batch`` writes one a
line. Plain dicts, lists and numbers, ready for orjson.
"""

from __future__ import annotations

import base64
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

import core

__all__ = ["PNG_DATA_URL", "Extraction", "camber_answer"]

PNG_DATA_URL = "data:image/png;base64,"
"""How an image starts in the answer."""


@dataclass(frozen=True)
class Extraction:
    """One section's computation as the core gave it: what an answer is made of.

    Attributes
    ----------
    result : core.CamberResult
    timings_ms : mapping of str to float
        Wall time per stage: the core's, and the service's own (``parse``, ``images``).
    stations : core.Stations or None
        The line read at the chord fractions asked for, if any were.
    images : mapping of core.ImageKind to bytes, or None
        The PNG images asked for, if any were.
    contour : bool
        Whether the answer carries the outline used.
    """

    result: core.CamberResult
    timings_ms: Mapping[str, float]
    stations: core.Stations | None = None
    images: Mapping[core.ImageKind, bytes] | None = None
    contour: bool = False


def camber_answer(extraction: Extraction) -> dict[str, Any]:
    """The answer of ``POST /v1/camber`` for ``extraction``.

    Examples
    --------
    >>> result = core.extract_camber(core.naca("4412"))
    >>> answer = camber_answer(Extraction(result, result.timings_ms))
    >>> answer["max_camber"]["value"] == result.max_camber, answer["contour"]
    (True, None)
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
        "stations": None if extraction.stations is None else _stations(extraction.stations),
        "images": None if extraction.images is None else {
            kind.value: PNG_DATA_URL + base64.b64encode(png).decode("ascii")
            for kind, png in extraction.images.items()},
        "contour": result.contour.tolist() if extraction.contour else None,
        "timings_ms": dict(extraction.timings_ms),
    }


def _stations(found: core.Stations) -> dict[str, list[Any]]:
    # NaN (a station beyond the plain line's ends) is null: JSON has no NaN.
    return {
        "chord_fraction": found.chord_fraction.tolist(),
        "point": [None if math.isnan(px) else [px, py] for px, py in found.camber.tolist()],
        "camber": _nullable(found.height),
        "thickness": _nullable(found.thickness),
    }


def _nullable(values: np.ndarray) -> list[float | None]:
    return [None if math.isnan(v) else v for v in values.tolist()]
