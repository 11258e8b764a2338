"""Leading and trailing edge of the section, decided from the outline's geometry.

The ridge chain's two ends point at the section's two ends, and each is read from the outline
there: a *base* (a flat stretch between two corners: a blunt, flatback or open trailing edge,
a square end), a *sharp* corner (a closed trailing edge, a wedge nose) or a *round* cap (a
nose, a round trailing edge). The trailing edge is the end of the bluntest kind (base, then
sharp, then round); between two of a kind, the narrower base, the sharper corner or the
smaller cap; and where even that cannot tell (a symmetric plate, a biconvex lens), the end
farther along the input's x axis. The leading edge is where the camber line, continued
forward, meets the nose: the point of a round nose whose normal is the camber line's
direction there, the tip of a sharp one, the middle of a base.

A round edge drawn as a circle (a blade's edge circle: the outline stays on one circle over
more than :data:`DESIGNED_SPAN`, along a dozen points or more) ends the medial axis at the
circle's centre, and the camber line runs on from there along the axis's own end tangent:
the bisector of the two surfaces where they leave the circle, since the circle touches both
there and its two contact points are mirror images across the line. Its edge point is where
that bisector meets the circle, at the nose and at a round trailing edge alike.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

import numba
import numpy as np
import shapely
from scipy.interpolate import splev, splprep
from scipy.optimize import brentq

from .outline import (
    SHARP_TURN,
    Curve,
    Side,
    _cubic_at,
    _moved_pieces,
    _moved_point,
    _piece,
    _side_arrays,
    turn_angles,
)
from .polyline import cyclic_shift
from .refine import _medial, _ridge_guess

__all__ = [
    "DESIGNED_SPAN",
    "MIN_ARC_POINTS",
    "EndKind",
    "RoundEdge",
    "SectionEnd",
    "TrailingEdge",
    "circle_fit",
    "end_direction",
    "farthest_vertex",
    "le_radius",
    "leading_edge",
    "round_edges",
    "round_trailing_edge",
    "section_ends",
    "split_sides",
    "surface_polynomial",
    "trailing_edge",
]

_STEEP = np.cos(np.radians(60.0))
"""Edges turned more than 60 degrees from the camber direction belong to a blunt base (a
sharp edge of even an 80 % thick section closes at about 45 degrees each side)."""
_AFT_REGION = 0.05
"""A round cap's base lies within this distance (outline units) of the aftmost point."""
_CAP_REACH = 2.5
"""An end's cap: the outline ahead of the chain's end, within this many inscribed radii of
its line (the chain stops well short of a thin trailing edge)."""
_BASE_ACROSS = 0.5
"""Two corners make a base when the line between them is within 60 degrees of square to the
camber direction (|cos| below this)."""
_SHARPER = np.radians(10.0)
"""Two sharp ends whose included angles differ by less than this are alike."""
_ALIKE = 1.25
"""Two round caps (or bases) whose radii (widths) differ by less than this factor are alike."""
_NOSE_FIT = 0.15
"""The camber line's forward tangent is fitted over this much chord behind the nose."""
_RADIUS_WINDOW = 0.5
"""The leading-edge circle is fitted to the outline within this many nose radii (arc
length) of the leading edge: a NACA nose's radius to 4 %."""
MIN_ARC_POINTS = 5
"""Outline points an edge's arc needs to be fitted as a circle; fewer make it a sharp edge."""
DESIGNED_SPAN = np.radians(120.0)
"""A round edge whose outline stays on its fitted circle over more than this arc is an edge
circle by design (a blade's: 180 degrees less its wedge angle); a NACA nose stays on its best
circle over 60-80 degrees only, and its camber line is continued from farther back..."""
_DESIGNED_POINTS = 12
"""...if the arc holds at least this many points (a blade's edge circle is drawn along it;
the five to ten points of a sparse nose fit some circle whatever its shape)..."""
_DESIGNED_RESIDUAL = 0.02
_DESIGNED_SCATTER = 3.0
"""...within this share of its radius (rms) and this many times the outline's scatter (or
:data:`_INTERPOLATED_SCATTER`): a nose drawn as some other curve stays within a few
hundredths of a radius of a circle over 130 degrees, but not within its own scatter."""
_ARC_CURVATURE = 0.5
"""An edge's arc runs on while the outline bends at least this share of its bend at the edge:
a round edge joins its surfaces with a step in curvature, far below the circle's."""
_MIN_SPAN = np.radians(45.0)
"""An edge's circle turns the outline by at least this much (a NACA nose's by 60-80 degrees,
a blade's edge circle by 180 less its wedge angle): a shorter arc is a gently bent stretch
of surface beside a sharp edge."""
_ARC_ITERATIONS = 4
"""Rounds of fitting a circle and taking the points on it as the arc (two settle it)."""
_MAX_ROUND_RESIDUAL = 0.1
"""Largest fit residual, as a share of the radius, for an edge to count as round (a blunt
base with two corners fits a circle far worse)."""
_INTERPOLATED_SCATTER = 1e-7
"""Scatter (outline units, about chords) below which the outline is taken as exact:
coordinates printed to seven digits scatter about this much."""
_CURVATURE_MEDIAN = 5
"""Vertices over which a scattered outline's curvature (or the local cubics', see
:func:`round_edges`) is taken as the median."""
_SURFACE_RADII = 4.0
_SURFACE_DEGREE = 3
"""A surface's direction where it leaves an edge circle is that of a cubic through this many
radii of outline beyond the arc: a quadratic over two radii errs by 0.3 degrees on a surface
that bends fast there, a cubic over four by 0.1, with less scatter."""
_SURFACE_TURN = np.radians(15.0)
"""A surface that bends more than this within :data:`_SURFACE_RADII` radii is fitted over
less (a blade's suction side 80 degrees off its chord, past the nose: over four radii its
inlet angle came out 6.7 degrees off and its wedge 5.4; over what bends less, 0.01 and 0.9)."""
_FIT_POINTS = 5
"""Fewest outline points a surface's polynomial is fitted to."""


class EndKind(StrEnum):
    """What an end of the section is."""

    ROUND = "round"
    SHARP = "sharp"
    BASE = "base"


_BLUNTNESS = {EndKind.ROUND: 0, EndKind.SHARP: 1, EndKind.BASE: 2}


@dataclass(frozen=True, eq=False)
class SectionEnd:
    """One end of the section as the outline shows it.

    Attributes
    ----------
    kind : EndKind
    corners : tuple of int
        A base's first and last vertex, walked forward; a sharp end's corner twice; ``(-1,
        -1)`` for a round cap.
    point : ndarray, shape (2,)
        The ridge chain's end.
    direction : ndarray, shape (2,)
        The chain's direction there, out of the section.
    radius : float
        Inscribed radius at the chain's end.
    angle : float
        A sharp end's included angle (radians); pi for a round cap, 0 for a base.
    width : float
        A base's width (0 otherwise).
    """

    kind: EndKind
    corners: tuple[int, int]
    point: np.ndarray
    direction: np.ndarray
    radius: float
    angle: float
    width: float


@dataclass(frozen=True, eq=False)
class TrailingEdge:
    """Trailing edge on a ring.

    Attributes
    ----------
    point : ndarray, shape (2,)
    corners : tuple of int
        Ring indices ``(first, last)`` of the base, walked forward (``first == last`` for a
        sharp edge). The base lies between them and belongs to neither side.
    split : float or None
        The curve parameter where both sides end instead, for an edge on an edge circle
        (:func:`round_trailing_edge`); the corners still bound its gap.
    """

    point: np.ndarray
    corners: tuple[int, int]
    split: float | None = None


@dataclass(frozen=True, eq=False)
class RoundEdge:
    """Circle fitted to a round edge of a ring, and the surfaces where they leave it.

    Attributes
    ----------
    centre : ndarray, shape (2,)
    radius : float
    residual : float
        Root-mean-square distance of the arc's points from the circle.
    arc : ndarray of int
        Ring indices of the arc, walked forward.
    surfaces : ndarray, shape (2, 2)
        Unit directions, pointing away from the edge, of the surface leaving the arc's last
        point (walked forward) and of the one leaving its first (walked backward), where
        they touch the circle.
    span : float
        The arc's turn seen from the centre (radians).
    scatter : float
        The outline's scatter, as estimated from cubics through each seven vertices.
    """

    centre: np.ndarray
    radius: float
    residual: float
    arc: np.ndarray
    surfaces: np.ndarray
    span: float
    scatter: float

    @property
    def drawn(self) -> bool:
        """Whether the outline is drawn on this circle (see :data:`DESIGNED_SPAN`)."""
        return _drawn(self.span, len(self.arc), self.residual, self.radius, self.scatter)

    @property
    def axis(self) -> np.ndarray:
        """Unit bisector of the surfaces' directions: where the medial axis leaves the
        centre, into the section."""
        middle = self.surfaces[0] + self.surfaces[1]
        return middle / np.hypot(*middle)


def end_direction(ridge: np.ndarray) -> np.ndarray:
    """Unit direction of the chain's last stretch (its last 15 %), towards its end.

    Examples
    --------
    >>> end_direction(np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 1.0]])).round(6).tolist()
    [0.707107, 0.707107]
    """
    tail = ridge[min(int(0.85 * len(ridge)), len(ridge) - 2)]
    direction = ridge[-1] - tail
    return direction / np.hypot(*direction)


def _read_end(ring: np.ndarray, corners: np.ndarray, turn: np.ndarray, point: np.ndarray,
              direction: np.ndarray, radius: float, margin: float) -> SectionEnd:
    """Classify the outline's cap ahead of a chain end (``turn``: the ring's turn angles)."""
    offset = ring - point
    across = offset[:, 0] * direction[1] - offset[:, 1] * direction[0]
    cap = (offset @ direction >= 0) & (np.abs(across) <= _CAP_REACH * radius + margin)
    tip = int(np.argmax(offset @ direction))
    cap[tip] = True
    run = _run(cap, tip)  # the contiguous stretch of the cap round its tip
    found = run[corners[run] & (turn[run] > 0)]
    if len(found) >= 2:
        first, last = int(found[0]), int(found[-1])
        chord = ring[last] - ring[first]
        width = float(np.hypot(*chord))
        if abs(chord @ direction) < _BASE_ACROSS * width and min(turn[first], turn[last]) >= (
                SHARP_TURN):
            return SectionEnd(EndKind.BASE, (first, last), point, direction, radius, 0.0, width)
        found = found[[int(np.argmax(offset[found] @ direction))]]
    if len(found):
        corner = int(found[0])
        return SectionEnd(EndKind.SHARP, (corner, corner), point, direction, radius,
                          float(np.pi - turn[corner]), 0.0)
    return SectionEnd(EndKind.ROUND, (-1, -1), point, direction, radius, float(np.pi), 0.0)


def section_ends(ring: np.ndarray, corners: np.ndarray, chain: np.ndarray,
                 chain_radius: np.ndarray, margin: float) -> tuple[SectionEnd, SectionEnd]:
    """The section's nose and tail, read at the ridge chain's two ends.

    Parameters
    ----------
    ring : ndarray, shape (n, 2)
        Counter-clockwise outline, normalised frame (the input's axes, shifted and scaled).
    corners : ndarray of bool, shape (n,)
        The ring's corners (:func:`core.outline.find_corners`).
    chain : ndarray, shape (k, 2)
        The ridge chain, in either order.
    chain_radius : ndarray, shape (k,)
        Inscribed radius at each chain point.
    margin : float
        Extra reach of each end's cap (a grid cell or two: the chain stops short of the end).

    Returns
    -------
    nose, tail : SectionEnd

    Examples
    --------
    >>> from core.outline import find_corners
    >>> t = np.linspace(0.0, 2 * np.pi, 40, endpoint=False)
    >>> round_nosed = np.column_stack([np.cos(t), 0.1 * np.sin(t) * (1 - np.cos(t))])
    >>> chain = np.column_stack([np.linspace(0.9, -0.9, 9), np.zeros(9)])  # tail first
    >>> nose, tail = section_ends(round_nosed, find_corners(round_nosed), chain,
    ...                           np.full(9, 0.01), 0.05)
    >>> nose.kind, tail.kind, nose.point.tolist()
    (<EndKind.ROUND: 'round'>, <EndKind.SHARP: 'sharp'>, [-0.9, 0.0])
    """
    turn = turn_angles(ring)
    first = _read_end(ring, corners, turn, chain[0], end_direction(chain[::-1]),
                      chain_radius[0], margin)
    last = _read_end(ring, corners, turn, chain[-1], end_direction(chain), chain_radius[-1],
                     margin)
    if _BLUNTNESS[first.kind] != _BLUNTNESS[last.kind]:
        first_is_tail = _BLUNTNESS[first.kind] > _BLUNTNESS[last.kind]
    elif first.kind is EndKind.SHARP and abs(first.angle - last.angle) > _SHARPER:
        first_is_tail = first.angle < last.angle
    elif first.kind is EndKind.ROUND and max(first.radius, last.radius) > _ALIKE * min(
            first.radius, last.radius):
        first_is_tail = first.radius < last.radius
    elif first.kind is EndKind.BASE and max(first.width, last.width) > _ALIKE * min(
            first.width, last.width):
        first_is_tail = first.width < last.width
    else:  # alike ends: the nose is the one first along the input's x (then y) axis
        first_is_tail = bool(tuple(first.point) > tuple(last.point))
    return (last, first) if first_is_tail else (first, last)


def trailing_edge(ring: np.ndarray, tail: SectionEnd) -> TrailingEdge:
    """The trailing edge at the section's tail.

    A sharp tail's corner; the middle of a base (where the camber direction through the
    corners' midpoint meets it); for a round cap, the base grown from the aftmost vertex over
    neighbouring edges turned more than 60 degrees from the camber direction, and its middle
    likewise.

    Examples
    --------
    >>> ring = np.array([[0.0, 0.0], [1.0, -0.05], [1.0, 0.05]])
    >>> tail = SectionEnd(EndKind.BASE, (1, 2), np.array([0.9, 0.0]), np.array([1.0, 0.0]),
    ...                   0.04, 0.0, 0.1)
    >>> trailing_edge(ring, tail).point.tolist()
    [1.0, 0.0]
    """
    if tail.kind is EndKind.SHARP:
        return TrailingEdge(point=ring[tail.corners[0]].copy(), corners=tail.corners)
    if tail.kind is EndKind.BASE:
        return _midpoint_edge(ring, tail.corners, tail.direction)
    n = len(ring)
    direction = tail.direction
    along = ring @ direction
    aft_region = along > along.max() - _AFT_REGION
    first = last = int(np.argmax(along))
    edges = cyclic_shift(ring, -1) - ring  # edge k runs from vertex k to vertex k + 1
    lengths = np.hypot(edges[:, 0], edges[:, 1])
    steep = ((np.abs(edges @ direction) < _STEEP * lengths) & aft_region
             & cyclic_shift(aft_region, -1))
    forward = steep[(last + np.arange(n)) % n]
    backward = steep[(first - 1 - np.arange(n)) % n]
    if forward.all():  # the whole outline cannot be a base
        ahead = behind = 0
    else:
        ahead, behind = int(np.argmin(forward)), int(np.argmin(backward))
    return _midpoint_edge(ring, ((first - behind) % n, (last + ahead) % n), direction)


def _midpoint_edge(ring: np.ndarray, corners: tuple[int, int], direction: np.ndarray
                   ) -> TrailingEdge:
    first, last = corners
    if first == last:
        return TrailingEdge(point=ring[first].copy(), corners=corners)
    middle = 0.5 * (ring[first] + ring[last])
    count = (last - first) % len(ring) + 1
    base = ring[(first + np.arange(count)) % len(ring)]
    # A flat base holds its midpoint; a rounded one is met by the camber direction.
    ray = shapely.LineString([middle - 1e-9 * direction, middle + direction])
    hits = shapely.get_coordinates(shapely.intersection(shapely.LineString(base), ray))
    if len(hits):
        middle = hits[np.argmin(np.hypot(*(hits - middle).T))]
    return TrailingEdge(point=middle, corners=corners)


def farthest_vertex(ring: np.ndarray, point: np.ndarray, exclude: tuple[int, int]) -> int:
    """Index of the ring vertex farthest from ``point``, outside the base ``exclude``.

    Parameters
    ----------
    ring : ndarray, shape (n, 2)
    point : ndarray, shape (2,)
    exclude : tuple of int
        A base's first and last vertex, walked forward (:attr:`TrailingEdge.corners`); the
        same vertex twice excludes none.

    Returns
    -------
    int

    Examples
    --------
    >>> ring = np.array([[0.0, 0.0], [0.5, -0.1], [1.0, -0.05], [1.0, 0.06], [0.5, 0.12]])
    >>> farthest_vertex(ring, np.array([1.0, 0.005]), (2, 3))
    0
    >>> farthest_vertex(ring, ring[0], (0, 0)), farthest_vertex(ring, ring[0], (2, 3))
    (3, 4)
    """
    first, last = exclude
    distance = np.hypot(*(ring - point).T)
    base = (np.arange(len(ring)) - first) % len(ring) <= (last - first) % len(ring)
    distance[base & (first != last)] = -np.inf
    return int(np.argmax(distance))


def circle_fit(points: np.ndarray) -> tuple[np.ndarray, float]:
    """Least-squares circle through points (Taubin's algebraic fit): centre and radius.

    Taubin's normalisation makes the fit nearly unbiased on short arcs, where Kasa's simpler
    one shrinks the circle. Points on a line fit none: an infinite radius.

    Examples
    --------
    >>> t = np.linspace(0.0, 0.5, 7)
    >>> centre, radius = circle_fit(np.column_stack([2 + 3 * np.cos(t), 1 + 3 * np.sin(t)]))
    >>> centre.round(9).tolist(), round(radius, 9)
    ([2.0, 1.0], 3.0)
    >>> circle_fit(np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]))[1]
    inf
    """
    centre_x, centre_y, radius = _taubin(np.ascontiguousarray(points, dtype=float))
    return np.array([centre_x, centre_y]), radius


_JACOBI_SWEEPS = 30
"""Most sweeps of Jacobi rotations in :func:`_taubin` (three columns are orthogonal to
round-off after four to six)."""


# Compiled: numpy's SVD and the array operations round it cost 24 us a fit of a dozen points,
# and numba's binding of LAPACK's SVD takes a second to compile. One-sided Jacobi rotations
# are as accurate (each is orthogonal, and the columns' norms end as the singular values to
# round-off).
@numba.njit(cache=True, nogil=True, error_model="numpy")
def _taubin(points: np.ndarray) -> tuple[float, float, float]:
    """:func:`circle_fit` compiled: the centre's coordinates and the radius, from the right
    singular vector of Taubin's scaled design matrix with the smallest singular value."""
    n = len(points)
    mean_x, mean_y = 0.0, 0.0
    for i in range(n):
        mean_x += points[i, 0]
        mean_y += points[i, 1]
    mean_x, mean_y = mean_x / n, mean_y / n
    design = np.empty((n, 3))
    z_mean = 0.0
    for i in range(n):
        x, y = points[i, 0] - mean_x, points[i, 1] - mean_y
        design[i, 0], design[i, 1], design[i, 2] = x * x + y * y, x, y
        z_mean += design[i, 0]
    z_mean /= n
    root = 2.0 * np.sqrt(z_mean)
    for i in range(n):
        design[i, 0] = (design[i, 0] - z_mean) / root
    # Rotate pairs of columns until all three are orthogonal; v gathers the rotations.
    v = np.empty((3, 3))
    for p in range(3):
        for q in range(3):
            v[p, q] = 1.0 if p == q else 0.0
    for _ in range(_JACOBI_SWEEPS):
        rotated = False
        for p, q in ((0, 1), (0, 2), (1, 2)):
            alpha, beta, gamma = 0.0, 0.0, 0.0
            for i in range(n):
                alpha += design[i, p] * design[i, p]
                beta += design[i, q] * design[i, q]
                gamma += design[i, p] * design[i, q]
            if not abs(gamma) > 1e-15 * np.sqrt(alpha * beta):
                continue  # orthogonal to round-off, or a zero column
            rotated = True
            zeta = (beta - alpha) / (2.0 * gamma)
            tangent = np.copysign(1.0 / (abs(zeta) + np.hypot(1.0, zeta)), zeta)
            cosine = 1.0 / np.sqrt(1.0 + tangent * tangent)
            sine = cosine * tangent
            for i in range(n):
                first, second = design[i, p], design[i, q]
                design[i, p] = cosine * first - sine * second
                design[i, q] = sine * first + cosine * second
            for i in range(3):
                first, second = v[i, p], v[i, q]
                v[i, p] = cosine * first - sine * second
                v[i, q] = sine * first + cosine * second
        if not rotated:
            break
    smallest, least = 0, np.inf
    for k in range(3):
        norm = 0.0
        for i in range(n):
            norm += design[i, k] * design[i, k]
        if norm < least:
            smallest, least = k, norm
    a, b, c = v[0, smallest] / root, v[1, smallest], v[2, smallest]
    # a = 0 (points on a line): an infinite radius, the centre at infinity or undefined.
    radius = np.sqrt(b * b + c * c + 4.0 * a * a * z_mean) / (2.0 * abs(a))
    return mean_x - b / (2.0 * a), mean_y - c / (2.0 * a), radius


def split_sides(curve: Curve, nose: tuple[float, float], trailing: TrailingEdge
                ) -> tuple[Side, Side]:
    """The two sides of an outline from the nose to the trailing edge.

    Parameters
    ----------
    curve : Curve
    nose : tuple of float
        Parameters where the sides leave the nose: the end of the side walked backward and
        the start of the side walked forward (the leading edge's parameter twice, but for a
        base at the nose, its first and last corner).
    trailing : TrailingEdge
        The sides end at its first and last corner, walked forward (the same vertex for a
        sharp edge), or both at its ``split``.

    Returns
    -------
    Side, Side
        The side walked forward from the nose (to the trailing edge's first corner) and the
        side walked backward (from its last corner).

    Examples
    --------
    An ellipse, nose at (0, 0) and trailing edge at (1, 0): the sides are its two halves.

    >>> from core.options import Outline
    >>> from core.outline import nearest_points, read_outline
    >>> t = np.linspace(0.0, 2 * np.pi, 64, endpoint=False)
    >>> curve = read_outline(np.column_stack([0.5 + 0.5 * np.cos(t), 0.1 * np.sin(t)]),
    ...                      Outline.SMOOTH)
    >>> nose = (curve.knots[32], curve.knots[32])  # vertex 32 is (0, 0), vertex 0 is (1, 0)
    >>> sides = split_sides(curve, nose, TrailingEdge(curve.vertices[0], (0, 0)))
    >>> lower, upper = nearest_points(sides, np.array([[0.5, -0.05]]))
    >>> round(float(lower.distance[0]), 9), round(float(upper.distance[0]), 9)
    (0.05, 0.15)
    """
    forward_lo, forward_hi, backward_lo, backward_hi = _stretches(
        *nose, *_side_ends(curve, trailing), curve.length)
    return Side(curve, forward_lo, forward_hi), Side(curve, backward_lo, backward_hi)


def _side_ends(curve: Curve, trailing: TrailingEdge) -> tuple[float, float]:
    """Parameters where the sides end at the trailing edge (see :func:`split_sides`): the
    side walked forward, the one walked backward."""
    if trailing.split is None:
        return float(curve.knots[trailing.corners[0]]), float(curve.knots[trailing.corners[1]])
    return trailing.split, trailing.split


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _stretches(nose_back: float, nose_forward: float, first: float, last: float,
               period: float) -> tuple[float, float, float, float]:
    """The stretches ``(lo, hi)`` of :func:`split_sides`' sides, forward then backward, from
    where they leave the nose and end at the trailing edge."""
    return (nose_forward, nose_forward + (first - nose_forward) % period, last,
            last + (nose_back - last) % period)


def leading_edge(curve: Curve, nose: SectionEnd, trailing: TrailingEdge, ridge: np.ndarray
                 ) -> tuple[tuple[float, float], np.ndarray, np.ndarray]:
    """Where the camber line meets the nose, and its forward tangent there.

    A sharp nose: its tip. A base: its middle. A round nose on an edge circle (see
    :data:`DESIGNED_SPAN`): where the bisector of the surfaces leaving the circle meets it
    ahead of the centre. Any other round nose: the point whose normal is the camber line's
    direction at the nose, the tangent of a cubic fitted to the medial axis over
    :data:`_NOSE_FIT` chord from two nose radii behind the nose (closer in, the medial axis
    of a nose that is no circle bends away from the line it continues). The point is sought
    no farther from the point farthest from the trailing edge than the camber line's turn
    round a round nose moves it (theta nose radii for a tangent theta off the chord, at
    least half a radius): beyond, the nose is flat or drooped, not a circle on the camber
    line. On a polygon the point is a vertex, but on an edge circle, where the polygon
    crosses the bisector.

    Returns
    -------
    nose : tuple of float
        Where the sides leave the nose (see :func:`split_sides`): the leading edge's
        parameter twice, or a base's corners.
    tangent : ndarray, shape (2,)
        Unit vector, normalised frame, from the leading edge into the section.
    point : ndarray, shape (2,)
        The leading edge.

    Examples
    --------
    An ellipse bent on the camber line ``y = 0.2 x (1 - x)``: the leading edge lies a little
    below its tip, where the outline's normal is the line's direction (12 degrees up).

    >>> from core.options import Outline
    >>> from core.outline import read_outline
    >>> t = np.linspace(0.0, 2 * np.pi, 64, endpoint=False)
    >>> x = 0.5 + 0.5 * np.cos(t)
    >>> curve = read_outline(np.column_stack([x, 0.1 * np.sin(t) + 0.2 * x * (1 - x)]),
    ...                      Outline.SMOOTH)
    >>> xs = np.linspace(0.05, 0.95, 19)
    >>> ridge = np.column_stack([xs, 0.2 * xs * (1 - xs)])  # nose end first
    >>> nose = SectionEnd(EndKind.ROUND, (-1, -1), ridge[0], np.array([-1.0, 0.0]), 0.03,
    ...                   np.pi, 0.0)
    >>> _, tangent, point = leading_edge(curve, nose, TrailingEdge(curve.vertices[0], (0, 0)),
    ...                                  ridge)
    >>> point.round(3).tolist(), round(float(np.degrees(np.arctan2(*tangent[::-1]))))
    ([0.0, -0.004], 12)
    """
    ring = curve.vertices
    if nose.kind is EndKind.SHARP:
        s = float(curve.knots[nose.corners[0]])
        tip = ring[nose.corners[0]].copy()
        return (s, s), _unit(trailing.point - tip), tip
    if nose.kind is EndKind.BASE:
        first, last = nose.corners
        middle = _midpoint_edge(ring, nose.corners, nose.direction).point
        return (float(curve.knots[first]), float(curve.knots[last])), -nose.direction, middle
    anchor = _farthest_point(curve, trailing.point, farthest_vertex(
        ring, trailing.point, trailing.corners))
    s, tangent_x, tangent_y = _round_nose(
        curve.knots, curve.coefficients, ring, curve.reading == "polygon", anchor,
        float(trailing.point[0]), float(trailing.point[1]), *_side_ends(curve, trailing),
        np.ascontiguousarray(ridge, dtype=float))
    point = curve.at(np.array(s))
    # An edge circle is sought where that puts the leading edge: the point farthest from the
    # trailing edge leaves the circle for a surface when the inlet turns far off the chord.
    circle = _designed_circle(ring, _nearest_vertex(ring, point))
    if circle is None:
        return (s, s), np.array([tangent_x, tangent_y]), point
    s = _axis_crossing(curve, circle, s)
    return (s, s), circle.axis, curve.at(np.array(s))


_NOSE_ROUNDS = 2
"""Rounds of a round nose's search: the chord frame from the last leading edge, the camber
line's tangent in it, the leading edge it puts on the outline. The second round moves the
leading edge by 3e-6 chord on the median UIUC file, a third would by 1e-8; on drooped and
flapped noses the rounds need not settle (a third moves some by 2e-3 to 2e-2), and two are
what the analytic NACA sections and wings are matched with."""
_NOSE_STATIONS = 12
"""Stations the camber line's forward tangent is fitted to."""


# Compiled, both rounds in one kernel: each is a dozen small steps (a frame, the moved curve,
# its sides, the medial points, the fit, the extreme point), which as Python calls cost four
# times their work.
@numba.njit(cache=True, nogil=True, error_model="numpy")
def _round_nose(knots: np.ndarray, coefficients: np.ndarray, vertices: np.ndarray,
                polygon: bool, anchor: float, trailing_x: float, trailing_y: float,
                first: float, last: float, ridge: np.ndarray) -> tuple[float, float, float]:
    """:func:`leading_edge` on a round nose but its edge circle, compiled, on the curve's
    knots, coefficients and vertices: the leading edge's parameter and the camber line's
    unit tangent there. ``anchor``: the point farthest from the trailing edge; ``first``,
    ``last``: where the sides end (:func:`_side_ends`); ``ridge``: nose end first."""
    period = knots[-1]
    k, t = _piece(knots, anchor)
    x, y, _, _, _, _ = _cubic_at(coefficients, k, t)
    length = np.hypot(trailing_x - x, trailing_y - y)
    s, tangent_x, tangent_y = anchor, (trailing_x - x) / length, (trailing_y - y) / length
    for _ in range(_NOSE_ROUNDS):
        # The chord frame from the leading edge so far (core.frame.chord_frame).
        k, t = _piece(knots, s)
        origin_x, origin_y, _, _, _, _ = _cubic_at(coefficients, k, t)
        scale = np.hypot(trailing_x - origin_x, trailing_y - origin_y)
        x_axis, y_axis = (trailing_x - origin_x) / scale, (trailing_y - origin_y) / scale
        radius = _radius_estimate(knots, coefficients, vertices, s, polygon) / scale
        start = min(max(2.0 * radius, 0.015), 0.5)
        xs = np.linspace(start, min(start + _NOSE_FIT, 0.9), _NOSE_STATIONS)
        moved = _moved_pieces(coefficients, origin_x, origin_y, x_axis, y_axis, scale)
        forward_lo, forward_hi, backward_lo, backward_hi = _stretches(s, s, first, last,
                                                                      period)
        forward = _side_arrays(knots, moved, forward_lo, forward_hi)[2]
        backward = _side_arrays(knots, moved, backward_lo, backward_hi)[2]
        ridge_c = np.empty_like(ridge)
        for i in range(len(ridge)):
            ridge_c[i, 0], ridge_c[i, 1] = _moved_point(
                ridge[i, 0] - origin_x, ridge[i, 1] - origin_y, x_axis, y_axis, scale)
        # The pieces' constant terms are the vertices.
        heights, _ = _medial(moved[3], xs, _ridge_guess(ridge_c, xs), np.zeros(len(xs)),
                             forward, backward)
        found_x, found_y, count = np.empty(len(xs)), np.empty(len(xs)), 0
        for i in range(len(xs)):
            if np.isfinite(heights[i]):
                found_x[count], found_y[count], count = xs[i], heights[i], count + 1
        if count < 4:
            break
        slope = _slope_at_zero(found_x[:count], found_y[:count], 3 if count >= 6 else 2)
        # (1, slope) in the chord frame, in the curve's coordinates.
        along_x, along_y = x_axis - y_axis * slope, y_axis + x_axis * slope
        length = np.hypot(along_x, along_y)
        tangent_x, tangent_y = along_x / length, along_y / length
        allowed = max(0.5, abs(np.arctan(slope))) * radius * scale
        s = _extreme_point(knots, coefficients, polygon, tangent_x, tangent_y, anchor, allowed)
    return s, tangent_x, tangent_y


# Compiled: np.polyfit's checks, scaling and SVD cost 25 us on a dozen points.
@numba.njit(cache=True, nogil=True, error_model="numpy")
def _slope_at_zero(x: np.ndarray, y: np.ndarray, degree: int) -> float:
    """The slope at ``x = 0`` of the polynomial of ``degree`` fitted to ``(x, y)`` by least
    squares (``np.polyfit``'s), as the sum of its components along the polynomials
    orthogonal over the points (Forsythe's three-term recurrence, in ``x`` mapped onto
    [-1, 1]): no system to solve, and nearer the exact fit than polyfit's (on the UIUC noses'
    stations, within 2e-13 of it where polyfit strays 6e-13). Needs more distinct ``x`` than
    ``degree`` (the nose fits at least four): with no more, the fit is not unique."""
    lo, hi = np.inf, -np.inf
    for value in x:
        lo, hi = min(lo, value), max(hi, value)
    middle, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
    zero = -middle / half
    # p_k and p_(k-1) at the points; their values and slopes at zero.
    current, previous = np.empty(len(x)), np.empty(len(x))
    for j in range(len(x)):
        current[j], previous[j] = 1.0, 0.0
    value, slope, last_value, last_slope = 1.0, 0.0, 0.0, 0.0
    fitted, last_norm = 0.0, 1.0
    for k in range(degree + 1):
        norm, moment, weight = 0.0, 0.0, 0.0
        for j in range(len(x)):
            norm += current[j] * current[j]
            moment += y[j] * current[j]
            weight += (x[j] - middle) / half * current[j] * current[j]
        fitted += moment / norm * slope  # the component's coefficient times its slope at zero
        if k == degree:
            break
        # p_(k+1) = (u - alpha) p_k - beta p_(k-1), orthogonal to both over the points.
        alpha, beta = weight / norm, (norm / last_norm if k else 0.0)
        for j in range(len(x)):
            current[j], previous[j] = ((x[j] - middle) / half - alpha) * current[j] - (
                beta * previous[j]), current[j]
        value, slope, last_value, last_slope = (
            (zero - alpha) * value - beta * last_value,
            value + (zero - alpha) * slope - beta * last_slope, value, slope)
        last_norm = norm
    return fitted / half


def round_trailing_edge(curve: Curve, tail: SectionEnd, trailing: TrailingEdge
                        ) -> TrailingEdge:
    """The trailing edge moved onto its edge circle, for a round tail drawn as one (see
    :data:`DESIGNED_SPAN`): where the bisector of the surfaces leaving the circle meets it
    behind the centre, the sides split there. Any other trailing edge is returned as it is.

    Examples
    --------
    A stadium whose trailing edge, found at a slant, moves to its cap's tip:

    >>> from core.options import Outline
    >>> from core.outline import read_outline
    >>> t = np.linspace(-np.pi / 2, np.pi / 2, 17)[1:-1]
    >>> cap = np.column_stack([0.05 * np.cos(t), 0.05 * np.sin(t)])
    >>> x = np.linspace(0.0, 0.9, 30)
    >>> ring = np.concatenate([np.column_stack([x, np.full(30, -0.05)]), cap + [0.9, 0.0],
    ...                        np.column_stack([x[::-1], np.full(30, 0.05)]), -cap])
    >>> tail = SectionEnd(EndKind.ROUND, (-1, -1), np.array([0.9, 0.0]),
    ...                   np.array([1.0, 0.0]), 0.05, np.pi, 0.0)
    >>> slanted = TrailingEdge(point=np.array([0.94, 0.02]), corners=(31, 43))
    >>> edge = round_trailing_edge(read_outline(ring, Outline.SMOOTH), tail, slanted)
    >>> edge.point.round(6).tolist(), edge.corners
    ([0.95, 0.0], (31, 43))
    """
    if tail.kind is not EndKind.ROUND:
        return trailing
    ring = curve.vertices
    vertex = _nearest_vertex(ring, trailing.point)
    circle = _designed_circle(ring, vertex)
    if circle is None:
        return trailing
    s = _axis_crossing(curve, circle, float(curve.knots[vertex]))
    return TrailingEdge(point=curve.at(np.array(s)), corners=trailing.corners, split=s)


def _nearest_vertex(ring: np.ndarray, point: np.ndarray) -> int:
    return int(np.argmin(np.hypot(*(ring - point).T)))


def _designed_circle(ring: np.ndarray, vertex: int) -> RoundEdge | None:
    """The edge circle at a ring vertex if the outline is drawn on one there (see
    :data:`DESIGNED_SPAN`), else None."""
    return round_edges(ring, ring[[vertex]], drawn_only=True)[0]


def _axis_crossing(curve: Curve, circle: RoundEdge, anchor: float) -> float:
    """The parameter, within the circle's arc length of ``anchor``, where the curve crosses
    the circle's axis ahead of its centre: on a scattered outline, the point of the edge
    that is farthest along the axis sits off it by the scatter's wiggle, a degree or two."""
    axis, centre, reach = circle.axis, circle.centre, circle.span * circle.radius

    def across(t: np.ndarray) -> np.ndarray:
        away = curve.at(t) - centre
        return away[..., 0] * axis[1] - away[..., 1] * axis[0]

    s = np.sort(_samples_near(curve.knots, anchor, reach, 129))
    side, ahead = np.sign(across(s)), (curve.at(s) - centre) @ axis < 0
    flips = np.flatnonzero((side[:-1] != side[1:]) & ahead[:-1] & ahead[1:])
    if not len(flips):  # a guard: the arc the circle was fitted to holds the crossing
        return _extreme_point(curve.knots, curve.coefficients, curve.reading == "polygon",
                              float(axis[0]), float(axis[1]), anchor, reach)
    k = flips[0]  # the samples bracket a sign change
    return float(brentq(lambda t: float(across(np.array(t))), s[k], s[k + 1], xtol=1e-15))


def _unit(vector: np.ndarray) -> np.ndarray:
    return vector / np.hypot(*vector)


def _farthest_point(curve: Curve, point: np.ndarray, vertex: int) -> float:
    """The parameter, near a vertex, of the curve point farthest from ``point``."""
    s = float(curve.knots[vertex])
    if curve.reading == "polygon":
        return s
    return _farthest_newton(curve.knots, curve.coefficients, s, float(point[0]), float(point[1]))


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _farthest_newton(knots: np.ndarray, coefficients: np.ndarray, s: float, px: float,
                     py: float) -> float:
    """Newton's method on ``(c - p) . c' = 0`` from ``s``, while it climbs to a maximum of
    the distance from ``p``."""
    for _ in range(8):
        k, t = _piece(knots, s)
        x, y, dx, dy, ddx, ddy = _cubic_at(coefficients, k, t)
        slope = (x - px) * dx + (y - py) * dy
        bend = (dx * dx + dy * dy) + ((x - px) * ddx + (y - py) * ddy)
        if bend >= 0:
            break
        s -= slope / bend
    return s


# Compiled, as the helpers below, for the round nose's kernel.
@numba.njit(cache=True, nogil=True, error_model="numpy")
def _offsets(knots: np.ndarray, s: float) -> np.ndarray:
    """Each vertex's parameter (a curve's knots but the last) less ``s``, wrapped into half
    a period either side."""
    period = knots[-1]
    offsets = np.empty(len(knots) - 1)
    for i in range(len(offsets)):
        offsets[i] = np.mod(knots[i] - s + period / 2, period) - period / 2
    return offsets


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _samples_near(knots: np.ndarray, anchor: float, reach: float, count: int) -> np.ndarray:
    """Parameters within ``reach`` of ``anchor`` on a curve (by its knots): ``count`` evenly
    spaced, then the vertices' own (where a polygon, or a curve's corner, turns), unsorted
    (a vertex may repeat an even one)."""
    offsets = _offsets(knots, anchor)
    near = 0
    for offset in offsets:
        near += abs(offset) <= reach
    samples, even = np.empty(count + near), np.linspace(-reach, reach, count)
    for i in range(count):
        samples[i] = anchor + even[i]
    for offset in offsets:
        if abs(offset) <= reach:
            samples[count] = anchor + offset
            count += 1
    return samples


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _radius_estimate(knots: np.ndarray, coefficients: np.ndarray, vertices: np.ndarray,
                     s: float, polygon: bool) -> float:
    """First estimate of the radius of curvature at ``s`` of a curve (its knots, coefficients
    and vertices): the curve's own on a smooth curve, the circle through the nearest vertex
    and its neighbours on a polygon."""
    if not polygon:
        k, t = _piece(knots, s)
        _, _, dx, dy, ddx, ddy = _cubic_at(coefficients, k, t)
        curvature = (dx * ddy - dy * ddx) / np.hypot(dx, dy) ** 3.0
        return 1.0 / max(abs(curvature), 1e-12)
    offsets, nearest = _offsets(knots, s), 0
    for i in range(len(offsets)):
        if abs(offsets[i]) < abs(offsets[nearest]):
            nearest = i
    points = np.empty((3, 2))
    for j in range(3):
        points[j, 0] = vertices[(nearest - 1 + j) % len(vertices), 0]
        points[j, 1] = vertices[(nearest - 1 + j) % len(vertices), 1]
    return _taubin(points)[2]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _extreme_point(knots: np.ndarray, coefficients: np.ndarray, polygon: bool, tx: float,
                   ty: float, anchor: float, allowed: float) -> float:
    """The parameter within ``allowed`` (arc length) of ``anchor`` of the point of a curve
    (its knots and coefficients) least far along ``(tx, ty)``: a vertex of a polygon (the
    next vertex either side is always allowed: a sparse nose may place it farther), a point
    where the curve's tangent is normal to ``(tx, ty)`` on a smooth curve."""
    if polygon:
        offsets = _offsets(knots, anchor)
        after, before = np.inf, -np.inf  # the nearest vertex ahead and behind
        for offset in offsets:
            if offset > 0:
                after = min(after, offset)
            elif offset < 0:
                before = max(before, offset)
        after = allowed if after == np.inf else max(allowed, after)
        before = -allowed if before == -np.inf else min(-allowed, before)
        samples, count = np.empty(len(offsets)), 0
        for offset in offsets:
            if before <= offset <= after:
                samples[count], count = anchor + offset, count + 1
        samples = samples[:count]
    else:
        samples = _samples_near(knots, anchor, allowed, 65)
    return _extreme_newton(knots, coefficients, samples, tx, ty, anchor - allowed,
                           anchor + allowed)


# Compiled, the samples' search and Newton's method in one kernel: evaluating and comparing
# some 75 points is a handful of numpy calls, and each kernel a fifth of a second's compiling.
@numba.njit(cache=True, nogil=True, error_model="numpy")
def _extreme_newton(knots: np.ndarray, coefficients: np.ndarray, samples: np.ndarray,
                    tx: float, ty: float, lo: float, hi: float) -> float:
    """Newton's method on ``c' . t = 0``, kept within ``[lo, hi]``, while it descends to a
    minimum of ``c . t``, from the first of the parameters ``samples`` whose curve point lies
    least far along ``t = (tx, ty)`` (that sample itself on a polygon, whose pieces do not
    bend)."""
    s, least = samples[0], np.inf
    for sample in samples:
        k, t = _piece(knots, sample)
        x, y, _, _, _, _ = _cubic_at(coefficients, k, t)
        if x * tx + y * ty < least:
            s, least = sample, x * tx + y * ty
    for _ in range(6):
        k, t = _piece(knots, s)
        _, _, dx, dy, ddx, ddy = _cubic_at(coefficients, k, t)
        slope, bend = dx * tx + dy * ty, ddx * tx + ddy * ty
        if bend <= 0:
            break
        s = min(max(s - slope / bend, lo), hi)
    return s


def le_radius(curve: Curve, leading: float) -> tuple[float, int]:
    """Radius of the nose: a circle (:func:`circle_fit`) fitted to the outline within
    :data:`_RADIUS_WINDOW` nose radii (the radius of curvature there, first) of the leading
    edge, and the number of the outline's own points within one nose radius.

    On a polygon the vertices in the window are fitted (at least two either side).

    Examples
    --------
    >>> from core.outline import read_outline
    >>> from core.options import Outline
    >>> t = np.linspace(0.0, 2 * np.pi, 60, endpoint=False)
    >>> ellipse = np.column_stack([np.cos(t), 0.3 * np.sin(t)])  # nose radius b^2 / a
    >>> radius, points = le_radius(read_outline(ellipse, Outline.SMOOTH), 0.0)
    >>> round(radius, 2), points
    (0.09, 5)
    """
    first = _radius_estimate(curve.knots, curve.coefficients, curve.vertices, leading,
                             curve.reading == "polygon")
    reach = min(_RADIUS_WINDOW * first, 0.25 * curve.length)
    offset = _offsets(curve.knots, leading)
    inside = int(np.sum(np.abs(offset) <= min(first, 0.25 * curve.length)))
    if curve.reading == "polygon":
        n = len(curve.vertices)
        nearest = int(np.argmin(np.abs(offset)))
        window = np.union1d(np.flatnonzero(np.abs(offset) <= reach),
                            (nearest + np.arange(-2, 3)) % n)
        return circle_fit(curve.vertices[window])[1], inside
    return circle_fit(curve.at(leading + np.linspace(-reach, reach, 31)))[1], inside


def round_edges(ring: np.ndarray, points: np.ndarray, *, drawn_only: bool = False
                ) -> tuple[RoundEdge | None, ...]:
    """Circles fitted to a ring's round edges, one at the vertex nearest each point.

    The edge's arc is first the run of vertices around it that bend at least half as hard
    (the curvature of a periodic spline through the ring; ``drawn_only``, that of the cubics
    through each seven vertices, as the median of five), less a tenth at each end, where a
    smoothed curvature steps down to the surfaces'. A circle (:func:`circle_fit`) is fitted
    to it, the arc becomes the run of vertices within four times the outline's scatter of
    the circle (or twice the fit's residual), and the circle is fitted again until the run
    stays put: that puts the arc's ends where the surfaces leave the circle. Each surface's
    direction there is that of a cubic through four radii of outline beyond the arc, where
    it touches the circle.

    Parameters
    ----------
    ring : ndarray, shape (n, 2)
        Counter-clockwise outline.
    points : ndarray, shape (k, 2)
        Near each edge.
    drawn_only : bool
        Keep only the circles the outline is drawn on (:attr:`RoundEdge.drawn`), sparing the
        others the fits of their surfaces and every arc the smoothing spline.

    Returns
    -------
    tuple of RoundEdge or None
        None where the outline does not bend there, the arc has fewer than
        :data:`MIN_ARC_POINTS` points or no circle fits it (a residual over a tenth of the
        radius: a blunt base, or an arc under 45 degrees).

    Examples
    --------
    A stadium: two semicircular caps of radius 0.05 joined by flat sides.

    >>> t = np.linspace(-np.pi / 2, np.pi / 2, 17)[1:-1]
    >>> cap = np.column_stack([0.05 * np.cos(t), 0.05 * np.sin(t)])
    >>> x = np.linspace(0.0, 0.9, 30)
    >>> ring = np.concatenate([np.column_stack([x, np.full(30, -0.05)]), cap + [0.9, 0.0],
    ...                        np.column_stack([x[::-1], np.full(30, 0.05)]), -cap])
    >>> tail, = round_edges(ring, np.array([[1.0, 0.0]]))
    >>> tail.centre.round(9).tolist(), round(tail.radius, 9), tail.axis.round(9).tolist()
    ([0.9, 0.0], 0.05, [-1.0, 0.0])
    >>> round(float(np.degrees(tail.span)))
    180
    >>> drawn, = round_edges(ring, np.array([[1.0, 0.0]]), drawn_only=True)
    >>> drawn.arc.tolist() == tail.arc.tolist(), drawn.centre.round(9).tolist()
    (True, [0.9, 0.0])
    """
    noise, bend = _local_cubics(ring)
    # A drawn circle's arc bends evenly, so the local cubics' bends find the same arc as the
    # smoothing spline's curvature (on every UIUC and generated section tried) without its
    # smoothing iterations, half a millisecond on a UIUC file; on a nose that is no circle
    # the seed decides where the fit settles, and the spline's smoother curvature is kept.
    curvature = (_wrapped_median(bend, _CURVATURE_MEDIAN) if drawn_only
                 else _curvature(ring, noise))
    found = []
    for point in points:
        nearest = _nearest_vertex(ring, point)
        arc = _arc(curvature, nearest)
        found.append(None if arc is None else _round_edge(ring, nearest, arc, noise,
                                                          drawn_only))
    return tuple(found)


def surface_polynomial(path: np.ndarray, length: float
                       ) -> tuple[np.ndarray, np.ndarray, np.polynomial.Polynomial]:
    """``across = p(along)`` fitted to the first ``length`` of a path (at least five points),
    both measured from its first point: the axes (``along`` towards the last point fitted)
    and the cubic.

    Examples
    --------
    >>> x = np.linspace(0.0, 1.0, 11)
    >>> along, across, p = surface_polynomial(np.column_stack([x, x * (1 - x)]), 2.0)
    >>> along.tolist(), across.tolist(), round(float(p.deriv()(0.0)), 9)
    ([1.0, 0.0], [-0.0, 1.0], 1.0)
    """
    run = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(path, axis=0).T))])
    points = path[: max(int(np.searchsorted(run, length)) + 1, _FIT_POINTS)]
    chord = points[-1] - points[0]
    along = chord / np.hypot(*chord)
    across = np.array([-along[1], along[0]])
    local = points - points[0]
    coefficients = np.polynomial.polynomial.polyfit(local @ along, local @ across,
                                                    min(_SURFACE_DEGREE, len(points) - 2))
    return along, across, np.polynomial.Polynomial(coefficients)


_RIDGE = 1e-12
"""Added to the diagonal of each run's normal matrix, whose entries are of order one."""


def _local_cubics(ring: np.ndarray) -> tuple[float, np.ndarray]:
    """Cubics fitted to each run of seven vertices: a robust estimate of the outline's
    scatter, their median residual (the few runs across a corner or a step in curvature do
    not move the median), and the signed curvature of each at its run's middle vertex
    (positive where a counter-clockwise ring is convex)."""
    mean_square, bend = _run_cubics(np.ascontiguousarray(ring, dtype=float))
    # 7 points, 4 coefficients: the residual's mean square is 3/7 of the scatter's.
    return _median(np.sqrt(mean_square * 7 / 3)), bend


def _median(values: np.ndarray) -> float:
    """``np.median`` of a 1-d array without NaNs, from one partition: np.median's
    generality and NaN checks cost three times as much."""
    half = len(values) // 2
    if len(values) % 2:
        return float(np.partition(values, half)[half])
    low, high = np.partition(values, [half - 1, half])[half - 1 : half + 1]
    return float((low + high) / 2)


# Compiled: a 4 x 4 least-squares fit a vertex, which numpy's batched solve and einsums
# spend ten times as long on in per-call overhead and temporaries.
@numba.njit(cache=True, nogil=True, error_model="numpy")
def _run_cubics(ring: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For each vertex, the cubic ``v(u)`` fitted by least squares to the seven vertices
    round it, in the axes of their chord (``u`` scaled by its largest value): its mean
    square residual, and its signed curvature at the middle vertex."""
    n = len(ring)
    mean_square, bend = np.empty(n), np.empty(n)
    u, v = np.empty(7), np.empty(7)
    normal, rhs = np.empty((4, 4)), np.empty(4)
    for i in range(n):
        first, last = (i - 3) % n, (i + 3) % n
        ax, ay = ring[last, 0] - ring[first, 0], ring[last, 1] - ring[first, 1]
        norm = np.hypot(ax, ay)
        ax, ay = ax / norm, ay / norm
        scale = 0.0
        for j in range(7):
            k = (i - 3 + j) % n
            dx, dy = ring[k, 0] - ring[first, 0], ring[k, 1] - ring[first, 1]
            u[j], v[j] = dx * ax + dy * ay, dy * ax - dx * ay
            scale = max(scale, abs(u[j]))
        # A run whose seven points project onto fewer than four places (a corner folding
        # back on itself) makes its normal matrix singular: a tiny ridge keeps it solvable.
        for a in range(4):
            rhs[a] = 0.0
            for b in range(4):
                normal[a, b] = _RIDGE if a == b else 0.0
        for j in range(7):
            x = u[j] / scale
            for a in range(4):
                rhs[a] += x**a * v[j]
                for b in range(4):
                    normal[a, b] += x ** (a + b)
        c = _solve4(normal, rhs)
        total = 0.0
        for j in range(7):
            x = u[j] / scale
            total += (v[j] - (((c[3] * x + c[2]) * x + c[1]) * x + c[0])) ** 2
        mean_square[i] = total / 7
        x = u[3] / scale
        slope = (c[1] + 2 * c[2] * x + 3 * c[3] * x * x) / scale
        second = (2 * c[2] + 6 * c[3] * x) / scale**2
        bend[i] = second / (1 + slope * slope) ** 1.5
    return mean_square, bend


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _solve4(matrix: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """``matrix @ x = rhs`` for a 4 x 4 system, by Gaussian elimination with partial
    pivoting (both arguments are overwritten)."""
    for col in range(4):
        pivot = col
        for row in range(col + 1, 4):
            if abs(matrix[row, col]) > abs(matrix[pivot, col]):
                pivot = row
        if pivot != col:
            for k in range(4):
                matrix[col, k], matrix[pivot, k] = matrix[pivot, k], matrix[col, k]
            rhs[col], rhs[pivot] = rhs[pivot], rhs[col]
        for row in range(col + 1, 4):
            factor = matrix[row, col] / matrix[col, col]
            for k in range(col, 4):
                matrix[row, k] -= factor * matrix[col, k]
            rhs[row] -= factor * rhs[col]
    x = np.empty(4)
    for row in range(3, -1, -1):
        total = rhs[row]
        for k in range(row + 1, 4):
            total -= matrix[row, k] * x[k]
        x[row] = total / matrix[row, row]
    return x


def _curvature(ring: np.ndarray, noise: float) -> np.ndarray:
    """Signed curvature at each vertex of a periodic cubic spline of the ring over its chord
    length (positive where a counter-clockwise ring is convex). Curvature is a second
    derivative: an interpolating spline would hand it the scatter over the spacing squared,
    so a scattered outline is smoothed down to its scatter; below
    :data:`_INTERPOLATED_SCATTER` the spline interpolates."""
    closed = np.vstack([ring, ring[:1]])
    smoothing = len(ring) * noise * noise if noise > _INTERPOLATED_SCATTER else 0.0
    spline, u = splprep(closed.T, s=smoothing, per=1, quiet=1)
    (dx, dy), (ddx, ddy) = splev(u[:-1], spline, der=1), splev(u[:-1], spline, der=2)
    curvature = (dx * ddy - dy * ddx) / np.hypot(dx, dy) ** 3
    if not smoothing:
        return curvature
    # A smoothed spline still bends by twice or half as much from one vertex to the next
    # along a scattered arc: the median of each five takes that out, and a corner's spike
    # one or two vertices wide with it.
    return _wrapped_median(curvature, _CURVATURE_MEDIAN)


# Compiled: scipy's median_filter spends 12 us (40 among an extraction's other work) in its
# checks and set-up on a ring of 200 values.
@numba.njit(cache=True, nogil=True, error_model="numpy")
def _wrapped_median(values: np.ndarray, size: int) -> np.ndarray:
    """The median of each ``size`` (odd) consecutive values round a ring, centred on each
    (``scipy.ndimage.median_filter`` with ``mode="wrap"``)."""
    n, half = len(values), size // 2
    median, window = np.empty(n), np.empty(size)
    for i in range(n):
        for j in range(size):  # insertion sort: a handful of values
            value, k = values[(i - half + j) % n], j
            while k > 0 and window[k - 1] > value:
                window[k] = window[k - 1]
                k -= 1
            window[k] = value
        median[i] = window[half]
    return median


def _arc(curvature: np.ndarray, nearest: int) -> np.ndarray | None:
    """Ring indices of the edge's arc, walked forward: the vertices around ``nearest`` that
    bend at least half as hard as it; None when there are too few or ``nearest`` is no bend."""
    bend = curvature[nearest]
    if not bend > 0:
        return None
    return _run_around(curvature >= _ARC_CURVATURE * bend, nearest)


def _run_around(mask: np.ndarray, nearest: int) -> np.ndarray | None:
    """Ring indices, walked forward, of the run of ``mask`` holding ``nearest``; None when it
    has fewer than :data:`MIN_ARC_POINTS` or is the whole ring."""
    run = _run(mask, nearest)
    return None if len(run) < MIN_ARC_POINTS or len(run) >= len(mask) else run


def _run(mask: np.ndarray, index: int) -> np.ndarray:
    """Ring indices, walked forward, of the run of ``mask`` round ``index``: empty if the
    mask leaves it out, the ring twice over less ``index`` once if it holds the whole ring."""
    first, count = _run_bounds(mask, index)
    return (first + np.arange(count)) % len(mask)


# Compiled: two walks along the ring, a dozen numpy calls' overhead as array operations.
@numba.njit(cache=True, nogil=True, error_model="numpy")
def _run_bounds(mask: np.ndarray, index: int) -> tuple[int, int]:
    """The first ring index and the length of :func:`_run`."""
    n = len(mask)
    if not mask[index]:
        return index, 0
    ahead, behind = 1, 1
    while ahead < n and mask[(index + ahead) % n]:
        ahead += 1
    while behind < n and mask[(index - behind) % n]:
        behind += 1
    return (index - behind + 1) % n, ahead + behind - 1


def _round_edge(ring: np.ndarray, nearest: int, arc: np.ndarray, noise: float,
                drawn_only: bool) -> RoundEdge | None:
    """The circle of a round edge from the arc its curvature shows (see :func:`round_edges`);
    None when no circle fits the arc (or, ``drawn_only``, when the outline is not drawn on
    it)."""
    trim = max(1, len(arc) // 10) if len(arc) >= MIN_ARC_POINTS + 2 else 0
    arc = arc[trim : len(arc) - trim]
    for _ in range(_ARC_ITERATIONS):
        points = ring[arc]
        centre, radius = circle_fit(points)
        if not np.isfinite(radius):  # the arc is straight (a base between corners)
            return None
        residual = float(np.sqrt(np.mean((np.hypot(*(points - centre).T) - radius) ** 2)))
        if residual > _MAX_ROUND_RESIDUAL * radius:
            return None
        tolerance = max(4.0 * noise, 2.0 * residual, _INTERPOLATED_SCATTER)
        run = _run_around(np.abs(np.hypot(*(ring - centre).T) - radius) <= tolerance, nearest)
        if run is None:
            return None
        if len(run) == len(arc) and run[0] == arc[0]:  # both run forward round the ring
            break
        arc = run
    # The span, an unwrapping of the arc's angles, is measured only where it could decide.
    if drawn_only and not _drawn(np.inf, len(arc), residual, radius, noise):
        return None
    angles = np.unwrap(np.arctan2(*(ring[arc] - centre).T[::-1]))
    span = float(abs(angles[-1] - angles[0]))
    if span < _MIN_SPAN or (drawn_only and not _drawn(span, len(arc), residual, radius, noise)):
        return None
    surfaces = np.array([_leaving_direction(ring, end, step, centre, radius)
                         for end, step in ((arc[-1], 1), (arc[0], -1))])
    return RoundEdge(centre=centre, radius=radius, residual=residual, arc=arc,
                     surfaces=surfaces, span=span, scatter=noise)


def _drawn(span: float, points: int, residual: float, radius: float, scatter: float) -> bool:
    """Whether an arc is a drawn edge circle's (see :data:`DESIGNED_SPAN`)."""
    return bool(span > DESIGNED_SPAN and points >= _DESIGNED_POINTS
                and residual <= _DESIGNED_RESIDUAL * radius
                and residual <= _DESIGNED_SCATTER * max(scatter, _INTERPOLATED_SCATTER))


def _fit_length(path: np.ndarray, radius: float) -> float:
    """:data:`_SURFACE_RADII` radii of the path, or less where it bends by more than
    :data:`_SURFACE_TURN` within them: a cubic over the chord of a run that bends that much
    reads its first direction degrees off. The bend is read off chords from the path's
    first point (a chord turns half as fast as the tangent), from half a radius on, where
    the outline's scatter cannot turn them."""
    chords = path[1:] - path[0]
    reach = np.hypot(*chords.T)
    heading = np.unwrap(np.arctan2(chords[:, 1], chords[:, 0]))
    far = np.flatnonzero(reach >= 0.5 * radius)
    if len(far) == 0:
        return _SURFACE_RADII * radius
    run = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(path, axis=0).T))])[1:]
    bent = far[(np.abs(heading[far] - heading[far[0]]) > 0.5 * _SURFACE_TURN)
               & (run[far] <= _SURFACE_RADII * radius)]
    return float(run[bent[0]]) if len(bent) else _SURFACE_RADII * radius


def _leaving_direction(ring: np.ndarray, end: int, step: int, centre: np.ndarray,
                       radius: float) -> np.ndarray:
    """Direction, pointing away from the edge, of the surface that leaves the arc ending at
    ring index ``end`` (walked in ``step``): a polynomial through the outline beyond the arc,
    taken where it touches the circle (its point nearest the centre). The arc's own points
    are left out, since a direction read a little inside the arc errs by that distance over
    the radius."""
    n = len(ring)
    beyond = ring[(end + step * np.arange(1, n)) % n]
    along, across, surface = surface_polynomial(beyond, _fit_length(beyond, radius))
    xi, eta = (centre - beyond[0]) @ along, (centre - beyond[0]) @ across
    # Nearest point: d/dx of (x - xi)^2 + (surface(x) - eta)^2 vanishes.
    x = np.polynomial.Polynomial([0.0, 1.0])
    roots = ((x - xi) + (surface - eta) * surface.deriv()).roots()
    real = roots[np.abs(roots.imag) < 1e-9].real
    touch = real[np.argmin(np.abs(real))]
    tangent = along + surface.deriv()(touch) * across
    return tangent / np.hypot(*tangent)
