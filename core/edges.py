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

import itertools
from dataclasses import dataclass
from enum import StrEnum

import numpy as np
import shapely
from scipy.interpolate import splev, splprep
from scipy.optimize import brentq

from . import _kernels
from .outline import SHARP_TURN, Curve, Side, turn_angles
from .polyline import cyclic_shift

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
_BASE_PATH = 1.6
"""A base's outline is at most this many times as long as the line between its corners (a
semicircle's is 1.57 times)."""
_SHARPER = np.radians(10.0)
"""Two sharp ends whose included angles differ by less than this are alike."""
_ALIKE = 1.25
"""Two round caps (or bases) whose radii (widths) differ by less than this factor are alike."""
_NOSE_FIT = 0.15
"""The camber line's forward tangent is fitted over this much chord behind the nose."""
_LEADING_REACH = 0.04
"""A round nose's leading edge is sought within this share of the chord, along the outline, of
the point farthest from the trailing edge (the UIUC sample's lie within 0.018 of it in a
straight line, where Goettingen sections' camber lines meet their noses, and NACA 7218's
within 0.03 along its outline): the tangent of a thick root's camber line, fitted two nose
radii back (40 % of its chord) where its aft camber bends it, put its leading edge up to 16 %
of the chord down the lower surface."""
_CUBIC_NOSE_SCATTER = 1e-4
"""The camber line's forward tangent comes from a cubic through the medial points behind the
nose, as a smooth reading's, in a fit through points scattered by this much or less (a
quadratic cannot follow a camber line that bends hard near its nose: NACA 23015's leading
edge 2.4e-3 chord along the nose from a file printed to 5 decimals)..."""
_CUBIC_SIGNIFICANCE = 16.0
"""...and in a fit through points scattered more, where the cubic term stands out of the
medial points' residual about the cubic by this many standard errors, else from a quadratic:
where nothing bends, the cubic's extrapolation to the nose hands it their scatter (the
tangent of a 24 % thick section 3 degrees off, its leading edge 3.5e-3 chord, from 2,000
points at 5e-4). A fit's medial points lie on a smooth curve, whose residual understates the
term's uncertainty many times: from 2,000 points at 5e-4, NACA 4424 passed 4 (its leading
edge then 1.5 of the ends' bound off) and NACA 0024 passed 8, and NACA 23015 failed 32."""
_SCATTERED_CIRCLE_TURN = np.radians(30.0)
"""A nose circle drawn only within a fit's scatter puts the leading edge where its axis
crosses it only where the camber line leaves the nose turned this far off the chord or more
(a blade's inlet; a 24 % NACA section's nose passes for a circle within 5e-4 chord, its
camber line 11 degrees off the chord, and the circle's axis put its leading edge 2e-3 off)."""
_RADIUS_WINDOW = 0.5
"""The leading-edge circle is fitted to the outline within this many nose radii (arc
length) of the leading edge: a NACA nose's radius to 4 %."""
_NOSE_PINNED = 0.005
"""The nose series' radius is taken where its fit pins it down to this share (its standard
error, from the residual): exact points do over a few points each side, points printed to
five decimals over more of them, scattered ones over none (seven coefficients fitted to a
dozen scattered points hand the radius their scatter over the radius many times over, where
the circle averages it out)..."""
_NOSE_WINDOWS = (4, 5, 6, 8, 11, 16, 23, 32)
"""...fitted to this many of the outline's points nearest the leading edge on either side
(or those within :data:`_RADIUS_WINDOW` of the circle's radius of arc, if more), the
narrowest window that pins it (with three, a sparse thin nose is fitted by curves of every
radius)..."""
_NOSE_STABLE = 0.01
"""...if it keeps its radius to this share over the next wider window and with the frame
moved :data:`_NOSE_SHIFT` of a radius along the outline either way: a nose the series does
not follow over its points, or a frame its sparse points leave uncertain (a thick nose's
leading edge read off its vertex), moves it more..."""
_NOSE_SHIFT = 0.02
_NOSE_SPARE = 2
"""...fitted with this many points more than its seven coefficients at least (with one, the
residual tells nothing of the radius' error)."""
_NOSE_AGREES = 0.5
"""...and within this factor of the circle's radius (a guard)."""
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
    if len(found) == 1:
        # The cap's band, a few radii of the chain's end wide, may hold one corner of a base
        # only: the heat equation's chain runs on into the base, where its radius is nil.
        found = _with_base_partner(ring, corners, turn, int(found[0]), direction, offset)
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


def _with_base_partner(ring: np.ndarray, corners: np.ndarray, turn: np.ndarray, corner: int,
                       direction: np.ndarray, offset: np.ndarray) -> np.ndarray:
    """``corner`` and the neighbouring corner it makes a base with, walked forward: the next
    convex corner either way along the ring, not behind the chain's end, both sharp, the line
    between them across the camber direction and the outline between them about as long as
    that line (flat, or rounded no more than a semicircle); ``corner`` alone if neither is.
    """
    n = len(ring)
    convex = np.flatnonzero(corners & (turn > 0))
    if len(convex) < 2 or turn[corner] < SHARP_TURN:
        return np.array([corner])
    at = int(np.searchsorted(convex, corner))
    best, pair = np.inf, np.array([corner])
    for first, last in ((corner, int(convex[(at + 1) % len(convex)])),
                        (int(convex[at - 1]), corner)):
        other = last if first == corner else first
        chord = ring[last] - ring[first]
        width = float(np.hypot(*chord))
        # (The chain may end closer to the base than its slant puts the far corner ahead.)
        if other == corner or turn[other] < SHARP_TURN or offset[other] @ direction < -width:
            continue
        steps = (first + np.arange((last - first) % n + 1)) % n
        path = float(np.hypot(*np.diff(ring[steps], axis=0).T).sum())
        slant = abs(chord @ direction) / width
        if slant < _BASE_ACROSS and path <= _BASE_PATH * width and slant < best:
            best, pair = slant, np.array([first, last])
    return pair


def section_ends(ring: np.ndarray, corners: np.ndarray, chain: np.ndarray,
                 chain_radius: np.ndarray, margin: float) -> tuple[SectionEnd, SectionEnd]:
    """The section's nose and tail, read at the ridge chain's two ends.

    Parameters
    ----------
    ring : ndarray, shape (n, 2)
        Counter-clockwise outline, normalised frame (the input's axes, shifted and scaled).
    corners : ndarray of bool, shape (n,)
        The ring's corners (:func:`camberline.outline.find_corners`).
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
    >>> from camberline.outline import find_corners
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
    first, last = (_widened(ring, corners, turn, end) for end in (first, last))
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


def _widened(ring: np.ndarray, corners: np.ndarray, turn: np.ndarray, end: SectionEnd
             ) -> SectionEnd:
    """A sharp end read at one corner of a base as the base: where the next convex corner
    either way round the ring (which may turn less sharply: a cambered root's upper surface
    meets its base at 120 degrees) and this one lie across the chain's direction
    (:data:`_BASE_ACROSS`) and the outline between them is about as long as the line
    between them (a flat or gently rounded base; :data:`_BASE_PATH`). A thick root's medial
    axis forks towards a wide base's two corners, and its chain ends at one of them, whose
    cap holds no other corner; any other end is returned as it is."""
    if end.kind is not EndKind.SHARP or turn[end.corners[0]] < SHARP_TURN:
        return end
    n, corner = len(ring), end.corners[0]
    convex = np.flatnonzero(corners & (turn > 0))
    if len(convex) < 2:
        return end
    at = int(np.searchsorted(convex, corner))
    best = None
    for first, last in ((corner, int(convex[(at + 1) % len(convex)])),
                        (int(convex[at - 1]), corner)):
        if first == last:
            continue
        chord = ring[last] - ring[first]
        width = float(np.hypot(*chord))
        steps = (first + np.arange((last - first) % n + 1)) % n
        path = float(np.hypot(*np.diff(ring[steps], axis=0).T).sum())
        slant = abs(chord @ end.direction) / width
        if slant < _BASE_ACROSS and path <= _BASE_PATH * width and (
                best is None or slant < best[0]):
            best = slant, first, last, width
    if best is None:
        return end
    _, first, last, width = best
    return SectionEnd(EndKind.BASE, (first, last), end.point, end.direction, end.radius, 0.0,
                      width)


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
    centre_x, centre_y, radius = _kernels.taubin(np.ascontiguousarray(points, dtype=float))
    return np.array([centre_x, centre_y]), radius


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

    >>> from camberline.options import Outline
    >>> from camberline.outline import nearest_points, read_outline
    >>> t = np.linspace(0.0, 2 * np.pi, 64, endpoint=False)
    >>> curve = read_outline(np.column_stack([0.5 + 0.5 * np.cos(t), 0.1 * np.sin(t)]),
    ...                      Outline.SMOOTH)
    >>> nose = (curve.knots[32], curve.knots[32])  # vertex 32 is (0, 0), vertex 0 is (1, 0)
    >>> sides = split_sides(curve, nose, TrailingEdge(curve.vertices[0], (0, 0)))
    >>> lower, upper = nearest_points(sides, np.array([[0.5, -0.05]]))
    >>> round(float(lower.distance[0]), 9), round(float(upper.distance[0]), 9)
    (0.05, 0.15)
    """
    forward_lo, forward_hi, backward_lo, backward_hi = _kernels.stretches(
        *nose, *_side_ends(curve, trailing), curve.length)
    return Side(curve, forward_lo, forward_hi), Side(curve, backward_lo, backward_hi)


def _side_ends(curve: Curve, trailing: TrailingEdge) -> tuple[float, float]:
    """Parameters where the sides end at the trailing edge (see :func:`split_sides`): the
    side walked forward, the one walked backward."""
    if trailing.split is None:
        return float(curve.knots[trailing.corners[0]]), float(curve.knots[trailing.corners[1]])
    return trailing.split, trailing.split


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
    least half a radius), and no farther than :data:`_LEADING_REACH` of the chord: beyond,
    the nose is flat or drooped, not a circle on the camber line. On a polygon the point is
    a vertex, but on an edge circle, where the polygon crosses the bisector.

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

    >>> from camberline.options import Outline
    >>> from camberline.outline import read_outline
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
    s, tangent_x, tangent_y = _kernels.round_nose(
        curve.knots, curve.coefficients, ring, curve.reading == "polygon", anchor,
        float(trailing.point[0]), float(trailing.point[1]), *_side_ends(curve, trailing),
        np.ascontiguousarray(ridge, dtype=float), _NOSE_FIT,
        _CUBIC_SIGNIFICANCE if curve.scatter > _CUBIC_NOSE_SCATTER else 0.0, _LEADING_REACH)
    point = curve.at(np.array(s))
    # An edge circle is sought where that puts the leading edge: the point farthest from the
    # trailing edge leaves the circle for a surface when the inlet turns far off the chord.
    circle = _designed_circle(ring, _nearest_vertex(ring, point), curve.scatter)
    if circle is None:
        return (s, s), np.array([tangent_x, tangent_y]), point
    tangent = np.array([tangent_x, tangent_y])
    # Within a fit's scatter a nose that is no circle (a thick NACA section's) passes for
    # one: such a circle decides only where the camber line leaves the nose far off the
    # chord, where the point whose normal is its direction is sought too near the point
    # farthest from the trailing edge.
    if (curve.scatter > 0
            and float(_unit(trailing.point - point) @ tangent) > np.cos(_SCATTERED_CIRCLE_TURN)
            and _designed_circle(ring, _nearest_vertex(ring, point)) is None):
        return (s, s), tangent, point
    s = _axis_crossing(curve, circle, s)
    return (s, s), circle.axis, curve.at(np.array(s))


def round_trailing_edge(curve: Curve, tail: SectionEnd, trailing: TrailingEdge
                        ) -> TrailingEdge:
    """The trailing edge moved onto its edge circle, for a round tail drawn as one (see
    :data:`DESIGNED_SPAN`): where the bisector of the surfaces leaving the circle meets it
    behind the centre, the sides split there. Any other trailing edge is returned as it is.

    Examples
    --------
    A stadium whose trailing edge, found at a slant, moves to its cap's tip:

    >>> from camberline.options import Outline
    >>> from camberline.outline import read_outline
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
    circle = _designed_circle(ring, vertex, curve.scatter)
    if circle is None:
        return trailing
    s = _axis_crossing(curve, circle, float(curve.knots[vertex]))
    return TrailingEdge(point=curve.at(np.array(s)), corners=trailing.corners, split=s)


def _nearest_vertex(ring: np.ndarray, point: np.ndarray) -> int:
    return int(np.argmin(np.hypot(*(ring - point).T)))


def _designed_circle(ring: np.ndarray, vertex: int, scatter: float = 0.0) -> RoundEdge | None:
    """The edge circle at a ring vertex if the outline is drawn on one there (see
    :data:`DESIGNED_SPAN`), else None; ``scatter``: the points' scatter a fit's ring stands
    for (see :func:`round_edges`)."""
    return round_edges(ring, ring[[vertex]], drawn_only=True, scatter=scatter)[0]


def _axis_crossing(curve: Curve, circle: RoundEdge, anchor: float) -> float:
    """The parameter, within the circle's arc length of ``anchor``, where the curve crosses
    the circle's axis ahead of its centre: on a scattered outline, the point of the edge
    that is farthest along the axis sits off it by the scatter's wiggle, a degree or two."""
    axis, centre, reach = circle.axis, circle.centre, circle.span * circle.radius

    def across(t: np.ndarray) -> np.ndarray:
        away = curve.at(t) - centre
        return away[..., 0] * axis[1] - away[..., 1] * axis[0]

    s = np.sort(_kernels.samples_near(curve.knots, anchor, reach, 129))
    side, ahead = np.sign(across(s)), (curve.at(s) - centre) @ axis < 0
    flips = np.flatnonzero((side[:-1] != side[1:]) & ahead[:-1] & ahead[1:])
    if not len(flips):  # a guard: the arc the circle was fitted to holds the crossing
        return _kernels.extreme_point(curve.knots, curve.coefficients,
                                      curve.reading == "polygon", float(axis[0]),
                                      float(axis[1]), anchor, reach)
    k = flips[0]  # the samples bracket a sign change
    return float(brentq(lambda t: float(across(np.array(t))), s[k], s[k + 1], xtol=1e-15))


def _unit(vector: np.ndarray) -> np.ndarray:
    return vector / np.hypot(*vector)


def _farthest_point(curve: Curve, point: np.ndarray, vertex: int) -> float:
    """The parameter, near a vertex, of the curve point farthest from ``point``."""
    s = float(curve.knots[vertex])
    if curve.reading == "polygon":
        return s
    return _kernels.farthest_newton(curve.knots, curve.coefficients, s, float(point[0]),
                                    float(point[1]))


def le_radius(curve: Curve, leading: float, scatter: float = 0.0) -> tuple[float, int, bool]:
    """Radius of the nose, the osculating circle's at the leading edge; the number of the
    outline's own points within one nose radius; whether the points pinned the radius down.

    A round nose is, on each side, a series in the square root of the depth into the
    section along the nose's normal, ``y = +-a sqrt(x) + b x + c x^1.5 + d x^2 + ...``, whose
    radius is ``a^2 / 2`` (NACA's thickness is such a series, a circle's and an ellipse's
    too). Where the outline's points pin it down (:func:`_nose_series`), that is the
    radius. Else it is the radius of a circle (:func:`circle_fit`) fitted to the outline
    within :data:`_RADIUS_WINDOW` nose radii (arc length) of the leading edge, which reads
    the osculating circle to a few per cent where the nose is nearly a circle over that arc:
    a thin NACA nose is, a thick one is not (its curvature falls off on the chord's scale,
    which a large radius spans). On a polygon the vertices in the window are fitted with a
    circle (at least two either side), never pinned. ``scatter``: the points' about the
    curve (normalised frame), a fit's or their printed digits' (the radius is pinned down
    against it).

    Examples
    --------
    >>> from camberline.outline import read_outline
    >>> from camberline.options import Outline
    >>> t = np.linspace(0.0, 2 * np.pi, 60, endpoint=False)
    >>> ellipse = np.column_stack([np.cos(t), 0.3 * np.sin(t)])  # nose radius b^2 / a
    >>> radius, points, pinned = le_radius(read_outline(ellipse, Outline.SMOOTH), 0.0)
    >>> round(radius, 4), points, pinned
    (0.09, 5, True)
    """
    first = _kernels.radius_estimate(curve.knots, curve.coefficients, curve.vertices, leading,
                             curve.reading == "polygon")
    reach = min(_RADIUS_WINDOW * first, 0.25 * curve.length)
    offset = _kernels.offsets(curve.knots, leading)
    inside = int(np.sum(np.abs(offset) <= min(first, 0.25 * curve.length)))
    if curve.reading == "polygon":
        n = len(curve.vertices)
        nearest = int(np.argmin(np.abs(offset)))
        window = np.union1d(np.flatnonzero(np.abs(offset) <= reach),
                            (nearest + np.arange(-2, 3)) % n)
        return circle_fit(curve.vertices[window])[1], inside, False
    radius = circle_fit(curve.at(leading + np.linspace(-reach, reach, 31)))[1]
    series = _nose_series(curve, leading, radius, scatter, offset)
    return (radius, inside, False) if series is None else (series, inside, True)


def _nose_series(curve: Curve, leading: float, radius: float, scatter: float,
                 offset: np.ndarray) -> float | None:
    """The radius of the nose series (:func:`le_radius`) least-squares fitted to the
    outline's points round the leading edge, in the frame of the curve's tangent there:
    over the narrowest of :data:`_NOSE_WINDOWS` that pins it down (its standard error within
    :data:`_NOSE_PINNED`, the points scattered by ``scatter`` at least) and keeps it, within
    :data:`_NOSE_STABLE`, over the next wider window and in the frames :data:`_NOSE_SHIFT`
    of ``radius`` (the circle's) along the outline either way; None where none does.
    ``offset``: the vertices' parameters' offsets from ``leading``."""
    frame = _NoseFrame.at(curve, leading, offset)
    ahead = frame.ahead.astype(bool)
    before, after = frame.reach[~ahead & (frame.reach > 0)], frame.reach[ahead]
    windows = np.array([k for k in _NOSE_WINDOWS if k <= min(len(before), len(after))])
    if len(windows) < 2:
        return None
    reaches = np.maximum(_RADIUS_WINDOW * radius,
                         np.maximum(before[windows - 1], after[windows - 1]))
    moved: list[_NoseFrame] = []  # made once, when needed
    for reach, wider in itertools.pairwise(reaches):
        first, error = frame.radius(reach, radius, scatter)
        if not (error <= _NOSE_PINNED and _NOSE_AGREES <= first / radius <= 1.0 / _NOSE_AGREES):
            continue
        moved = moved or [_NoseFrame.at(curve, leading + shift * radius)
                          for shift in (-_NOSE_SHIFT, _NOSE_SHIFT)]
        checks = np.array([frame.radius(wider, radius, scatter)[0]]
                          + [other.radius(reach, radius, scatter)[0] for other in moved])
        if np.all(np.abs(checks / first - 1.0) <= _NOSE_STABLE):
            return first
    return None


@dataclass(frozen=True, eq=False)
class _NoseFrame:
    """The outline's points in the frame of the curve's tangent at a parameter, nearest
    first along the curve: their parameters' distance from it, their depth along its inward
    normal, their distance along the tangent, whether they lie ahead of it, and over each
    first so many of them the largest distance along the tangent and the count of points
    deeper than the tangent."""

    reach: np.ndarray
    depth: np.ndarray
    along: np.ndarray
    ahead: np.ndarray
    size: np.ndarray
    inside: np.ndarray

    @classmethod
    def at(cls, curve: Curve, anchor: float, offset: np.ndarray | None = None) -> _NoseFrame:
        """The frame at ``anchor``; ``offset``: the vertices' parameters' offsets from it,
        if known."""
        point, tangent, _ = curve.jet(np.array(anchor))
        tangent = tangent / np.hypot(*tangent)
        if offset is None:
            offset = _kernels.offsets(curve.knots, anchor)
        order = np.argsort(np.abs(offset), kind="stable")
        local = curve.vertices[order] - point
        along = local @ tangent
        depth = local @ np.array([-tangent[1], tangent[0]])
        return cls(np.abs(offset[order]), depth, along,
                   (offset[order] > 0).astype(np.uint8), np.maximum.accumulate(np.abs(along)),
                   np.cumsum(depth > 0))

    def radius(self, reach: float, radius: float, scatter: float) -> tuple[float, float]:
        """:func:`_nose_series`'s radius from the points within ``reach`` of the anchor, and
        its relative standard error: from the fit's residual or the points' ``scatter``,
        whichever is larger (rounding to a few printed digits moves a sparse nose's points
        together, and the fit follows them); NaN and infinity where no such fit holds (too
        few points, columns dependent).

        A point's distance to the series is its offset along the tangent over ``sqrt(1 +
        y'^2)``, ``y' ~ a / (2 sqrt(x))``: weighted so (``a^2 = 2 radius``), the points round
        the tip, whose depth their scatter moves most against its size, count as much as
        their distance from the curve."""
        count = int(np.searchsorted(self.reach, reach * (1.0 + 1e-9), side="right"))
        if count == 0:
            return np.nan, np.inf
        size, spare = float(self.size[count - 1]), int(self.inside[count - 1]) - 7
        if not size > 0 or spare < _NOSE_SPARE:
            return np.nan, np.inf
        fit = _kernels.nose_fit(self.depth[:count], self.along[:count], self.ahead[:count],
                                radius, size)
        if fit is None or not abs(fit[0]) > 0:
            return np.nan, np.inf
        slope, residual, entry = fit
        variance = max(residual / spare, (scatter / size) ** 2)
        return float(size * slope**2 / 2.0), float(2.0 * np.sqrt(variance * entry) / abs(slope))


def round_edges(ring: np.ndarray, points: np.ndarray, *, drawn_only: bool = False,
                scatter: float = 0.0) -> tuple[RoundEdge | None, ...]:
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
    scatter : float
        The scatter of the points the ring stands for, when it is a fit's (smooth itself):
        the outline's scatter is taken as at least this.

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
    # A fit's ring is smooth, but stands for points that scattered: circles drawn through
    # them are drawn within that scatter.
    noise = max(noise, scatter)
    # A drawn circle's arc bends evenly, so the local cubics' bends find the same arc as the
    # smoothing spline's curvature (on every UIUC and generated section tried) without its
    # smoothing iterations, half a millisecond on a UIUC file; on a nose that is no circle
    # the seed decides where the fit settles, and the spline's smoother curvature is kept.
    curvature = (_kernels.wrapped_median(bend, _CURVATURE_MEDIAN) if drawn_only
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


def _local_cubics(ring: np.ndarray) -> tuple[float, np.ndarray]:
    """Cubics fitted to each run of seven vertices: a robust estimate of the outline's
    scatter, their median residual (the few runs across a corner or a step in curvature do
    not move the median), and the signed curvature of each at its run's middle vertex
    (positive where a counter-clockwise ring is convex)."""
    mean_square, bend = _kernels.run_cubics(np.ascontiguousarray(ring, dtype=float))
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
    return _kernels.wrapped_median(curvature, _CURVATURE_MEDIAN)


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
    first, count = _kernels.run_bounds(mask, index)
    return (first + np.arange(count)) % len(mask)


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
