"""Multi-element sections: a slat, a main element and flaps, tandem blades, a wing and its flap.

Each element is a closed outline of its own, extracted as one section
(:func:`camberline.extract_camber`); the configuration's figures relate them: each chord's
angle to the main element's (the longest chord), and for each element and the next behind
it the gap (the shortest distance from its trailing edge to the next element's outline) and
the overlap (how far, along the main chord, its trailing edge lies behind the next one's
leading edge). The elements come as separate arrays, as one ``.dat`` file of a block each
(:func:`camberline.read_dat_elements`), or as one set of points: closed loops one after the
other, or a cloud, split into its bodies (:func:`camberline.bodies.separate_bodies`).
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

import numpy as np

from .bodies import closed_loops, separate_bodies
from .camber import CamberResult, extract_camber
from .contour import MIN_POINTS, prepare_contour, read_dat_elements
from .errors import ContourError, ErrorCode
from .grid import GridPlan
from .options import Options
from .outline import Side, nearest_points, read_outline
from .polyline import extent

__all__ = ["MultiElementResult", "extract_elements"]

_SAME = 1e-12
"""Points closer than this share of the points' extent close a loop."""


@dataclass(frozen=True, eq=False)
class MultiElementResult:
    """The camber lines of a multi-element section's elements and how they stand together.

    Lengths are in the input's units.

    Attributes
    ----------
    elements : tuple of CamberResult
        Front to back: by the position of each leading edge along the main chord.
    names : tuple of str
        Each element's name (its ``.dat`` block's name line; ``""`` where there is none).
    main : int
        Index of the main element: the longest chord.
    angle_deg : ndarray, shape (k,)
        Each element's chord angle relative to the main element's, counter-clockwise, in
        (-180, 180] (a slat turned nose-down is positive, a flap turned down negative when the
        section is drawn nose left).
    gap : ndarray, shape (k - 1,)
        For each element and the next: the shortest distance from its trailing edge to the
        next element's outline (its smooth reading, or polygon as the element was read).
    gap_points : ndarray, shape (k - 1, 2, 2)
        The gap's ends: the trailing edge, and the nearest point of the next outline.
    overlap : ndarray, shape (k - 1,)
        For each element and the next: the distance along the main chord from the next
        element's leading edge to this one's trailing edge (positive where the trailing
        edge lies behind the leading edge, over the next element).
    timings_ms : Mapping of str to float
        Wall time: ``split`` (reading and splitting the input), ``elements`` (their
        extractions), ``configuration``.
    """

    elements: tuple[CamberResult, ...]
    names: tuple[str, ...]
    main: int
    angle_deg: np.ndarray
    gap: np.ndarray
    gap_points: np.ndarray
    overlap: np.ndarray
    timings_ms: Mapping[str, float]

    def without_fields(self) -> MultiElementResult:
        """The same result without the elements' grid arrays (see
        :meth:`CamberResult.without_fields`)."""
        return dataclasses.replace(self, elements=tuple(e.without_fields() for e in self.elements))

    def __getstate__(self) -> dict[str, object]:
        return {**self.__dict__, "timings_ms": dict(self.timings_ms)}

    def __setstate__(self, state: dict[str, object]) -> None:
        self.__dict__.update(state, timings_ms=MappingProxyType(state["timings_ms"]))


def extract_elements(
    source: str | np.ndarray | Sequence[np.ndarray],
    options: Options | None = None,
    *,
    admit: Callable[[GridPlan], None] | None = None,
    **fields: Any,
) -> MultiElementResult:
    """Camber lines of a multi-element section, front to back, and the configuration.

    Parameters
    ----------
    source : str, array_like of shape (n, 2), or sequence of array_like
        The text of a ``.dat`` file with a block of coordinates per element
        (:func:`camberline.read_dat_elements`); one set of points, closed loops given one
        after the other or an unordered cloud of several bodies; or the elements' points,
        one array each (any order of elements, each ordered or a cloud).
    options : Options, optional
        How each element's camber line is extracted (:func:`camberline.extract_camber`).
    admit : callable, optional
        Called with each element's :class:`~camberline.GridPlan` before its fields are
        computed (see :func:`camberline.extract_camber`).
    **fields
        Options given one by one.

    Returns
    -------
    MultiElementResult

    Raises
    ------
    ContourError
        The source holds no readable points (``parse_error``), or an element is refused: the
        detail names it (``element 2 of 3 (main): ...``).
    OptionError
        An option is out of range.

    Examples
    --------
    A main element and a flap turned 30 degrees down, its leading edge 0.08 chord ahead of
    the main trailing edge:

    >>> import camberline
    >>> down = np.radians(-30.0)
    >>> turn = np.array([[np.cos(down), np.sin(down)], [-np.sin(down), np.cos(down)]])
    >>> flap = 0.3 * camberline.naca("4412") @ turn + [0.92, -0.04]
    >>> found = camberline.extract_elements([flap, camberline.naca("2412")])
    >>> [round(e.chord, 3) for e in found.elements], found.main
    ([1.0, 0.3], 0)
    >>> [round(float(a), 1) for a in found.angle_deg], round(float(found.overlap[0]), 3)
    ([0.0, -30.0], 0.08)
    >>> round(float(found.gap[0]), 3)
    0.049
    """
    options = Options.given(options, **fields)
    started = time.perf_counter()
    named = _elements_of(source)
    split_ms = 1e3 * (time.perf_counter() - started)
    results = []
    for index, (name, points) in enumerate(named):
        try:
            results.append(extract_camber(points, options, admit=admit))
        except ContourError as error:
            raise ContourError(error.code, f"{_which(index, len(named), name)}: "
                               f"{error.message}") from None
    elements_ms = 1e3 * (time.perf_counter() - started) - split_ms
    main = int(np.argmax([result.chord for result in results]))
    along = _unit(results[main].trailing_edge - results[main].leading_edge)
    order = sorted(range(len(results)),
                   key=lambda k: float((results[k].leading_edge - results[main].leading_edge)
                                       @ along))
    results = [results[k] for k in order]
    names = tuple(named[k][0] for k in order)
    main = order.index(main)
    angle = np.array([_wrapped(result.angle_deg - results[main].angle_deg)
                      for result in results])
    gap_points = np.array([_gap_ends(results[k].trailing_edge, results[k + 1])
                           for k in range(len(results) - 1)]).reshape(-1, 2, 2)
    gap = np.hypot(*(gap_points[:, 1] - gap_points[:, 0]).T)
    overlap = np.array([float((results[k].trailing_edge - results[k + 1].leading_edge) @ along)
                        for k in range(len(results) - 1)])
    configuration_ms = 1e3 * (time.perf_counter() - started) - split_ms - elements_ms
    return MultiElementResult(
        elements=tuple(results), names=names, main=main, angle_deg=_frozen(angle),
        gap=_frozen(gap), gap_points=_frozen(gap_points), overlap=_frozen(overlap),
        timings_ms=MappingProxyType({"split": split_ms, "elements": elements_ms,
                                     "configuration": configuration_ms}))


def _elements_of(source: str | np.ndarray | Sequence[np.ndarray]
                 ) -> list[tuple[str, np.ndarray]]:
    """The source's elements, named where a file names them, in the order given."""
    if isinstance(source, str):
        return read_dat_elements(source)
    try:
        points = np.asarray(source, dtype=float)
    except (TypeError, ValueError):  # arrays of different lengths: one an element
        points = None
    if points is not None and points.ndim == 2:
        if points.shape[1] != 2:
            raise ContourError(ErrorCode.PARSE_ERROR, "points must be a list of [x, y] pairs")
        return [("", points[body]) for body in _bodies(points)]
    elements = [np.asarray(element, dtype=float) for element in source]
    if not elements:
        raise ContourError(ErrorCode.PARSE_ERROR, "no elements given")
    return [("", element) for element in elements]


def _bodies(points: np.ndarray) -> list[np.ndarray]:
    """One set of points as its elements' indices: closed loops one after the other, else the
    bodies the points fall into."""
    if not np.all(np.isfinite(points)):
        return [np.arange(len(points))]  # refused as non_finite by the element
    span = extent(points)
    loops = closed_loops(points, _SAME * span) if span > 0 else None
    if loops is not None and min(len(loop) for loop in loops) > MIN_POINTS:
        return loops
    return separate_bodies(points, MIN_POINTS)


def _gap_ends(point: np.ndarray, element: CamberResult) -> np.ndarray:
    """``point`` and the nearest point of ``element``'s outline, read as it was."""
    contour = prepare_contour(element.contour)
    curve = read_outline(contour.ring, element.outline)
    local = contour.frame.to_local(point[None, :])
    found, = nearest_points((Side(curve, 0.0, curve.length),), local)
    return np.array([point, contour.frame.to_input(found.foot)[0]])


def _which(index: int, count: int, name: str) -> str:
    return f"element {index + 1} of {count}" + (f" ({name})" if name else "")


def _unit(vector: np.ndarray) -> np.ndarray:
    return vector / np.hypot(*vector)


def _wrapped(angle: float) -> float:
    """An angle in degrees in (-180, 180]."""
    return float(180.0 - (180.0 - angle) % 360.0)


def _frozen(array: np.ndarray) -> np.ndarray:
    array = np.ascontiguousarray(array, dtype=float)
    array.flags.writeable = False
    return array

