"""Stage 1b: the outline read as a curve, smooth or polygonal.

An airfoil file samples a smooth section. The smooth reading passes an arc-length
parameterised cubic spline through the points (as XFOIL splines a section), broken at the
real corners: vertices where the outline turns sharply against its neighbours (a sharp or
blunt trailing edge, a wedge nose, a flap hinge). The polygon reading takes the straight
segments between the points, for outlines that are true polygons. Both are one
:class:`Curve`: a closed, piecewise cubic curve of its length parameter, so that everything
downstream measures distances to the same kind of object.
"""

from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np

from .frame import Frame
from .options import Outline
from .polyline import cyclic_shift, edge_lengths, group_offsets

__all__ = ["Curve", "NearestPoints", "Side", "find_corners", "find_spikes", "nearest_points",
           "read_outline", "thin_outline", "turn_angles"]

CORNER_TURN = np.radians(30.0)
"""A corner turns the outline by at least this much at one vertex..."""
CORNER_RATIO = 3.0
"""...and this many times more than its neighbours do."""
SHARP_TURN = np.radians(60.0)
"""Turns this sharp are corners if they stand out against their gentler neighbours."""
_SAMPLES_PER_PIECE = 1
"""Samples of each piece kept for the nearest-point searches (each interval's bound makes
the search exact however few: fewer, the searches scan less and polish a little more)..."""
_MAX_SAMPLE_SPACING = 0.05
"""...and at most this far apart (normalised frame, section length 1), for long edges."""
_BLOCK = 8
"""Samples per block of the nearest-point search, which skips a block wholly too far."""
_MAX_NEWTON_STEPS = 16
"""Newton steps at most from a sample interval's chord to the nearest point on it, until
they settle..."""
_SETTLED = 1e-8
"""...to this share of the interval: the distance is then off by about the step squared
over the distance, under 1e-16 (the steps shrink quadratically, or linearly where the
distance is flat along the curve)."""
_SPREAD_STARTS = 4
"""Starts spread over an interval on which the distance is not convex, besides its ends."""

_THIN_START = 128
"""Vertices kept, evenly by index, before :func:`thin_outline` splits pieces where needed..."""
_THIN_ROUNDS = 8
"""...at most this many times..."""
_THIN_MARGIN = 1.2
"""...splitting each piece into this many times the pieces its gap asks for."""


def turn_angles(ring: np.ndarray) -> np.ndarray:
    """Signed turn of a counter-clockwise ring at each vertex (positive where convex).

    Examples
    --------
    >>> square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    >>> np.degrees(turn_angles(square)).tolist()
    [90.0, 90.0, 90.0, 90.0]
    """
    incoming = ring - cyclic_shift(ring, 1)
    outgoing = cyclic_shift(ring, -1) - ring
    cross = incoming[:, 0] * outgoing[:, 1] - incoming[:, 1] * outgoing[:, 0]
    dot = (incoming * outgoing).sum(axis=1)
    return np.arctan2(cross, dot)


def find_corners(ring: np.ndarray) -> np.ndarray:
    """Vertices where a counter-clockwise ring has a corner, as a boolean mask.

    A corner turns the outline by at least :data:`CORNER_TURN` and :data:`CORNER_RATIO`
    times more than either neighbour; a sharp corner (:data:`SHARP_TURN` or more) need only
    stand out against the neighbours that are not sharp themselves (the two corners of a
    blunt trailing edge sit side by side). A sparsely sampled round nose turns by similar
    amounts at consecutive vertices, and has none.

    Examples
    --------
    >>> t = np.linspace(0.0, 2 * np.pi, 24, endpoint=False)
    >>> ellipse = np.column_stack([np.cos(t), 0.2 * np.sin(t)])
    >>> bool(find_corners(ellipse).any())
    False
    >>> wedge = np.array([[0.0, 0.0], [0.5, -0.05], [1.0, -0.1], [1.0, 0.1], [0.5, 0.05]])
    >>> np.flatnonzero(find_corners(wedge)).tolist()
    [0, 2, 3]
    """
    return _corners(turn_angles(ring))


# Compiled: one pass over the turns, which numpy spends a dozen calls' overhead on, twice an
# extraction (the section's ends, then its smooth reading).
@numba.njit(cache=True, nogil=True, error_model="numpy")
def _corners(turn: np.ndarray) -> np.ndarray:
    """:func:`find_corners` from the ring's signed turn at each vertex."""
    n = len(turn)
    corners = np.empty(n, dtype=np.bool_)
    for i in range(n):
        here, before, after = abs(turn[i]), abs(turn[i - 1]), abs(turn[(i + 1) % n])
        if here >= SHARP_TURN:  # a sharp neighbour of a sharp corner does not drown it
            before = 0.0 if before >= SHARP_TURN else before
            after = 0.0 if after >= SHARP_TURN else after
        corners[i] = here >= CORNER_TURN and here >= CORNER_RATIO * max(before, after)
    return corners


def find_spikes(ring: np.ndarray) -> np.ndarray:
    """Vertices far off the curve through their neighbours: the outline turns sharply there
    (:data:`SHARP_TURN` or more) and back at both neighbours (by a quarter as much or more),
    as it does round a point that does not belong to it. A corner's neighbours turn with it.

    Examples
    --------
    >>> t = np.linspace(0.0, 2 * np.pi, 40, endpoint=False)
    >>> ring = np.column_stack([np.cos(t), 0.2 * np.sin(t)])
    >>> ring[10] = [0.0, 0.6]
    >>> find_spikes(ring).tolist(), find_spikes(ring[::-1].copy()).tolist()
    ([10], [29])
    """
    turn = turn_angles(ring)
    before, after = cyclic_shift(turn, 1), cyclic_shift(turn, -1)
    back = (np.sign(before) == -np.sign(turn)) & (np.sign(after) == -np.sign(turn))
    strong = np.minimum(np.abs(before), np.abs(after)) >= 0.25 * np.abs(turn)
    return np.flatnonzero((np.abs(turn) >= SHARP_TURN) & back & strong)


@dataclass(frozen=True, eq=False)
class Curve:
    """A closed curve through a ring's vertices, cubic between consecutive vertices.

    Piece ``k`` runs from vertex ``k`` to vertex ``k + 1`` (the last back to vertex 0) over
    the parameter interval ``knots[k] <= s <= knots[k + 1]``, the parameter being the
    cumulative length of the ring's edges; on it the curve is
    ``((c[0, k] t + c[1, k]) t + c[2, k]) t + c[3, k]`` with ``t = s - knots[k]``.

    Attributes
    ----------
    vertices : ndarray, shape (n, 2)
    knots : ndarray, shape (n + 1,)
    coefficients : ndarray, shape (4, n, 2)
        By power, highest first (as :attr:`scipy.interpolate.PPoly.c`); the constant terms
        are the vertices.
    corners : ndarray of bool, shape (n,)
        Vertices where the curve's tangent may jump (every vertex of a polygon).
    reading : Outline
    """

    vertices: np.ndarray
    knots: np.ndarray
    coefficients: np.ndarray
    corners: np.ndarray
    reading: Outline

    @property
    def length(self) -> float:
        """The parameter's period."""
        return float(self.knots[-1])

    def at(self, s: np.ndarray, derivative: int = 0) -> np.ndarray:
        """Points (or their first or second derivative) at parameters ``s``, shape (..., 2).

        Examples
        --------
        >>> square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
        >>> curve = read_outline(square, Outline.POLYGON)
        >>> curve.at(np.array([0.5, 2.25, 4.0])).tolist()
        [[0.5, 0.0], [0.75, 1.0], [0.0, 0.0]]
        """
        return self._evaluate(s, derivative > 0)[derivative]

    def jet(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Points, first and second derivatives at parameters ``s``, each shape (..., 2), from
        one lookup of the pieces.

        Examples
        --------
        >>> square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
        >>> curve = read_outline(square, Outline.POLYGON)
        >>> [d.tolist() for d in curve.jet(np.array(1.5))]  # up the right-hand side
        [[1.0, 0.5], [0.0, 1.0], [0.0, 0.0]]
        """
        return self._evaluate(s, True)

    def _evaluate(self, s: np.ndarray, derivatives: bool) -> tuple[np.ndarray, ...]:
        s = np.asarray(s, dtype=float)
        found = _points_on(self.coefficients, *_locate(self.knots, s.ravel()), derivatives)
        return tuple(values.reshape(*s.shape, 2) for values in found[:3 if derivatives else 1])

    def curvature(self, s: np.ndarray) -> np.ndarray:
        """Signed curvature at parameters ``s`` (positive where the outline is convex)."""
        _, d1, d2 = self.jet(s)
        cross = d1[..., 0] * d2[..., 1] - d1[..., 1] * d2[..., 0]
        return cross / np.hypot(d1[..., 0], d1[..., 1]) ** 3

    def polygon_gap(self) -> np.ndarray:
        """A bound, for each piece, on how far it strays from the straight edge between its
        ends at the same parameter (the polygon reading's): on a piece of length ``L`` the
        two differ by ``t (t - L) (c0 t + c0 L + c1)`` (``c0``, ``c1``: its cubic and
        square coefficients), at most ``L^2 / 4`` times the larger of the last factor's
        ends.

        Examples
        --------
        A circle of sixteen vertices: at each piece's middle the two readings lie 0.998 of
        the bound apart.

        >>> t = np.linspace(0.0, 2 * np.pi, 16, endpoint=False)
        >>> circle = read_outline(np.column_stack([np.cos(t), np.sin(t)]), Outline.SMOOTH)
        >>> polygon = read_outline(circle.vertices, Outline.POLYGON)
        >>> middle = 0.5 * (circle.knots[:-1] + circle.knots[1:])
        >>> apart = np.hypot(*(circle.at(middle) - polygon.at(middle)).T)
        >>> round(float(np.max(apart / circle.polygon_gap())), 3)
        0.998
        >>> float(polygon.polygon_gap().max())
        0.0
        """
        return _polygon_gaps(self.knots, self.coefficients)

    def moved(self, frame: Frame) -> Curve:
        """The same curve in ``frame``'s local coordinates (the parameter unchanged)."""
        (origin_x, origin_y), (x_axis, y_axis) = frame.origin, frame.axes[0]
        coefficients = _moved_pieces(self.coefficients, float(origin_x), float(origin_y),
                                     float(x_axis), float(y_axis), float(frame.scale))
        # The pieces' constant terms are the vertices: moved once, as the round nose's kernel
        # moves them.
        return Curve(coefficients[3].copy(), self.knots, coefficients, self.corners,
                     self.reading)


# Compiled: a dozen numpy calls on a few hundred pieces, for the readings' check.
@numba.njit(cache=True, nogil=True, error_model="numpy")
def _polygon_gaps(knots: np.ndarray, coefficients: np.ndarray) -> np.ndarray:
    """:meth:`Curve.polygon_gap` on a curve's knots and coefficients."""
    gaps = np.empty(len(knots) - 1)
    for k in range(len(gaps)):
        length = knots[k + 1] - knots[k]
        ends = max(np.hypot(coefficients[1, k, 0] + coefficients[0, k, 0] * length,
                            coefficients[1, k, 1] + coefficients[0, k, 1] * length),
                   np.hypot(coefficients[1, k, 0] + 2.0 * coefficients[0, k, 0] * length,
                            coefficients[1, k, 1] + 2.0 * coefficients[0, k, 1] * length))
        gaps[k] = length**2 / 4.0 * ends
    return gaps


# Compiled, for a round nose's search too (core.edges), which moves the curve in its kernel.
@numba.njit(cache=True, nogil=True, error_model="numpy")
def _moved_pieces(coefficients: np.ndarray, origin_x: float, origin_y: float, x_axis: float,
                  y_axis: float, scale: float) -> np.ndarray:
    """A curve's coefficients (by power first) in the frame whose origin, unit x axis and
    scale are given (its y axis the x axis turned a quarter counter-clockwise, as
    :class:`core.frame.Frame`'s): each power's rotated and scaled, the constant terms moved
    as points."""
    moved = np.empty_like(coefficients)
    for power in range(4):
        shift_x, shift_y = (origin_x, origin_y) if power == 3 else (0.0, 0.0)
        for k in range(coefficients.shape[1]):
            moved[power, k, 0], moved[power, k, 1] = _moved_point(
                coefficients[power, k, 0] - shift_x, coefficients[power, k, 1] - shift_y,
                x_axis, y_axis, scale)
    return moved


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _moved_point(x: float, y: float, x_axis: float, y_axis: float, scale: float
                 ) -> tuple[float, float]:
    """An offset from a frame's origin in the frame's coordinates (as
    :meth:`core.frame.Frame.to_local`)."""
    return (x * x_axis + y * y_axis) / scale, (y * x_axis - x * y_axis) / scale


def read_outline(ring: np.ndarray, reading: Outline, corners: np.ndarray | None = None
                 ) -> Curve:
    """The outline through a ring's vertices, as the chosen reading.

    Parameters
    ----------
    ring : ndarray, shape (n, 2)
        Counter-clockwise vertices, closing edge implied.
    reading : Outline
        ``smooth``: arc-length cubic splines through the vertices between the corners
        (:func:`find_corners`; one periodic spline when there is none). ``polygon``: the
        straight edges.
    corners : ndarray of bool, shape (n,), optional
        The ring's :func:`find_corners`, when the caller has them already.

    Returns
    -------
    Curve

    Examples
    --------
    >>> t = np.linspace(0.0, 2 * np.pi, 16, endpoint=False)
    >>> circle = np.column_stack([np.cos(t), np.sin(t)])
    >>> curve = read_outline(circle, Outline.SMOOTH)
    >>> halfway = 0.5 * (curve.knots[:-1] + curve.knots[1:])
    >>> float(np.abs(np.hypot(*curve.at(halfway).T) - 1.0).max()) < 1e-4
    True
    >>> polygon = read_outline(circle, Outline.POLYGON)
    >>> float(np.hypot(*polygon.at(halfway).T).max()) < 0.99
    True
    """
    lengths = edge_lengths(ring)
    knots = np.concatenate([[0.0], np.cumsum(lengths)])
    if reading is Outline.POLYGON:
        every = np.ones(len(ring), dtype=bool)
        return Curve(ring, knots, _pieces(ring, knots, lengths, every, False), every, reading)
    corners = find_corners(ring) if corners is None else corners
    return Curve(ring, knots, _pieces(ring, knots, lengths, corners, True), corners, reading)


# Compiled: a dozen numpy calls a run of pieces between corners, in Python, cost three times
# the splines' solves.
@numba.njit(cache=True, nogil=True, error_model="numpy")
def _pieces(ring: np.ndarray, knots: np.ndarray, lengths: np.ndarray, corners: np.ndarray,
            smooth: bool) -> np.ndarray:
    """:func:`read_outline`'s coefficients: the straight edges, or (``smooth``) a not-a-knot
    spline through each run of vertices from a corner to the next (one periodic spline
    when there is none), a run of one edge staying straight."""
    # Scalar loops only: numba compiles slice assignments and np.flatnonzero seconds longer.
    n = len(ring)
    coefficients = np.empty((4, n, 2))
    for k in range(n):
        for axis in range(2):
            coefficients[0, k, axis] = 0.0
            coefficients[1, k, axis] = 0.0
            coefficients[2, k, axis] = (ring[(k + 1) % n, axis] - ring[k, axis]) / lengths[k]
            coefficients[3, k, axis] = ring[k, axis]
    if not smooth:
        return coefficients
    starts = np.empty(n, dtype=np.int64)
    found = 0
    for k in range(n):
        if corners[k]:
            starts[found], found = k, found + 1
    periodic = found == 0  # (a variable: a literal bool compiles the spline twice more)
    if periodic:
        closed = np.empty((n + 1, 2))
        for k in range(n + 1):
            for axis in range(2):
                closed[k, axis] = ring[k % n, axis]
        return _cubic_spline(knots, closed, periodic)
    for j in range(found):
        first, last = starts[j], starts[(j + 1) % found]
        count = (last - first - 1) % n + 1
        if count < 2:
            continue  # one straight edge between two corners
        # The run's knots from its first: its edges' lengths summed in turn, put after the
        # first knot and taken back (the round-off of the knots runs have always had).
        at, points = np.empty(count + 1), np.empty((count + 1, 2))
        along = 0.0
        for i in range(count + 1):
            if i:
                along += lengths[(first + i - 1) % n]
            at[i] = (knots[first] + along) - knots[first]
            for axis in range(2):
                points[i, axis] = ring[(first + i) % n, axis]
        run = _cubic_spline(at, points, periodic)
        for i in range(count):
            for power in range(4):
                for axis in range(2):
                    coefficients[power, (first + i) % n, axis] = run[power, i, axis]
    return coefficients


def thin_outline(ring: np.ndarray, tolerance: float, sagitta: float) -> np.ndarray | None:
    """Few of a dense ring's vertices (pieces split as their gap asks) whose smooth reading passes
    within ``tolerance`` of every vertex, its corners kept: the same curve, read through
    fewer knots.

    Parameters
    ----------
    ring : ndarray, shape (n, 2)
        Counter-clockwise vertices, closing edge implied.
    tolerance : float
        Largest distance of a dropped vertex from the thinned reading.
    sagitta : float
        The ring is not thinned when the polygon through all its vertices strays farther
        than this from the smooth reading (at its edges' middles): its two readings may
        then differ, and both are wanted.

    Returns
    -------
    ndarray of int or None
        Indices of the kept vertices, increasing, the first and last included; None when
        the ring is not thinned.

    Examples
    --------
    >>> t = np.linspace(0.0, 2 * np.pi, 4000, endpoint=False)
    >>> ellipse = np.column_stack([np.cos(t), 0.2 * np.sin(t)])
    >>> kept = thin_outline(ellipse, 1e-8, 1e-4)
    >>> len(kept) < 400, kept[0], kept[-1]
    (True, np.int64(0), np.int64(3999))
    >>> thin_outline(ellipse[::50], 1e-8, 1e-4) is None  # 80 points: their polygon strays
    True
    """
    n = len(ring)
    corners = find_corners(ring)
    keep = corners.copy()
    keep[np.linspace(0, n - 1, min(n, _THIN_START)).astype(int)] = True
    length = np.concatenate([[0.0], np.cumsum(edge_lengths(ring))])
    for _ in range(_THIN_ROUNDS):
        kept = np.flatnonzero(keep)
        curve = read_outline(ring[kept], Outline.SMOOTH)
        if not np.array_equal(curve.corners, corners[kept]):
            return None  # the thinned ring's corners are not the ring's own
        piece = np.searchsorted(kept, np.arange(n), side="right") - 1
        off = _off_reading(curve, kept, length, piece, ring, length[:n])
        bad = off > tolerance
        if not bad.any():
            halfway = 0.5 * (ring + cyclic_shift(ring, -1))
            strays = _off_reading(curve, kept, length, piece, halfway,
                                  0.5 * (length[:n] + length[1:]))
            return kept if strays.max() <= sagitta else None
        worst = np.zeros(len(kept))
        np.maximum.at(worst, piece[bad], off[bad])
        split = np.flatnonzero(worst > 0)
        # The gap of a cubic spline falls as the fourth power of its knots' spacing.
        parts = np.ceil(_THIN_MARGIN * (worst[split] / tolerance) ** 0.25).astype(int)
        first, count = kept[split], np.append(kept[1:], n)[split] - kept[split]
        rows, step = group_offsets(parts - 1)
        keep[first[rows] + ((step + 1) * count[rows]) // parts[rows]] = True
    return None


def _off_reading(curve: Curve, kept: np.ndarray, length: np.ndarray, piece: np.ndarray,
                 points: np.ndarray, along: np.ndarray) -> np.ndarray:
    """Distance of points from a thinned curve, to first order: each is taken at its share
    of its piece's length along the ring (``along``) and measured along the normal there."""
    start = length[kept][piece]
    span = np.append(length[kept[1:]], length[-1])[piece] - start
    t = (along - start) / span * np.diff(curve.knots)[piece]
    position, tangent, _ = _points_on(curve.coefficients, piece, t, True)
    away = position - points
    return np.abs(away[:, 0] * tangent[:, 1] - away[:, 1] * tangent[:, 0]) / np.hypot(
        tangent[:, 0], tangent[:, 1])


@dataclass(frozen=True, eq=False)
class NearestPoints:
    """Nearest points of a side to query points.

    Attributes
    ----------
    distance : ndarray, shape (m,)
    foot : ndarray, shape (m, 2)
    piece, t : ndarray, shape (m,)
        Where the foot is: the side's piece and the offset in it.
    """

    distance: np.ndarray
    foot: np.ndarray
    piece: np.ndarray
    t: np.ndarray


class Side:
    """A stretch ``[lo, hi]`` of a curve's parameter (``hi`` may pass the period) as a list
    of pieces, ready for nearest-point queries (:func:`nearest_points`).

    Attributes
    ----------
    t_lo, t_hi : ndarray, shape (p,)
        The stretch of each piece on the side (the whole piece, but at the side's ends), as
        offsets from the piece's start.
    arrays : tuple of ndarray
        What the compiled searches read: the pieces' coefficients, highest power first,
        then :func:`_samples`.
    """

    def __init__(self, curve: Curve, lo: float, hi: float) -> None:
        lo, hi = float(lo), float(hi)
        if not (np.isfinite(lo) and np.isfinite(hi) and lo <= hi):
            raise ValueError(f"a side's stretch must be finite and ordered: [{lo}, {hi}]")
        self.t_lo, self.t_hi, self.arrays = _side_arrays(curve.knots, curve.coefficients, lo, hi)


def nearest_points(sides: tuple[Side, ...], points: np.ndarray) -> list[NearestPoints]:
    """Nearest points of each side to ``points``, shape (m, 2): Newton's method on the
    side's sample intervals that may hold a point nearer than the others' (by each
    interval's distance from its chord, less how far the curve strays from that), from
    several starts where the distance is not convex on one.

    Examples
    --------
    >>> square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    >>> curve = read_outline(square, Outline.POLYGON)
    >>> bottom, top = Side(curve, 0.0, 1.0), Side(curve, 2.0, 3.0)
    >>> found = nearest_points((bottom, top), np.array([[0.25, 0.25]]))
    >>> [f.foot.tolist() for f in found], [f.distance.tolist() for f in found]
    ([[[0.25, 0.0]], [[0.25, 1.0]]], [[0.25], [0.75]])
    """
    points = np.ascontiguousarray(points, dtype=float).reshape(-1, 2)
    return [NearestPoints(*_nearest_many(side.arrays, points)) for side in sides]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _side_arrays(knots: np.ndarray, coefficients: np.ndarray, lo: float, hi: float
                 ) -> tuple[np.ndarray, np.ndarray, tuple[np.ndarray, ...]]:
    """A :class:`Side`'s ``t_lo``, ``t_hi`` and ``arrays``, from its curve's knots and
    coefficients and its stretch."""
    by_power, t_lo, t_hi = _side_pieces(knots, coefficients, lo, hi)
    return t_lo, t_hi, (by_power, *_samples(by_power, t_lo, t_hi))


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _side_pieces(knots: np.ndarray, coefficients: np.ndarray, lo: float, hi: float
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The pieces of a curve (its knots and coefficients) on the stretch ``[lo, hi]``: their
    coefficients by power first, each power's rows contiguous (what the searches evaluate),
    and the stretch of each piece as offsets from its start."""
    period = knots[-1]
    snap = 1e-12 * period  # a knot that round-off puts a hair inside an end is that end
    first_lap, last_lap = np.floor(lo / period), np.floor(hi / period)
    edges = np.empty(int(last_lap - first_lap + 1) * (len(knots) - 1) + 2)
    edges[0], count = lo, 1
    lap = first_lap
    while lap <= last_lap:  # loops, not an array expression: seconds less of compiling
        for knot in knots[:-1]:
            laid = knot + period * lap
            if lo + snap < laid < hi - snap:
                edges[count], count = laid, count + 1
        lap += 1.0
    edges[count] = hi
    edges = edges[: count + 1]
    by_power = np.empty((4, len(edges) - 1, 2))
    t_lo, t_hi = np.empty(len(edges) - 1), np.empty(len(edges) - 1)
    for j in range(len(edges) - 1):
        middle = 0.5 * (edges[j] + edges[j + 1])
        k, _ = _piece(knots, middle)
        start = knots[k] + period * np.floor(middle / period)
        for power in range(4):
            by_power[power, j, 0] = coefficients[power, k, 0]
            by_power[power, j, 1] = coefficients[power, k, 1]
        t_lo[j], t_hi[j] = edges[j] - start, edges[j + 1] - start
    return by_power, t_lo, t_hi


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _samples(by_power: np.ndarray, t_lo: np.ndarray, t_hi: np.ndarray
             ) -> tuple[np.ndarray, ...]:
    """Samples of a side's pieces for the nearest-point searches: at least
    :data:`_SAMPLES_PER_PIECE` a piece, at most :data:`_MAX_SAMPLE_SPACING` apart in the
    parameter, and the side's end. For each, its piece, its offset, the end of its interval
    (the next sample of its piece, or the piece's end), the interval's chord length and how
    far at most the curve strays from that chord (zero for the side's end); then the
    circles round the curve of each :data:`_BLOCK` consecutive intervals (which the
    searches skip when too far)."""
    # Loops rather than array expressions here and below: seconds less of compiling.
    counts = np.empty(len(t_lo), dtype=np.int64)
    for k in range(len(t_lo)):
        counts[k] = max(_SAMPLES_PER_PIECE, np.ceil((t_hi[k] - t_lo[k]) / _MAX_SAMPLE_SPACING))
    total = counts.sum() + 1
    piece, t, t_end = np.empty(total, np.int64), np.empty(total), np.empty(total)
    points, chord, stray = np.empty((total, 2)), np.zeros(total), np.zeros(total)
    i = 0
    for k in range(len(counts)):
        step = (t_hi[k] - t_lo[k]) / counts[k]
        for j in range(counts[k]):
            piece[i], t[i] = k, t_lo[k] + j * step
            t_end[i] = t_lo[k] + (j + 1) * step if j + 1 < counts[k] else t_hi[k]
            i += 1
    piece[i], t[i], t_end[i] = len(counts) - 1, t_hi[-1], t_hi[-1]
    for i in range(total):
        x, y, _, _, ddx, ddy = _cubic_at(by_power, piece[i], t[i])
        points[i, 0], points[i, 1] = x, y
        if i + 1 == total:
            break
        x_end, y_end, _, _, ddx_end, ddy_end = _cubic_at(by_power, piece[i], t_end[i])
        chord[i] = np.sqrt((x_end - x) ** 2 + (y_end - y) ** 2)
        # Each coordinate of a cubic strays from the chord by at most h^2 / 8 times its
        # largest second derivative, which is linear in t: the larger end's.
        bend_x, bend_y = max(abs(ddx), abs(ddx_end)), max(abs(ddy), abs(ddy_end))
        stray[i] = (t_end[i] - t[i]) ** 2 / 8.0 * np.sqrt(bend_x * bend_x + bend_y * bend_y)
    blocks = max((total - 1 + _BLOCK - 1) // _BLOCK, 1)
    centres, radii = np.empty((blocks, 2)), np.empty(blocks)
    for b in range(blocks):
        # The block's intervals, so its samples and the next block's first.
        first, last = b * _BLOCK, min((b + 1) * _BLOCK, total - 1)
        for axis in range(2):
            low, high = np.inf, -np.inf
            for i in range(first, last + 1):
                low, high = min(low, points[i, axis]), max(high, points[i, axis])
            centres[b, axis] = 0.5 * (low + high)
        reach, most = 0.0, 0.0
        for i in range(first, last + 1):
            reach = max(reach, (points[i, 0] - centres[b, 0]) ** 2
                        + (points[i, 1] - centres[b, 1]) ** 2)
            most = max(most, stray[i])
        radii[b] = np.sqrt(reach) + most
    return piece, t, t_end, points, chord, stray, centres, radii


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _nearest_many(arrays: tuple[np.ndarray, ...], points: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """:func:`nearest_points` of one side, compiled: a loop of :func:`_nearest`."""
    m = len(points)
    distance, foot = np.empty(m), np.empty((m, 2))
    piece, t = np.empty(m, dtype=np.int64), np.empty(m)
    for i in range(m):
        distance[i], foot[i, 0], foot[i, 1], piece[i], t[i] = _nearest(
            arrays, points[i, 0], points[i, 1])
    return distance, foot, piece, t


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _nearest(arrays: tuple[np.ndarray, ...], px: float, py: float
             ) -> tuple[float, float, float, int, float]:
    """Nearest point of a side (:attr:`Side.arrays`) to ``(px, py)``: distance, foot, piece
    and offset.

    Each sample interval's curve lies within its stray of its chord, so no point of it is
    nearer than the chord's distance less the stray: the three intervals of least bound
    are polished (:func:`_polish`) in that order while it is below the nearest point so
    far, and every interval if another's bound is below the nearest point found. (Near a
    centre of curvature the distance is flat along the curve, and the nearest point need
    not lie next to the nearest sample.) The bound of each interval follows from its ends'
    distances and chord length (the triangle's height); blocks of intervals whose circle is
    farther than the nearest sample are skipped."""
    by_power, sample_piece, sample_t, sample_hi, samples, chord, stray, centres, radii = arrays
    count = len(samples)
    # (Scalars, not an array of the gaps: an allocation costs as much as the blocks' test.)
    nearest_block, nearest_gap = 0, np.inf
    for block in range(len(radii)):
        gap = np.sqrt((px - centres[block, 0]) ** 2 + (py - centres[block, 1]) ** 2) - radii[
            block]
        if gap < nearest_gap:
            nearest_block, nearest_gap = block, gap
    # First the nearest sample, whose distance bounds the nearest point's.
    upper2, nearest_at = np.inf, count - 1
    for turn in range(len(radii)):
        block = nearest_block if turn == 0 else turn - (turn <= nearest_block)
        reach = radii[block] + np.sqrt(upper2)
        if turn and ((px - centres[block, 0]) ** 2 + (py - centres[block, 1]) ** 2
                     >= reach * reach):
            continue
        for i in range(block * _BLOCK, min((block + 1) * _BLOCK, count - 1) + 1):
            d2 = (px - samples[i, 0]) ** 2 + (py - samples[i, 1]) ** 2
            if d2 < upper2:
                upper2, nearest_at = d2, i
    upper = np.sqrt(upper2)
    # Then the three intervals of least bound below it, and the least bound of any other
    # (polished only if it beats the three's nearest point: a rescan).
    bound_1 = bound_2 = bound_3 = dropped = np.inf
    at_1 = at_2 = at_3 = -1
    for block in range(len(radii)):
        # (A hair wider: the nearest sample's own block is never skipped for round-off.)
        reach = (radii[block] + upper) * (1.0 + 1e-9)
        if (px - centres[block, 0]) ** 2 + (py - centres[block, 1]) ** 2 > reach * reach:
            continue
        first, last = block * _BLOCK, min((block + 1) * _BLOCK, count - 1)
        d2 = (px - samples[first, 0]) ** 2 + (py - samples[first, 1]) ** 2
        for i in range(first, last):
            d2_next = (px - samples[i + 1, 0]) ** 2 + (py - samples[i + 1, 1]) ** 2
            # The chord's nearest point is within half its length of an end, so its squared
            # distance is at least the nearer end's less a quarter of the length squared:
            # a first bound, which skips the intervals no nearer than the nearest sample
            # and counts those no nearer than the third's bound among the dropped.
            least2 = min(d2, d2_next) - 0.25 * chord[i] * chord[i]
            if least2 >= (upper + stray[i]) ** 2:
                d2 = d2_next
                continue
            reach = bound_3 + stray[i]
            if reach >= 0.0 and least2 >= reach * reach:
                dropped = min(dropped, np.sqrt(least2) - stray[i])
            else:
                bound = _chord_distance(d2, d2_next, chord[i]) - stray[i]
                if bound < bound_3:
                    dropped = min(dropped, bound_3)
                    if bound < bound_2:
                        bound_3, at_3 = bound_2, at_2
                        if bound < bound_1:
                            bound_2, at_2, bound_1, at_1 = bound_1, at_1, bound, i
                        else:
                            bound_2, at_2 = bound, i
                    else:
                        bound_3, at_3 = bound, i
                else:
                    dropped = min(dropped, bound)
            d2 = d2_next
    if at_1 < 0:  # a side of one point, or every bound lost to round-off
        at_1 = min(nearest_at, count - 2) if count > 1 else 0
    result = _polish(by_power, sample_piece, sample_t, sample_hi, samples, at_1, px, py)
    for bound, at in ((bound_2, at_2), (bound_3, at_3)):
        if at >= 0 and bound < result[0]:
            found = _polish(by_power, sample_piece, sample_t, sample_hi, samples, at, px, py)
            if found[0] < result[0]:
                result = found
    if dropped < result[0]:  # more intervals may hold a nearer point than the three did
        for i in range(count - 1):
            if i in (at_1, at_2, at_3):
                continue
            d2 = (px - samples[i, 0]) ** 2 + (py - samples[i, 1]) ** 2
            d2_next = (px - samples[i + 1, 0]) ** 2 + (py - samples[i + 1, 1]) ** 2
            if _chord_distance(d2, d2_next, chord[i]) - stray[i] < result[0]:
                found = _polish(by_power, sample_piece, sample_t, sample_hi, samples, i, px,
                                py)
                if found[0] < result[0]:
                    result = found
    return result


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _chord_distance(d2_start: float, d2_end: float, length: float) -> float:
    """Distance from a point to a segment, from its squared distances to the ends and the
    segment's length."""
    if length == 0.0:
        return np.sqrt(min(d2_start, d2_end))
    along = (d2_start - d2_end + length * length) / (2.0 * length)
    if along <= 0.0:
        return np.sqrt(d2_start)
    if along >= length:
        return np.sqrt(d2_end)
    return np.sqrt(max(d2_start - along * along, 0.0))


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _polish(by_power: np.ndarray, sample_piece: np.ndarray, sample_t: np.ndarray,
            sample_hi: np.ndarray, samples: np.ndarray, start: int, px: float, py: float
            ) -> tuple[float, float, float, int, float]:
    """The nearest point to ``(px, py)`` on sample interval ``start`` (from sample ``start``
    to the next): the projection onto its chord on a straight piece; else :func:`_newton`
    from that projection, and, should the distance not be convex on the way or an end be
    nearer than where it settles (a sharply bent interval may hold two minima), from the
    ends and from starts spread between them too. Distance, foot, piece and offset."""
    k, lo, hi = sample_piece[start], sample_t[start], sample_hi[start]
    sx, sy = samples[start, 0], samples[start, 1]
    if not hi > lo:  # the side's end
        return np.sqrt((sx - px) ** 2 + (sy - py) ** 2), sx, sy, k, lo
    ex, ey = samples[start + 1, 0], samples[start + 1, 1]
    ax, ay = ex - sx, ey - sy
    length2 = ax * ax + ay * ay
    share = min(max(((px - sx) * ax + (py - sy) * ay) / length2 if length2 > 0.0 else 0.0,
                    0.0), 1.0)
    if (by_power[0, k, 0] == 0.0 and by_power[0, k, 1] == 0.0 and by_power[1, k, 0] == 0.0
            and by_power[1, k, 1] == 0.0):  # a straight piece (a polygon's): the projection
        x, y = sx + share * ax, sy + share * ay
        return np.sqrt((x - px) ** 2 + (y - py) ** 2), x, y, k, lo + share * (hi - lo)
    d, x, y, t, convex = _newton(by_power, k, lo, hi, lo + share * (hi - lo), px, py)
    d_lo, d_hi = np.sqrt((sx - px) ** 2 + (sy - py) ** 2), np.sqrt((ex - px) ** 2 + (ey - py) ** 2)
    if convex and d <= min(d_lo, d_hi):
        return d, x, y, k, t
    # The distance is not convex on the interval (the point lies past a centre of
    # curvature of it), which may hold another minimum.
    for j in range(_SPREAD_STARTS + 2):  # the ends, and the middles of equal parts
        share = min(max((j - 0.5) / _SPREAD_STARTS, 0.0), 1.0)
        found = _newton(by_power, k, lo, hi, lo + share * (hi - lo), px, py)
        if found[0] < d:
            d, x, y, t = found[0], found[1], found[2], found[3]
    return d, x, y, k, t


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _newton(by_power: np.ndarray, k: int, lo: float, hi: float, t: float, px: float,
            py: float) -> tuple[float, float, float, float, bool]:
    """Newton's method on piece ``k`` for the point nearest ``(px, py)``, kept in
    ``[lo, hi]``, from ``t`` until the steps settle (they shrink quadratically; where the
    distance is flat along the curve, near a centre of curvature, linearly): distance, foot
    and offset, and whether the distance was convex at every step (where it is not, the
    step goes to the end the slope falls to)."""
    convex = True
    for _ in range(_MAX_NEWTON_STEPS):
        x, y, dx, dy, ddx, ddy = _cubic_at(by_power, k, t)
        slope = (x - px) * dx + (y - py) * dy
        bend = dx * dx + dy * dy + (x - px) * ddx + (y - py) * ddy
        step = t - slope / bend if bend > 0.0 else (lo if np.copysign(1.0, slope) > 0 else hi)
        step = min(max(step, lo), hi)
        convex &= bend > 0.0
        if abs(step - t) <= _SETTLED * (hi - lo):
            break  # t is as near as the settled step: the distance is off by its square
        t = step
    else:
        x, y, _, _, _, _ = _cubic_at(by_power, k, t)
    return np.sqrt((x - px) ** 2 + (y - py) ** 2), x, y, t, convex


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _cubic_at(by_power: np.ndarray, k: int, t: float) -> tuple[float, ...]:
    """Point, first and second derivative of piece ``k`` at offset ``t``, as six floats."""
    c0x, c0y = by_power[0, k, 0], by_power[0, k, 1]
    c1x, c1y = by_power[1, k, 0], by_power[1, k, 1]
    c2x, c2y = by_power[2, k, 0], by_power[2, k, 1]
    c3x, c3y = by_power[3, k, 0], by_power[3, k, 1]
    return (((c0x * t + c1x) * t + c2x) * t + c3x, ((c0y * t + c1y) * t + c2y) * t + c3y,
            (3.0 * c0x * t + 2.0 * c1x) * t + c2x, (3.0 * c0y * t + 2.0 * c1y) * t + c2y,
            6.0 * c0x * t + 2.0 * c1x, 6.0 * c0y * t + 2.0 * c1y)


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _piece(knots: np.ndarray, s: float) -> tuple[int, float]:
    """The piece of a curve (by its knots) holding parameter ``s``, taken modulo the period,
    and the offset in it."""
    u = np.mod(s, knots[-1])
    k = min(max(np.searchsorted(knots, u, side="right") - 1, 0), len(knots) - 2)
    return k, u - knots[k]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _locate(knots: np.ndarray, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:func:`_piece` of each parameter: pieces and offsets."""
    piece, t = np.empty(len(s), dtype=np.int64), np.empty(len(s))
    for i in range(len(s)):
        piece[i], t[i] = _piece(knots, s[i])
    return piece, t


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _points_on(by_power: np.ndarray, piece: np.ndarray, t: np.ndarray, derivatives: bool
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Points of cubic pieces (coefficients by power first) at offsets ``t`` in them, and
    their first and second derivatives (empty unless asked for), each shape (m, 2)."""
    m = len(t)
    asked = m if derivatives else 0
    point, d1, d2 = np.empty((m, 2)), np.empty((asked, 2)), np.empty((asked, 2))
    for i in range(m):
        x, y, dx, dy, ddx, ddy = _cubic_at(by_power, piece[i], t[i])
        point[i, 0], point[i, 1] = x, y
        if derivatives:
            d1[i, 0], d1[i, 1], d2[i, 0], d2[i, 1] = dx, dy, ddx, ddy
    return point, d1, d2


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _cubic_spline(x: np.ndarray, y: np.ndarray, periodic: bool) -> np.ndarray:
    """The coefficients, shape (4, n - 1, 2) by power first, of the cubic spline through the
    points ``y`` (n, 2) at the increasing knots ``x``: periodic (``y[-1]`` repeats ``y[0]``;
    three points or more) or not-a-knot (two points or more). The equations of
    :class:`scipy.interpolate.CubicSpline`, without its per-call checks.

    The slopes at the knots solve a tridiagonal system, row ``i`` making the second
    derivative continuous at knot ``i``. Not-a-knot, a continuous third derivative at the
    second knot, folded with that knot's row, is the first row (the same at the other end);
    the elimination takes it without pivoting, as it leaves the second row dominant. Two
    points are a straight line, three the parabola through them. Periodic, the system is
    cyclic, a row for each distinct knot: the rows but the last are solved twice, for the
    data and for the last slope's column moved to the right-hand side (the leading slopes
    are the first answer plus the last slope times the second), and the last row then gives
    the last slope.
    """
    # Loops rather than array expressions (seconds less of compiling), and neither a float
    # np.zeros nor in-place operators on float items, new to the core's kernels (a tenth of a
    # second more to compile).
    n = len(x)
    dx, slope = np.empty(n - 1), np.empty((n - 1, 2))
    for i in range(n - 1):
        dx[i] = x[i + 1] - x[i]
        for axis in range(2):
            slope[i, axis] = (y[i + 1, axis] - y[i, axis]) / dx[i]
    rows = n - 1 if periodic else n
    lower, diagonal, upper = np.empty(rows), np.empty(rows), np.empty(rows)
    solved = np.empty((rows, 3 if periodic else 2))  # right-hand sides, then the solutions
    for i in range(0 if periodic else 1, n - 1):  # dx[-1] closes a periodic ring
        lower[i], diagonal[i], upper[i] = dx[i], 2.0 * (dx[i - 1] + dx[i]), dx[i - 1]
        for axis in range(2):
            solved[i, axis] = 3.0 * (dx[i] * slope[i - 1, axis] + dx[i - 1] * slope[i, axis])
        if periodic:
            solved[i, 2] = 0.0
    size = rows - 1 if periodic else rows
    if periodic:  # the last slope's column: in row 0 (cyclically) and the last-but-one row,
        solved[0, 2] = -lower[0]  # which are one row when the ring has two vertices
        solved[size - 1, 2] = solved[size - 1, 2] - upper[size - 1]
    elif n < 4:
        # Two points: both slopes the chord's. Three, the parabola's: each chord's slope is
        # the mean of its ends' (s0 + s1 = 2 slope0, s1 + s2 = 2 slope1).
        share = n - 2.0  # of the neighbour in an end row
        diagonal[0], upper[0], lower[n - 1], diagonal[n - 1] = 1.0, share, share, 1.0
        for axis in range(2):
            solved[0, axis] = (1.0 + share) * slope[0, axis]
            solved[n - 1, axis] = (1.0 + share) * slope[n - 2, axis]
    else:
        span = x[2] - x[0]
        diagonal[0], upper[0] = dx[1], span
        for axis in range(2):
            solved[0, axis] = ((dx[0] + 2.0 * span) * dx[1] * slope[0, axis]
                               + dx[0] * dx[0] * slope[1, axis]) / span
        span = x[n - 1] - x[n - 3]
        lower[n - 1], diagonal[n - 1] = span, dx[n - 3]
        for axis in range(2):
            solved[n - 1, axis] = (dx[n - 2] * dx[n - 2] * slope[n - 3, axis] + (
                2.0 * span + dx[n - 2]) * dx[n - 3] * slope[n - 2, axis]) / span
    # Thomas's algorithm over the first `size` rows: elimination, then back substitution.
    for i in range(1, size):
        factor = lower[i] / diagonal[i - 1]
        diagonal[i] = diagonal[i] - factor * upper[i - 1]
        for column in range(solved.shape[1]):
            solved[i, column] = solved[i, column] - factor * solved[i - 1, column]
    for i in range(size - 1, -1, -1):
        for column in range(solved.shape[1]):
            above = upper[i] * solved[i + 1, column] if i + 1 < size else 0.0
            solved[i, column] = (solved[i, column] - above) / diagonal[i]
    if periodic:
        last = rows - 1
        pivot = diagonal[last] + upper[last] * solved[0, 2] + lower[last] * solved[last - 1, 2]
        for axis in range(2):
            solved[last, axis] = (solved[last, axis] - upper[last] * solved[0, axis]
                                  - lower[last] * solved[last - 1, axis]) / pivot
            for i in range(last):
                solved[i, axis] = solved[i, axis] + solved[last, axis] * solved[i, 2]
    coefficients = np.empty((4, n - 1, 2))
    for i in range(n - 1):
        for axis in range(2):
            start, end = solved[i, axis], solved[(i + 1) % rows, axis]  # a ring's end: its start
            bend = (start + end - 2.0 * slope[i, axis]) / dx[i]
            coefficients[0, i, axis] = bend / dx[i]
            coefficients[1, i, axis] = (slope[i, axis] - start) / dx[i] - bend
            coefficients[2, i, axis] = start
            coefficients[3, i, axis] = y[i, axis]
    return coefficients
