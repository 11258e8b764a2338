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

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.spatial import cKDTree

from .frame import Frame
from .options import Outline
from .polyline import dot

__all__ = ["Curve", "NearestPoints", "Side", "find_corners", "find_spikes", "nearest_points",
           "read_outline", "thin_outline", "turn_angles"]

CORNER_TURN = np.radians(30.0)
"""A corner turns the outline by at least this much at one vertex..."""
CORNER_RATIO = 3.0
"""...and this many times more than its neighbours do."""
SHARP_TURN = np.radians(60.0)
"""Turns this sharp are corners if they stand out against their gentler neighbours."""
_SAMPLES_PER_PIECE = 4
"""Samples of each piece kept for the nearest-point searches."""
_MAX_SAMPLE_SPACING = 0.01
"""...and at most this far apart (normalised frame, section length 1), for long edges."""
_CANDIDATES = 2
"""Nearest samples whose intervals are searched: near a centre of curvature the distance
is flat along the curve, and the nearest sample may lie an interval off the foot."""
_NEWTON_STEPS = 2
"""Newton steps from a sample interval's chord to the nearest point (cubic convergence of
the distance: 1e-12 from intervals a quarter piece long)."""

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
    incoming = ring - np.roll(ring, 1, axis=0)
    outgoing = np.roll(ring, -1, axis=0) - ring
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
    turn = np.abs(turn_angles(ring))
    sharp = turn >= SHARP_TURN
    neighbours = np.stack([np.roll(turn, 1), np.roll(turn, -1)])
    louder = np.where(sharp & np.stack([np.roll(sharp, 1), np.roll(sharp, -1)]), 0.0, neighbours)
    return (turn >= CORNER_TURN) & (turn >= CORNER_RATIO * louder.max(axis=0))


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
    before, after = np.roll(turn, 1), np.roll(turn, -1)
    back = (np.sign(before) == -np.sign(turn)) & (np.sign(after) == -np.sign(turn))
    strong = np.minimum(np.abs(before), np.abs(after)) >= 0.25 * np.abs(turn)
    return np.flatnonzero((np.abs(turn) >= SHARP_TURN) & back & strong)


@dataclass(frozen=True, eq=False)
class Curve:
    """A closed curve through a ring's vertices, cubic between consecutive vertices.

    Piece ``k`` runs from vertex ``k`` to vertex ``k + 1`` (the last back to vertex 0) over
    the parameter interval ``knots[k] <= s <= knots[k + 1]``, the parameter being the
    cumulative length of the ring's edges; on it the curve is
    ``((c[k, 0] t + c[k, 1]) t + c[k, 2]) t + c[k, 3]`` with ``t = s - knots[k]``.

    Attributes
    ----------
    vertices : ndarray, shape (n, 2)
    knots : ndarray, shape (n + 1,)
    coefficients : ndarray, shape (n, 4, 2)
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

    def piece(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The piece holding each parameter (taken modulo the period) and the offset in it."""
        s = np.mod(s, self.length)
        k = np.minimum(np.maximum(np.searchsorted(self.knots, s, side="right") - 1, 0),
                       len(self.vertices) - 1)
        return k, s - self.knots[k]

    def at(self, s: np.ndarray, derivative: int = 0) -> np.ndarray:
        """Points (or their first or second derivative) at parameters ``s``, shape (..., 2).

        Examples
        --------
        >>> square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
        >>> curve = read_outline(square, Outline.POLYGON)
        >>> curve.at(np.array([0.5, 2.25, 4.0])).tolist()
        [[0.5, 0.0], [0.75, 1.0], [0.0, 0.0]]
        """
        k, t = self.piece(np.asarray(s, dtype=float))
        c = self.coefficients[k]
        t = t[..., None]
        if derivative == 0:
            return ((c[..., 0, :] * t + c[..., 1, :]) * t + c[..., 2, :]) * t + c[..., 3, :]
        if derivative == 1:
            return (3 * c[..., 0, :] * t + 2 * c[..., 1, :]) * t + c[..., 2, :]
        return 6 * c[..., 0, :] * t + 2 * c[..., 1, :]

    def curvature(self, s: np.ndarray) -> np.ndarray:
        """Signed curvature at parameters ``s`` (positive where the outline is convex)."""
        d1, d2 = self.at(s, 1), self.at(s, 2)
        cross = d1[..., 0] * d2[..., 1] - d1[..., 1] * d2[..., 0]
        return cross / np.hypot(d1[..., 0], d1[..., 1]) ** 3

    def moved(self, frame: Frame) -> Curve:
        """The same curve in ``frame``'s local coordinates (the parameter unchanged)."""
        coefficients = self.coefficients @ frame.axes.T / frame.scale
        coefficients[:, 3] = frame.to_local(self.coefficients[:, 3])
        return Curve(frame.to_local(self.vertices), self.knots, coefficients, self.corners,
                     self.reading)


def read_outline(ring: np.ndarray, reading: Outline) -> Curve:
    """The outline through a ring's vertices, as the chosen reading.

    Parameters
    ----------
    ring : ndarray, shape (n, 2)
        Counter-clockwise vertices, closing edge implied.
    reading : Outline
        ``smooth``: arc-length cubic splines through the vertices between the corners
        (:func:`find_corners`; one periodic spline when there is none). ``polygon``: the
        straight edges.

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
    n = len(ring)
    ends = np.roll(ring, -1, axis=0)
    lengths = np.hypot(*(ends - ring).T)
    knots = np.concatenate([[0.0], np.cumsum(lengths)])
    coefficients = np.zeros((n, 4, 2))
    coefficients[:, 2] = (ends - ring) / lengths[:, None]
    coefficients[:, 3] = ring
    if reading is Outline.POLYGON:
        return Curve(ring, knots, coefficients, np.ones(n, dtype=bool), reading)
    corners = find_corners(ring)
    if not corners.any():
        spline = CubicSpline(knots, np.concatenate([ring, ring[:1]]), bc_type="periodic")
        coefficients = np.moveaxis(spline.c, 0, 1)
    else:
        starts = np.flatnonzero(corners)
        for first, last in zip(starts, np.roll(starts, -1), strict=True):
            pieces = (first + np.arange((last - first - 1) % n + 1)) % n
            if len(pieces) < 2:
                continue  # one straight edge between two corners
            s = knots[pieces[0]] + np.concatenate([[0.0], np.cumsum(lengths[pieces])])
            points = ring[np.append(pieces, (pieces[-1] + 1) % n)]
            spline = CubicSpline(s - s[0], points, bc_type="not-a-knot")
            coefficients[pieces] = np.moveaxis(spline.c, 0, 1)
    return Curve(ring, knots, coefficients, corners, reading)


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
    length = np.concatenate([[0.0], np.cumsum(np.hypot(*(np.roll(ring, -1, axis=0) - ring).T))])
    for _ in range(_THIN_ROUNDS):
        kept = np.flatnonzero(keep)
        curve = read_outline(ring[kept], Outline.SMOOTH)
        if not np.array_equal(curve.corners, corners[kept]):
            return None  # the thinned ring's corners are not the ring's own
        piece = np.searchsorted(kept, np.arange(n), side="right") - 1
        off = _off_reading(curve, kept, length, piece, ring, length[:n])
        bad = off > tolerance
        if not bad.any():
            halfway = 0.5 * (ring + np.roll(ring, -1, axis=0))
            strays = _off_reading(curve, kept, length, piece, halfway,
                                  0.5 * (length[:n] + length[1:]))
            return kept if strays.max() <= sagitta else None
        worst = np.zeros(len(kept))
        np.maximum.at(worst, piece[bad], off[bad])
        split = np.flatnonzero(worst > 0)
        # The gap of a cubic spline falls as the fourth power of its knots' spacing.
        parts = np.ceil(_THIN_MARGIN * (worst[split] / tolerance) ** 0.25).astype(int)
        first, count = kept[split], np.append(kept[1:], n)[split] - kept[split]
        rows = np.repeat(np.arange(len(split)), parts - 1)
        step = np.arange(len(rows)) - np.repeat(np.cumsum(parts - 1) - (parts - 1), parts - 1) + 1
        keep[first[rows] + (step * count[rows]) // parts[rows]] = True
    return None


def _off_reading(curve: Curve, kept: np.ndarray, length: np.ndarray, piece: np.ndarray,
                 points: np.ndarray, along: np.ndarray) -> np.ndarray:
    """Distance of points from a thinned curve, to first order: each is taken at its share
    of its piece's length along the ring (``along``) and measured along the normal there."""
    start = length[kept][piece]
    span = np.append(length[kept[1:]], length[-1])[piece] - start
    t = (along - start) / span * np.diff(curve.knots)[piece]
    position, tangent, _ = _cubic(np.moveaxis(curve.coefficients, 1, 0).take(piece, axis=1), t)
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
    coefficients : ndarray, shape (p, 4, 2)
        The side's pieces in order, as :attr:`Curve.coefficients`.
    t_lo, t_hi : ndarray, shape (p,)
        The stretch of each piece on the side (the whole piece, but at the side's ends).
    start : ndarray, shape (p,)
        The curve parameter where each piece's offset is zero.
    """

    def __init__(self, curve: Curve, lo: float, hi: float) -> None:
        period = curve.length
        laps = np.arange(np.floor(lo / period), np.floor(hi / period) + 1)
        knots = (curve.knots[:-1][None, :] + period * laps[:, None]).ravel()
        snap = 1e-12 * period  # a knot that round-off puts a hair inside an end is that end
        edges = np.concatenate([[lo], knots[(knots > lo + snap) & (knots < hi - snap)], [hi]])
        middle = 0.5 * (edges[:-1] + edges[1:])
        pieces, _ = curve.piece(middle)
        self.start = curve.knots[pieces] + period * np.floor(middle / period)
        self.coefficients = curve.coefficients[pieces]
        # The same, by power first, each power's rows contiguous: what the searches evaluate.
        self._by_power = np.ascontiguousarray(np.moveaxis(self.coefficients, 1, 0))
        self.t_lo, self.t_hi = edges[:-1] - self.start, edges[1:] - self.start
        lengths = self.t_hi - self.t_lo
        count = np.maximum(_SAMPLES_PER_PIECE, np.ceil(lengths / _MAX_SAMPLE_SPACING)).astype(int)
        self._sample_piece = np.append(np.repeat(np.arange(len(pieces)), count), len(pieces) - 1)
        offset = np.arange(count.sum()) - np.repeat(np.cumsum(count) - count, count)
        self._sample_t = np.append(np.repeat(self.t_lo, count) + offset * np.repeat(
            lengths / count, count), self.t_hi[-1])
        samples = self.evaluate(self._sample_piece, self._sample_t)[0]
        self._tree = cKDTree(samples)
        # The interval from each sample to the next one of its piece (or the piece's end),
        # with its chord: where the nearest-point searches start.
        following = np.minimum(np.arange(len(samples)) + 1, len(samples) - 1)
        self._sample_hi = np.where(self._sample_piece[following] == self._sample_piece,
                                   self._sample_t[following], self.t_hi[self._sample_piece])
        chord = self.evaluate(self._sample_piece, self._sample_hi)[0] - samples
        length2 = (chord * chord).sum(axis=-1)
        # One column per interval, gathered at once: piece, ends, start point and chord over
        # its squared length.
        self._intervals = np.vstack([
            self._sample_piece, self._sample_t, self._sample_hi, samples.T,
            (chord / np.where(length2 > 0, length2, np.inf)[:, None]).T])

    def evaluate(self, piece: np.ndarray, t: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Point, first and second derivative at offsets ``t`` of the side's pieces."""
        return _cubic(self._by_power.take(piece, axis=1), t)

    def _starts(self, points: np.ndarray) -> tuple[np.ndarray, ...]:
        """Where the nearest-point search starts: the intervals from the sample before and
        at each of the nearest samples, shape (2 * candidates, m), as piece, bounds of the
        offset and the offset itself (the projection onto the interval's chord, exact on a
        straight piece), and the pieces' coefficients by power."""
        _, q = self._tree.query(points, k=_CANDIDATES)
        q = np.minimum(q.T, len(self._sample_t) - 1)
        first = np.concatenate([np.maximum(q - 1, 0), q])
        piece, lo, hi, x, y, across, up = self._intervals.take(first, axis=1)
        piece = piece.astype(int)
        share = (points[:, 0] - x) * across + (points[:, 1] - y) * up
        # (np.minimum of np.maximum: np.clip's own, without its wrappers' cost per call.)
        t = lo + np.minimum(np.maximum(share, 0.0), 1.0) * (hi - lo)
        return piece, lo, hi, t, self._by_power.take(piece, axis=1)


def nearest_points(sides: tuple[Side, ...], points: np.ndarray, steps: int = _NEWTON_STEPS
                   ) -> list[NearestPoints]:
    """Nearest points of each side to ``points``, shape (m, 2): the two nearest dense samples
    of the side, then ``steps`` of Newton's method on the sample intervals either side of
    each (fewer give a start for a search that refines the feet itself). The sides are
    searched together: the search's cost is mostly per call.

    Examples
    --------
    >>> square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    >>> curve = read_outline(square, Outline.POLYGON)
    >>> bottom, top = Side(curve, 0.0, 1.0), Side(curve, 2.0, 3.0)
    >>> found = nearest_points((bottom, top), np.array([[0.25, 0.25]]))
    >>> [f.foot.tolist() for f in found], [f.distance.tolist() for f in found]
    ([[[0.25, 0.0]], [[0.25, 1.0]]], [[0.25], [0.75]])
    """
    starts = [side._starts(points) for side in sides]
    piece, lo, hi, t = (np.concatenate([start[k] for start in starts]) for k in range(4))
    coefficients = np.concatenate([start[4] for start in starts], axis=1)
    target = points[None]
    with np.errstate(divide="ignore", invalid="ignore"):
        for _ in range(steps):
            position, d1, d2 = _cubic(coefficients, t)
            away = position - target
            slope = dot(away, d1)
            bend = dot(d1, d1) + dot(away, d2)
            step = np.where(bend > 0, slope / bend, np.copysign(np.inf, slope))
            t = np.minimum(np.maximum(t - step, lo), hi)
    foot = _cubic(coefficients, t, derivatives=False)[0]
    distance = np.hypot(*(foot - target).transpose(2, 0, 1))
    rows = np.arange(len(points))
    found = []
    for block in np.split(np.arange(len(piece)), len(sides)):
        best = block[np.argmin(distance[block], axis=0)]
        found.append(NearestPoints(distance[best, rows], foot[best, rows], piece[best, rows],
                                   t[best, rows]))
    return found


def _cubic(by_power: np.ndarray, t: np.ndarray, derivatives: bool = True
           ) -> tuple[np.ndarray, ...]:
    """Point (and first and second derivative) of cubic pieces at offsets ``t`` (shape
    (...)): ``by_power`` holds their coefficients highest power first, shape (4, ..., 2) (as
    :attr:`Curve.coefficients` with its powers' axis first)."""
    c0, c1, c2, c3 = by_power
    t = t[..., None]
    point = ((c0 * t + c1) * t + c2) * t + c3
    if not derivatives:
        return (point,)
    cubic = 3 * c0 * t
    return point, (cubic + 2 * c1) * t + c2, 2 * (cubic + c1)
