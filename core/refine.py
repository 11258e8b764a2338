"""Refinement against the exact contour: points equidistant from both sides.

In the chord frame (leading edge at the origin, trailing edge at (1, 0)) each camber point is
sought on the chord-normal line through its station, where the distances to the two sides of
the outline are equal. That is the medial axis exactly, whatever the grid spacing.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from . import _kernels
from ._kernels import TOLERANCE
from .outline import Side

__all__ = ["LINE_TOLERANCE", "TOLERANCE", "MedialPoints", "chord_normal_points",
           "medial_points", "ridge_guess", "until_straight"]

LINE_TOLERANCE = 2e-6
"""Largest gap (chords) left between a returned polyline's segment and the line it stands for,
checked at each segment's middle station."""
_MAX_ROUNDS = 12


@dataclass(frozen=True, eq=False)
class MedialPoints:
    """Equidistant points found on chord-normal lines.

    Attributes
    ----------
    y : ndarray, shape (m,)
        Height of each point; NaN where the line holds no equidistant point.
    radius : ndarray, shape (m,)
        Distance to either side: the inscribed circle's radius; NaN also where ``y`` is
        only estimated (see :func:`medial_points`' ``enough``).
    """

    y: np.ndarray
    radius: np.ndarray


def chord_normal_points(xs: np.ndarray, guess: np.ndarray, ring: np.ndarray
                        ) -> tuple[np.ndarray, np.ndarray]:
    """Midpoint and length of the outline's cut along each line ``x = xs``.

    The chord-normal convention (XFOIL, AeroSandbox): the camber point halfway between the
    upper and lower surface at the same chord station, the cut's length as thickness. The
    cut is the interior interval holding the guess (else the widest); NaN where none.

    Parameters
    ----------
    xs : ndarray, shape (m,)
        Stations, chord frame.
    guess : ndarray, shape (m,)
        A height inside the section at each station (from the ridge).
    ring : ndarray, shape (n, 2)
        The closed outline's vertices, chord frame.

    Returns
    -------
    height, thickness : ndarray, shape (m,)

    Examples
    --------
    >>> kite = np.array([[0.0, 0.0], [0.5, -0.05], [1.0, 0.0], [0.5, 0.15]])
    >>> height, thickness = chord_normal_points(np.array([0.25, 0.5, 1.5]), np.zeros(3), kite)
    >>> height.round(6).tolist(), thickness.round(6).tolist()
    ([0.025, 0.05, nan], [0.1, 0.2, nan])
    """
    xs, guess = _stations(xs, guess)
    lo, hi = _kernels.interval(np.ascontiguousarray(ring, dtype=float), xs, guess)
    return 0.5 * (lo + hi), hi - lo


def _stations(xs: np.ndarray, guess: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Stations and their guesses as float arrays of one length (the compiled loops read
    both by the stations' index, unchecked)."""
    xs, guess = np.ascontiguousarray(xs, dtype=float), np.ascontiguousarray(guess, dtype=float)
    if xs.shape != guess.shape or xs.ndim != 1:
        raise ValueError(f"{xs.shape} stations but {guess.shape} guesses")
    return xs, guess


def medial_points(xs: np.ndarray, guess: np.ndarray, ring: np.ndarray, side_a: Side,
                  side_b: Side, enough: np.ndarray | None = None) -> MedialPoints:
    """Points on the lines ``x = xs`` equidistant from two sides of an outline.

    Safeguarded Newton iteration inside the interior interval of each line: the difference
    of the two distances changes sign across the interval, and its derivative along the line
    follows from the nearest points; a step leaving the bracket is replaced by bisection.

    Parameters
    ----------
    xs : ndarray, shape (m,)
        Stations, chord frame.
    guess : ndarray, shape (m,)
        First estimate of each point's height (from the ridge).
    ring : ndarray, shape (n, 2)
        The closed outline's vertices, chord frame, for the interior intervals.
    side_a, side_b : Side
        The outline's two sides between leading and trailing edge, chord frame: ``side_a``
        starts at the leading edge and ``side_b`` ends there (:func:`camberline.edges.split_sides`).
    enough : ndarray, shape (m,), optional
        Where the first Newton step from the guess is shorter than this (and the feet lie
        clearly above and below), the height is that step's estimate, its radius NaN: good
        to the step's square, which is all a straightness check needs (a step of the line's
        tolerance leaves some 1e-12). Zero (the default): every point is solved to
        :data:`TOLERANCE`.

    Returns
    -------
    MedialPoints

    Examples
    --------
    >>> from camberline.options import Outline
    >>> from camberline.outline import Side, read_outline
    >>> t = np.linspace(0.0, 2 * np.pi, 64, endpoint=False)
    >>> ellipse = np.column_stack([0.5 + 0.5 * np.cos(t), 0.1 * np.sin(t)])
    >>> curve = read_outline(ellipse, Outline.SMOOTH)
    >>> half = curve.knots[32]  # the vertex at (0, 0): the sides meet there and at (1, 0)
    >>> # radius b sqrt(1 - x0^2 / (a^2 - b^2)), x0 from the centre
    >>> medial = medial_points(np.array([0.3, 0.5]), np.zeros(2), ellipse,
    ...                        Side(curve, 0.0, half), Side(curve, half, curve.length))
    >>> bool(np.abs(medial.y).max() < 1e-12), medial.radius.round(4).tolist()
    (True, [0.0913, 0.1])
    """
    xs, guess = _stations(xs, guess)
    enough = np.zeros(len(xs)) if enough is None else np.ascontiguousarray(enough, dtype=float)
    if enough.shape != xs.shape:
        raise ValueError(f"{xs.shape} stations but {enough.shape} step bounds")
    y, radius = _kernels.medial(np.ascontiguousarray(ring, dtype=float), xs, guess, enough,
                        side_a.arrays, side_b.arrays)
    return MedialPoints(y=y, radius=radius)


def ridge_guess(ridge_c: np.ndarray, xs: np.ndarray) -> np.ndarray:
    """Ridge height at stations ``xs``, continued straight to the leading and trailing edge.

    Only the ridge points that advance along the chord are used.

    Parameters
    ----------
    ridge_c : ndarray, shape (k, 2)
        The ridge chain, chord frame, leading edge end first.
    xs : ndarray, shape (m,)
        Stations.

    Returns
    -------
    ndarray, shape (m,)

    Examples
    --------
    The third ridge point steps back along the chord and is left out:

    >>> ridge_c = np.array([[0.2, 0.03], [0.5, 0.05], [0.45, 0.9], [0.8, 0.02]])
    >>> ridge_guess(ridge_c, np.array([0.1, 0.35, 0.9])).round(6).tolist()
    [0.015, 0.04, 0.01]
    """
    return _kernels.ridge_guess(np.ascontiguousarray(ridge_c, dtype=float),
                                np.ascontiguousarray(xs, dtype=float))


def until_straight(solve: Callable[[np.ndarray, np.ndarray | None, np.ndarray],
                                   tuple[np.ndarray, np.ndarray]],
                   stations: np.ndarray, ends: tuple[np.ndarray, np.ndarray],
                   max_points: int, tolerance: float = LINE_TOLERANCE
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Stations where a line is solved, added until the polyline through them is straight to
    ``tolerance``: every segment's middle station is solved, and a segment whose middle point
    is farther than that from it is split, its pieces checked in turn.

    Each round is one call of ``solve`` (whose cost is mostly per call), so segments are
    split at once into as many pieces as their gap asks for (the gap shrinks as the square
    of a segment's length on a smooth line), the pieces' middle stations solved with them.
    Where the lines through a segment's neighbours meet inside it and foretell its middle
    (a kink: where the medial axis meets a branch, or the leading edge's normal), it is
    split there and at its middle instead; a piece still bent is split in
    :data:`_SPLIT_AGAIN` (or at its kink) in turn.

    Parameters
    ----------
    solve : callable
        ``(xs, guess, enough) -> (height, value)``: the line's height and a quantity carried
        along (NaN where there is no point), from a guess of the height (None at first; then
        the polyline so far, which is close). A middle station, only checked, may come as an
        estimate good to ``enough`` squared (value NaN) where it is known to lie within
        ``enough`` (the tolerance; zero at the others) of its guess; it is solved again
        should it join the line.
    stations : ndarray, shape (m,)
        First stations, increasing, strictly between the ends.
    ends : tuple of ndarray
        ``(x, height, value)`` rows of the two end points, each shape (3,).
    max_points : int
        Stop adding once the line has this many points (with as many first stations, none
        is checked).

    Returns
    -------
    x, height, value : ndarray
        The line's points, ends included, in station order.

    Examples
    --------
    >>> def parabola(xs, guess, enough):
    ...     return xs * (1 - xs), np.ones_like(xs)
    >>> x, y, _ = until_straight(parabola, np.array([0.5]), (np.zeros(3), np.array([1.0, 0, 1])),
    ...                          1000, tolerance=1e-4)
    >>> bool(np.all(np.diff(x) ** 2 / 4 <= 1e-4)), len(x) < 100  # the gap is |y''| h^2 / 8
    (True, True)
    """
    x = np.concatenate([[ends[0][0]], stations, [ends[1][0]]])
    checking = len(x) < max_points
    first = np.concatenate([stations, _middles(x)]) if checking else stations
    height, value = solve(first, None, _checked(len(first), len(stations), tolerance))
    keep = np.concatenate([[True], np.isfinite(height[:len(stations)]), [True]])
    x = x[keep]
    y = np.concatenate([[ends[0][1]], height[:len(stations)], [ends[1][1]]])[keep]
    v = np.concatenate([[ends[0][2]], value[:len(stations)], [ends[1][2]]])[keep]
    # The middle stations solved so far (NaN where the line has no point).
    solved = (first[len(stations):], height[len(stations):], value[len(stations):])
    for round_ in range(_MAX_ROUNDS):
        if not checking or len(x) >= max_points:
            break
        x_new, y_new, v_new, wanted, pieces_middles, line_x, line_y = _kernels.plan_round(
            x, y, v, *solved, tolerance, max_points - len(x), round_ == 0)
        if not len(wanted):
            if round_ == 0:
                continue  # no first split fits the budget; _SPLIT_AGAIN's pieces may
            break
        vertices = int(np.isnan(y_new).sum())  # the first stations wanted
        height, value = solve(wanted, _kernels.guesses(line_x, line_y, wanted),
                              _checked(len(wanted), vertices, tolerance))
        x, y, v, solved = _kernels.merge_round(x_new, y_new, v_new, wanted, pieces_middles,
                                               height, value, *solved)
    return x, y, v


def _middles(x: np.ndarray) -> np.ndarray:
    return 0.5 * (x[:-1] + x[1:])


def _checked(count: int, points: int, tolerance: float) -> np.ndarray:
    """``enough`` for ``count`` stations of which the first ``points`` join the line."""
    enough = np.full(count, tolerance)
    enough[:points] = 0.0
    return enough
