"""The compute task: one section in, its answer out; what a worker runs, and ``camber FILE``
in its own process.

Pipeline refusals propagate as the core's :class:`~camberline.CamberError` and the limits its
caller set as :class:`~camberline.service.compute.errors.LimitError`, both of which pickle
across the process boundary; anything else is a bug.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable, Collection, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import orjson

import camberline

# What the tasks run, imported with this module rather than at its first use: the workers'
# fork server imports it once, and every worker forks with the core's stages loaded.
from camberline import (
    ImageKind,
    Method,
    OptionError,
    blade_parameters,
    extract_camber,
    read_dat,
    render_images,
    sample_stations,
)

from ..answer import ElementsExtraction, Extraction, camber_answer, elements_answer
from .cost import REFERENCE, Budget, CostModel, refusal
from .errors import TooCostlyError, TooManyPointsError

__all__ = ["NO_LIMITS", "Blade", "Elements", "Limits", "Options", "Section", "admission",
           "compute", "compute_each_json", "compute_elements_json", "compute_json", "extract",
           "extract_elements", "ms_since"]


@dataclass(frozen=True)
class Blade:
    """What :func:`camberline.blade_parameters` is asked with: the ``blade`` option (the contract's
    ``BladeOptions``); checked by the core.

    Examples
    --------
    >>> Blade(pitch=0.8)
    Blade(axial=(1.0, 0.0), pitch=0.8)
    """

    axial: tuple[float, float] = (1.0, 0.0)
    pitch: float | None = None


@dataclass(frozen=True)
class Options:
    """What to answer for a section: the ``options`` of ``POST /v1/camber``, already
    validated (the contract's ``CamberOptions`` documents each; a test keeps the two alike):
    the core's extraction options, and what the answer carries besides.

    Examples
    --------
    >>> Options(camberline.Options(method="heat")).extraction.convention
    <Convention.MEDIAL: 'medial'>
    """

    extraction: camberline.Options = field(default_factory=camberline.Options)
    images: Collection[ImageKind] = frozenset()
    stations: Sequence[float] | None = None
    contour: bool = False
    blade: Blade | None = None


@dataclass(frozen=True)
class Section:
    """One section to compute: its outline, as coordinates or as the text of a ``.dat``
    file, and the options."""

    points: Sequence[Sequence[float]] | None = None
    dat: str | None = None
    options: Options = field(default_factory=Options)


@dataclass(frozen=True)
class Elements:
    """A multi-element section to compute: its elements' points (a list each), the text of
    a ``.dat`` file of a block each, or one set of points (a cloud of several bodies, or
    their loops one after another); and the options each element is extracted with."""

    elements: Sequence[Sequence[Sequence[float]]] | None = None
    dat: str | None = None
    points: Sequence[Sequence[float]] | None = None
    options: Options = field(default_factory=Options)


@dataclass(frozen=True)
class Limits:
    """The service's limits that can only be checked once the input is parsed."""

    max_points: int
    max_resolution: int
    budget: Budget | None = field(default=None, kw_only=True)
    """What one computation may cost (see :mod:`.cost`); None admits any."""
    cost: CostModel = field(default=REFERENCE, kw_only=True)
    """The cost model of the machine."""

    def check_resolution(self, resolution: int | None) -> None:
        """Refuse a resolution above :attr:`max_resolution` (None, chosen by the core, is
        bounded by its own range).

        Raises
        ------
        OptionError
            ``resolution`` is above the limit.

        Examples
        --------
        >>> Limits(max_points=1000, max_resolution=512).check_resolution(1024)
        Traceback (most recent call last):
        ...
        camberline.errors.OptionError: resolution must be at most 512 on this service
        """
        if resolution is not None and resolution > self.max_resolution:
            raise OptionError(f"resolution must be at most {self.max_resolution} on this service")


NO_LIMITS = Limits(max_points=sys.maxsize, max_resolution=sys.maxsize)
"""A local run has no service limits: only the core's own option ranges apply."""


def admission(limits: Limits, method: Method, began: float
              ) -> Callable[[camberline.GridPlan], None]:
    """The ``admit`` hook of :func:`camberline.extract_camber` for a computation that began at
    ``began`` (:func:`time.perf_counter`): it raises :class:`TooCostlyError` for a grid that
    would not fit the limits' budget, before any field is computed on it.

    Examples
    --------
    >>> tight = Limits(max_points=1000, max_resolution=4096, budget=Budget(1.0, 10**6))
    >>> admit = admission(tight, Method.HEAT, time.perf_counter())
    >>> admit(camberline.GridPlan.of_box(thickness=0.12, resolution=300, points=160))
    >>> admit(camberline.GridPlan.of_box(thickness=0.12, resolution=4096, points=160))
    Traceback (most recent call last):
    ...
    camberline.service.compute.errors.TooCostlyError: the grid would have 2,047,397 cells, ...
    """

    def admit(plan: camberline.GridPlan) -> None:
        if limits.budget is not None and (reason := refusal(
                plan, method, limits.budget, limits.cost,
                spent_s=time.perf_counter() - began)) is not None:
            raise TooCostlyError(reason)

    return admit


def extract(section: Section, limits: Limits) -> Extraction:
    """Extract the camber line of ``section``, with what its options ask for besides.

    Raises
    ------
    CamberError
        The core's refusals, and ``invalid_option`` for a resolution above the limit (or a
        blade option the core refuses).
    TooManyPointsError
        More distinct points than the limit.
    TooCostlyError
        The computation would not fit the budget; raised before any field is computed.

    Examples
    --------
    >>> text = "NACA 0012\\n" + "\\n".join(f"{x} {y}" for x, y in camberline.naca("0012"))
    >>> found = extract(Section(dat=text, options=Options(stations=[0.3])), NO_LIMITS)
    >>> round(float(found.stations.thickness[0]), 2), sorted(found.timings_ms)[-2:]
    (0.12, ['refine', 'ridge'])
    """
    options = section.options
    limits.check_resolution(options.extraction.resolution)
    timings: dict[str, float] = {}
    began = time.perf_counter()
    if section.dat is not None:
        points = read_dat(section.dat)
        timings["parse"] = ms_since(began)
    else:
        points = np.asarray(section.points, dtype=float).reshape(-1, 2)
    if len(points) > limits.max_points:
        raise TooManyPointsError(
            f"{len(points)} points; this service accepts at most {limits.max_points}")

    result = extract_camber(
        points, options.extraction, admit=admission(limits, options.extraction.method, began))
    return _extras(result, options, timings)


def _extras(result: camberline.CamberResult, options: Options, timings: dict[str, float]
            ) -> Extraction:
    """One section's extraction with what its options ask for besides the core's answer."""
    stations = (None if options.stations is None
                else sample_stations(result, options.stations))
    blade = None
    if options.blade is not None:
        started = time.perf_counter()
        blade = blade_parameters(result, axial=options.blade.axial,
                                            pitch=options.blade.pitch)
        timings["blade"] = ms_since(started)
    images = None
    if options.images:
        started = time.perf_counter()
        images = render_images(result, sorted(options.images))
        timings["images"] = ms_since(started)
    return Extraction(result, {**result.timings_ms, **timings}, stations=stations,
                      images=images, contour=options.contour, blade=blade)


def extract_elements(elements: Elements, limits: Limits) -> ElementsExtraction:
    """Extract the elements of a multi-element section, each with what its options ask for
    besides (as :func:`extract` does one section's).

    Raises
    ------
    CamberError
        The core's refusals (naming the element), and ``invalid_option`` as :func:`extract`.
    TooManyPointsError
        More points in all than the limit.
    TooCostlyError
        An element's computation would not fit what is left of the budget.

    Examples
    --------
    >>> flap = 0.3 * camberline.naca("4412") + [1.05, -0.08]
    >>> found = extract_elements(Elements(elements=[camberline.naca("2412").tolist(),
    ...                                             flap.tolist()]), NO_LIMITS)
    >>> [round(e.result.chord, 3) for e in found.elements], round(float(found.result.gap[0]), 3)
    ([1.0, 0.3], 0.09)
    """
    options = elements.options
    limits.check_resolution(options.extraction.resolution)
    began = time.perf_counter()
    source: Any
    if elements.dat is not None:
        source = elements.dat
    elif elements.points is not None:
        source = np.asarray(elements.points, dtype=float).reshape(-1, 2)
    else:
        source = [np.asarray(points, dtype=float).reshape(-1, 2)
                  for points in elements.elements or ()]
    count = (len(source) if isinstance(source, np.ndarray)
             else sum(map(len, source)) if isinstance(source, list) else 0)
    if count > limits.max_points:
        raise TooManyPointsError(
            f"{count} points in all; this service accepts at most {limits.max_points}")
    found = camberline.extract_elements(
        source, options.extraction, admit=admission(limits, options.extraction.method, began))
    if isinstance(source, str):
        total = sum(len(element.contour) for element in found.elements)
        if total > limits.max_points:  # (the text is bounded by the body limit)
            raise TooManyPointsError(
                f"{total} points in all; this service accepts at most {limits.max_points}")
    extractions = tuple(_extras(result, options, {}) for result in found.elements)
    return ElementsExtraction(found, extractions, {**found.timings_ms,
                                                  "total": ms_since(began)})


def compute(section: Section, limits: Limits) -> dict[str, Any]:
    """:func:`extract`'s answer, as ``POST /v1/camber`` gives it.

    Examples
    --------
    >>> answer = compute(Section(points=camberline.naca("4412").tolist()), NO_LIMITS)
    >>> round(answer["max_camber"]["value"], 3), answer["stations"]
    (0.04, None)
    """
    return camber_answer(extract(section, limits))


def compute_elements_json(elements: Elements, limits: Limits) -> bytes:
    """:func:`extract_elements`' answer, as ``POST /v1/camber/elements`` gives it, serialised
    in the worker (see :func:`compute_json`)."""
    return orjson.dumps(elements_answer(extract_elements(elements, limits)))


def compute_json(section: Section, limits: Limits) -> bytes:
    """:func:`compute`, serialised here: the answer crosses the process boundary as JSON
    bytes the server sends unchanged, so the one server process neither re-validates nor
    re-encodes it, and workers, not the event loop, pay for the encoding."""
    return orjson.dumps(compute(section, limits))


def compute_each_json(sections: Sequence[Section], limits: Limits) -> list[bytes | Exception]:
    """:func:`compute_json` of each section, the exception it raised in place of a refused
    one's answer: several sections (a batch's files) cross the process boundary at once, so
    that the caller pays one hand-over for them.

    Examples
    --------
    >>> good = Section(points=camberline.naca("0012", 40).tolist())
    >>> bad = Section(points=[[0.0, 0.0], [1.0, 0.0]])
    >>> [type(answer).__name__ for answer in compute_each_json([good, bad], NO_LIMITS)]
    ['bytes', 'ContourError']
    """
    answers: list[bytes | Exception] = []
    for section in sections:
        try:
            answers.append(compute_json(section, limits))
        except Exception as error:  # the caller records it as that section's outcome
            answers.append(error)
    return answers


def ms_since(started: float) -> float:
    """Milliseconds since ``started`` (:func:`time.perf_counter`): a phase's timing.

    Examples
    --------
    >>> 0.0 <= ms_since(time.perf_counter()) < 1e3
    True
    """
    return 1e3 * (time.perf_counter() - started)
