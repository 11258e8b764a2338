"""The comparison task: a measured section and its nominal in, their deviations out; what a
worker runs for ``POST /v1/camber/compare``, and ``camber compare`` in its own process.

Each section is read as :func:`~.task.extract` reads one (the service's limits on each), then
compared by :func:`camberline.compare_readings`; refusals propagate as there, the core's
naming which section they are about.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

import orjson

import camberline

from ..answer import comparison_answer
from .task import Limits, Options, Section, extract, ms_since

__all__ = ["Comparison", "compare", "compare_json", "comparison"]


@dataclass(frozen=True)
class Comparison:
    """A measured section and its nominal: each an outline (coordinates or ``.dat`` text),
    read with the same extraction options, and the stations of the deviations."""

    nominal: Section
    measured: Section
    extraction: camberline.Options = field(default_factory=camberline.Options)
    stations: int = camberline.COMPARISON_STATIONS


def comparison(task: Comparison, limits: Limits) -> tuple[camberline.SectionComparison,
                                                           dict[str, float]]:
    """Both sections read, then compared, and the time each phase took.

    Raises
    ------
    CamberError
        Either section's refusal (its message names which), or ``invalid_option``.
    LimitError
        Either section past the service's limits.

    Examples
    --------
    >>> from camberline.service.compute.task import NO_LIMITS
    >>> nominal = Section(points=camberline.naca("2412", 120).tolist())
    >>> found, timings = comparison(Comparison(nominal, nominal), NO_LIMITS)
    >>> found.twist_deg, sorted(timings)
    (0.0, ['compare', 'measured', 'nominal'])
    """
    timings: dict[str, float] = {}
    results = []
    for name, section in (("nominal", task.nominal), ("measured", task.measured)):
        began = time.perf_counter()
        asked = Section(points=section.points, dat=section.dat,
                        options=Options(task.extraction, contour=True))
        try:
            results.append(extract(asked, limits).result)
        except camberline.ContourError as error:
            raise camberline.ContourError(error.code, f"the {name} section: {error.message}"
                                          ) from None
        timings[name] = ms_since(began)
    began = time.perf_counter()
    found = camberline.compare_readings(*results, stations=task.stations)
    timings["compare"] = ms_since(began)
    return found, timings


def compare(task: Comparison, limits: Limits) -> dict[str, Any]:
    """:func:`comparison`'s answer, as ``POST /v1/camber/compare`` gives it."""
    return comparison_answer(*comparison(task, limits))


def compare_json(task: Comparison, limits: Limits) -> bytes:
    """:func:`compare`, serialised in the worker (as :func:`~.task.compute_json`)."""
    return orjson.dumps(compare(task, limits))
