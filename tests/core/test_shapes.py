"""Generated sections of every kind: where the ends are, the trailing-edge thickness, zero
camber for symmetric shapes, and the refusals and warnings for outlines that are not whole or
look wrong."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

import camberline
from support import shapes
from support.truth import DATA

READINGS = ["smooth", "polygon"]
END_TOL = 1e-3  # chord
SYMMETRIC_CAMBER = 1e-6  # chord


def codes(result: camberline.CamberResult) -> list[str]:
    return [warning.code for warning in result.warnings]


@pytest.mark.parametrize("reading", READINGS)
@pytest.mark.parametrize(
    ("name", "points", "te_thickness"),
    [
        ("wedge with a base", shapes.wedge_with_base(0.1), 0.1),
        ("triangle (base as wide as the section is thick)", shapes.wedge_with_base(0.3), 0.3),
        ("double wedge", shapes.double_wedge(0.08), 0.0),
        ("biconvex", shapes.biconvex(0.1), 0.0),
        ("square-ended plate", shapes.square_plate(0.05), 0.05),
    ],
)
def test_sharp_and_square_ends(name: str, points: np.ndarray, te_thickness: float,
                               reading: str) -> None:
    """Symmetric shapes with corners: the ends at their tips or the middles of their
    bases, nothing but the chord as camber line. A base is the trailing edge; between two
    alike ends the leading edge is the one first along x."""
    result = camberline.extract_camber(points, outline=reading)
    assert np.hypot(*result.leading_edge) <= END_TOL, name
    assert np.hypot(*(result.trailing_edge - [1.0, 0.0])) <= END_TOL, name
    assert result.te_thickness == pytest.approx(te_thickness, abs=1e-9)
    assert np.abs(result.camber[:, 1]).max() <= SYMMETRIC_CAMBER
    assert result.le_radius == 0.0  # a sharp nose, or a square end
    # The same shape the other way round: a base stays the trailing edge; of alike ends,
    # the first along x leads.
    mirrored = camberline.extract_camber(points * [-1.0, 1.0], outline=reading)
    one_base = name.startswith(("wedge", "triangle"))
    end = mirrored.trailing_edge if one_base else mirrored.leading_edge
    assert np.hypot(*(end - [-1.0, 0.0])) <= END_TOL


@pytest.mark.parametrize("reading", READINGS)
def test_round_ended_plate(reading: str) -> None:
    result = camberline.extract_camber(shapes.round_plate(0.05), outline=reading)
    assert np.hypot(*result.leading_edge) <= END_TOL
    assert np.hypot(*(result.trailing_edge - [1.0, 0.0])) <= END_TOL
    assert np.abs(result.camber[:, 1]).max() <= SYMMETRIC_CAMBER
    assert result.le_radius == pytest.approx(0.025, rel=0.02)  # the caps' radius


PLATE_THICKNESS = (0.005, 0.01, 0.02, 0.05)
PLATE_SIDES = (20, 40, 100, 300)  # points along each flat side


@pytest.mark.parametrize("sent", ["ordered", "cloud"])
@pytest.mark.parametrize(("kind", "ends"), [("square", (0, 1, 3, 5)), ("round", (5, 9, 15, 31))])
def test_a_plate_is_as_thick_as_it_is(kind: str, ends: tuple[int, ...], sent: str) -> None:
    """Plates 0.5-5 % thick, 20-300 points a side, square ends with 0-5 points between their
    corners or round ends of 3-29 points, in order (without their closing vertex) or
    shuffled: the thickness within 2 %, the chord within 0.2 %, no camber, the leading-edge
    radius the caps' (2 %) or nil. A spline through
    the whole outline bulged by up to 85 % of the thickness where a flat side meets a tight
    cap; the square nose's thickness was nil, and a parabola through it overshot by 56 %."""
    rng = np.random.default_rng(24)
    worst = 0.0
    for thickness in PLATE_THICKNESS:
        for n in PLATE_SIDES:
            for count in ends:
                points = (shapes.square_plate(thickness, n, count) if kind == "square"
                          else shapes.round_plate(thickness, n, count))
                if sent == "cloud":
                    points = rng.permutation(points)
                result = camberline.extract_camber(points)
                error = result.max_thickness / thickness - 1.0
                worst = max(worst, abs(error))
                case = (thickness, n, count)
                assert abs(error) <= 0.02, case
                assert result.chord == pytest.approx(1.0, abs=2e-3), case
                assert np.abs(result.camber[:, 1]).max() <= SYMMETRIC_CAMBER, case
                assert abs(result.max_camber) <= SYMMETRIC_CAMBER, case
                # The caps' radius (a cloud's was once read as 33.7 chords), or a square end.
                radius = 0.5 * thickness if kind == "round" else 0.0
                assert result.le_radius == pytest.approx(radius, rel=0.02), case
    print(f"{kind} plates, {sent}: thickness within {worst:.1e}")


@pytest.mark.parametrize("reading", READINGS)
@pytest.mark.parametrize(("code", "cut"), [("0035", 0.8), ("4430", 0.7)])
def test_flatback_bases(code: str, cut: float, reading: str) -> None:
    """Thick root sections cut short by a flat base (19 % and 26 % of their chord): the base
    is the trailing edge, never the nose."""
    points, base = shapes.flatback(code, cut)
    result = camberline.extract_camber(points, outline=reading)
    upper_end = points[np.argmax(points[:, 0] + points[:, 1])]
    lower_end = points[np.argmax(points[:, 0] - points[:, 1])]
    assert np.hypot(*(result.trailing_edge - 0.5 * (upper_end + lower_end))) <= 1e-9
    # The cambered 30 % section's camber line leaves its nose at 11 degrees: the fitted
    # tangent puts the leading edge 0.5 % (smooth) and 0.8 % (polygon) of its chord off.
    tolerance = END_TOL if code[0] == "0" else 0.01
    assert np.hypot(*result.leading_edge) <= tolerance * result.chord
    assert result.te_thickness * result.chord == pytest.approx(base, rel=1e-6)
    if code[0] == "0":
        assert np.abs(result.camber[:, 1]).max() <= SYMMETRIC_CAMBER


@pytest.mark.parametrize("n", [200, 201, 300, 400, 2000])
@pytest.mark.parametrize(("name", "outline", "te_thickness"), [
    ("wedge with a base", shapes.wedge_with_base(0.1), 0.1),
    ("flatback NACA 0030 cut at 80 %", shapes.flatback("0030", 0.8, 400)[0], 0.16),
    ("square-ended plate", shapes.square_plate(0.03), 0.03),
])
def test_corners_between_points(name: str, outline: np.ndarray, te_thickness: float,
                                n: int) -> None:
    """Sections sampled evenly along their outline, as a scanner or a CAD export samples
    them: their base corners fall between points, the outline turning over two. The base is
    still the trailing edge, as wide as it is, and the ends where they are."""
    result = camberline.extract_camber(shapes.evenly(outline, n))
    chord = 0.8 if name.startswith("flatback") else 1.0
    ends = sorted([result.leading_edge.tolist(), result.trailing_edge.tolist()])
    assert np.hypot(*(np.array(ends[0]) - [0.0, 0.0])) <= 2 * END_TOL * chord, name
    assert np.hypot(*(np.array(ends[1]) - [chord, 0.0])) <= 2 * END_TOL * chord, name
    assert result.te_thickness == pytest.approx(te_thickness, rel=0.01), name


@pytest.mark.parametrize(("turning", "thickness"), [(60.0, 0.1), (110.0, 0.08)])
def test_highly_cambered_blades(turning: float, thickness: float) -> None:
    """Circular-arc camber lines turning 60 and 110 degrees: the ends and the max camber of
    the arc (to 3e-3 chord at 110 degrees, where the camber line leaves the nose at 55)."""
    result = camberline.extract_camber(shapes.cambered_blade(turning, thickness))
    half = np.radians(turning) / 2
    assert np.hypot(*(result.trailing_edge - [1.0, 0.0])) <= END_TOL
    assert np.hypot(*result.leading_edge) <= 5e-3
    arc = (1 - np.cos(half)) / (2 * np.sin(half))
    assert result.max_camber == pytest.approx(arc, abs=1e-3 if turning < 90 else 3e-3)
    assert result.max_camber_at == pytest.approx(0.5, abs=0.01)


@pytest.mark.parametrize("closing", ["repeated", "distinct"])
def test_closed_ring_with_or_without_its_first_point_repeated(closing: str) -> None:
    """A ring as shapely writes it (distinct vertices, or the first repeated at the end),
    starting anywhere: its closing edge is an edge, not an open trailing edge."""
    ring = shapely.Polygon(camberline.naca("4412", 120)[:-1]).exterior
    points = np.asarray(ring.coords)
    points = np.roll(points[:-1], 40, axis=0)
    if closing == "repeated":
        points = np.concatenate([points, points[:1]])
    result = camberline.extract_camber(points)
    assert result.te_thickness == 0.0
    assert np.hypot(*result.leading_edge) <= END_TOL
    assert np.hypot(*(result.trailing_edge - [1.0, 0.0])) <= END_TOL
    assert result.max_camber == pytest.approx(0.04, abs=1e-3)


@pytest.mark.parametrize(
    ("name", "points"),
    [
        ("upper surface only", camberline.naca("2412", 120)[:61]),
        ("lower surface only", camberline.naca("2412", 120)[59:]),
        ("cut short at mid-chord", camberline.naca("2412", 120)[:90]),
    ],
)
def test_incomplete_outlines_are_refused(name: str, points: np.ndarray) -> None:
    with pytest.raises(camberline.ContourError, match="one surface only") as info:
        camberline.extract_camber(points)
    assert info.value.code == "incomplete_outline", name


def test_an_open_trailing_edge_is_no_incomplete_outline() -> None:
    points = camberline.naca("0012", 120, closed_te=False)
    result = camberline.extract_camber(points)
    assert result.te_thickness == pytest.approx(np.hypot(*(points[0] - points[-1])), rel=1e-6)


@pytest.mark.parametrize("sides", [4, 6, 64])
def test_outlines_without_a_chord_are_refused(sides: int) -> None:
    t = np.linspace(0.0, 2 * np.pi, sides, endpoint=False)
    polygon = np.column_stack([np.cos(t), np.sin(t)])
    outline = np.concatenate([np.linspace(a, b, 6, endpoint=False)
                              for a, b in zip(polygon, np.roll(polygon, -1, axis=0),
                                              strict=True)])
    with pytest.raises(camberline.ContourError) as info:
        camberline.extract_camber(outline)
    assert info.value.code == "no_chord"


def test_thick_sections_have_a_chord() -> None:
    result = camberline.extract_camber(camberline.naca("0060", 200))
    assert result.max_thickness == pytest.approx(0.6, abs=5e-3)
    assert result.le_radius == pytest.approx(1.1019 * 0.6**2, rel=0.2)  # 0.397 nominal
    assert "sparse_nose" not in codes(result)


RADIUS_FLAGS = {"sparse_nose", "uncertain_le_radius"}


@pytest.mark.parametrize("decimals", [None, 6, 5])
@pytest.mark.parametrize("n", [30, 40, 50, 60, 100, 160, 200, 400])
def test_naca_00tt_leading_edge_radius(n: int, decimals: int | None) -> None:
    """The osculating circle at the nose, 1.1019 t^2 for NACA 00tt, within 2 % from 4 % to
    60 % thick, from exact points and from points printed to 6 or 5 decimals, or the radius
    flagged. The nose series the points pin down keeps within 1 %; the circle over half a
    radius of arc read thick noses 3.5-14 % small and thin ones 2-4 % large, unflagged."""
    worst = 0.0
    for tt in (4, 6, 9, 12, 15, 20, 30, 40, 50, 60):
        points = camberline.naca(f"00{tt:02d}", n)
        result = camberline.extract_camber(points if decimals is None else
                                           points.round(decimals))
        error = result.le_radius / (1.1019 * (tt / 100) ** 2) - 1.0
        if not RADIUS_FLAGS & set(codes(result)):
            worst = max(worst, abs(error))
            assert abs(error) <= 0.02, tt
    print(f"NACA 00tt of {n} points ({decimals} decimals): leading-edge radius within "
          f"{worst:.1e} of 1.1019 t^2")
    assert worst <= 0.01


def test_a_sparse_thick_nose_is_read_or_flagged() -> None:
    """NACA 0060 from 40 points: the series pins the nose down to 1 % (the circle read it
    14 % small). From 30 it cannot: the circle's radius, flagged (and the line, which the
    smooth and polygon readings of so few points put apart)."""
    nominal = 1.1019 * 0.6**2
    result = camberline.extract_camber(camberline.naca("0060", 40))
    assert result.le_radius == pytest.approx(nominal, rel=0.01)
    assert codes(result) == []
    sparser = camberline.extract_camber(camberline.naca("0060", 30))
    assert "uncertain_le_radius" in codes(sparser)
    assert f"{sparser.le_radius:.4f} chord" in str(sparser.warnings)  # the radius it read


@pytest.mark.parametrize(("code", "n", "decimals", "why"), [
    ("0004", 500, 5, "printed digits"),  # the circle 3.2 % large
    ("23012", 53, None, "exact points"),  # the circle 3.6 % small
])
def test_a_radius_read_from_a_circle_is_flagged(code: str, n: int, decimals: int | None,
                                                why: str) -> None:
    """A nose the series cannot pin, neither blunt nor sparse by the point count: a thin one
    rounded by its digits, a sparse cambered one given exact. Its circle's radius is
    flagged, saying why."""
    points = camberline.naca(code, n)
    result = camberline.extract_camber(points if decimals is None else points.round(decimals))
    assert codes(result) == ["uncertain_le_radius"]
    assert why in result.warnings[0].detail


@pytest.mark.parametrize(("name", "thickness"), [("naca0018.dat", 0.18), ("naca0080.dat", 0.8)])
def test_printed_naca_tables_give_their_radius(name: str, thickness: float) -> None:
    """Two UIUC files of NACA sections: 35 points printed to 4-5 decimals (the classic
    table's stations), and 399 points of an 80 % thick one. Their noses read to 0.5 % of
    1.1019 t^2 (the circle read them 7 % small and 2.2 % large)."""
    result = camberline.extract_camber(camberline.read_dat((DATA / name).read_text()))
    assert result.le_radius == pytest.approx(1.1019 * thickness**2, rel=0.005)


def test_a_noisy_nose_keeps_the_circles_radius() -> None:
    """Scattered points (1e-5 chord) do not pin the nose series down: the radius is the
    circle's, within 3 % of the nominal on each of ten scatters."""
    rng = np.random.default_rng(5)
    clean = camberline.naca("0012", 160)
    for _ in range(10):
        points = clean + rng.normal(0.0, 1e-5, clean.shape) * [0.0, 1.0] * (clean[:, :1] < 0.8)
        result = camberline.extract_camber(points)
        assert result.le_radius == pytest.approx(1.1019 * 0.12**2, rel=0.03)


def test_a_spike_is_flagged() -> None:
    points = camberline.naca("2412", 120)
    points[30] += [0.0, 0.2]  # flung 0.2 chord off the upper surface
    result = camberline.extract_camber(points)
    assert codes(result) == ["spike"]
    assert "(" in result.warnings[0].detail  # names where
    assert codes(camberline.extract_camber(camberline.naca("2412", 120))) == []


@pytest.mark.parametrize(("points", "corner"), [
    (camberline.naca("0012", 32, spacing="uniform"), True),
    (camberline.naca("0012", 23), False),
])
def test_a_sparse_nose_is_flagged_and_its_radius_sane(points: np.ndarray,
                                                      corner: bool) -> None:
    """16 uniform stations a side: the nose is one vertex turning 118 degrees (read as a
    corner, radius 0). 12 cosine stations a side: a round nose with one point within its
    radius. Both are flagged, and the radius is zero or within 25 % of the nominal 0.0159,
    never the 15-40 chords a three-point circle gave."""
    result = camberline.extract_camber(points)
    assert "sparse_nose" in codes(result)
    if corner:
        assert result.le_radius == 0.0
    else:
        assert result.le_radius == pytest.approx(0.0159, rel=0.25)
    dense = camberline.extract_camber(camberline.naca("0012", 200))
    assert codes(dense) == []
    assert dense.le_radius == pytest.approx(0.0159, rel=0.05)


def test_a_very_large_trailing_edge_gap_is_flagged() -> None:
    result = camberline.extract_camber(shapes.flatback("4430", 0.7)[0])
    assert "large_te_gap" in codes(result)
    open_te = camberline.naca("0012", 120, closed_te=False)
    assert "large_te_gap" not in codes(camberline.extract_camber(open_te))


def test_readings_that_disagree_are_flagged() -> None:
    """Twelve points a side: the polygon through them and the smooth curve differ by more
    than 5e-4 chord; a hundred a side agree."""
    sparse = camberline.extract_camber(camberline.naca("4412", 23))
    assert "readings_disagree" in codes(sparse)
    assert "readings_disagree" not in codes(camberline.extract_camber(camberline.naca("4412", 199)))


def test_a_pdf_copy_is_read_whole() -> None:
    """Unicode minus signs on the lower surface once left the upper surface alone, answered
    as a 9.8 % section: now every line is read."""
    points = camberline.naca("0012", 61)
    text = "NACA 0012\n" + "\n".join(f"{x:.5f}\u00a0{y:.5f}".replace("-", "\u2212")
                                     for x, y in points)
    points = camberline.read_dat(camberline.decode_text(text.encode("utf-16")))
    result = camberline.extract_camber(points)
    assert result.max_thickness == pytest.approx(0.12, abs=2e-3)
