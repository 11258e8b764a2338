"""Refinement against the exact contour: points equidistant from both sides.

In the chord frame (leading edge at the origin, trailing edge at (1, 0)) each camber point is
sought on the chord-normal line through its station, where the distances to the two sides of
the outline are equal. That is the medial axis exactly, whatever the grid spacing.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numba
import numpy as np

from .outline import Side, _cubic_at, _nearest
from .polyline import _bisect_left, vertical_crossings

__all__ = ["LINE_TOLERANCE", "MedialPoints", "chord_normal_points", "medial_points",
           "ridge_guess", "until_straight"]

LINE_TOLERANCE = 2e-6
"""Largest gap (chords) left between a returned polyline's segment and the line it stands for,
checked at each segment's middle station."""
_MAX_ROUNDS = 12
_SPLIT_MARGIN = 1.15
"""A bent segment is split into this many times the pieces its gap asks for: the line's
curvature varies along it."""
_SPLIT_AGAIN = 4
"""A piece still bent is split into this many (or at its kink and middle): another round
costs more than the stations."""
_SHORTEST = 1e-5
"""Chords: a segment this short that is still bent holds a jump (the line meeting an end it
does not reach), which no split straightens."""
_KINK_APART = 0.05
"""A kink station is kept this share of its segment away from the others."""
_KINK_FIT = 0.25
"""A first segment is read as kinked when its neighbours' lines foretell its middle this
much better than the segment does."""

TOLERANCE = 1e-12
"""Converged when the two distances agree to this (chord-frame units, i.e. chords)."""
MAX_ITERATIONS = 64
_CLEAR_SLOPE = 0.5
"""Where the distances' difference changes this fast along a line, its direction orients
the search; elsewhere the bracket's bottom end is measured."""
_NOSE_REACH = 0.4
"""Chords: no nose's centre of curvature lies farther from its leading edge (NACA 0060's
radius is 0.40 chord)."""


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


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _interval(ring: np.ndarray, xs: np.ndarray, guess: np.ndarray
              ) -> tuple[np.ndarray, np.ndarray]:
    """The interior interval of each chord-normal line across a ring's edges: the one
    holding the guess, else the widest; NaN where the line crosses no interior."""
    ends = np.empty_like(ring)  # each edge runs to the next vertex (ring_segments, compiled)
    for i in range(len(ring)):
        ends[i, 0], ends[i, 1] = ring[(i + 1) % len(ring), 0], ring[(i + 1) % len(ring), 1]
    crossings = vertical_crossings(ring, ends, xs)
    lo, hi = np.full(len(xs), np.nan), np.full(len(xs), np.nan)
    for i in range(len(xs)):
        widest = -1.0
        # Crossings are sorted, padded with inf: pairs with a finite top are intervals.
        for j in range(0, crossings.shape[1] - 1, 2):
            bottom, top = crossings[i, j], crossings[i, j + 1]
            if not np.isfinite(top):
                break
            if bottom < guess[i] < top:
                lo[i], hi[i] = bottom, top
                break
            if top - bottom > widest:
                widest, lo[i], hi[i] = top - bottom, bottom, top
    return lo, hi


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
    lo, hi = _interval(np.ascontiguousarray(ring, dtype=float), xs, guess)
    return 0.5 * (lo + hi), hi - lo


def _stations(xs: np.ndarray, guess: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Stations and their guesses as float arrays of one length (the compiled loops read
    both by the stations' index, unchecked)."""
    xs, guess = np.asarray(xs, dtype=float), np.asarray(guess, dtype=float)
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
        starts at the leading edge and ``side_b`` ends there (:func:`core.edges.split_sides`).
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
    >>> from core.options import Outline
    >>> from core.outline import Side, read_outline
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
    enough = np.zeros(len(xs)) if enough is None else np.asarray(enough, dtype=float)
    if enough.shape != xs.shape:
        raise ValueError(f"{xs.shape} stations but {enough.shape} step bounds")
    y, radius = _medial(np.ascontiguousarray(ring, dtype=float), xs, guess, enough,
                        side_a.arrays, side_b.arrays)
    return MedialPoints(y=y, radius=radius)


# Compiled, stations one by one: a line's interval, its nose test and its iteration are a
# few dozen scalar steps, which numpy would spend its per-call overhead on each.
@numba.njit(cache=True, nogil=True, error_model="numpy")
def _medial(ring: np.ndarray, xs: np.ndarray, guess: np.ndarray, enough: np.ndarray,
            side_a: tuple[np.ndarray, ...], side_b: tuple[np.ndarray, ...]
            ) -> tuple[np.ndarray, np.ndarray]:
    """:func:`medial_points` compiled, on the ring's vertices and the sides' arrays: heights
    and radii, NaN where a line holds no equidistant point (the radius alone where the
    height is an estimate)."""
    lo, hi = _interval(ring, xs, guess)
    height, reach, nose = _on_leading_normal(xs, np.isfinite(lo), side_a, side_b)
    y, radius = np.full(len(xs), np.nan), np.full(len(xs), np.nan)
    for i in range(len(xs)):
        if nose[i]:
            y[i], radius[i] = height[i], reach[i]
        elif np.isfinite(lo[i]):
            y[i], radius[i], estimate = _equidistant(xs[i], guess[i], lo[i], hi[i],
                                                     enough[i], side_a, side_b)
            if np.isnan(radius[i]) and not estimate:
                y[i] = np.nan
    return y, radius


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _on_leading_normal(xs: np.ndarray, valid: np.ndarray, side_a: tuple[np.ndarray, ...],
                       side_b: tuple[np.ndarray, ...]
                       ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Stations ahead of the nose's centre of curvature, on which the equidistant point lies
    on the outline's normal at the leading edge (both sides' nearest point is the leading
    edge itself: a double root of ``d_a - d_b`` that Newton's method would only creep up
    to), of the ``valid`` ones: the height and radius on that normal, and which they are."""
    nose = np.zeros(len(xs), dtype=np.bool_)
    height, reach = np.empty(len(xs)), np.empty(len(xs))
    # Where the sides leave the leading edge: side_a's first sample, side_b's last (the
    # arrays are the coefficients, then the samples' pieces and offsets: Side.arrays).
    (by_power_a, piece_a, t_a), (by_power_b, piece_b, t_b) = side_a[:3], side_b[:3]
    px, py, lx, ly, bx, by = _cubic_at(by_power_a, piece_a[0], t_a[0])
    qx, qy, ax, ay, tx, ty = _cubic_at(by_power_b, piece_b[-1], t_b[-1])
    # The outline's tangent there; at a polygon's vertex, the middle of its two edges'.
    along_x = lx / np.hypot(lx, ly) + ax / np.hypot(ax, ay)
    along_y = ly / np.hypot(lx, ly) + ay / np.hypot(ax, ay)
    if abs(along_y) <= 1e-12 * np.hypot(along_x, along_y) or np.hypot(qx - px, qy - py) > 1e-9:
        return height, reach, nose  # no shared leading edge (a base at the nose)
    for i in range(len(xs)):
        height[i] = py - (xs[i] - px) * along_x / along_y
        reach[i] = np.hypot(xs[i] - px, height[i] - py)
    # Past the nose's centre of curvature the leading edge is no nearest point: only
    # stations within twice the larger radius of curvature there are tested (a polygon's
    # vertex, of radius zero, is bounded by the nose's reach alone).
    curvature = min(abs(lx * by - ly * bx) / np.hypot(lx, ly) ** 3,
                    abs(ax * ty - ay * tx) / np.hypot(ax, ay) ** 3)
    limit = _NOSE_REACH if curvature <= 2.0 / _NOSE_REACH else 2.0 / curvature
    for i in range(len(xs)):
        if valid[i] and reach[i] <= limit:
            nose[i] = (_nearest(side_a, xs[i], height[i])[0] >= reach[i] - 1e3 * TOLERANCE
                       and _nearest(side_b, xs[i], height[i])[0] >= reach[i] - 1e3 * TOLERANCE)
    return height, reach, nose


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _equidistant(x: float, height: float, below: float, above: float, enough: float,
                 side_a: tuple[np.ndarray, ...], side_b: tuple[np.ndarray, ...]
                 ) -> tuple[float, float, bool]:
    """The equidistant point on the line at ``x`` inside ``(below, above)``, from ``height``,
    by safeguarded iteration on the height, both distances measured afresh each step: each
    step is the secant through the last two heights (Newton's at first, the distances'
    derivative along the line following from the feet), else bisection, keeping a bracket
    on the root. Its height, radius (NaN where the line holds no equidistant point) and
    whether the height is the first step's estimate (a step shorter than ``enough``,
    where the feet lie clearly above and below: radius NaN)."""
    if not below < height < above:
        height = 0.5 * (below + above)
    f, slope, radius = _difference(x, height, side_a, side_b)
    # Orient f = d_a - d_b to fall along the line (positive at the bottom, where the
    # bottom side is at distance zero): the feet tell, where they lie clearly above
    # and below the point (the slope's terms are the sines of their directions).
    f_below, f_above = np.nan, np.nan  # f at the bracket's ends, measured when needed
    if abs(slope) >= _CLEAR_SLOPE:
        sign = -np.sign(slope)
        step = height - f / slope
        if abs(step - height) < enough and below < step < above:
            return step, np.nan, True
    else:
        f_below = _difference(x, below, side_a, side_b)[0]
        sign = 1.0 if f_below > 0 else -1.0
        f_below *= sign
    last_y, last_f = np.nan, np.nan
    for _ in range(MAX_ITERATIONS):
        f, slope = sign * f, sign * slope
        if f > 0:
            below, f_below = height, f
        else:
            above, f_above = height, f
        # f is 2-Lipschitz (a difference of distances): once the bracket is too short
        # for f to fall from its ends to the acceptance level, no height in it is
        # accepted (f keeps its sign on the line, or jumps: near a nose's centre of
        # curvature the nearest point can leave f a step of 1e-7). A bracket closed to
        # round-off ends the search too.
        width = above - below
        if (abs(f) <= TOLERANCE or width <= TOLERANCE
                or f_below - f_above - 2.0 * width > 2e3 * TOLERANCE):
            break
        secant = (f - last_f) / (height - last_y)
        if np.isfinite(secant) and secant < 0:
            slope = secant
        step = height - f / slope
        last_y, last_f = height, f
        if slope < 0 and below < step < above:
            height = step
        else:
            # Bisection needs f's sign at both ends: a line on which f keeps its sign
            # holds no root (the smooth outline bulging past the polygon's interval,
            # at a thin trailing edge).
            if np.isnan(f_above):
                f_above = sign * _difference(x, above, side_a, side_b)[0]
            if np.isnan(f_below):
                f_below = sign * _difference(x, below, side_a, side_b)[0]
            if f_above > 1e3 * TOLERANCE or f_below < -1e3 * TOLERANCE:
                break
            height = 0.5 * (below + above)
        f, slope, radius = _difference(x, height, side_a, side_b)
    return height, (radius if abs(f) <= 1e3 * TOLERANCE else np.nan), False


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _difference(x: float, y: float, side_a: tuple[np.ndarray, ...],
                side_b: tuple[np.ndarray, ...]) -> tuple[float, float, float]:
    """``d_a - d_b`` at ``(x, y)``, its derivative in y, and the smaller distance."""
    d_a, _, foot_a, _, _ = _nearest(side_a, x, y)
    d_b, _, foot_b, _, _ = _nearest(side_b, x, y)
    slope = (y - foot_a) / d_a - (y - foot_b) / d_b
    if np.isnan(slope):
        slope = 0.0
    elif np.isinf(slope):
        slope = np.copysign(1.7976931348623157e308, slope)
    return d_a - d_b, slope, min(d_a, d_b)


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
    return _ridge_guess(np.ascontiguousarray(ridge_c, dtype=float),
                        np.ascontiguousarray(xs, dtype=float))


# Compiled: a round nose's search (core.edges) takes its guesses in its own kernel.
@numba.njit(cache=True, nogil=True, error_model="numpy")
def _ridge_guess(ridge_c: np.ndarray, xs: np.ndarray) -> np.ndarray:
    """:func:`ridge_guess` compiled."""
    # The ridge points inside the chord that lie ahead of every point before them, between
    # the chord's ends.
    x, y = np.empty(len(ridge_c) + 2), np.empty(len(ridge_c) + 2)
    x[0], y[0], count, ahead = 0.0, 0.0, 1, -np.inf
    for i in range(len(ridge_c)):
        if 0.0 < ridge_c[i, 0] < 1.0 and ridge_c[i, 0] > ahead:
            x[count], y[count], count = ridge_c[i, 0], ridge_c[i, 1], count + 1
        ahead = max(ahead, ridge_c[i, 0])
    x[count], y[count] = 1.0, 0.0
    guess = np.empty(len(xs))
    for i in range(len(xs)):
        # np.interp's, as a loop (its compiled overload takes a second to compile): the ends'
        # heights beyond them, a knot's own on it.
        j = _bisect_left(x[: count + 1], xs[i])  # x[j - 1] < xs[i] <= x[j]
        if j == 0 or j > count or xs[i] == x[j]:
            guess[i] = y[min(j, count)]
        else:
            slope = (y[j] - y[j - 1]) / (x[j] - x[j - 1])
            guess[i] = slope * (xs[i] - x[j - 1]) + y[j - 1]
    return guess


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
        x_new, y_new, v_new, wanted, pieces_middles, line_x, line_y = _plan_round(
            x, y, v, *solved, tolerance, max_points - len(x), round_ == 0)
        if not len(wanted):
            if round_ == 0:
                continue  # no first split fits the budget; _SPLIT_AGAIN's pieces may
            break
        vertices = int(np.isnan(y_new).sum())  # the first stations wanted
        height, value = solve(wanted, _guesses(line_x, line_y, wanted),
                              _checked(len(wanted), vertices, tolerance))
        x, y, v, solved = _merge_round(x_new, y_new, v_new, wanted, pieces_middles, height,
                                       value, *solved)
    return x, y, v


def _middles(x: np.ndarray) -> np.ndarray:
    return 0.5 * (x[:-1] + x[1:])


# Compiled: np.interp's linear guesses leave the middles a segment's gap off, 1.7 times the
# tolerance on the median (so that one Newton step does not settle them).
@numba.njit(cache=True, nogil=True, error_model="numpy")
def _guesses(line_x: np.ndarray, line_y: np.ndarray, xs: np.ndarray) -> np.ndarray:
    """Heights at stations ``xs`` of the parabola through the three points of the line
    (increasing ``line_x``, at least two) nearest each: the line's curvature guessed too."""
    guess = np.empty(len(xs))
    last = len(line_x) - 1
    for i in range(len(xs)):
        j = min(max(_bisect_left(line_x, xs[i]) - 1, 0), last - 1)
        if last < 2:
            share = (xs[i] - line_x[j]) / (line_x[j + 1] - line_x[j])
            guess[i] = line_y[j] + share * (line_y[j + 1] - line_y[j])
            continue
        # The segment holding the station, and the nearer of its two neighbours' points.
        if j + 2 > last or (j > 0 and xs[i] - line_x[j] < line_x[j + 1] - xs[i]):
            j -= 1
        x0, x1, x2 = line_x[j], line_x[j + 1], line_x[j + 2]
        u = xs[i]
        guess[i] = (line_y[j] * (u - x1) * (u - x2) / ((x0 - x1) * (x0 - x2))
                    + line_y[j + 1] * (u - x0) * (u - x2) / ((x1 - x0) * (x1 - x2))
                    + line_y[j + 2] * (u - x0) * (u - x1) / ((x2 - x0) * (x2 - x1)))
    return guess


def _checked(count: int, points: int, tolerance: float) -> np.ndarray:
    """``enough`` for ``count`` stations of which the first ``points`` join the line."""
    enough = np.full(count, tolerance)
    enough[:points] = 0.0
    return enough


# The rounds' bookkeeping is compiled: some thirty numpy calls a round on a few hundred
# stations, whose per-call overhead cost as much as the stations' solves. It keeps every
# array in station order as it goes, with no sort (numba's sorts cost seconds to compile).
@numba.njit(cache=True, nogil=True, error_model="numpy")
def _plan_round(x: np.ndarray, y: np.ndarray, v: np.ndarray, solved_x: np.ndarray,
                solved_y: np.ndarray, solved_v: np.ndarray, tolerance: float, budget: int,
                first_round: bool) -> tuple:
    """One round of :func:`until_straight` on the line's vertices and the middles solved so
    far (by station): the vertices with the bent segments' middles and splits added (height
    and value NaN where still to be solved), the stations to solve (those new vertices, then
    the middles of the segments next to them, then the middles never solved), how many of
    them are the segments' middles, and the line so far (vertices and solved middles) for
    their guesses. No station to solve: the line is straight."""
    m = len(x) - 1
    middle = np.empty(m)
    for i in range(m):
        middle[i] = 0.5 * (x[i] + x[i + 1])
    known, mid_y, mid_v = _solved_at(solved_x, solved_y, solved_v, middle)
    # Bent segments are split at once into as many pieces as their gaps ask for (the first
    # round), else into _SPLIT_AGAIN, while the budget lasts (a kink's vertex may join each
    # split's); a first segment bent by a kink is split there and at its middle instead.
    pieces = np.zeros(m, dtype=np.int64)
    kinks = np.full(m, np.nan)
    total = 0
    for i in range(m):
        # A NaN middle has no gap: straight.
        gap = abs(mid_y[i] - 0.5 * (y[i] + y[i + 1]))
        if not (known[i] and gap > tolerance and x[i + 1] - x[i] > _SHORTEST):
            continue
        count = (max(2, int(np.ceil(_SPLIT_MARGIN * np.sqrt(gap / tolerance)))) if first_round
                 else _SPLIT_AGAIN)
        total += count
        if total > budget:
            break
        pieces[i] = count
        kinks[i] = _kink(x, y, i, mid_y[i], first_round)
    # A segment split in an even count gains its splits, its middle among them; in an odd
    # count, whose splits miss the middle, the splits alone (rounding every count up to even
    # would add more stations than the middle saves); a kinked one gains its middle and
    # the kink.
    size = len(x)
    for i in range(m):
        size += 2 if np.isfinite(kinks[i]) else max(pieces[i] - 1, 0)
    new_x, new_y, new_v = np.empty(size), np.empty(size), np.empty(size)
    added = np.zeros(size, dtype=np.bool_)
    at = 0
    for i in range(m + 1):
        new_x[at], new_y[at], new_v[at] = x[i], y[i], v[i]
        at += 1
        if i == m or not pieces[i]:
            continue
        # The middle is solved already: it joins the line as it is, among the splits (or
        # beside the kink), in station order; not among an odd count's.
        # An estimated middle (value NaN) is solved again.
        placed = pieces[i] % 2 == 1 and not np.isfinite(kinks[i])
        joined = mid_y[i] if np.isfinite(mid_v[i]) else np.nan
        for inner in range(1, 2 if np.isfinite(kinks[i]) else pieces[i]):
            if 2 * inner == pieces[i] and not np.isfinite(kinks[i]):
                continue
            station = (kinks[i] if np.isfinite(kinks[i])
                       else x[i] + (x[i + 1] - x[i]) * inner / pieces[i])
            if not placed and middle[i] < station:
                new_x[at], new_y[at], new_v[at], added[at] = middle[i], joined, mid_v[i], True
                at += 1
                placed = True
            new_x[at], new_y[at], new_v[at], added[at] = station, np.nan, np.nan, True
            at += 1
        if not placed:
            new_x[at], new_y[at], new_v[at], added[at] = middle[i], joined, mid_v[i], True
            at += 1
    # To solve: the new vertices, the pieces of the split segments (those next to a vertex
    # just added), the middles never solved.
    wanted = np.empty(2 * size + m)
    count = 0
    for i in range(size):
        if np.isnan(new_y[i]):
            wanted[count] = new_x[i]
            count += 1
    for i in range(size - 1):
        if added[i] or added[i + 1]:
            wanted[count] = 0.5 * (new_x[i] + new_x[i + 1])
            count += 1
    pieces_middles = count
    for i in range(m):
        if not known[i]:
            wanted[count] = middle[i]
            count += 1
    line_x, line_y = np.empty(2 * m + 1), np.empty(2 * m + 1)
    line_x[0], line_y[0] = x[0], y[0]
    points = 1
    for i in range(m):
        if known[i] and np.isfinite(mid_y[i]):
            line_x[points], line_y[points] = middle[i], mid_y[i]
            points += 1
        line_x[points], line_y[points] = x[i + 1], y[i + 1]
        points += 1
    return (new_x, new_y, new_v, wanted[:count], pieces_middles, line_x[:points],
            line_y[:points])


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _merge_round(x: np.ndarray, y: np.ndarray, v: np.ndarray, wanted: np.ndarray,
                 pieces_middles: int, height: np.ndarray, value: np.ndarray,
                 solved_x: np.ndarray, solved_y: np.ndarray, solved_v: np.ndarray) -> tuple:
    """A round's solves put in place: the new vertices' heights and values (the first of
    the stations solved, in order), the vertices with no point dropped, and the middles
    solved (two runs in station order: the new pieces', the others') merged into those
    solved before."""
    count = 0
    for i in range(len(y)):
        if np.isnan(y[i]):
            y[i], v[i] = height[count], value[count]
            count += 1
    keep = np.isfinite(y)
    solved = (solved_x, solved_y, solved_v)
    for lo, hi in ((count, pieces_middles), (pieces_middles, len(wanted))):
        solved = _merged(*solved, wanted[lo:hi], height[lo:hi], value[lo:hi])
    return x[keep], y[keep], v[keep], solved


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _merged(a_x: np.ndarray, a_y: np.ndarray, a_v: np.ndarray, b_x: np.ndarray,
            b_y: np.ndarray, b_v: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Two runs of stations in order (with their heights and values) merged in order,
    ``a``'s first where they tie."""
    n = len(a_x) + len(b_x)
    out_x, out_y, out_v = np.empty(n), np.empty(n), np.empty(n)
    i = j = 0
    for k in range(n):
        if j >= len(b_x) or (i < len(a_x) and a_x[i] <= b_x[j]):
            out_x[k], out_y[k], out_v[k] = a_x[i], a_y[i], a_v[i]
            i += 1
        else:
            out_x[k], out_y[k], out_v[k] = b_x[j], b_y[j], b_v[j]
            j += 1
    return out_x, out_y, out_v


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _solved_at(solved_x: np.ndarray, solved_y: np.ndarray, solved_v: np.ndarray,
               xs: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Whether each station (in order) was solved, and its height and value (NaN if not),
    from the stations solved (in order): middles are computed alike, so a station solved
    before is found exactly equal."""
    known = np.zeros(len(xs), dtype=np.bool_)
    height, value = np.full(len(xs), np.nan), np.full(len(xs), np.nan)
    j = 0
    for i in range(len(xs)):
        while j < len(solved_x) and solved_x[j] < xs[i]:
            j += 1
        if j < len(solved_x) and solved_x[j] == xs[i]:
            known[i] = True
            height[i], value[i] = solved_y[j], solved_v[j]
    return known, height, value


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _kink(x: np.ndarray, y: np.ndarray, k: int, middle: float, first_round: bool) -> float:
    """Where the lines through segment ``k``'s neighbours meet, if that is inside it (apart
    from its ends and middle): a kink there; NaN where not. In the first round, given the
    height solved at the segment's middle, only where those lines foretell it better than
    the segment does."""
    if k == 0 or k + 2 >= len(x):  # the line's end segments have no neighbour on one side
        return np.nan
    left = (y[k] - y[k - 1]) / (x[k] - x[k - 1])
    right = (y[k + 2] - y[k + 1]) / (x[k + 2] - x[k + 1])
    if left == right:  # parallel lines meet nowhere
        return np.nan
    meet = (y[k + 1] - y[k] + left * x[k] - right * x[k + 1]) / (left - right)
    halfway = 0.5 * (x[k] + x[k + 1])
    apart = min(abs(x[k] - meet), abs(x[k + 1] - meet), abs(halfway - meet))
    if not (x[k] < meet < x[k + 1] and apart > _KINK_APART * (x[k + 1] - x[k])):
        return np.nan
    if first_round:
        if halfway < meet:
            foretold = y[k] + left * (halfway - x[k])
        else:
            foretold = y[k + 1] + right * (halfway - x[k + 1])
        if not abs(middle - foretold) <= _KINK_FIT * abs(middle - 0.5 * (y[k] + y[k + 1])):
            return np.nan
    return meet
