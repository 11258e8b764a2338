"""Analytic blade sections whose turbomachinery parameters are known exactly.

Four families, all in a frame whose +x is the axial direction and +y the tangential one;
angles are in degrees, counter-clockwise from +x:

- :func:`round_edged_blade`: a circular-arc or parabolic-arc camber line (:func:`circular_arc`,
  :func:`parabolic_arc`) carrying a radius function. The outline is the envelope of the circles
  centred on the camber line, so that line *is* the medial axis: it ends at the centres of the
  edge circles, its direction there is the metal angle, the edge circles are the radius
  function's end values and the wedge angles follow from its end slopes
  (``sin(wedge / 2) = |d radius / d arc length|``).
- :func:`double_circular_arc`: the sharp-edged compressor section (two circular arcs).
- :func:`round_nosed_wedge`: a round nose, straight converging sides and a square base.
- :func:`pritchard_blade`: L. J. Pritchard's eleven-parameter axial-turbine section
  (ASME 85-GT-219, 1985) with its cascade pitch and throat.

A metal angle is the direction of the medial axis where it leaves the edge: at the centre of a
round edge's circle, at the tip of a sharp one. Both equal the bisector of the two surfaces'
directions where they leave the edge, which is how Pritchard's model defines its blade angles.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely
from numpy.polynomial import Polynomial
from scipy.optimize import brentq
from scipy.spatial import cKDTree

import camberline

__all__ = [
    "Blade",
    "ConicArc",
    "PritchardParameters",
    "angle_error",
    "centre_figures",
    "circular_arc",
    "double_circular_arc",
    "parabolic_arc",
    "pritchard_blade",
    "round_edged_blade",
    "round_nosed_wedge",
    "scattered",
]

_FINE = 8193
"""Samples of a curve's parameter from which its arc length is summed (relative error below
1e-9 for the curves here)."""
_MIN_ARC_POINTS = 16
"""Fewest points placed on a round edge's arc, however coarse the rest of the outline."""


@dataclass(frozen=True, eq=False)
class Blade:
    """An analytic blade section and what it was built with.

    Attributes
    ----------
    outline : ndarray, shape (n, 2)
        Counter-clockwise (trailing edge -> suction side -> leading edge -> pressure side),
        closed: the last point repeats the first (an ordered outline that does not close is
        read as one with an open trailing edge).
    leading_edge, trailing_edge : ndarray, shape (2,)
        Where the camber line meets the outline: the tip of a sharp edge, or the point of a
        round edge's circle straight ahead of (behind) its centre along the metal angle.
    inlet_angle_deg, outlet_angle_deg : float
        Metal angles: the camber line's direction (leading -> trailing edge) at each edge.
    stagger_deg : float
        Direction of the chord, ``leading_edge -> trailing_edge``.
    le_centre, te_centre : ndarray, shape (2,), or None
        Edge circle centres (None for a sharp edge).
    le_radius, te_radius : float or None
    le_wedge_deg, te_wedge_deg : float
        Angle between the two surfaces where they leave each edge (its circle or its tip).
    max_thickness : float
        Largest thickness as twice the largest inscribed radius (NaN where not known).
    camber : ndarray, shape (m, 2), or None
        The exact medial axis, leading edge -> trailing edge (round-edged blades only).
    pitch, throat : float or None
        Cascade pitch along +y and the throat it gives (Pritchard's blades only).
    """

    outline: np.ndarray
    leading_edge: np.ndarray
    trailing_edge: np.ndarray
    inlet_angle_deg: float
    outlet_angle_deg: float
    stagger_deg: float
    le_centre: np.ndarray | None
    te_centre: np.ndarray | None
    le_radius: float | None
    te_radius: float | None
    le_wedge_deg: float
    te_wedge_deg: float
    max_thickness: float = float("nan")
    camber: np.ndarray | None = None
    pitch: float | None = None
    throat: float | None = None


@dataclass(frozen=True, eq=False)
class ConicArc:
    """A rational quadratic Bezier arc: a circular arc when ``weight`` is the cosine of half
    its turning, a parabolic arc when ``weight`` is 1. Its end directions are those of the
    control polygon's legs.

    Attributes
    ----------
    start, control, end : ndarray, shape (2,)
    weight : float
    """

    start: np.ndarray
    control: np.ndarray
    end: np.ndarray
    weight: float

    def points(self, t: np.ndarray) -> np.ndarray:
        """Points at parameters ``t`` in [0, 1], shape (len(t), 2)."""
        numerator, denominator, _, _ = self._terms(np.asarray(t, dtype=float))
        return numerator / denominator[:, None]

    def tangents(self, t: np.ndarray) -> np.ndarray:
        """Unit tangents (start -> end) at parameters ``t``, shape (len(t), 2)."""
        numerator, denominator, d_numerator, d_denominator = self._terms(
            np.asarray(t, dtype=float))
        slope = d_numerator * denominator[:, None] - numerator * d_denominator[:, None]
        return slope / np.hypot(*slope.T)[:, None]

    def _terms(self, t: np.ndarray) -> tuple[np.ndarray, ...]:
        s, w = 1.0 - t, self.weight
        basis = np.column_stack([s * s, 2 * w * s * t, t * t])
        d_basis = np.column_stack([-2 * s, 2 * w * (s - t), 2 * t])
        control = np.array([self.start, self.control, self.end], dtype=float)
        weights = np.array([1.0, 1.0, 1.0])
        return basis @ control, basis @ weights, d_basis @ control, d_basis @ weights


def circular_arc(inlet_deg: float, outlet_deg: float, length: float = 1.0) -> ConicArc:
    """Circular arc from the origin with end directions ``inlet_deg`` and ``outlet_deg`` and a
    chord of ``length``; its chord points along their mean."""
    half_turning = np.radians(inlet_deg - outlet_deg) / 2
    chord_angle = np.radians(inlet_deg + outlet_deg) / 2
    leg = length / 2 / np.cos(half_turning)
    return ConicArc(start=np.zeros(2), control=leg * _unit(np.radians(inlet_deg)),
                    end=length * _unit(chord_angle), weight=float(np.cos(half_turning)))


def parabolic_arc(inlet_deg: float, outlet_deg: float, chord_angle_deg: float,
                  length: float = 1.0) -> ConicArc:
    """Parabolic arc from the origin with end directions ``inlet_deg`` and ``outlet_deg``
    and a chord of ``length`` pointing along ``chord_angle_deg`` (strictly between the two
    end directions; off their mean, the arc's crest moves fore or aft)."""
    front, back = np.radians(inlet_deg - chord_angle_deg), np.radians(chord_angle_deg - outlet_deg)
    if front * back <= 0 or abs(front + back) >= np.pi:
        raise ValueError("the chord must point strictly between the end directions")
    leg = length * np.sin(back) / np.sin(front + back)  # law of sines in the control triangle
    return ConicArc(start=np.zeros(2), control=leg * _unit(np.radians(inlet_deg)),
                    end=length * _unit(np.radians(chord_angle_deg)), weight=1.0)


def round_edged_blade(camber: ConicArc, *, le_radius: float, te_radius: float,
                      le_wedge_deg: float, te_wedge_deg: float, max_thickness: float,
                      n: int = 600) -> Blade:
    """Blade whose medial axis is ``camber`` extended straight to the edges.

    The radius ``r(u)`` over the camber arc's normalised length ``u`` is a quartic: the cubic
    Hermite polynomial meeting the edge radii with end slopes ``+-L sin(wedge / 2)``, plus
    ``k u^2 (1 - u)^2`` with ``k`` set so that the largest thickness ``2 max r`` is
    ``max_thickness``. Each surface point is where the circle about a camber point touches the
    envelope; each edge is the arc of its end circle between the two surfaces.

    Parameters
    ----------
    camber : ConicArc
        From the leading-edge circle's centre to the trailing-edge circle's centre.
    le_radius, te_radius : float
    le_wedge_deg, te_wedge_deg : float
    max_thickness : float
    n : int
        About this many outline points, evenly spaced, and at least 16 on each edge arc.

    Raises
    ------
    ValueError
        No radius function fits (the thickness cannot be reached, or it would grow faster
        than 1 along the arc), or its envelope is not a simple outline.
    """
    t_fine = np.linspace(0.0, 1.0, _FINE)
    s_fine = _cumulative_length(camber.points(t_fine))
    length = s_fine[-1]
    radius = _radius_function(length, le_radius, te_radius, np.radians(le_wedge_deg) / 2,
                              np.radians(te_wedge_deg) / 2, max_thickness / 2)
    growth = radius.deriv()

    spacing = (2 * length + np.pi * (le_radius + te_radius)) / n
    u = np.linspace(0.0, 1.0, max(int(np.ceil(length / spacing)), 8) + 1)
    t = np.interp(u * length, s_fine, t_fine)
    centres, tangents = camber.points(t), camber.tangents(t)
    normals = tangents @ np.array([[0.0, 1.0], [-1.0, 0.0]])  # tangents turned +90 degrees
    rho, slope = radius(u), growth(u) / length
    back = -(rho * slope)[:, None] * tangents
    across = (rho * np.sqrt(1.0 - slope * slope))[:, None] * normals
    suction, pressure = centres + back + across, centres + back - across

    first, last = tangents[0], tangents[-1]
    nose = _arc(centres[0], le_radius, suction[0], pressure[0], spacing)
    tail = _arc(centres[-1], te_radius, pressure[-1], suction[-1], spacing)
    outline = np.concatenate([suction[::-1], nose, pressure, tail, suction[-1:]])
    medial = np.concatenate([[centres[0] - le_radius * first], centres,
                             [centres[-1] + te_radius * last]])
    _check_envelope(outline, centres, rho)
    return Blade(
        outline=outline, leading_edge=medial[0], trailing_edge=medial[-1],
        inlet_angle_deg=_degrees(first), outlet_angle_deg=_degrees(last),
        stagger_deg=_degrees(medial[-1] - medial[0]),
        le_centre=centres[0], te_centre=centres[-1],
        le_radius=float(le_radius), te_radius=float(te_radius),
        le_wedge_deg=float(le_wedge_deg), te_wedge_deg=float(te_wedge_deg),
        max_thickness=float(max_thickness), camber=medial,
    )


def double_circular_arc(camber_deg: float, thickness: float, *, stagger_deg: float = 0.0,
                        chord: float = 1.0, n: int = 400) -> Blade:
    """Sharp-edged double-circular-arc (DCA) compressor section.

    Both surfaces are circular arcs through the two edges; at mid-chord they lie
    ``thickness / 2`` (a fraction of the chord) either side of the circular-arc camber line of
    ``camber_deg`` turning. The metal angles are the bisectors of the surfaces at the tips:
    ``stagger +- (phi_s + phi_p) / 2``, within a fraction of a degree of the camber line's
    ``stagger +- camber / 2``; each wedge is ``phi_s - phi_p``, with ``phi = 2 atan(2 h)`` the
    end angle of an arc of sagitta ``h`` chords.
    """
    mid_height = np.tan(np.radians(camber_deg) / 4) / 2
    sagittas = mid_height + thickness / 2, mid_height - thickness / 2
    suction_end, pressure_end = (2 * np.arctan(2 * h) for h in sagittas)
    if pressure_end <= -np.pi / 2 or suction_end >= np.pi / 2 or suction_end <= pressure_end:
        raise ValueError("the surfaces must be arcs of less than 180 degrees, apart")
    rotation = _rotation(np.radians(stagger_deg)) * chord
    sides = []
    for end_angle in (suction_end, pressure_end):
        arc = ConicArc(start=np.zeros(2), control=np.array([0.5, 0.5 * np.tan(end_angle)]),
                       end=np.array([1.0, 0.0]), weight=float(np.cos(end_angle)))
        sides.append(arc.points(_even_parameters(arc, n // 2)) @ rotation)
    suction, pressure = sides
    outline = np.concatenate([suction[::-1], pressure[1:]])
    half_angle = np.degrees(suction_end + pressure_end) / 2
    wedge = float(np.degrees(suction_end - pressure_end))
    return Blade(
        outline=outline, leading_edge=suction[0], trailing_edge=suction[-1],
        inlet_angle_deg=float(stagger_deg + half_angle),
        outlet_angle_deg=float(stagger_deg - half_angle), stagger_deg=float(stagger_deg),
        le_centre=None, te_centre=None, le_radius=None, te_radius=None,
        le_wedge_deg=wedge, te_wedge_deg=wedge,
    )


def round_nosed_wedge(half_angle_deg: float, nose_radius: float, length: float, *,
                      stagger_deg: float = 0.0, n: int = 400) -> Blade:
    """A round nose, two straight sides converging at ``half_angle_deg`` and a square base.

    The nose circle (centre at the origin before turning by ``stagger_deg``) touches both
    sides; the base is cut normal to the axis ``length`` behind the centre. Both wedge angles
    are ``2 half_angle_deg``: where the sides leave the nose circle and at the base's
    corners, where they end.
    """
    alpha = np.radians(half_angle_deg)
    half_base = nose_radius / np.cos(alpha) - length * np.tan(alpha)
    if half_base <= 0:
        raise ValueError("the sides meet before the base")
    spacing = 2 * (length + nose_radius) / n
    upper_end = np.array([length, half_base])
    upper_touch = nose_radius * np.array([np.sin(alpha), np.cos(alpha)])
    lower_touch, lower_end = upper_touch * [1, -1], upper_end * [1, -1]

    def straight(start: np.ndarray, end: np.ndarray) -> np.ndarray:
        count = max(int(np.ceil(np.hypot(*(end - start)) / spacing)), 2) + 1
        return start + np.linspace(0.0, 1.0, count)[:, None] * (end - start)

    outline = np.concatenate([
        straight(upper_end, upper_touch)[:-1],
        _arc(np.zeros(2), nose_radius, upper_touch, lower_touch, spacing, ends=True)[:-1],
        straight(lower_touch, lower_end)[:-1],
        straight(lower_end, upper_end),
    ]) @ _rotation(np.radians(stagger_deg))
    wedge = float(2 * half_angle_deg)
    return Blade(
        outline=outline,
        leading_edge=np.array([-nose_radius, 0.0]) @ _rotation(np.radians(stagger_deg)),
        trailing_edge=np.array([length, 0.0]) @ _rotation(np.radians(stagger_deg)),
        inlet_angle_deg=float(stagger_deg), outlet_angle_deg=float(stagger_deg),
        stagger_deg=float(stagger_deg),
        le_centre=np.zeros(2), te_centre=None, le_radius=float(nose_radius), te_radius=None,
        le_wedge_deg=wedge, te_wedge_deg=wedge, max_thickness=2 * float(nose_radius),
    )


@dataclass(frozen=True)
class PritchardParameters:
    """The eleven parameters of Pritchard's axial-turbine section (ASME 85-GT-219).

    Lengths in any one unit; angles in degrees against the axial direction, the tangential
    coordinate falling from the leading edge (at ``y = tangential_chord``) to the trailing
    edge (at ``y = 0``), so a turbine's outlet angle is negative. The outlet wedge angle is
    not a parameter: it is solved for so that the suction surface's uncovered-turning arc
    joins the throat point smoothly.

    Attributes
    ----------
    radius : float
        Radius of the cylinder the section lies on; with ``blades`` it sets the pitch.
    axial_chord, tangential_chord : float
    unguided_turning_deg : float
        Turning of the suction surface between the throat and the trailing-edge circle.
    inlet_angle_deg, inlet_half_wedge_deg : float
    le_radius : float
    outlet_angle_deg : float
    te_radius : float
    blades : int
    throat : float
    """

    radius: float
    axial_chord: float
    tangential_chord: float
    unguided_turning_deg: float
    inlet_angle_deg: float
    inlet_half_wedge_deg: float
    le_radius: float
    outlet_angle_deg: float
    te_radius: float
    blades: int
    throat: float

    @property
    def pitch(self) -> float:
        """Blade spacing on the cylinder, ``2 pi R / N``."""
        return 2 * np.pi * self.radius / self.blades


def pritchard_blade(parameters: PritchardParameters, n: int = 800) -> Blade:
    """Pritchard's section: two edge circles, a cubic pressure surface, and a suction surface
    made of a cubic from the leading-edge circle to the throat point and a circular arc (the
    uncovered turning) from there to the trailing-edge circle.

    The throat point lies ``throat + te_radius`` from the centre of the next blade's
    trailing-edge circle (one pitch along +y), where the suction surface is normal to that
    line, so the throat is the given one.

    Parameters
    ----------
    parameters : PritchardParameters
    n : int
        About this many outline points, evenly spaced, and at least 16 on each edge arc.

    Raises
    ------
    ValueError
        No outlet wedge angle joins the uncovered-turning arc to the throat point, or the
        outline is not simple.
    """
    p = parameters
    inlet, outlet = np.radians(p.inlet_angle_deg), np.radians(p.outlet_angle_deg)
    half_wedge_in, unguided = np.radians(p.inlet_half_wedge_deg), np.radians(p.unguided_turning_deg)
    le_centre = np.array([p.le_radius, p.tangential_chord])
    te_centre = np.array([p.axial_chord - p.te_radius, 0.0])
    next_te = te_centre + np.array([0.0, p.pitch])

    def uncovered_ends(half_wedge_out: float) -> tuple[np.ndarray, np.ndarray, float, float]:
        trailing = outlet - half_wedge_out  # suction surface direction at the TE circle
        throat_angle = trailing + unguided
        at_te = te_centre + p.te_radius * _unit(trailing + np.pi / 2)
        at_throat = next_te + (p.throat + p.te_radius) * _unit(throat_angle - np.pi / 2)
        return at_te, at_throat, trailing, throat_angle

    def mismatch(half_wedge_out: float) -> float:
        # A circular arc's chord bisects its end directions.
        at_te, at_throat, trailing, throat_angle = uncovered_ends(half_wedge_out)
        (cx, cy), (dx, dy) = at_te - at_throat, _unit((trailing + throat_angle) / 2)
        return float(cx * dy - cy * dx)

    trial = np.radians(np.linspace(0.01, 60.0, 600))
    sign = np.sign([mismatch(w) for w in trial])
    flips = np.flatnonzero(sign[:-1] * sign[1:] < 0)
    if not len(flips):
        raise ValueError("no outlet wedge angle joins the uncovered turning to the throat")
    half_wedge_out = brentq(mismatch, trial[flips[0]], trial[flips[0] + 1], xtol=1e-14)
    at_te, at_throat, trailing, throat_angle = uncovered_ends(half_wedge_out)
    arc_radius = np.hypot(*(at_te - at_throat)) / (2 * np.sin(unguided / 2))
    arc_centre = at_te + arc_radius * _unit(trailing - np.pi / 2)

    suction_le = le_centre + p.le_radius * _unit(inlet + half_wedge_in + np.pi / 2)
    pressure_le = le_centre + p.le_radius * _unit(inlet - half_wedge_in - np.pi / 2)
    pressure_te = te_centre + p.te_radius * _unit(outlet + half_wedge_out - np.pi / 2)
    suction_cubic = _cubic(at_throat, throat_angle, suction_le, inlet + half_wedge_in)
    pressure_cubic = _cubic(pressure_le, inlet - half_wedge_in, pressure_te,
                            outlet + half_wedge_out)

    perimeter = _cumulative_length(np.concatenate([
        _cubic_points(suction_cubic, np.linspace(at_throat[0], suction_le[0], 256)),
        _cubic_points(pressure_cubic, np.linspace(pressure_le[0], pressure_te[0], 256))]))[-1]
    spacing = perimeter / n
    outline = np.concatenate([
        _arc(te_centre, p.te_radius, pressure_te, at_te, spacing, ends=True)[:-1],
        _arc(arc_centre, arc_radius, at_te, at_throat, spacing, min_points=2, ends=True)[:-1],
        _even_curve(lambda x: _cubic_points(suction_cubic, x), at_throat[0], suction_le[0],
                    spacing),
        _arc(le_centre, p.le_radius, suction_le, pressure_le, spacing),
        _even_curve(lambda x: _cubic_points(pressure_cubic, x), pressure_le[0],
                    pressure_te[0], spacing),
    ])
    outline[-1] = outline[0]  # both are the pressure side's trailing-edge tangent point
    if not shapely.Polygon(outline).is_valid:
        raise ValueError("the parameters give a self-intersecting outline")
    leading = le_centre - p.le_radius * _unit(inlet)
    trailing_point = te_centre + p.te_radius * _unit(outlet)
    return Blade(
        outline=outline, leading_edge=leading, trailing_edge=trailing_point,
        inlet_angle_deg=p.inlet_angle_deg, outlet_angle_deg=p.outlet_angle_deg,
        stagger_deg=_degrees(trailing_point - leading),
        le_centre=le_centre, te_centre=te_centre,
        le_radius=p.le_radius, te_radius=p.te_radius,
        le_wedge_deg=2 * p.inlet_half_wedge_deg,
        te_wedge_deg=float(2 * np.degrees(half_wedge_out)),
        pitch=p.pitch, throat=p.throat,
    )


def _unit(angle: float) -> np.ndarray:
    return np.array([np.cos(angle), np.sin(angle)])


def _degrees(vector: np.ndarray) -> float:
    return float(np.degrees(np.arctan2(vector[1], vector[0])))


def _rotation(angle: float) -> np.ndarray:
    """Right-multiplying matrix that turns row vectors by ``angle`` counter-clockwise."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, s], [-s, c]])


def _cumulative_length(points: np.ndarray) -> np.ndarray:
    return np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(points, axis=0).T))])


def _even_parameters(arc: ConicArc, count: int) -> np.ndarray:
    """``count`` parameters of ``arc`` evenly spaced in arc length, both ends included."""
    t_fine = np.linspace(0.0, 1.0, _FINE)
    s_fine = _cumulative_length(arc.points(t_fine))
    return np.interp(np.linspace(0.0, s_fine[-1], count), s_fine, t_fine)


def _even_curve(curve, lo: float, hi: float, spacing: float) -> np.ndarray:
    """Points of ``curve(parameters)`` from ``lo`` to ``hi`` about ``spacing`` apart, evenly
    in arc length, both ends included."""
    fine = np.linspace(lo, hi, _FINE)
    s_fine = _cumulative_length(curve(fine))
    count = max(int(np.ceil(s_fine[-1] / spacing)), 2) + 1
    return curve(np.interp(np.linspace(0.0, s_fine[-1], count), s_fine, fine))


def _arc(centre: np.ndarray, radius: float, start: np.ndarray, end: np.ndarray,
         spacing: float, *, min_points: int = _MIN_ARC_POINTS, ends: bool = False
         ) -> np.ndarray:
    """Counter-clockwise arc of a circle from ``start`` to ``end``; the end points are left
    out (they belong to the neighbouring pieces) unless ``ends``."""
    begin = np.arctan2(*(start - centre)[::-1])
    sweep = (np.arctan2(*(end - centre)[::-1]) - begin) % (2 * np.pi)
    count = max(int(np.ceil(radius * sweep / spacing)), min_points) + 1
    angles = begin + sweep * np.linspace(0.0, 1.0, count)
    if not ends:
        angles = angles[1:-1]
    return centre + radius * np.column_stack([np.cos(angles), np.sin(angles)])


def _radius_function(length: float, le_radius: float, te_radius: float, le_half_wedge: float,
                     te_half_wedge: float, max_radius: float) -> Polynomial:
    u = Polynomial([0.0, 1.0])
    hermite = (le_radius * (2 * u**3 - 3 * u**2 + 1)
               + length * np.sin(le_half_wedge) * (u**3 - 2 * u**2 + u)
               + te_radius * (-2 * u**3 + 3 * u**2)
               - length * np.sin(te_half_wedge) * (u**3 - u**2))
    bump = u**2 * (1 - u) ** 2
    grid = np.linspace(0.0, 1.0, 2001)

    def excess(k: float) -> float:
        return float((hermite + k * bump)(grid).max() - max_radius)

    limit = 1e3 * max(max_radius, le_radius, te_radius)
    if excess(-limit) * excess(limit) > 0:
        raise ValueError("no radius function reaches this thickness")
    radius = hermite + brentq(excess, -limit, limit, xtol=1e-15) * bump
    if radius(grid).min() <= 0 or np.abs(radius.deriv()(grid)).max() >= length:
        raise ValueError("the radius must stay positive and grow slower than the arc length")
    return radius


def _check_envelope(outline: np.ndarray, centres: np.ndarray, rho: np.ndarray) -> None:
    """The envelope is the outline of the circles only if it is simple and no outline point
    lies inside a circle (by more than the sagitta of the edge arcs' sampling, 0.5 %)."""
    reach, _ = cKDTree(outline).query(centres)
    if not shapely.Polygon(outline).is_valid or np.any(reach < rho * (1 - 1e-2)):
        raise ValueError("the radius function's envelope is not a simple outline")


def _cubic(start: np.ndarray, start_angle: float, end: np.ndarray, end_angle: float
           ) -> np.ndarray:
    """Coefficients (constant first) of the cubic ``y(x)`` through two points with the
    slopes of two directions."""
    (x0, y0), (x1, y1) = start, end
    rows = [[1, x0, x0**2, x0**3], [0, 1, 2 * x0, 3 * x0**2],
            [1, x1, x1**2, x1**3], [0, 1, 2 * x1, 3 * x1**2]]
    return np.linalg.solve(np.array(rows), [y0, np.tan(start_angle), y1, np.tan(end_angle)])


def _cubic_points(coefficients: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Points ``(x, y(x))`` of a cubic."""
    return np.column_stack([x, Polynomial(coefficients)(x)])


def angle_error(measured: float, true: float) -> float:
    """How far apart two directions are, in degrees (at most 180)."""
    return abs((measured - true + 180.0) % 360.0 - 180.0)


def scattered(outline: np.ndarray, sigma: float, rng: np.random.Generator) -> np.ndarray:
    """A closed outline (last point repeating the first) with Gaussian scatter ``sigma`` on
    each of its points, closed again."""
    ring = outline[:-1] + sigma * rng.standard_normal(outline[:-1].shape)
    return np.vstack([ring, ring[:1]])


def centre_figures(parameters: camberline.BladeParameters, result: camberline.CamberResult
                   ) -> tuple[float, float]:
    """How far the camber line misses each edge circle's centre (radii), and how sharply it
    turns there (degrees): between its straight run from the edge point to the centre and
    the metal angle it leaves the centre with. The larger over the edges that have a circle."""
    line = shapely.LineString(result.camber)
    miss = turn = 0.0
    for circle, edge, metal, sign in (
            (parameters.le_circle, result.leading_edge, parameters.inlet_angle_deg, 1.0),
            (parameters.te_circle, result.trailing_edge, parameters.outlet_angle_deg, -1.0)):
        if circle is None:
            continue
        miss = max(miss, shapely.distance(line, shapely.Point(circle.centre)) / circle.radius)
        run = sign * (circle.centre - edge)
        turn = max(turn, angle_error(np.degrees(np.arctan2(run[1], run[0])), metal))
    return miss, turn
