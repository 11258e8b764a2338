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

from . import _kernels
from .frame import Frame
from .options import Outline
from .polyline import cyclic_shift, edge_lengths, group_offsets

__all__ = ["Curve", "NearestPoints", "Side", "find_corners", "find_spikes", "nearest_points",
           "read_outline", "restore_corners", "thin_outline", "turn_angles"]

CORNER_TURN = np.radians(30.0)
"""A corner turns the outline by at least this much at one vertex..."""
CORNER_RATIO = 3.0
"""...and this many times more than its neighbours do."""
SHARP_TURN = np.radians(60.0)
"""Turns this sharp are corners if they stand out against their gentler neighbours."""
BLUNT_TURN = np.radians(135.0)
"""Corners turning less than this are blunt (a base's, a plate's), not a sharp edge's."""
_CUT_SIDES = 8.0
"""A corner the sampling cut turns the outline at two vertices, and this many times less
beside them (see :func:`restore_corners`)."""
_STRAIGHT_TURN = 1e-9
"""A vertex where the outline turns less than this (radians) lies on a straight run: points
on one line to round-off, as a flat plate's or a flat bottom's are given."""
_PLATE_SIDE = 0.1
"""A plate's flat side, a straight run facing another, is at least this share of its outline
(each is nearly half of it)."""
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
    dot = incoming[:, 0] * outgoing[:, 0] + incoming[:, 1] * outgoing[:, 1]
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
    return _kernels.corners(turn_angles(ring), CORNER_TURN, CORNER_RATIO, SHARP_TURN)


def restore_corners(ring: np.ndarray) -> np.ndarray:
    """A ring with its blunt corners that fell between two vertices put back: the two
    replaced by the point where the lines of the edges on either side meet.

    Sampled evenly along the outline (as a scanner or a CAD export samples it), a base's
    corner mostly falls between two points, and the outline turns by its angle over both:
    by neither enough to be a corner, or at one by less than the corner's angle, the corner
    cut. Such a pair turns by :data:`SHARP_TURN` to :data:`BLUNT_TURN` in all, its
    neighbours by less than its lesser turn over :data:`_CUT_SIDES`; the lines meet within
    the cut edge's length of both.

    Examples
    --------
    A wedge whose base corners fell between points:

    >>> wedge = np.array([[0.0, 0.0], [0.5, -0.05], [0.9, -0.09], [0.98, -0.098],
    ...                   [1.0, -0.08], [1.0, 0.0], [1.0, 0.08], [0.98, 0.098], [0.9, 0.09],
    ...                   [0.5, 0.05]])
    >>> bool(find_corners(wedge)[3:8].any())
    False
    >>> restored = restore_corners(wedge)
    >>> restored.round(3).tolist()[2:7]
    [[0.9, -0.09], [1.0, -0.1], [1.0, 0.0], [1.0, 0.1], [0.9, 0.09]]
    >>> np.flatnonzero(find_corners(restored)).tolist()
    [0, 3, 5]
    """
    n = len(ring)
    if n < 6:
        return ring
    turn = turn_angles(ring)
    total = turn[1:-2] + turn[2:-1]  # pairs from the second vertex on, not across the closing
    at = np.flatnonzero((total >= SHARP_TURN) & (total < BLUNT_TURN)) + 1  # edge (maybe a gap)
    # The lesser turn of a cut corner is its own: the sides beside it run on straight, or
    # nearly (a sparsely sampled round nose turns by a quarter as much or more beside).
    beside = np.maximum(np.abs(turn[at - 1]), np.abs(turn[at + 2]))
    at = at[_CUT_SIDES * beside < np.minimum(turn[at], turn[at + 1])]
    if not len(at):
        return ring
    at = at[np.concatenate([[True], np.diff(at) > 1])]  # pairs of three in a row: the first
    before, first, second, after = ring[at - 1], ring[at], ring[at + 1], ring[at + 2]
    d1, d2 = first - before, after - second
    cross = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
    gap = second - before
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (gap[:, 0] * d2[:, 1] - gap[:, 1] * d2[:, 0]) / cross
    meet = before + t[:, None] * d1
    cut = np.hypot(*(second - first).T)
    near = (np.isfinite(t) & (np.hypot(*(meet - first).T) <= cut)
            & (np.hypot(*(meet - second).T) <= cut))
    if not near.any():
        return ring
    restored = ring.copy()
    restored[at[near]] = meet[near]
    return np.delete(restored, at[near] + 1, axis=0)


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
    scatter : float
        The scatter of the points a fit's vertices stand for (``fit`` reading), normalised
        frame: how far a circle drawn through them may miss the curve; 0 otherwise.
    """

    vertices: np.ndarray
    knots: np.ndarray
    coefficients: np.ndarray
    corners: np.ndarray
    reading: Outline
    scatter: float = 0.0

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
        found = _kernels.points_on(self.coefficients, *_kernels.locate(self.knots, s.ravel()),
                                   derivatives)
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
        return _kernels.polygon_gaps(self.knots, self.coefficients)

    def moved(self, frame: Frame) -> Curve:
        """The same curve in ``frame``'s local coordinates (the parameter unchanged)."""
        (origin_x, origin_y), (x_axis, y_axis) = frame.origin, frame.axes[0]
        coefficients = _kernels.moved_pieces(self.coefficients, float(origin_x), float(origin_y),
                                     float(x_axis), float(y_axis), float(frame.scale))
        # The pieces' constant terms are the vertices: moved once, as the round nose's kernel
        # moves them.
        return Curve(coefficients[3].copy(), self.knots, coefficients, self.corners,
                     self.reading, self.scatter / frame.scale)


def read_outline(ring: np.ndarray, reading: Outline, corners: np.ndarray | None = None
                 ) -> Curve:
    """The outline through a ring's vertices, as the chosen reading.

    Parameters
    ----------
    ring : ndarray, shape (n, 2)
        Counter-clockwise vertices, closing edge implied.
    reading : Outline
        ``smooth``: arc-length cubic splines through the vertices between the corners
        (:func:`find_corners`; one periodic spline when there is none); ``fit``, the same
        through a fit's samples. ``polygon``: the straight edges.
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
    ring = np.ascontiguousarray(ring, dtype=float)
    lengths = edge_lengths(ring)
    knots = np.concatenate([[0.0], np.cumsum(lengths)])
    if reading is Outline.POLYGON:
        every = np.ones(len(ring), dtype=bool)
        return Curve(ring, knots, _kernels.pieces(ring, knots, lengths, every, False), every,
                     reading)
    corners = find_corners(ring) if corners is None else corners
    coefficients = _kernels.pieces(ring, knots, lengths, corners, True)
    on_line = _plate_sides(ring, lengths)
    if on_line.any():
        coefficients = _straight_runs(ring, knots, lengths, corners, on_line, coefficients)
    return Curve(ring, knots, coefficients, corners, reading)


def _plate_sides(ring: np.ndarray, lengths: np.ndarray) -> np.ndarray:
    """The edges on straight runs that face another straight run across the section, as a
    boolean mask (edge ``k`` from vertex ``k`` to ``k + 1``): a plate's flat sides. A run is
    two edges or more on one line to round-off (:data:`_STRAIGHT_TURN`), as long as
    :data:`_PLATE_SIDE` of the outline at least; it faces the run that the inward normal from
    its middle edge's midpoint first meets."""
    straight = np.abs(turn_angles(ring)) <= _STRAIGHT_TURN
    on_line = straight | cyclic_shift(straight, -1)
    if not straight.any() or on_line.all():
        return np.zeros(len(ring), dtype=bool)
    # Runs of edges on a line, numbered; the first starts after an edge off every line.
    start = int(np.argmin(on_line))
    order = (start + np.arange(len(ring))) % len(ring)
    run = np.full(len(ring), -1)
    run[order] = np.where(on_line[order], np.cumsum(~on_line[order]), -1)
    direction = (cyclic_shift(ring, -1) - ring) / lengths[:, None]
    # Short runs are left to the splines: four-digit coordinates put a few points on a line.
    run_length = np.bincount(run[on_line], weights=lengths[on_line])
    run[on_line & (run_length[np.maximum(run, 0)] < _PLATE_SIDE * lengths.sum())] = -1
    facing = np.zeros(len(ring), dtype=bool)
    for label in np.unique(run[run >= 0]):
        edges = np.flatnonzero(run == label)
        middle = edges[len(edges) // 2]
        hit = _first_hit(ring, ring[middle] + 0.5 * lengths[middle] * direction[middle],
                         np.array([-direction[middle, 1], direction[middle, 0]]), middle)
        if hit >= 0 and run[hit] >= 0 and run[hit] != label:
            facing[edges] = True
    return facing


def _first_hit(ring: np.ndarray, origin: np.ndarray, ray: np.ndarray, skip: int) -> int:
    """The edge that the ray from ``origin`` along ``ray`` first crosses (not edge ``skip``,
    which holds the origin); -1 if none."""
    a = ring - origin
    edge = cyclic_shift(ring, -1) - ring
    denominator = ray[0] * edge[:, 1] - ray[1] * edge[:, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        along = (a[:, 0] * edge[:, 1] - a[:, 1] * edge[:, 0]) / denominator
        share = (a[:, 0] * ray[1] - a[:, 1] * ray[0]) / denominator
    crossed = (along > 0) & (share >= 0) & (share <= 1) & np.isfinite(along)
    crossed[skip] = False
    return int(np.argmin(np.where(crossed, along, np.inf))) if crossed.any() else -1


def _straight_runs(ring: np.ndarray, knots: np.ndarray, lengths: np.ndarray,
                   corners: np.ndarray, on_line: np.ndarray, coefficients: np.ndarray
                   ) -> np.ndarray:
    """The smooth reading's pieces with straight runs kept straight: the edges ``on_line``
    are lines, and the curved runs between them are splines that leave each line along it
    (clamped, the tangent continuous), or start at a corner as before (not-a-knot). A
    spline through the whole ring bulges where a flat side meets a tight cap (a plate's
    round end), by a share of the plate's thickness."""
    n = len(ring)
    junction = on_line != cyclic_shift(on_line, 1)
    direction = (cyclic_shift(ring, -1) - ring) / lengths[:, None]
    breaks = np.flatnonzero(corners | junction)
    out = coefficients.copy()
    for j, first in enumerate(breaks):
        last = int(breaks[(j + 1) % len(breaks)])
        edges = (first + np.arange((last - first - 1) % n + 1)) % n
        if on_line[edges[0]]:
            out[:2, edges], out[2, edges], out[3, edges] = 0.0, direction[edges], ring[edges]
            continue
        at = np.concatenate([[0.0], (knots[first] + np.cumsum(lengths[edges])) - knots[first]])
        points = ring[np.append(edges, last % n)]
        start = (1, direction[first - 1]) if junction[first] and not corners[first] else (
            "not-a-knot")
        end = (1, direction[last]) if junction[last] and not corners[last] else "not-a-knot"
        out[:, edges] = CubicSpline(at, points, bc_type=(start, end)).c
    return out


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
    ring = np.ascontiguousarray(ring, dtype=float)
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
        off = _kernels.off_reading(curve.coefficients, curve.knots, kept, length, ring,
                                   length[:n])
        bad = np.flatnonzero(off > tolerance)
        if not len(bad):
            halfway = 0.5 * (ring + cyclic_shift(ring, -1))
            strays = _kernels.off_reading(curve.coefficients, curve.knots, kept, length,
                                          halfway, 0.5 * (length[:n] + length[1:]))
            return kept if strays.max() <= sagitta else None
        # A vertex's piece is the last kept vertex's at or before it.
        worst = np.zeros(len(kept))
        np.maximum.at(worst, np.searchsorted(kept, bad, side="right") - 1, off[bad])
        split = np.flatnonzero(worst > 0)
        # The gap of a cubic spline falls as the fourth power of its knots' spacing.
        parts = np.ceil(_THIN_MARGIN * (worst[split] / tolerance) ** 0.25).astype(int)
        first, count = kept[split], np.append(kept[1:], n)[split] - kept[split]
        rows, step = group_offsets(parts - 1)
        keep[first[rows] + ((step + 1) * count[rows]) // parts[rows]] = True
    return None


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
    arrays : camberline._kernels.SideArrays
        What the compiled searches read: the pieces' coefficients, highest power first
        (``arrays.coefficients``, shape (4, p, 2)), and samples along them.
    """

    def __init__(self, curve: Curve, lo: float, hi: float) -> None:
        lo, hi = float(lo), float(hi)
        if not (np.isfinite(lo) and np.isfinite(hi) and lo <= hi):
            raise ValueError(f"a side's stretch must be finite and ordered: [{lo}, {hi}]")
        self.t_lo, self.t_hi, self.arrays = _kernels.side_arrays(curve.knots, curve.coefficients,
                                                                 lo, hi)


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
    return [NearestPoints(*_kernels.nearest_many(side.arrays, points)) for side in sides]
