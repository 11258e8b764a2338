"""Measured sections: scattered points read as a fit, their scatter told from them, crossings
within it accepted; dense files printed to few decimals and thick flatback roots answered;
design files read as before."""

from __future__ import annotations

import functools

import numpy as np
import pytest

import camberline
from camberline.contour import prepare_contour
from camberline.measured import (
    MIN_MEASURED_POINTS,
    estimate_noise,
    fit_outline,
    measured_noise,
    order_cloud,
    printed_step,
)
from support.scans import (
    KINDS,
    ORDERS,
    clean_section,
    flatback_root,
    kind_truth,
    rounded_naca,
    scanned,
)
from support.shapes import evenly, flatback, wedge_with_base
from support.truth import SAMPLE, checked_points, medial_errors, naca_truth

SIGMAS = (2e-5, 1e-4, 5e-4)
COUNTS = (200, 2000, 20000)
ACCURACY = {200: 1.5, 2000: 0.5, 20000: 0.5}
"""Largest medial error over 5-95 % chord, in scatters, by point count (the issue's)."""
ENDS = 3.0, 2e-3
"""The ends within max(3 sigma, 0.2 % chord) of the clean section's."""
ESTIMATE = 1.5
"""The scatter's estimate within this factor of sigma, from 2,000 points."""


@functools.cache
def _clean(kind: str, n: int) -> camberline.CamberResult:
    return camberline.extract_camber(clean_section(kind, n))


@functools.cache
def _truth(kind: str) -> tuple[np.ndarray, np.ndarray]:
    return kind_truth(kind)


def _medial_error(result: camberline.CamberResult, kind: str) -> float:
    upper, lower = _truth(kind)
    points = checked_points(result.camber, result.chord_fraction)
    return float(medial_errors(points, upper, lower, result.chord).max())


@pytest.mark.parametrize("order", ORDERS)
@pytest.mark.parametrize("sigma", SIGMAS)
@pytest.mark.parametrize("n", COUNTS)
@pytest.mark.parametrize("kind", sorted(KINDS))
def test_noisy_section_is_answered_on_the_clean_medial_axis(kind, n, sigma, order):
    """Every noisy section answered at default options, read as a fit (the noisy_outline
    warning, its scatter estimated), its camber line within the issue's share of sigma of
    the clean section's medial axis and its ends within max(3 sigma, 0.2 % chord) of the
    clean section's."""
    clean = _clean(kind, n)
    result = camberline.extract_camber(scanned(clean_section(kind, n), sigma, order))
    assert result.outline is camberline.Outline.FIT
    assert camberline.WarningCode.NOISY_OUTLINE in {w.code for w in result.warnings}
    assert _medial_error(result, kind) <= ACCURACY[n] * sigma
    limit = max(ENDS[0] * sigma, ENDS[1])
    assert np.hypot(*(result.leading_edge - clean.leading_edge)) <= limit
    assert np.hypot(*(result.trailing_edge - clean.trailing_edge)) <= limit
    if n >= 2000:
        assert 1 / ESTIMATE <= result.noise / sigma <= ESTIMATE
    if KINDS[kind][1]:  # the blunt base, given without its points, is still a base
        assert result.te_thickness == pytest.approx(KINDS[kind][1], abs=limit)


def test_a_cloud_wound_round_its_sharp_edge_keeps_its_surfaces():
    """20,000 points of a sharp trailing edge scattered by 2e-5, in no order (seed 8): the
    fit through the edge's points, ordered only within the scatter, winds round them in
    loops that took 168 of the resampling's 240 points by their turn, untangled away after:
    the camber line swung 1.4e-3 chord off at 98 % chord (20 sigma)."""
    result = camberline.extract_camber(scanned(clean_section("sharp", 20000), 2e-5,
                                               "shuffled", seed=8))
    assert _medial_error(result, "sharp") <= ACCURACY[20000] * 2e-5


@pytest.mark.parametrize(("sigma", "seed"), [(5e-4, 9), (5e-4, 33), (5e-4, 19), (2e-4, 32)])
def test_a_clouds_sharp_edge_keeps_its_tip(sigma, seed):
    """2,000 points of a sharp trailing edge in no order: where the surfaces lie within the
    scatter of each other, the points past the first fit's tip all fell on its last vertex
    and kept no order among them, so the second fit ended short too. The trailing edge was
    1.09-1.29 times the ends' bound short of the clean one (2.2e-3 to 2.6e-3 chord)."""
    clean = _clean("sharp", 2000)
    result = camberline.extract_camber(scanned(clean_section("sharp", 2000), sigma,
                                               "shuffled", seed=seed))
    limit = max(ENDS[0] * sigma, ENDS[1])
    assert np.hypot(*(result.trailing_edge - clean.trailing_edge)) <= 0.5 * limit


@pytest.mark.parametrize("kind", ["cambered", "thick"])
def test_sparse_points_follow_a_jump_of_curvature(kind):
    """200 points at 2e-5, ten seeds: NACA four-digit mean lines change their curvature at
    once at 40 % chord. With a knot at every other point the fit's smoothing there left the
    camber line up to 1.66 scatters off (seed 9); with one at every point, as a smoothing
    spline has, all within the issue's 1.5."""
    for seed in range(7, 17):
        result = camberline.extract_camber(scanned(clean_section(kind, 200), 2e-5, "ordered",
                                                   seed=seed))
        assert _medial_error(result, kind) <= ACCURACY[200] * 2e-5, seed


@pytest.mark.parametrize("seed", [25, 34])
def test_an_open_base_keeps_its_corners_alone(seed):
    """2,000 points at 2e-4 in order, the 0.5 % base given without its points: a corner
    was found two reaches before the lower end, whose sides there look across the gap, and
    the base was read as a sharp edge at its upper corner (te_thickness 0, the trailing edge
    1.2 times the ends' bound off)."""
    clean = _clean("cambered", 2000)
    result = camberline.extract_camber(scanned(clean_section("cambered", 2000), 2e-4,
                                               "ordered", seed=seed))
    limit = max(ENDS[0] * 2e-4, ENDS[1])
    assert np.hypot(*(result.trailing_edge - clean.trailing_edge)) <= 0.5 * limit
    assert result.te_thickness == pytest.approx(KINDS["cambered"][1], abs=limit)


@pytest.mark.parametrize("seed", [1, 2])
def test_a_ring_without_its_closing_point_has_no_base_there(seed):
    """A flatback root (NACA 0030 cut at 80 %), 2,000 points spaced evenly round it from the
    nose, the first not repeated at the end, scattered by 2e-5: its closing edge, one step
    long, was taken for a base given without points (its ends more than the corners' reach
    apart), and the nose read as one. The base at the tail was lost (te_thickness 0) and the
    leading edge was 1.1e-3 to 1.3e-2 chord off."""
    ring, base = flatback("0030", 0.8, 400)
    points = evenly(ring, 2000)
    result = camberline.extract_camber(points + np.random.default_rng(seed).normal(
        0.0, 2e-5, points.shape))
    assert result.te_thickness == pytest.approx(base / 0.8, abs=2e-3)  # chords of 0.8
    assert np.hypot(*result.leading_edge) <= 5e-4


@pytest.mark.parametrize("sent", ["ordered", "cloud"])
@pytest.mark.parametrize("sigma", [2e-5, 1e-4])
@pytest.mark.parametrize(("name", "outline", "base", "chord"), [
    ("wedge with a base", wedge_with_base(0.1), 0.1, 1.0),
    ("flatback NACA 0030 cut at 80 %", *flatback("0030", 0.8, 400), 0.8),
])
def test_scattered_bases_keep_their_corners(name, outline, base, chord, sigma, sent):
    """2,000 points spaced evenly round a section with a base, scattered, in order or not
    (four seeds each): the fit's runs ended on the corner point, which lies on one side or
    the other, and the other side's fit curled to it within a few scatters. The corner
    read as two lesser turns, the base was lost (te_thickness 0) on most seeds of the wedge
    and up to half of the flatback's."""
    points = evenly(outline, 2000)
    clean = camberline.extract_camber(points)
    limit = max(ENDS[0] * sigma, ENDS[1]) * chord
    for seed in range(4):
        rng = np.random.default_rng(seed)
        noisy = points + rng.normal(0.0, sigma * chord, points.shape)
        result = camberline.extract_camber(rng.permutation(noisy) if sent == "cloud" else noisy)
        assert result.te_thickness * chord == pytest.approx(base, rel=0.05), (name, seed)
        assert np.hypot(*(result.leading_edge - clean.leading_edge)) <= limit, (name, seed)
        assert np.hypot(*(result.trailing_edge - clean.trailing_edge)) <= limit, (name, seed)


def test_a_lone_blunt_corner_is_no_base():
    """NACA 0012 from 2,000 points at 5e-4 in no order (seed 9): its noisy nose reads as a
    corner turning 60 degrees. Taken for a base's corner, the runs either side were drawn on
    straight past it and cut the nose: the leading edge 1.15 times the ends' bound off."""
    clean = _clean("sharp", 2000)
    result = camberline.extract_camber(scanned(clean_section("sharp", 2000), 5e-4, "shuffled",
                                               seed=9))
    limit = max(ENDS[0] * 5e-4, ENDS[1])
    assert np.hypot(*(result.leading_edge - clean.leading_edge)) <= 0.5 * limit


def test_camber_line_does_not_follow_the_noise():
    """The fit's camber line is as smooth as the clean one over 5-95 % chord: no more
    points, and no turn of its direction between neighbouring segments beyond the clean
    line's by a tenth of a degree."""
    clean = _clean("cambered", 2000)
    result = camberline.extract_camber(scanned(clean_section("cambered", 2000), 1e-4,
                                               "ordered"))
    assert len(result.camber) <= 1.2 * len(clean.camber)

    def worst_turn(result: camberline.CamberResult) -> float:
        inside = (result.chord_fraction >= 0.05) & (result.chord_fraction <= 0.95)
        heading = np.unwrap(np.arctan2(*np.diff(result.camber[inside], axis=0).T[::-1]))
        return float(np.degrees(np.abs(np.diff(heading)).max()))

    assert worst_turn(result) <= worst_turn(clean) + 0.1


def test_design_coordinates_are_read_as_before():
    """A design file is not measured: noise 0, the smooth reading, no warning, and the
    automatic reading's answer is the smooth one's."""
    points = camberline.naca("4412", 2000)
    result = camberline.extract_camber(points)
    assert result.noise == 0.0 and result.outline is camberline.Outline.SMOOTH
    assert result.warnings == ()
    smooth = camberline.extract_camber(points, outline="smooth")
    np.testing.assert_array_equal(result.camber, smooth.camber)


def test_fit_on_request_reads_design_coordinates_as_measured():
    """outline='fit' on a design file: its scatter estimated (below a hundredth of 1e-4),
    the warning given, the line within 1e-5 chord of the smooth reading's medial axis."""
    result = camberline.extract_camber(camberline.naca("4412", 400), outline="fit")
    assert result.outline is camberline.Outline.FIT
    assert camberline.WarningCode.NOISY_OUTLINE in {w.code for w in result.warnings}
    assert 0.0 < result.noise < 1e-6
    upper, lower = naca_truth("4412")
    points = checked_points(result.camber, result.chord_fraction)
    assert medial_errors(points, upper, lower, result.chord).max() <= 1e-5


def test_smooth_on_request_keeps_interpolating_measured_points():
    result = camberline.extract_camber(
        scanned(clean_section("cambered", 200), 1e-4, "ordered"), outline="smooth")
    assert result.outline is camberline.Outline.SMOOTH and result.noise == 0.0
    assert result.warnings == ()


def test_crossings_within_the_scatter_are_noise():
    """2,000 points at 1e-4 cross their own polygon (a noisy sharp trailing edge, a densely
    drawn nose): the contour carries the crossing, the fit answers, and the interpolation,
    asked for, is refused as self-intersecting."""
    points = scanned(clean_section("sharp", 2000), 1e-4, "ordered")
    contour = prepare_contour(points)
    assert contour.crossing and contour.noise > 0
    assert camberline.extract_camber(points).outline is camberline.Outline.FIT
    with pytest.raises(camberline.ContourError) as error:
        camberline.extract_camber(points, outline="smooth")
    assert error.value.code == camberline.ErrorCode.SELF_INTERSECTING


@pytest.mark.parametrize("sigma", [0.0, 1e-4])
def test_crossings_larger_than_the_scatter_are_refused(sigma):
    """A section whose upper surface crosses the lower near the trailing edge by 4e-3 chord,
    exact or scattered by 1e-4, is no noisy section."""
    points = scanned(clean_section("sharp", 2000), sigma, "ordered")
    points[1:40, 1] -= 4e-3
    with pytest.raises(camberline.ContourError) as error:
        camberline.extract_camber(points)
    assert error.value.code == camberline.ErrorCode.SELF_INTERSECTING


@pytest.mark.parametrize("code", ["4412", "23015", "0006", "2412"])
@pytest.mark.parametrize("decimals", [5, 6])
@pytest.mark.parametrize("n", [2000, 4000, 10000, 20000])
def test_dense_rounded_files_are_answered(n, decimals, code):
    """NACA sections at up to 20,000 cosine-spaced points written with 5 or 6 decimals (the
    rounding larger than the spacing at the nose; NACA 0006's last stations printed onto
    one point): answered within 1e-4 chord of the analytic section's medial axis. NACA
    23015's camber line bends hard behind its nose: a quadratic fitted there put its
    leading edge 2.4e-3 chord along the nose."""
    result = camberline.extract_camber(rounded_naca(code, n, decimals))
    upper, lower = naca_truth(code)
    points = checked_points(result.camber, result.chord_fraction)
    assert medial_errors(points, upper, lower, result.chord).max() <= 1e-4
    assert result.noise <= 10.0 ** -decimals


def test_a_thick_noisy_nose_keeps_the_quadratic():
    """NACA 0040 from 2,000 points at 5e-4: its camber tangent's stations start 0.35 chord
    behind the nose, farther than they span. The cubic's bend, extrapolated so far, stood
    out of the scatter and put the leading edge 3e-2 chord off; the quadratic keeps it within
    the ends' bound."""
    clean = camberline.extract_camber(camberline.naca("0040", 2000))
    points = camberline.naca("0040", 2000)
    result = camberline.extract_camber(points + np.random.default_rng(0).normal(0.0, 5e-4,
                                                                               points.shape))
    limit = max(ENDS[0] * 5e-4, ENDS[1])
    assert np.hypot(*(result.leading_edge - clean.leading_edge)) <= limit


@pytest.mark.parametrize("n", [2000, 5000])
@pytest.mark.parametrize("code", ["0030", "0040"])
def test_thick_sections_printed_densely_keep_their_leading_edge(code, n):
    """Thick sections printed to 6 decimals, their closest points 2.2 steps apart: an
    interpolation turns with the rounding, and the medial axis with it times the inscribed
    radius. Read as a fit: the leading edge within 1e-4 chord of the exact file's (the
    interpolation put NACA 0040's up to 2.5e-3 chord up the nose), the camber line within
    1e-4 of the analytic medial axis."""
    result = camberline.extract_camber(camberline.naca(code, n).round(6))
    exact = camberline.extract_camber(camberline.naca(code, n))
    assert result.outline is camberline.Outline.FIT
    assert np.hypot(*(result.leading_edge - exact.leading_edge)) <= 1e-4
    upper, lower = naca_truth(code)
    points = checked_points(result.camber, result.chord_fraction)
    assert medial_errors(points, upper, lower, result.chord).max() <= 1e-4


FILES = sorted(SAMPLE.glob("*.dat")) if SAMPLE.is_dir() else []


@pytest.mark.skipif(not FILES, reason=f"{SAMPLE} is absent")
def test_no_uiuc_file_reads_as_measured():
    """Every file of the UIUC sample is design coordinates: its contour's noise is 0, so the
    automatic reading is the smooth one (whose answers test_uiuc.py checks)."""
    noisy = []
    for path in FILES:
        points = camberline.read_dat(camberline.decode_text(path.read_bytes()))
        try:
            contour = prepare_contour(points)
        except camberline.ContourError:
            continue
        if contour.noise > 0:
            noisy.append(path.name)
    assert noisy == []


@pytest.mark.parametrize("sigma", [1e-3, 1.7e-3])
def test_a_sparse_scattered_cloud_is_read_as_measured(sigma):
    """NACA 4412 from 160 points scattered by 1e-3 and 1.7e-3, shuffled, 30 seeds: fewer
    than MIN_MEASURED_POINTS, the cloud was read as design coordinates, through a hull that
    zig-zags round the scattered points, and its ends were taken the wrong way round on 4 and
    6 seeds (a noisy round nose read as a base, the trailing edge as a sharp nose). Where the
    hull turns back and forth round points off it (spikes, which no design file's has), the
    points are measured: read as a fit, the right way round, max camber within 0.005."""
    wrong, measured, camber = [], 0, []
    for seed in range(30):
        rng = np.random.default_rng(seed)
        points = camberline.naca("4412", 160) + rng.normal(0.0, sigma, (160, 2))
        try:
            result = camberline.extract_camber(rng.permutation(points))
        except camberline.ContourError:
            continue
        if np.hypot(*result.leading_edge) > 0.02:
            wrong.append(seed)
            continue
        measured += result.noise > 0
        camber.append(abs(result.max_camber - 0.04))
    assert wrong == ([4] if sigma == 1e-3 else [])  # seed 4's hull has no spike
    assert measured >= 20 and max(camber) < 0.005


@pytest.mark.parametrize("thickness, base", [(0.47, 0.11), (0.48, 0.23)])
@pytest.mark.parametrize("camber", [0.0, 0.02])
@pytest.mark.parametrize("drawn", [0, 3, 8])
def test_thick_flatback_roots_are_answered(thickness, base, camber, drawn):
    """Roots 47-48 % thick with bases of 0.11 and 0.23 chord, the base given without points,
    partly or fully drawn: answered, the leading edge within 2 % chord of the nose (the
    smallest-x point), the line ending on the base's middle, the base's length as
    trailing-edge thickness."""
    ring = flatback_root(thickness, base, camber, drawn=drawn)
    result = camberline.extract_camber(ring)
    upper, lower = ring[0], ring[len(ring) - 1 - drawn]
    nose = ring[np.argmin(ring[:, 0])]
    assert np.hypot(*(result.leading_edge - nose)) <= 0.02
    assert np.hypot(*(result.trailing_edge - (upper + lower) / 2)) <= 1e-3
    assert result.te_thickness == pytest.approx(base, rel=0.01)


def test_printed_step_is_the_coarsest_decimal_lattice():
    points = np.round(camberline.naca("2412", 300), 5)
    assert printed_step(points) == pytest.approx(1e-5)
    assert printed_step(camberline.naca("2412", 300)) == 0.0


@pytest.mark.parametrize("n", [200, 2000, 20000])
def test_scatter_estimate(n):
    """The leave-one-out estimate is within 20 % of the scatter, however dense the points;
    below the measured floor, or from fewer than MIN_MEASURED_POINTS, it is no measurement."""
    ring = prepare_contour(clean_section("cambered", n)).ring
    rng = np.random.default_rng(3)
    assert estimate_noise(ring + rng.normal(0.0, 1e-4, ring.shape)) / 1e-4 == pytest.approx(
        1.0, abs=0.2)
    assert measured_noise(ring, 0.0) == 0.0
    few = ring[:: int(np.ceil(n / (MIN_MEASURED_POINTS - 50)))]
    assert measured_noise(few + rng.normal(0.0, 1e-4, few.shape), 0.0) == 0.0


def test_fit_outline_keeps_a_sharp_corner():
    """A noisy sharp trailing edge stays sharp in the fit: its tip within 3 scatters of the
    clean tip."""
    contour = prepare_contour(scanned(clean_section("sharp", 2000), 1e-4, "ordered"))
    fitted = fit_outline(contour.ring, contour.noise, contour.open_gap)
    tip = contour.frame.to_input(fitted)[np.argmax(contour.frame.to_input(fitted)[:, 0])]
    assert np.hypot(*(tip - [1.0, 0.0])) <= 3e-4


def test_order_cloud_follows_the_outline():
    """A shuffled noisy cloud ordered round its outline: consecutive points never jump
    across the section."""
    points = scanned(clean_section("thick", 2000), 1e-4, "shuffled")
    ordered = order_cloud(points)
    assert ordered is not None and len(ordered) == len(points)
    jumps = np.hypot(*np.diff(ordered, axis=0).T)
    assert jumps.max() <= 0.05


@pytest.mark.parametrize(("code", "seed", "shuffled"), [("0012", 105, False),
                                                        ("2412", 107, True),
                                                        ("4412", 107, True)])
def test_a_noisy_round_nose_is_no_corner(code, seed, shuffled):
    """2,000 points scattered by 5e-4 where the scatter turned the lines through the points
    near the nose just past four times its spread, on top of the nose's own bend: they were
    read as a corner there (warned sparse_nose, leading-edge radius 0), the leading edge up to
    6.8 times the ends' bound off (1.4e-2 chord, NACA 0012)."""
    clean = camberline.extract_camber(camberline.naca(code, 2000))
    rng = np.random.default_rng(seed)
    points = camberline.naca(code, 2000) + rng.normal(0.0, 5e-4, (2000, 2))
    result = camberline.extract_camber(rng.permutation(points) if shuffled else points)
    assert "sparse_nose" not in [warning.code for warning in result.warnings]
    assert result.le_radius == pytest.approx(clean.le_radius, rel=0.5)
    limit = max(ENDS[0] * 5e-4, ENDS[1])
    assert np.hypot(*(result.leading_edge - clean.leading_edge)) <= limit


@pytest.mark.parametrize("sigma", [2e-4, 5e-4])
@pytest.mark.parametrize("code", ["23015", "23012", "4424", "0024"])
def test_a_noisy_nose_keeps_its_leading_edge(code, sigma):
    """Scattered points above the cubic's threshold: the camber tangent from the cubic where
    the camber line bends hard near the nose (the 230 series), from the quadratic where the
    cubic would only follow the scatter (thick sections); either way the leading edge within
    half the ends' bound of the clean section's."""
    clean = camberline.extract_camber(camberline.naca(code, 2000))
    points = camberline.naca(code, 2000)
    result = camberline.extract_camber(points + np.random.default_rng(0).normal(0.0, sigma,
                                                                               points.shape))
    limit = max(ENDS[0] * sigma, ENDS[1])
    assert np.hypot(*(result.leading_edge - clean.leading_edge)) <= 0.5 * limit
