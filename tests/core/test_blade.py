"""Blade parameters against analytic blades whose parameters are known by construction.

Round-edged blades are envelopes of circles on circular- and parabolic-arc camber lines
(20-130 degrees of turning, stagger 0-60 degrees), so the camber line, the edge circles, the
metal and the wedge angles are exact; Pritchard's eleven-parameter turbine sections add the
throat at their pitch; double circular arcs have sharp edges and a round-nosed wedge a
square base. Tolerances are the issue's.
"""

from __future__ import annotations

import dataclasses
from types import SimpleNamespace

import numpy as np
import pytest
import shapely

import camberline
from support.blades import (
    PritchardParameters,
    angle_error,
    centre_figures,
    circular_arc,
    double_circular_arc,
    parabolic_arc,
    pritchard_blade,
    round_edged_blade,
    round_nosed_wedge,
    scattered,
)

METAL_DEG = 0.5
STAGGER_DEG = 0.1
RADIUS = 0.03
WEDGE_DEG = 1.0
AREA = 1e-3
"""Area, and centroid as a fraction of the chord, against the exact polygon values."""
THROAT = 5e-3
INVARIANCE_DEG = 0.01
THROUGH_CENTRE = 0.1
"""Radii: how near the camber line must pass to each edge circle's centre (measured at most
0.056 over these blades)."""
SMOOTH_DEG = 1.0
SCATTER = 1e-4
"""Chords of Gaussian scatter on a scattered blade's outline."""
DENSE = 20000
"""Outline points of the brute-force throat's sections (spacing 1e-4 to 2e-4 chord)."""

EDGES = {  # le_radius, te_radius, le_wedge_deg, te_wedge_deg, max_thickness
    "turbine": (0.02, 0.01, 20.0, 8.0, 0.12),
    "blunt nose": (0.03, 0.005, 24.0, 4.0, 0.12),
}
CIRCULAR = [(turning, stagger, edges) for turning in (20, 60, 100, 130)
            for stagger in (0, 30, 60) for edges in EDGES]
PARABOLIC = [  # inlet, outlet, chord angle, le wedge, thickness
    (50, -30, 20, 30, 0.10), (10, -80, -20, 30, 0.10), (60, -60, 20, 30, 0.10),
    (70, 0, 30, 30, 0.10), (35, -95, -25, 16, 0.12),
    # Its inlet 80 degrees off the chord: the point farthest from the trailing edge lies on
    # the suction surface, past the circle's arc, and that surface bends fast beyond it.
    (80, -10, 0, 30, 0.10),
]
PRITCHARD = {  # 11 parameters; throat None: Pritchard's default, pitch cos(outlet) - 2 R_TE
    "paper sample, 92 deg": dict(radius=5.5, axial_chord=1.102, tangential_chord=0.591,
                                 unguided_turning_deg=6.5, inlet_angle_deg=35.0,
                                 inlet_half_wedge_deg=9.0, le_radius=0.031,
                                 outlet_angle_deg=-57.0, te_radius=0.016, blades=51),
    "nozzle, 70 deg": dict(radius=5.5, axial_chord=1.102, tangential_chord=0.9,
                           unguided_turning_deg=10.0, inlet_angle_deg=0.0,
                           inlet_half_wedge_deg=9.0, le_radius=0.031, outlet_angle_deg=-70.0,
                           te_radius=0.016, blades=51),
    "rotor, 110 deg": dict(radius=5.5, axial_chord=1.102, tangential_chord=0.3,
                           unguided_turning_deg=6.5, inlet_angle_deg=45.0,
                           inlet_half_wedge_deg=12.0, le_radius=0.031, outlet_angle_deg=-65.0,
                           te_radius=0.016, blades=51),
}
DCA = [(10, 0.05, 0), (20, 0.06, 10), (40, 0.08, 30), (60, 0.10, 45)]
WEDGES = [(2.0, 0.05, 1.0, 0.0), (3.0, 0.06, 0.9, 30.0), (1.5, 0.04, 1.0, -45.0)]


def circular(turning: float, stagger: float, edges: str, n: int = 600):
    le_radius, te_radius, le_wedge, te_wedge, thickness = EDGES[edges]
    return round_edged_blade(circular_arc(stagger + turning / 2, stagger - turning / 2),
                             le_radius=le_radius, te_radius=te_radius, le_wedge_deg=le_wedge,
                             te_wedge_deg=te_wedge, max_thickness=thickness, n=n)


def parabolic(inlet, outlet, chord_angle, le_wedge, thickness, n: int = 600):
    return round_edged_blade(parabolic_arc(inlet, outlet, chord_angle), le_radius=0.025,
                             te_radius=0.008, le_wedge_deg=le_wedge, te_wedge_deg=6.0,
                             max_thickness=thickness, n=n)


def pritchard_parameters(name: str) -> PritchardParameters:
    values = PRITCHARD[name]
    pitch = 2 * np.pi * values["radius"] / values["blades"]
    throat = pitch * np.cos(np.radians(values["outlet_angle_deg"])) - 2 * values["te_radius"]
    return PritchardParameters(**values, throat=throat)


def check_blade(blade, parameters: camberline.BladeParameters) -> None:
    """Metal angles, stagger, edge circles and wedges against the blade's own."""
    assert angle_error(parameters.inlet_angle_deg, blade.inlet_angle_deg) <= METAL_DEG
    assert angle_error(parameters.outlet_angle_deg, blade.outlet_angle_deg) <= METAL_DEG
    assert angle_error(parameters.stagger_deg, blade.stagger_deg) <= STAGGER_DEG
    for circle, radius in ((parameters.le_circle, blade.le_radius),
                           (parameters.te_circle, blade.te_radius)):
        if radius is None:
            assert circle is None
        else:
            assert circle is not None and abs(circle.radius / radius - 1) <= RADIUS
    assert abs(parameters.le_wedge_deg - blade.le_wedge_deg) <= WEDGE_DEG
    assert abs(parameters.te_wedge_deg - blade.te_wedge_deg) <= WEDGE_DEG


def throat_brute_force(dense_outline: np.ndarray, te_centre: np.ndarray, te_radius: float,
                       pitch: float) -> float:
    """Smallest distance from the trailing-edge circle to every point of the densely sampled
    outlines of the section moved by +-pitch along y."""
    shift = np.array([0.0, pitch])
    neighbours = np.concatenate([dense_outline + shift, dense_outline - shift])
    return float(np.hypot(*(neighbours - te_centre).T).min() - te_radius)


@pytest.mark.parametrize(("turning", "stagger", "edges"), CIRCULAR)
def test_circular_arc_blades(turning, stagger, edges):
    blade = circular(turning, stagger, edges)
    parameters = camberline.blade_parameters(camberline.extract_camber(blade.outline))
    check_blade(blade, parameters)
    medial_length = np.hypot(*np.diff(blade.camber, axis=0).T).sum()
    assert abs(parameters.camber_length / medial_length - 1) <= 1e-3
    assert abs(parameters.max_thickness / blade.max_thickness - 1) <= 1e-3


@pytest.mark.parametrize("case", PARABOLIC)
def test_parabolic_arc_blades(case):
    blade = parabolic(*case)
    check_blade(blade, camberline.blade_parameters(camberline.extract_camber(blade.outline)))


@pytest.mark.parametrize("name", PRITCHARD)
def test_pritchard_sections_give_back_their_parameters(name):
    model = pritchard_parameters(name)
    blade = pritchard_blade(model)
    parameters = camberline.blade_parameters(camberline.extract_camber(blade.outline),
                                             pitch=model.pitch)
    check_blade(blade, parameters)
    assert abs(parameters.throat / model.throat - 1) <= THROAT
    brute = throat_brute_force(pritchard_blade(model, n=DENSE).outline, blade.te_centre,
                               model.te_radius, model.pitch)
    assert abs(parameters.throat / brute - 1) <= THROAT
    assert parameters.solidity == pytest.approx(parameters.chord / model.pitch)


@pytest.mark.parametrize("turning", [60, 100, 130])
def test_throat_matches_brute_force(turning):
    blade = circular(turning, 30, "turbine")
    pitch = 0.9
    parameters = camberline.blade_parameters(camberline.extract_camber(blade.outline), pitch=pitch)
    brute = throat_brute_force(circular(turning, 30, "turbine", n=DENSE).outline,
                               blade.te_centre, blade.te_radius, pitch)
    assert abs(parameters.throat / brute - 1) <= THROAT
    near, far = parameters.throat_points
    assert np.hypot(*(far - near)) == pytest.approx(parameters.throat)
    assert np.hypot(*(near - parameters.te_circle.centre)) == pytest.approx(
        parameters.te_circle.radius)


@pytest.mark.parametrize(("camber", "thickness", "stagger"), DCA)
def test_double_circular_arcs_have_sharp_edges(camber, thickness, stagger):
    blade = double_circular_arc(camber, thickness, stagger_deg=stagger)
    result = camberline.extract_camber(blade.outline)
    if np.hypot(*(result.leading_edge - blade.leading_edge)) > 0.5:
        # Fore-aft symmetric: nothing tells the leading edge from the trailing edge.
        blade = dataclasses.replace(
            blade, leading_edge=blade.trailing_edge, trailing_edge=blade.leading_edge,
            inlet_angle_deg=blade.outlet_angle_deg + 180.0,
            outlet_angle_deg=blade.inlet_angle_deg + 180.0, stagger_deg=stagger + 180.0)
    check_blade(blade, camberline.blade_parameters(result))


@pytest.mark.parametrize(("half_angle", "nose", "length", "stagger"), WEDGES)
def test_square_trailing_edge(half_angle, nose, length, stagger):
    blade = round_nosed_wedge(half_angle, nose, length, stagger_deg=stagger)
    check_blade(blade, camberline.blade_parameters(camberline.extract_camber(blade.outline)))


def test_square_base_given_by_its_corners_only():
    blade = round_nosed_wedge(*WEDGES[0][:3])
    base = blade.outline[:, 0] == WEDGES[0][2]
    corners = base & (np.abs(blade.outline[:, 1]) == np.abs(blade.outline[base, 1]).max())
    result = camberline.extract_camber(blade.outline[~base | corners])
    parameters = camberline.blade_parameters(result)
    check_blade(blade, parameters)


@pytest.mark.parametrize("blade", [circular(100, 30, "turbine"), parabolic(*PARABOLIC[0]),
                                   pritchard_blade(pritchard_parameters("rotor, 110 deg"))],
                         ids=["circular", "parabolic", "pritchard"])
def test_area_centroid_and_second_moments_are_the_polygons(blade):
    parameters = camberline.blade_parameters(camberline.extract_camber(blade.outline))
    polygon = shapely.Polygon(blade.outline)
    chord = np.hypot(*(blade.trailing_edge - blade.leading_edge))
    assert abs(parameters.area / polygon.area - 1) <= AREA
    assert np.hypot(*(parameters.centroid - polygon.centroid.coords[0])) <= AREA * chord
    # Independently: sum the exact moments of a constrained Delaunay triangulation.
    corners = np.array([np.asarray(t.exterior.coords)[:3] for t in
                        shapely.get_parts(shapely.constrained_delaunay_triangles(polygon))])
    corners = corners - parameters.centroid
    a, b, c = corners[:, 0], corners[:, 1], corners[:, 2]
    areas = 0.5 * np.abs((b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0])

    def moment(i: int, j: int) -> float:  # int x_i x_j dA over a triangle, exactly
        pairs = sum(p[:, i] * q[:, j] + p[:, j] * q[:, i] for p, q in ((a, b), (b, c), (c, a)))
        squares = sum(2 * p[:, i] * p[:, j] for p in (a, b, c))
        return float((areas * (squares + pairs)).sum() / 12)

    scale = parameters.area * chord**2
    assert abs(parameters.ixx - moment(1, 1)) <= 1e-9 * scale
    assert abs(parameters.iyy - moment(0, 0)) <= 1e-9 * scale
    assert abs(parameters.ixy - moment(0, 1)) <= 1e-9 * scale


def _turned(points: np.ndarray, degrees: float, mirrored: bool) -> np.ndarray:
    c, s = np.cos(np.radians(degrees)), np.sin(np.radians(degrees))
    matrix = np.array([[c, -s], [s, c]]) @ np.diag([1.0, -1.0 if mirrored else 1.0])
    return np.asarray(points) @ matrix.T


@pytest.mark.parametrize(("degrees", "mirrored"), [(37.0, False), (-123.0, False),
                                                   (0.0, True), (71.0, True)])
@pytest.mark.parametrize("name", ["circular", "pritchard", "naca", "wedge"])
def test_rotating_and_mirroring_change_no_angle(name, degrees, mirrored):
    blade = {"circular": circular(130, 45, "turbine"),
             "pritchard": pritchard_blade(pritchard_parameters("paper sample, 92 deg")),
             "naca": SimpleNamespace(outline=camberline.naca("4412", 301)),
             "wedge": round_nosed_wedge(*WEDGES[1][:3], stagger_deg=WEDGES[1][3])}[name]
    pitch = 1.2
    base = camberline.blade_parameters(camberline.extract_camber(blade.outline), pitch=pitch)
    scale, shift = 2.5, np.array([3.0, -7.0])
    moved = camberline.blade_parameters(
        camberline.extract_camber(scale * _turned(blade.outline, degrees, mirrored) + shift),
        axial=_turned([1.0, 0.0], degrees, mirrored), pitch=scale * pitch)
    sign = -1.0 if mirrored else 1.0  # a mirror turns counter-clockwise angles clockwise
    for field in ("inlet_angle_deg", "outlet_angle_deg", "camber_angle_deg", "stagger_deg"):
        assert angle_error(sign * getattr(moved, field), getattr(base, field)) <= INVARIANCE_DEG
    for field in ("le_wedge_deg", "te_wedge_deg"):
        assert abs(getattr(moved, field) - getattr(base, field)) <= INVARIANCE_DEG
    for field, power in (("chord", 1), ("axial_chord", 1), ("throat", 1), ("area", 2),
                         ("ixx", 4), ("iyy", 4)):
        assert getattr(moved, field) == pytest.approx(scale**power * getattr(base, field),
                                                      rel=1e-9)
    assert moved.ixy == pytest.approx(sign * scale**4 * base.ixy, rel=1e-9, abs=1e-12)
    for moved_circle, base_circle in ((moved.le_circle, base.le_circle),
                                      (moved.te_circle, base.te_circle)):
        assert (moved_circle is None) == (base_circle is None)
        if base_circle is not None:
            assert moved_circle.radius == pytest.approx(scale * base_circle.radius, rel=1e-9)


ROUND_EDGED = {
    **{f"circular {t}/{s}": circular(t, s, "turbine") for t in (20, 60, 100, 130)
       for s in (30,)},
    **{f"parabolic {i}/{o}": parabolic(i, o, c, w, t) for i, o, c, w, t in PARABOLIC},
    "pritchard 92 deg": pritchard_blade(pritchard_parameters("paper sample, 92 deg")),
}


def _centre_figures(outline: np.ndarray) -> tuple[float, float]:
    """:func:`support.blades.centre_figures` of an outline's camber line, both edge circles
    found (a missing one is a failure, not a figure left out)."""
    result = camberline.extract_camber(outline)
    parameters = camberline.blade_parameters(result)
    assert parameters.le_circle is not None and parameters.te_circle is not None
    return centre_figures(parameters, result)


@pytest.mark.parametrize("name", ROUND_EDGED)
def test_camber_line_runs_through_the_edge_circles_centres(name):
    miss, _ = _centre_figures(ROUND_EDGED[name].outline)
    assert miss <= THROUGH_CENTRE


@pytest.mark.parametrize("name", ROUND_EDGED)
def test_camber_line_is_smooth_through_the_edge_circles_centres(name):
    _, kink = _centre_figures(ROUND_EDGED[name].outline)
    assert kink <= SMOOTH_DEG


@pytest.mark.parametrize("name", ["circular 130/30", "parabolic 60/-60", "pritchard 92 deg"])
def test_scattered_outline_keeps_its_edge_circles(name):
    """Outline points scattered by 1e-4 chord (a hundredth of a trailing-edge radius): both
    edge circles are still found, their radii within 3 % (measured 1.9 % at most over the
    blades of bench/blade_bench.py), and the camber line still runs through their centres
    without turning."""
    blade = ROUND_EDGED[name]
    points = scattered(blade.outline, SCATTER, np.random.default_rng(1234))
    result = camberline.extract_camber(points)
    parameters = camberline.blade_parameters(result)
    for circle, radius in ((parameters.le_circle, blade.le_radius),
                           (parameters.te_circle, blade.te_radius)):
        assert circle is not None and abs(circle.radius / radius - 1) <= RADIUS
    miss, kink = centre_figures(parameters, result)
    assert miss <= THROUGH_CENTRE and kink <= SMOOTH_DEG


def test_strongly_aft_loaded_blade_keeps_its_leading_edge():
    blade = parabolic(30, -100, -30, 20, 0.12)
    result = camberline.extract_camber(blade.outline)
    assert np.hypot(*(result.leading_edge - blade.leading_edge)) <= 0.01


def test_without_a_pitch_there_is_no_cascade():
    result = camberline.extract_camber(circular(60, 30, "turbine").outline)
    parameters = camberline.blade_parameters(result)
    assert parameters.throat is None and parameters.throat_points is None
    assert parameters.solidity is None
    assert parameters.camber_angle_deg == pytest.approx(
        parameters.inlet_angle_deg - parameters.outlet_angle_deg)
    with pytest.raises(dataclasses.FrozenInstanceError):
        parameters.chord = 2.0  # type: ignore[misc]
    assert not parameters.centroid.flags.writeable
    assert not parameters.le_circle.centre.flags.writeable


@pytest.mark.parametrize("axial", [(0.0, 0.0), (np.nan, 1.0), (np.inf, 0.0), (1.0, 2.0, 3.0),
                                   "ab", None, (True, False)])
def test_axial_must_be_a_direction(axial):
    result = camberline.extract_camber(camberline.naca("4412", 101))
    with pytest.raises(camberline.OptionError) as error:
        camberline.blade_parameters(result, axial=axial)
    assert error.value.code == camberline.ErrorCode.INVALID_OPTION


@pytest.mark.parametrize("pitch", [0.0, -1.0, np.nan, np.inf, "x", True, 0.01])
def test_pitch_must_be_positive_and_keep_the_neighbours_apart(pitch):
    result = camberline.extract_camber(camberline.naca("4412", 101))
    with pytest.raises(camberline.OptionError):
        camberline.blade_parameters(result, pitch=pitch)
