"""Camber surfaces of generated wings and blades, from meshes (STL in memory) and sections."""

from __future__ import annotations

import dataclasses
import io
import pickle
import re

import numpy as np
import pytest
import shapely
import trimesh

import camberline
from camberline.naca import cosine_spacing
from support.wings import RotorBlade, Wing

WING = Wing()
BLADE = RotorBlade()
Z_AXIS = (0.0, 0.0, 1.0)


@pytest.fixture(scope="module")
def wing_mesh() -> trimesh.Trimesh:
    return WING.mesh()


@pytest.fixture(scope="module")
def wing_surface(wing_mesh: trimesh.Trimesh) -> camberline.CamberSurface:
    stl = camberline.read_mesh(wing_mesh.export(file_type="stl"), "stl")
    return camberline.camber_surface(stl, stations=20, span_axis=Z_AXIS)


def medial_gap(camber: np.ndarray, upper: np.ndarray, lower: np.ndarray, chord: float) -> float:
    """Largest ``|d(p, upper) - d(p, lower)| / 2`` over the camber points from 5 to 95 % of
    the chord (a surface's camber rows are at cosine-spaced chord fractions; points in one
    plane z = const, compared in x, y), as a fraction of ``chord``."""
    fractions = cosine_spacing(len(camber))
    inner = shapely.points(camber[(fractions >= 0.05) & (fractions <= 0.95), :2])
    gap = (shapely.distance(shapely.LineString(upper[:, :2]), inner)
           - shapely.distance(shapely.LineString(lower[:, :2]), inner))
    return float(np.max(np.abs(gap)) / 2 / chord)


def check_wing(surface: camberline.CamberSurface) -> None:
    """The issue's tolerances against the wing's exact values at the same span positions."""
    z = surface.stations
    assert all(error is None for error in surface.errors)
    assert surface.chord / WING.chord(z) == pytest.approx(1.0, abs=2e-3)
    assert surface.twist_deg == pytest.approx(WING.chord_angle_deg(z), abs=0.1)
    assert surface.max_camber == pytest.approx(WING.max_camber(z), abs=1e-3)
    assert surface.max_thickness == pytest.approx(WING.max_thickness(z), abs=1e-3)
    for k, station in enumerate(z):
        chord = WING.chord(station)
        assert surface.camber[k, :, 2] == pytest.approx(station, abs=1e-12)
        assert medial_gap(surface.camber[k], *WING.surfaces(station), chord) <= 1e-3
        # The edges within the chord's tolerance (0.2 %; measured: 0.11 % at the root station,
        # where the ends decided from the geometry read the cut's nose facets).
        for found, exact in ((surface.leading_edge[k], WING.leading_edge(station)),
                             (surface.trailing_edge[k], WING.trailing_edge(station))):
            assert np.linalg.norm(found - exact) <= 2e-3 * chord


@pytest.mark.parametrize("file_type", ["stl", "stl_ascii"])
def test_wing_mesh_gives_the_exact_spanwise_parameters(wing_mesh: trimesh.Trimesh,
                                                       file_type: str) -> None:
    data = wing_mesh.export(file_type=file_type)
    mesh = camberline.read_mesh(data.encode() if isinstance(data, str) else data, "stl")
    surface = camberline.camber_surface(mesh, stations=20, span_axis=Z_AXIS)
    assert len(surface.stations) == 20
    # Every station falls between two generating sections (they are 0.2 apart).
    assert np.min(np.abs(surface.stations[:, None] - WING.section_z)) > 0.02
    check_wing(surface)


def test_wing_surface_parameters_and_frame(wing_surface: camberline.CamberSurface) -> None:
    assert wing_surface.cut == "plane"
    assert wing_surface.reference_axis == pytest.approx([1.0, 0.0, 0.0])
    assert wing_surface.camber.shape == (20, 101, 3)
    # The 2D results are drawn in (x, y): the same numbers as the 3D ones.
    first = wing_surface.sections[0]
    fractions = camberline.spacing.cosine_spacing(101)
    assert wing_surface.camber[0, :, :2] == pytest.approx(
        camberline.sample_stations(first, fractions).camber, abs=1e-8)
    assert wing_surface.leading_edge[0, :2] == pytest.approx(first.leading_edge)
    assert wing_surface.max_camber_at == pytest.approx(WING.max_camber_at, abs=0.02)


def test_stacked_sections_give_the_same_answers(wing_mesh: trimesh.Trimesh) -> None:
    sections = WING.sections()
    shuffled = [sections[i] for i in np.random.default_rng(1234).permutation(len(sections))]
    # Read as the mesh's cuts are: as polygons.
    stacked = camberline.camber_surface(shuffled, outline="polygon")
    assert stacked.span_axis == pytest.approx(Z_AXIS)
    assert stacked.stations == pytest.approx(WING.section_z, abs=1e-12)
    check_wing(stacked)
    # Against the mesh cut at the same stations (the root's plane holds only the cap: no cut),
    # whose outlines are the sections' points less those within 1e-6 of a straight line.
    inner = stacked.stations[1:]
    cut = camberline.camber_surface(wing_mesh, stations=inner, span_axis=Z_AXIS)
    assert cut.chord == pytest.approx(stacked.chord[1:], rel=1e-6)
    assert cut.twist_deg == pytest.approx(stacked.twist_deg[1:], abs=1e-4)
    assert cut.max_camber == pytest.approx(stacked.max_camber[1:], abs=1e-6)
    assert cut.camber == pytest.approx(stacked.camber[1:], abs=2e-6)


def end_directions_deg(camber: np.ndarray) -> tuple[float, float]:
    """Direction of a camber line where it leaves its leading edge and where it reaches its
    trailing edge, counter-clockwise from +x: the slope at each end of a cubic fitted (in the
    chord frame) over 2-20 % of the chord from that end (0.09 deg off on the blade's exact
    circular arcs)."""
    chord = camber[-1] - camber[0]
    length = float(np.hypot(*chord))
    angle = np.arctan2(chord[1], chord[0])
    rotation = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    x, y = ((camber - camber[0]) @ rotation / length).T
    ends = []
    for lo, hi, at in ((0.02, 0.2, 0.0), (0.8, 0.98, 1.0)):
        near = (x >= lo) & (x <= hi)
        slope = np.polyval(np.polyder(np.polyfit(x[near], y[near], 3)), at)
        ends.append(float(np.degrees(angle + np.arctan(slope))))
    return ends[0], ends[1]


def check_metal_angles(surface: camberline.CamberSurface) -> None:
    assert all(error is None for error in surface.errors)
    for k, radius in enumerate(surface.stations):
        inlet, outlet = end_directions_deg(surface.sections[k].camber)
        assert inlet == pytest.approx(BLADE.inlet_deg(radius), abs=1.0)
        assert outlet == pytest.approx(BLADE.outlet_deg(radius), abs=1.0)
        # The blade parameters of each station, in its unrolled frame: the outlet (a sharp
        # edge) agrees; the inlet is the medial axis's direction at the NACA nose's circle,
        # which NACA thickness laid normal to a curved arc turns off the arc's (measured up to
        # 1.16 deg here; read where the surfaces leave the circle, it was 2.1 off).
        blade = surface.blades[k]
        assert blade.outlet_angle_deg == pytest.approx(BLADE.outlet_deg(radius), abs=0.1)
        assert blade.inlet_angle_deg == pytest.approx(BLADE.inlet_deg(radius), abs=1.25)
        on_cylinder = np.hypot(surface.camber[k, :, 0], surface.camber[k, :, 1])
        assert on_cylinder == pytest.approx(radius, abs=1e-12)


@pytest.mark.parametrize("given", ["mesh", "sections"])
def test_rotor_blade_cut_on_cylinders_gives_its_metal_angles(given: str) -> None:
    if given == "mesh":
        radii = BLADE.section_r[1:-1]  # the hub and tip radii hold the caps
        source = camberline.read_mesh(BLADE.mesh().export(file_type="stl"), "stl")
        surface = camberline.camber_surface(source, stations=radii, cut="cylinder",
                                            span_axis=Z_AXIS, blade={})
    else:
        radii = BLADE.section_r
        surface = camberline.camber_surface(BLADE.sections(), cut="cylinder", span_axis=Z_AXIS,
                                            blade={})
    assert surface.stations == pytest.approx(radii, abs=1e-12)
    check_metal_angles(surface)
    # The cuts are read as polygons (camber_surface's default for meshes): measured 0.115 deg
    # off at the hub (0.05 deg read as splines, where the wing's root reads 0.15 deg off).
    assert surface.twist_deg == pytest.approx(BLADE.stagger_deg(radii), abs=0.15)
    assert surface.chord / BLADE.chord(radii) == pytest.approx(1.0, abs=2e-3)


def test_rotor_blade_between_its_sections() -> None:
    middle = (BLADE.section_r[1:] + BLADE.section_r[:-1]) / 2
    source = camberline.read_mesh(BLADE.mesh().export(file_type="stl"), "stl")
    check_metal_angles(camberline.camber_surface(source, stations=middle, cut="cylinder",
                                                 span_axis=Z_AXIS, blade={}))


def test_open_mesh_is_cut_where_its_sections_close(wing_mesh: trimesh.Trimesh) -> None:
    sides = wing_mesh.copy()
    on_caps = np.isin(sides.triangles_center[:, 2], [0.0, WING.span])
    sides.update_faces(~on_caps)
    assert not sides.is_watertight
    surface = camberline.camber_surface(sides, stations=5, span_axis=Z_AXIS)
    assert all(error is None for error in surface.errors)


def test_a_hole_fails_its_station_only(wing_mesh: trimesh.Trimesh) -> None:
    holed = wing_mesh.copy()
    centres = holed.triangles_center
    hole = (np.abs(centres[:, 2] - 2.5) < 0.1) & (centres[:, 1] > WING.quarter_chord(2.5)[1])
    holed.update_faces(~hole)
    surface = camberline.camber_surface(holed, stations=[1.0, 1.5, 2.5, 3.5, 4.0], span_axis=Z_AXIS)
    assert [e and e.code for e in surface.errors] == [None, None, "open_section", None, None]
    assert np.isnan(surface.chord[2]) and np.all(np.isnan(surface.camber[2]))
    assert np.all(np.isfinite(surface.chord[[0, 1, 3, 4]]))
    # The camber surface leaves a gap at the failed station.
    assert len(surface.to_mesh().faces) == 2 * 2 * 100


def test_a_sphere_is_no_wing() -> None:
    surface = camberline.camber_surface(trimesh.creation.icosphere(3), stations=5)
    assert surface.sections == (None,) * 5
    assert all(isinstance(e, camberline.CamberError) and e.code and e.message
               for e in surface.errors)
    assert np.all(np.isnan(surface.chord)) and len(surface.to_mesh().faces) == 0


def test_two_bodies_give_several_loops(wing_mesh: trimesh.Trimesh) -> None:
    pair = trimesh.util.concatenate([wing_mesh, wing_mesh.copy().apply_translation([0, 2, 0])])
    surface = camberline.camber_surface(pair, stations=3, span_axis=Z_AXIS)
    assert [e.code for e in surface.errors] == ["several_loops"] * 3


def test_a_speck_beside_the_section_is_ignored(wing_mesh: trimesh.Trimesh) -> None:
    speck = trimesh.creation.icosphere(2, radius=0.01).apply_translation([3.0, 0.0, 2.5])
    surface = camberline.camber_surface(trimesh.util.concatenate([wing_mesh, speck]),
                                        stations=[2.5], span_axis=Z_AXIS)
    assert surface.errors == (None,)
    assert surface.chord[0] == pytest.approx(WING.chord(2.5), rel=2e-3)


def test_stations_beyond_the_mesh_meet_nothing(wing_mesh: trimesh.Trimesh) -> None:
    surface = camberline.camber_surface(wing_mesh, stations=[-1.0, 2.0, 9.0], span_axis=Z_AXIS)
    assert [e and e.code for e in surface.errors] == ["no_section", None, "no_section"]
    # Span positions are measured from axis_point.
    shifted = camberline.camber_surface(wing_mesh, stations=[1.0], span_axis=Z_AXIS,
                                        axis_point=(5.0, -3.0, 1.0))
    assert shifted.camber[0] == pytest.approx(surface.camber[1], abs=1e-12)


def test_a_ring_about_the_axis_is_no_blade() -> None:
    ring = trimesh.creation.annulus(r_min=0.5, r_max=1.0, height=0.2)
    surface = camberline.camber_surface(ring, stations=[0.75], cut="cylinder", span_axis=Z_AXIS)
    assert surface.errors[0].code == "encircles_axis"


def test_sections_off_their_station_are_reported() -> None:
    sections = WING.sections()[:3]
    tilted = sections[1].copy()
    tilted[:, 2] += 0.05 * tilted[:, 0]
    surface = camberline.camber_surface([sections[0], tilted, sections[2]], span_axis=Z_AXIS)
    assert [e and e.code for e in surface.errors] == [None, "not_planar", None]
    blade = BLADE.sections()[2].copy()
    blade[:, :2] *= 1 + blade[:, 2:]  # the radius grows along the axis
    surface = camberline.camber_surface([blade], cut="cylinder", span_axis=Z_AXIS)
    assert surface.errors[0].code == "not_on_cylinder"


@pytest.mark.parametrize("data", [b"", b"solid nothing\nendsolid nothing\n",
                                  b"\x00" * 84 + b"\xff" * 100,
                                  np.random.default_rng(1234).bytes(5000)])
@pytest.mark.parametrize("file_type", ["stl", "obj", "ply", "off", "glb"])
def test_bytes_that_are_not_a_mesh_are_refused(data: bytes, file_type: str) -> None:
    with pytest.raises(camberline.SurfaceError) as refused:
        camberline.read_mesh(data, file_type)
    assert refused.value.code == "not_a_mesh"
    # Told in the file's terms, not the parser's exception ("(ValueError)" before).
    assert not re.search(r"\b[A-Z][a-z]+(Error|Exception)\b", refused.value.message)
    assert file_type in refused.value.message.lower()


@pytest.mark.parametrize("file_type", ["obj", "ply", "off", "glb"])
def test_other_mesh_formats_give_the_same_wing(wing_mesh: trimesh.Trimesh,
                                               file_type: str) -> None:
    data = wing_mesh.export(file_type=file_type)
    mesh = camberline.read_mesh(data.encode() if isinstance(data, str) else data, file_type)
    assert mesh.is_watertight
    surface = camberline.camber_surface(mesh, stations=[1.0, 4.0], span_axis=Z_AXIS)
    assert surface.chord / WING.chord(surface.stations) == pytest.approx(1.0, abs=2e-3)


def test_a_point_cloud_is_not_a_mesh() -> None:
    cloud = trimesh.PointCloud(np.random.default_rng(1234).random((20, 3)))
    with pytest.raises(camberline.SurfaceError) as refused:
        camberline.read_mesh(cloud.export(file_type="ply"), "ply")
    assert refused.value.code == "not_a_mesh"


def test_unknown_format_and_limits_are_refused(wing_mesh: trimesh.Trimesh) -> None:
    with pytest.raises(camberline.SurfaceError) as refused:
        camberline.read_mesh(b"anything", "step")
    assert refused.value.code == "unsupported_format"
    with pytest.raises(camberline.SurfaceError) as refused:
        camberline.camber_surface(wing_mesh, stations=camberline.STATIONS_RANGE.hi + 1)
    assert refused.value.code == "too_many_stations"
    for options in ({"cut": "cone"}, {"cut": "cylinder"}, {"stations": 0}, {"stations": 2.5},
                    {"stations": [1.0, np.nan]}, {"span_axis": (0, 0, 0)},
                    {"blade": {"axial": (0, 0)}}, {"blade": {"pitch": -1.0}},
                    {"method": "magic"}):
        with pytest.raises(camberline.OptionError):
            camberline.camber_surface(wing_mesh, **options)
    with pytest.raises(camberline.OptionError):
        camberline.camber_surface(WING.sections(), stations=3)
    with pytest.raises(camberline.ContourError):
        camberline.camber_surface([np.zeros((10, 2))])


def test_default_span_axis_is_the_longest_principal_axis() -> None:
    straight = Wing(tip_chord=1.0, tip_code="4415", twist_deg=0.0, sweep_deg=0.0,
                    dihedral_deg=0.0, n_chord=41, n_sections=6)
    surface = camberline.camber_surface(straight.mesh(), stations=4)
    assert surface.span_axis == pytest.approx(Z_AXIS, abs=1e-9)
    assert surface.stations == pytest.approx(WING.span * (np.arange(4) + 0.5) / 4)


def test_camber_surface_mesh_exports(wing_surface: camberline.CamberSurface) -> None:
    mesh = wing_surface.to_mesh()
    assert len(mesh.vertices) == 20 * 101 and len(mesh.faces) == 19 * 100 * 2
    for file_type in ("obj", "stl", "ply", "glb"):
        data = mesh.export(file_type=file_type)
        data = data.encode() if isinstance(data, str) else data
        back = trimesh.load_mesh(io.BytesIO(data), file_type=file_type)
        assert back.area == pytest.approx(mesh.area, rel=1e-6)


def test_options_reach_every_station_and_results_are_frozen() -> None:
    sections = WING.sections()[::5]
    plain = camberline.camber_surface(sections, plain=True, method="heat")
    assert all(section.plain and section.method == "heat" for section in plain.sections)
    # The plain recipe's lines stop short of the edges: the surface mesh skips those points.
    assert np.isnan(plain.camber[:, [0, -1]]).all()
    assert np.isfinite(plain.to_mesh().vertices).all() and len(plain.to_mesh().faces) > 0
    short = camberline.camber_surface(sections, n_points=21)
    assert short.camber.shape == (len(sections), 21, 3)
    with pytest.raises(ValueError):
        short.chord[0] = 0.0
    with pytest.raises(camberline.SurfaceError) as refused:
        camberline.camber_surface(trimesh.Trimesh())
    assert refused.value.code == "not_a_mesh"


def test_the_three_steps_run_apart_give_the_same_surface(wing_mesh: trimesh.Trimesh) -> None:
    # What a process pool does: the cut and each station cross a process boundary (pickled),
    # the results without their grid arrays, and come back together.
    holed = wing_mesh.copy()
    centres = holed.triangles_center
    holed.update_faces(~((np.abs(centres[:, 2] - 2.5) < 0.1)
                         & (centres[:, 1] > WING.quarter_chord(2.5)[1])))
    span = {"stations": [0.5, 1.5, 2.5, 3.5, 4.5, 6.0], "span_axis": Z_AXIS}
    options = {"blade": {"pitch": 1.5}, "method": "fmm", "n_points": 51}
    whole = camberline.camber_surface(holed, **span, **options)
    cut = pickle.loads(pickle.dumps(camberline.cut_surface(holed, **span)))
    stations = []
    for outline in cut.outlines:
        station = camberline.camber_station(outline, outline=cut.reading, **options)
        if station.section is not None:
            station = dataclasses.replace(station, section=station.section.without_fields())
        stations.append(pickle.loads(pickle.dumps(station)))
    apart = camberline.assemble_surface(cut, stations, n_points=51)
    codes = [None, None, "open_section", None, None, "no_section"]
    assert [e and e.code for e in apart.errors] == [e and e.code for e in whole.errors] == codes
    for name in ("stations", "camber", "leading_edge", "trailing_edge", "chord", "twist_deg",
                 "max_camber", "max_camber_at", "max_thickness", "max_thickness_at"):
        np.testing.assert_array_equal(getattr(apart, name), getattr(whole, name), err_msg=name)
    assert [b is None for b in apart.blades] == [b is None for b in whole.blades]
    assert [b.throat for b in apart.blades if b] == [b.throat for b in whole.blades if b]
    assert all(s is None or s.fields is None for s in apart.sections)
    assert not apart.camber.flags.writeable and not apart.stations.flags.writeable
    assert len(apart.to_mesh().faces) == len(whole.to_mesh().faces)
    with pytest.raises(ValueError, match="3 stations' results for a cut of 6"):
        camberline.assemble_surface(cut, stations[:3])
    with pytest.raises(ValueError, match="fields were dropped"):
        camberline.render_images(stations[0].section, ["ridge"])


@pytest.mark.filterwarnings("ignore:overflow:RuntimeWarning", "ignore:invalid value:RuntimeWarning")
def test_span_positions_that_overflow_are_refused() -> None:
    huge = [np.column_stack([camberline.naca("2412", 40) * 1e200, np.full(40, z * 1e200)])
            for z in (0.0, 1.0)]
    with pytest.raises(camberline.ContourError) as refused:
        camberline.cut_surface(huge, cut="cylinder", span_axis=(0.0, 1.0, 0.0))
    assert refused.value.code == "non_finite"


def test_sections_whose_squares_overflow_are_refused() -> None:
    huge = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 9e307], [1.0, 0.0, 9e307]])
    with pytest.raises(camberline.ContourError) as refused:
        camberline.camber_surface([huge])
    assert refused.value.code == "non_finite"
