"""Turbomachinery section parameters read off a camber result.

Everything is measured on the result's outline (``contour``): the edge circles are fitted
to the arcs its curvature shows, each surface's direction is read where it leaves its edge
circle (or tip), and the throat is measured against the section's two neighbours in the
cascade. The metal angles follow from those directions: the camber line (the medial axis)
leaves an edge circle from its centre along the bisector of the two surfaces' directions
where they leave it, since the circle touches both there and its two contact points are
mirror images across the line. The outline gives that direction to a tenth of a degree on
an edge drawn as a circle, where :func:`camberline.extract_camber` ends the line on the same
bisector. A round edge that is no circle (a NACA nose) has no clean place where its
surfaces leave the circle fitted to it: there the camber line's own direction at the
circle's centre is read.

The work runs in the result's chord frame (leading edge at the origin, trailing edge at
(1, 0)), so it sees the same numbers however the section is placed, turned or scaled.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely

from .camber import CamberResult
from .edges import MIN_ARC_POINTS, RoundEdge, round_edges, surface_polynomial
from .errors import OptionError
from .frame import Frame, chord_frame
from .outline import turn_angles
from .polyline import cyclic_shift

__all__ = ["MIN_ARC_POINTS", "BladeParameters", "EdgeCircle", "blade_parameters"]

_SHARP_SURFACE = 0.02
"""Chords of each surface fitted from a sharp or square edge's corner."""
_LINE_RADII = 4.0
_LINE_POINTS = 4
"""The camber line's direction at a nose circle's centre is fitted over this many radii of
it, through at least this many of its points."""
_CORNER_REACH = 0.05
"""Chords from a sharp or square edge's point within which its corners are sought."""


@dataclass(frozen=True, eq=False)
class EdgeCircle:
    """Circle fitted to a rounded edge.

    Attributes
    ----------
    centre : ndarray, shape (2,)
        In the input's coordinates.
    radius : float
    residual : float
        Root-mean-square distance of the arc's outline points from the circle.
    """

    centre: np.ndarray
    radius: float
    residual: float


@dataclass(frozen=True, eq=False)
class BladeParameters:
    """What a blade designer reads off a section.

    Angles are in degrees, signed, counter-clockwise from the ``axial`` direction; lengths
    are in the input's units, areas in its units squared, second moments in its fourth power.

    Attributes
    ----------
    inlet_angle_deg, outlet_angle_deg : float
        Metal angles: the camber line's direction (leading -> trailing edge) where it leaves
        the leading-edge circle and enters the trailing-edge circle, at their centres (at
        the edge itself for a sharp or square one). A local estimate: the bisector of the
        two surfaces' directions where they leave the edge; for a round edge not drawn as a
        circle (:attr:`camberline.edges.RoundEdge.drawn`: a NACA nose), the camber line's slope
        at the circle's centre.
    camber_angle_deg : float
        ``inlet_angle_deg - outlet_angle_deg`` (within +-180).
    stagger_deg : float
        Direction of the chord line, leading -> trailing edge.
    le_circle, te_circle : EdgeCircle or None
        Least-squares (Taubin) circle over the arc of each rounded edge: the run of outline
        points around the edge that bend at least half as hard as the edge point, then
        those that stay on the circle fitted to them. None for a sharp or square edge (or a
        round one with fewer than :data:`MIN_ARC_POINTS` points on its arc).
    le_wedge_deg, te_wedge_deg : float
        Angle between the two surfaces where they leave each edge circle (where they meet
        at a sharp edge; at the corners of a square one). Each surface's direction is that
        of a cubic through four radii of outline beyond the arc, where it touches the circle.
    chord : float
        Length of the chord line. It joins the edge points: where the camber line, continued
        through an edge circle's centre along its metal angle, meets the circle, or the
        result's edge point for a sharp or square edge.
    axial_chord : float
        Extent of the outline along ``axial``.
    camber_length : float
        Arc length of the result's camber line.
    max_thickness : float
        Largest thickness (twice the largest inscribed radius), a length.
    max_thickness_at : float
        Where it occurs, as a fraction of the chord from the leading edge (as the result
        reports it).
    area : float
    centroid : ndarray, shape (2,)
        In the input's coordinates.
    ixx, iyy, ixy : float
        Second moments of area about the centroid in the axial frame (``x`` along
        ``axial``, ``y`` along ``axial`` turned 90 degrees counter-clockwise):
        ``ixx = int y^2 dA``, ``iyy = int x^2 dA``, ``ixy = int x y dA``.
    throat : float or None
        With a pitch: shortest distance from the trailing-edge circle (or the trailing edge
        of a sharp or square section) to the outlines of the two neighbours, the section
        displaced by ``+-pitch`` normal to ``axial``.
    throat_points : ndarray, shape (2, 2), or None
        The throat's ends: on the trailing edge, then on the neighbour.
    solidity : float or None
        ``chord / pitch``.
    """

    inlet_angle_deg: float
    outlet_angle_deg: float
    camber_angle_deg: float
    stagger_deg: float
    le_circle: EdgeCircle | None
    te_circle: EdgeCircle | None
    le_wedge_deg: float
    te_wedge_deg: float
    chord: float
    axial_chord: float
    camber_length: float
    max_thickness: float
    max_thickness_at: float
    area: float
    centroid: np.ndarray
    ixx: float
    iyy: float
    ixy: float
    throat: float | None
    throat_points: np.ndarray | None
    solidity: float | None


@dataclass(frozen=True, eq=False)
class _Edge:
    """One edge in the chord frame: its circle (None when sharp or square), the point the
    camber line emerges from (the circle's centre, else the edge point) and the directions
    of the two surfaces leaving it, pointing away from the edge; lengths in chords."""

    circle: EdgeCircle | None
    origin: np.ndarray
    radius: float
    surfaces: np.ndarray
    drawn: bool = False
    """The outline is drawn on the circle (:attr:`camberline.edges.RoundEdge.drawn`)."""


def blade_parameters(result: CamberResult, *, axial=(1.0, 0.0), pitch: float | None = None
                     ) -> BladeParameters:
    """Turbomachinery parameters of a section: metal angles, stagger, edge circles, wedges,
    chords, area properties and, with a pitch, the cascade's throat.

    Parameters
    ----------
    result : CamberResult
        From :func:`camberline.extract_camber`.
    axial : array_like, shape (2,)
        The axial direction (it need not be of unit length): angles are measured from it
        and the cascade is stacked normal to it.
    pitch : float, optional
        Spacing of the cascade, normal to ``axial``.

    Returns
    -------
    BladeParameters

    Raises
    ------
    OptionError
        ``axial`` is zero or not finite, ``pitch`` is not a positive finite number, or the
        section overlaps its neighbours at that pitch.

    Examples
    --------
    A NACA 4412 in a cascade of pitch 0.8 chords, the axial direction along its chord:

    >>> import camberline
    >>> result = camberline.extract_camber(camberline.naca("4412", 301))
    >>> blade = camberline.blade_parameters(result, axial=(1.0, 0.0), pitch=0.8)
    >>> round(blade.inlet_angle_deg, 1), round(blade.outlet_angle_deg, 1)
    (10.8, -7.6)
    >>> round(blade.le_circle.radius, 3), blade.te_circle is None  # a sharp trailing edge
    (0.016, True)
    >>> round(blade.te_wedge_deg, 1)  # the surfaces' angle at the tip
    16.4
    >>> round(blade.area, 4), round(blade.solidity, 2), round(blade.throat, 3)
    (0.082, 1.25, 0.777)
    """
    direction = _axial_direction(axial)
    pitch = _pitch(pitch)
    frame = chord_frame(result.leading_edge, result.trailing_edge)
    ring = frame.to_local(result.contour)
    ends = np.array([[0.0, 0.0], [1.0, 0.0]])
    circles = round_edges(ring, ends, scatter=result.noise)
    if result.noise > 0:
        # Within a fit's scatter the arc of a sharp edge's surface passes for a round edge;
        # a drawn edge circle's does not.
        circles = tuple(circle if circle is not None and circle.drawn else None
                        for circle in circles)
    leading, trailing = (_edge(ring, point, frame, circle)
                         for point, circle in zip(ends, circles, strict=True))
    camber = frame.to_local(result.camber)
    inlet = _metal_direction(leading, camber, 1.0)
    outlet = _metal_direction(trailing, camber, -1.0)
    le_point = _edge_point(leading, -inlet)
    te_point = _edge_point(trailing, outlet)

    axes = frame.axes.T  # chord-frame directions -> input directions
    inlet_deg = _angle(direction, axes @ inlet)
    outlet_deg = _angle(direction, axes @ outlet)
    chord_vector = frame.scale * (axes @ (te_point - le_point))
    along = result.contour @ direction
    area, centroid, (ixx, iyy, ixy) = _area_properties(result.contour, direction)
    throat = throat_points = solidity = None
    if pitch is not None:
        throat, throat_points = _throat(result.contour, frame, trailing, te_point, direction,
                                        pitch)
        solidity = float(np.hypot(*chord_vector) / pitch)
    return BladeParameters(
        inlet_angle_deg=inlet_deg,
        outlet_angle_deg=outlet_deg,
        camber_angle_deg=_wrapped(inlet_deg - outlet_deg),
        stagger_deg=_angle(direction, chord_vector),
        le_circle=leading.circle,
        te_circle=trailing.circle,
        le_wedge_deg=_wedge(leading.surfaces),
        te_wedge_deg=_wedge(trailing.surfaces),
        chord=float(np.hypot(*chord_vector)),
        axial_chord=float(along.max() - along.min()),
        camber_length=float(np.hypot(*np.diff(result.camber, axis=0).T).sum()),
        max_thickness=result.max_thickness * result.chord,
        max_thickness_at=result.max_thickness_at,
        area=area,
        centroid=_frozen(centroid),
        ixx=ixx,
        iyy=iyy,
        ixy=ixy,
        throat=throat,
        throat_points=None if throat_points is None else _frozen(throat_points),
        solidity=solidity,
    )


def _axial_direction(axial) -> np.ndarray:
    raw = np.asarray(axial)
    if raw.shape != (2,) or raw.dtype == bool:
        raise OptionError("axial must be two numbers")
    try:
        vector = raw.astype(float)
    except (TypeError, ValueError):
        raise OptionError("axial must be two numbers") from None
    length = float(np.hypot(*vector))
    if not (np.isfinite(length) and length > 0):
        raise OptionError("axial must be a finite, non-zero direction")
    return vector / length


def _pitch(pitch) -> float | None:
    if pitch is None:
        return None
    if isinstance(pitch, bool):
        raise OptionError("pitch must be a number")
    try:
        value = float(pitch)
    except (TypeError, ValueError):
        raise OptionError("pitch must be a number") from None
    if not (np.isfinite(value) and value > 0):
        raise OptionError("pitch must be a positive, finite number")
    return value


def _wrapped(degrees: float) -> float:
    """An angle in (-180, 180]."""
    return float(180.0 - (180.0 - degrees) % 360.0)


def _angle(reference: np.ndarray, vector: np.ndarray) -> float:
    """Direction of ``vector`` counter-clockwise from ``reference`` (a unit vector), degrees."""
    cross = reference[0] * vector[1] - reference[1] * vector[0]
    return float(np.degrees(np.arctan2(cross, reference @ vector)))


def _wedge(surfaces: np.ndarray) -> float:
    return float(np.degrees(np.arccos(np.clip(surfaces[0] @ surfaces[1], -1.0, 1.0))))


def _frozen(array: np.ndarray) -> np.ndarray:
    array = np.array(array, dtype=float)
    array.flags.writeable = False
    return array


def _edge(ring: np.ndarray, point: np.ndarray, frame: Frame, circle: RoundEdge | None
          ) -> _Edge:
    """The edge of a chord-frame ring at ``point``: round when the outline's curvature shows
    an arc there that a circle fits (``circle``, from :func:`camberline.edges.round_edges`), else
    sharp or square."""
    if circle is None:
        return _pointed_edge(ring, int(np.argmin(np.hypot(*(ring - point).T))), point)
    fitted = EdgeCircle(centre=_frozen(frame.to_input(circle.centre)),
                        radius=circle.radius * frame.scale, residual=circle.residual * frame.scale)
    return _Edge(circle=fitted, origin=circle.centre, radius=circle.radius,
                 surfaces=circle.surfaces, drawn=circle.drawn)


def _pointed_edge(ring: np.ndarray, nearest: int, point: np.ndarray) -> _Edge:
    """A sharp or square edge at ``point`` (``nearest`` is its nearest vertex): each surface
    leaves from the vertex that turns the outline most on its side of the edge point,
    within :data:`_CORNER_REACH` of it (the tip itself for a sharp edge, a corner of the
    base for a square one)."""
    n = len(ring)
    offsets = np.arange(n)
    near = np.hypot(*(ring - point).T) <= _CORNER_REACH
    turning = np.abs(turn_angles(ring))
    surfaces = []
    for step in (1, -1):
        walk = (nearest + step * offsets) % n
        reach = walk[: int(np.argmin(near[walk])) or 1]
        corner = int(reach[np.argmax(turning[reach])])
        surfaces.append(_surface_direction(ring, corner, step))
    return _Edge(circle=None, origin=point, radius=0.0, surfaces=np.array(surfaces))


def _surface_direction(ring: np.ndarray, corner: int, step: int) -> np.ndarray:
    """Direction, pointing away from ring index ``corner`` (walked in ``step``), of a
    polynomial through :data:`_SHARP_SURFACE` of outline from there, at the corner."""
    n = len(ring)
    path = ring[(corner + step * np.arange(n)) % n]
    along, across, surface = surface_polynomial(path, _SHARP_SURFACE)
    tangent = along + surface.deriv()(0.0) * across
    return tangent / np.hypot(*tangent)


def _bisector(surfaces: np.ndarray) -> np.ndarray:
    """Unit bisector of two unit directions."""
    middle = surfaces[0] + surfaces[1]
    return middle / np.hypot(*middle)


def _metal_direction(edge: _Edge, camber: np.ndarray, aft: float) -> np.ndarray:
    """Direction (leading -> trailing edge, chord frame) of the camber line where it leaves
    an edge (``aft`` +1 at the leading edge, -1 at the trailing edge).

    A sharp or square edge, or a circle the outline is drawn on: the bisector of the two
    surfaces leaving it. Any other round edge (a NACA nose, whose surfaces leave their best
    circle no cleaner than the nose's shape allows: up to 2 degrees off): the slope, at the
    circle's centre, of a quadratic fitted to the camber line over :data:`_LINE_RADII` radii
    from there, fewer than :data:`_LINE_POINTS` points there falling back to the bisector.
    """
    bisector = aft * _bisector(edge.surfaces)  # the surfaces point away from their edge
    if edge.circle is None or edge.drawn:
        return bisector
    x, y = camber[:, 0] - edge.origin[0], camber[:, 1]
    near = (aft * x >= 0) & (aft * x <= _LINE_RADII * edge.radius)
    if near.sum() < _LINE_POINTS:
        return bisector
    slope = np.polyval(np.polyder(np.polyfit(x[near], y[near], 2)), 0.0)
    return np.array([1.0, slope]) / np.hypot(1.0, slope)


def _edge_point(edge: _Edge, outward: np.ndarray) -> np.ndarray:
    """Where the camber line, continued from a round edge's centre along ``outward``, meets
    the circle (in the chord frame); a sharp or square edge's own point."""
    return edge.origin + edge.radius * outward


def _area_properties(ring: np.ndarray, axial: np.ndarray
                     ) -> tuple[float, np.ndarray, tuple[float, float, float]]:
    """Area, centroid and second moments about the centroid (axial frame) of a
    counter-clockwise polygon, by the exact polygon formulas."""
    origin = ring.mean(axis=0)  # near the centroid: keeps the sums well conditioned
    tangential = np.array([-axial[1], axial[0]])
    x, y = (ring - origin) @ axial, (ring - origin) @ tangential
    xn, yn = cyclic_shift(x, -1), cyclic_shift(y, -1)
    cross = x * yn - xn * y
    area = cross.sum() / 2
    cx = ((x + xn) * cross).sum() / (6 * area)
    cy = ((y + yn) * cross).sum() / (6 * area)
    ixx = ((y * y + y * yn + yn * yn) * cross).sum() / 12 - area * cy * cy
    iyy = ((x * x + x * xn + xn * xn) * cross).sum() / 12 - area * cx * cx
    ixy = ((x * yn + 2 * x * y + 2 * xn * yn + xn * y) * cross).sum() / 24 - area * cx * cy
    centroid = origin + cx * axial + cy * tangential
    return float(area), centroid, (float(ixx), float(iyy), float(ixy))


def _throat(contour: np.ndarray, frame: Frame, trailing: _Edge, te_point: np.ndarray,
            axial: np.ndarray, pitch: float) -> tuple[float, np.ndarray]:
    """Shortest distance from the trailing-edge circle (or edge point) to the outlines of
    the section displaced by +-pitch normal to ``axial``, and its two ends."""
    shift = pitch * np.array([-axial[1], axial[0]])
    section = shapely.Polygon(contour)
    if trailing.circle is None:
        centre, radius = frame.to_input(te_point), 0.0
    else:
        centre, radius = trailing.circle.centre, trailing.circle.radius
    best = None
    for sign in (1.0, -1.0):
        neighbour = shapely.Polygon(contour + sign * shift)
        if section.intersects(neighbour):
            raise OptionError("pitch is too small: the section overlaps its neighbours")
        line = shapely.shortest_line(shapely.Point(centre), neighbour.exterior)
        far = np.asarray(line.coords)[1]
        if best is None or line.length < best[0]:
            best = (line.length, far)
    length, far = best
    near = centre + radius * (far - centre) / length
    return float(length - radius), np.array([near, far])
