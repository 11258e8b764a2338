"""Accuracy and behaviour of the whole pipeline on analytic NACA sections."""

from __future__ import annotations

import functools
import zlib

import numpy as np
import pytest

import camberline
from camberline.naca import mean_line
from support.blades import circular_arc, round_edged_blade
from support.truth import medial_error, naca_medial_camber, naca_sides, naca_truth

SECTIONS = ["0006", "0012", "2412", "4412", "4424", "6409", "9612", "2408", "23012", "23018"]
SAMPLINGS = ["30 cosine", "100 cosine", "80 uniform", "80 quadratic"]
"""Points per side and how they are spaced along the chord."""
TRANSFORMS = ["plain", "reversed", "rotated", "mirrored", "shuffled"]

END_TOL = 1e-3  # chord, leading and trailing edge
CAMBER_TOL = 1e-3  # chord, max camber value
POSITION_TOL = 0.01  # chord, max camber position


def medial_tolerance(sampling: str) -> float:
    """Chords, at the camber line's vertices and segment midpoints over 5-95 % chord."""
    return 1e-5 if int(sampling.split()[0]) >= 100 else 1e-4


def analytic_max_camber(code: str) -> tuple[float, float]:
    x = np.linspace(0.0, 1.0, 200_001)
    yc, _ = mean_line(code, x)
    i = int(np.argmax(np.abs(yc)))
    return float(yc[i]), float(x[i])


def sampled(code: str, sampling: str) -> np.ndarray:
    """The section's points in Selig order for one of :data:`SAMPLINGS`."""
    count, spacing = sampling.split()
    if spacing == "uniform":
        return camberline.naca(code, 2 * int(count), spacing="uniform")
    if spacing == "cosine":
        return camberline.naca(code, 2 * int(count) - 1)
    x = np.linspace(0.0, 1.0, int(count)) ** 2  # clustered quadratically at the nose
    upper, lower = camberline.naca_surfaces(code, x)
    return np.concatenate([upper[::-1], lower[1:]])


@functools.cache
def truth(code: str) -> tuple[np.ndarray, np.ndarray]:
    return naca_truth(code)


@functools.cache
def medial_camber(code: str) -> tuple[float, float]:
    return naca_medial_camber(code)


def transform(kind: str, seed: int) -> tuple[np.ndarray, float, np.ndarray, bool]:
    """A similarity (rotation, scale, offset) or mirror for a case: matrix, scale, offset,
    and whether it mirrors."""
    rng = np.random.default_rng(seed)
    if kind == "rotated":
        angle = rng.uniform(-np.pi, np.pi)
        c, s = np.cos(angle), np.sin(angle)
        return np.array([[c, -s], [s, c]]), 10 ** rng.uniform(-3, 4), rng.uniform(-50, 50, 2), False
    if kind == "mirrored":
        return np.diag([-1.0, 1.0]), 1.0, np.zeros(2), True
    return np.eye(2), 1.0, np.zeros(2), False


def apply(points: np.ndarray, matrix: np.ndarray, scale: float, offset: np.ndarray) -> np.ndarray:
    return offset + scale * points @ matrix.T


@pytest.mark.parametrize("transform_kind", TRANSFORMS)
@pytest.mark.parametrize("sampling", SAMPLINGS)
@pytest.mark.parametrize("code", SECTIONS)
def test_naca_accuracy(code: str, sampling: str, transform_kind: str) -> None:
    """Against the analytic section (the smooth reading's ground truth): on its medial axis
    at the camber line's vertices and segment midpoints, the analytic edges, max camber."""
    seed = zlib.crc32(f"{code} {sampling} {transform_kind}".encode())  # stable across runs
    matrix, scale, offset, mirrors = transform(transform_kind, seed)
    points = apply(sampled(code, sampling), matrix, scale, offset)
    if transform_kind == "reversed":
        points = points[::-1]
    if transform_kind == "shuffled":
        points = points[np.random.default_rng(seed).permutation(len(points))]

    result = camberline.extract_camber(points)

    upper, lower = (apply(side, matrix, scale, offset) for side in truth(code))
    assert medial_error(result, upper, lower) <= medial_tolerance(sampling)
    leading, trailing = apply(np.array([[0.0, 0.0], [1.0, 0.0]]), matrix, scale, offset)
    assert np.hypot(*(result.leading_edge - leading)) <= END_TOL * scale
    assert np.hypot(*(result.trailing_edge - trailing)) <= END_TOL * scale
    assert np.allclose(result.camber[0], result.leading_edge)
    assert np.allclose(result.camber[-1], result.trailing_edge)
    assert result.chord == pytest.approx(scale, rel=END_TOL)
    value, at = medial_camber(code)
    assert (-1 if mirrors else 1) * result.max_camber == pytest.approx(value, abs=CAMBER_TOL)
    if code[0] != "0":  # a symmetric section's camber has no crest to place
        assert result.max_camber_at == pytest.approx(at, abs=POSITION_TOL)
    assert result.max_thickness == pytest.approx(int(code[-2:]) / 100, abs=2e-3)
    assert result.input_kind == ("point_cloud" if transform_kind == "shuffled" else "ordered")


@pytest.mark.parametrize(("code", "n"), [("7218", 160), ("7218", 400), ("23018", 400)])
def test_steep_nose_on_uniform_spacing(code: str, n: int) -> None:
    """The camber line meets these noses at 30-35 degrees and uniform stations put a vertex
    ahead of (0, 0): the polygon reading's leading edge is the nose vertex, (0, 0). The
    smooth reading's is within 0.4 % chord of it: NACA 7218's camber line leaves the nose at
    35 degrees, and its tangent, fitted behind a nose sampled every 1.25 % chord, turns the
    chord enough to read the max camber 2.5e-3 low (a known shortfall; NACA 23018 is within
    1e-3)."""
    points = camberline.naca(code, n, spacing="uniform")
    value = analytic_max_camber(code)[0]
    polygon = camberline.extract_camber(points, outline="polygon")
    assert np.hypot(*polygon.leading_edge) <= 1e-12
    assert polygon.max_camber == pytest.approx(value, abs=CAMBER_TOL)
    smooth = camberline.extract_camber(points)
    assert np.hypot(*smooth.leading_edge) <= 4e-3
    assert smooth.max_camber == pytest.approx(value, abs=CAMBER_TOL if code == "23018" else 3e-3)


@pytest.mark.parametrize("n", [60, 100, 200])
def test_a_teardrop_is_gridded_along_its_chord(n: int) -> None:
    """NACA 0080 with an open trailing edge: its minimum-area box lies across the chord, and
    on a grid along that box the heat equation's ridge ran to the upper surface (max camber
    0.21-0.23 at these counts)."""
    points = camberline.naca("0080", n, closed_te=False)
    fmm, heat = (camberline.extract_camber(points, method=method) for method in ("fmm", "heat"))
    assert heat.max_camber == pytest.approx(fmm.max_camber, abs=1e-6)
    assert abs(heat.max_camber) <= 2e-4  # symmetric
    assert np.hypot(*heat.leading_edge) <= 1e-3
    assert np.hypot(*(heat.trailing_edge - [1.0, 0.0])) <= 1e-3


@pytest.mark.parametrize("code", SECTIONS)
def test_heat_agrees_with_fmm(code: str) -> None:
    """The grid only guides the refinement: both methods give the same line (the same
    stations when they are asked for) and the same max camber to 1e-4 chord."""
    points = camberline.naca(code, 160)
    fmm = camberline.extract_camber(points, method="fmm", n_points=101)
    heat = camberline.extract_camber(points, method="heat", n_points=101)
    assert heat.method == "heat"
    assert np.array_equal(fmm.chord_fraction, heat.chord_fraction)
    assert np.max(np.abs(fmm.camber - heat.camber)) / fmm.chord <= 1e-6
    assert heat.max_camber == pytest.approx(fmm.max_camber, abs=1e-4)


def test_plain_recipe_is_the_papers_cell_accuracy() -> None:
    upper, lower = naca_sides("4412", 160, "cosine")
    points = camberline.naca("4412", 160)
    plain = camberline.extract_camber(points, plain=True, resolution=128)
    refined = camberline.extract_camber(points, resolution=128, outline="polygon")
    h = 1 / 128  # the section's box is about one chord long
    plain_error = medial_error(plain, upper, lower, 0.1, 0.9, midpoints=False)
    assert plain.plain and not refined.plain
    assert plain_error <= h  # about one cell, as the paper reports
    assert medial_error(refined, upper, lower, 0.1, 0.9, midpoints=False) <= 1e-9 < plain_error
    # The ridge cells' centres: each plain camber point sits on a grid cell centre.
    grid = plain.fields.grid
    local = grid.frame.to_local(plain.camber)
    offsets = (local - grid.origin) / grid.spacing
    assert np.allclose(offsets, np.round(offsets), atol=1e-6)


@pytest.mark.parametrize("code", ["0012", "4412", "23018"])
def test_plain_recipe_fits_the_nose_circle(code: str) -> None:
    """The plain recipe's leading-edge radius is a circle through the polygon's vertices
    round its nose: near the nominal 1.1019 t^2 (it was once fitted at the parameter equal
    to the vertex's index, 1.3 chords for NACA 4412)."""
    nominal = 1.1019 * (int(code[-2:]) / 100) ** 2
    plain = camberline.extract_camber(camberline.naca(code), plain=True)
    assert plain.le_radius == pytest.approx(nominal, rel=0.25)


def test_thickness_distribution_matches_inscribed_circles() -> None:
    points = camberline.naca("0012", 201)  # odd: both surfaces at the same stations, symmetric
    result = camberline.extract_camber(points)
    x = result.chord_fraction[1:-1]
    # Symmetric section: camber on the chord, inscribed radius at x is the distance from
    # (x, 0) to the surface, a little under the half-thickness y_t(x).
    upper, _ = naca_truth("0012")  # the smooth section's surface
    half = np.interp(x, upper[::-1, 0], upper[::-1, 1])
    assert np.all(result.thickness[1:-1] <= 2 * half + 1e-7)
    assert np.max(np.abs(result.camber[1:-1, 1])) <= 1e-9
    assert result.max_thickness == pytest.approx(0.12, abs=2e-4)
    assert result.max_thickness_at == pytest.approx(0.30, abs=0.02)
    assert result.le_radius == pytest.approx(1.1019 * 0.12**2, rel=0.08)
    assert result.te_thickness == 0.0


def test_open_trailing_edge_ends_at_its_midpoint() -> None:
    points = camberline.naca("2412", 120, closed_te=False)  # -0.1015: a finite TE gap
    result = camberline.extract_camber(points)
    assert result.trailing_edge == pytest.approx((points[0] + points[-1]) / 2, abs=1e-12)
    assert result.te_thickness == pytest.approx(np.hypot(*(points[0] - points[-1])), rel=1e-3)
    assert result.thickness[-1] == pytest.approx(result.te_thickness)


def test_blunt_flat_back_trailing_edge() -> None:
    points = camberline.naca("0012", 120, closed_te=False)
    base = np.linspace(points[-1], points[0], 6)[1:-1]  # a drawn flat back, closed outline
    result = camberline.extract_camber(np.concatenate([points, base]))
    assert result.trailing_edge == pytest.approx((points[0] + points[-1]) / 2, abs=1e-9)
    assert result.te_thickness == pytest.approx(points[0, 1] - points[-1, 1], rel=1e-6)


def test_start_anywhere_and_duplicates_give_the_same_line() -> None:
    points = camberline.naca("4412", 120)
    reference = camberline.extract_camber(points)
    rolled = np.roll(points[:-1], 37, axis=0)  # drop the closing copy, start mid-surface
    doubled = np.repeat(rolled, 2, axis=0)
    for variant in (rolled, doubled):
        result = camberline.extract_camber(variant)
        assert np.max(np.abs(result.camber - reference.camber)) <= 1e-9
        assert result.points_used == len(points) - 1


def test_uneven_spacing_and_many_points() -> None:
    rng = np.random.default_rng(3)
    x = np.sort(np.concatenate([[0.0, 1.0], rng.uniform(0, 1, 2498) ** 2]))
    upper, lower = camberline.naca_surfaces("4412", x)
    points = np.concatenate([upper[::-1], lower[1:]])
    result = camberline.extract_camber(points)
    assert len(points) == 4999
    assert medial_error(result, upper[::-1], lower) <= 1e-4
    assert result.max_camber == pytest.approx(0.04, abs=CAMBER_TOL)


@pytest.mark.parametrize("count", [2001, 20001])
def test_dense_outline_is_read_through_fewer_points(count: int) -> None:
    """A dense outline is read through as few of its points as keep its smooth reading to
    1e-8: the line is as close to the analytic section's as a 200-point one's is, and the
    answer still reports every point."""
    upper, lower = truth("4412")
    dense = camberline.extract_camber(camberline.naca("4412", count))
    sparse = camberline.extract_camber(camberline.naca("4412", 201))
    assert dense.points_used == len(dense.contour) == count - 1
    error = medial_error(dense, upper, lower)
    assert error <= 1e-5
    assert error <= 2 * medial_error(sparse, upper, lower) + 1e-7
    assert dense.max_camber == pytest.approx(medial_camber("4412")[0], abs=1e-5)
    assert np.hypot(*dense.leading_edge) <= 1e-4
    assert dense.warnings == ()


def test_dense_blade_keeps_its_edge_circles() -> None:
    """A thinned outline keeps a dozen points or more on a 120-degree edge circle, so a dense
    blade's edges are still read as drawn circles: ends as close to the blade's as on 600."""
    arc = circular_arc(30.0, -30.0)
    for count in (600, 6000):
        blade = round_edged_blade(arc, le_radius=0.02, te_radius=0.01, le_wedge_deg=20,
                                  te_wedge_deg=8, max_thickness=0.1, n=count)
        result = camberline.extract_camber(blade.outline)
        assert np.hypot(*(result.leading_edge - blade.leading_edge)) <= 2e-6
        assert np.hypot(*(result.trailing_edge - blade.trailing_edge)) <= 2e-6


def test_dense_symmetric_round_ended_section_has_no_camber() -> None:
    """Thinning keeps what a symmetric outline's ends are read from: a dense round-ended
    section, symmetric about its chord, has its trailing edge on the axis and no camber."""
    t = np.linspace(0.0, 2 * np.pi, 3000, endpoint=False)
    points = np.column_stack([0.5 + 0.5 * np.cos(t), 0.08 * np.sin(t) * (1 + 0.3 * np.cos(t))])
    result = camberline.extract_camber(points)
    # (Read off its unevenly thinned points, the tail's edge sat 3e-4 chord off the axis.)
    assert abs(result.trailing_edge[1]) <= 1e-6 and abs(result.leading_edge[1]) <= 1e-6
    assert abs(result.max_camber) <= 1e-6


@pytest.mark.parametrize("scale", [1e-300, 1e-3, 1e4, 1e300])
def test_extreme_scales(scale: float) -> None:
    points = camberline.naca("4412", 100)
    result = camberline.extract_camber(points * scale)
    assert result.chord == pytest.approx(scale, rel=1e-3)
    assert result.max_camber == pytest.approx(0.04, abs=CAMBER_TOL)
    assert np.all(np.isfinite(result.camber))


def test_result_is_frozen() -> None:
    result = camberline.extract_camber(camberline.naca("2412", 60))
    with pytest.raises(AttributeError):
        result.chord = 2.0  # type: ignore[misc]
    with pytest.raises(ValueError, match="read-only"):
        result.camber[0, 0] = 1.0
    with pytest.raises(TypeError):
        result.timings_ms["grid"] = 0.0  # type: ignore[index]


@pytest.mark.parametrize("code", ["2412", "0060", "23015"])
@pytest.mark.parametrize("n_points", [3, 5, 11])
def test_the_parameters_do_not_depend_on_how_many_points_are_asked_for(
        code: str, n_points: int) -> None:
    """A few cosine stations miss the crests (five read a NACA 2412 as 15 % thick): the
    parameters are the line's solved to its tolerance, and the points asked for lie on it."""
    points = camberline.naca(code, 100)
    full = camberline.extract_camber(points)
    few = camberline.extract_camber(points, n_points=n_points)
    assert len(few.camber) == n_points
    for name in ("max_camber", "max_camber_at", "max_thickness", "max_thickness_at"):
        assert getattr(few, name) == getattr(full, name)
    # (Off the nose, where reading the full line between its points is exact enough: its
    # points keep its height straight, not its thickness.)
    aft = few.chord_fraction >= 0.05
    at = camberline.sample_stations(full, few.chord_fraction[aft])
    np.testing.assert_allclose(few.camber[aft], at.camber, rtol=0, atol=1e-5)


def test_result_reports_fields_and_timings() -> None:
    result = camberline.extract_camber(camberline.naca("4412", 100), n_points=51)
    fields = result.fields
    assert len(result.camber) == 51
    assert fields.distance.shape == fields.grid.shape == fields.ridge_mask.shape
    assert fields.gradient.shape == (2, *fields.grid.shape)
    assert fields.ridge_mask.sum() >= len(fields.ridge) > 0.5 * result.resolution
    # The distance field's maximum is the largest inscribed radius, in grid units.
    radius = fields.distance.max() * fields.grid.frame.scale / result.chord
    assert 2 * radius == pytest.approx(result.max_thickness, abs=2 / result.resolution)
    stages = ["contour", "frame", "grid", "distance", "ridge", "chain", "edges", "refine",
              "parameters"]
    assert list(result.timings_ms) == stages
    assert all(t >= 0 for t in result.timings_ms.values())


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"method": "spline"}, "method"),
        ({"resolution": 0}, "resolution"),
        ({"resolution": 10**9}, "resolution"),
        ({"resolution": 64.5}, "resolution"),
        ({"resolution": True}, "resolution"),
        ({"n_points": 2}, "n_points"),
        ({"convention": "xfoil"}, "convention"),
    ],
)
def test_bad_options(options: dict, message: str) -> None:
    with pytest.raises(camberline.OptionError, match=message) as info:
        camberline.extract_camber(camberline.naca("0012", 60), **options)
    assert info.value.code == "invalid_option"


def test_chord_normal_convention_is_the_mean_of_the_surfaces() -> None:
    upper, lower = naca_sides("4412", 160, "cosine")
    # The polygon reading, whose cuts are those of the points' polygon (the smooth reading
    # cuts the same polygon: only its leading edge differs).
    medial = camberline.extract_camber(camberline.naca("4412", 160), outline="polygon")
    result = camberline.extract_camber(camberline.naca("4412", 160), convention="chord-normal",
                                       outline="polygon")
    assert result.convention == "chord-normal" and medial.convention == "medial"
    # Same edges, so the same chord frame: the input's own (LE at 0, TE at 1).
    assert np.array_equal(result.leading_edge, medial.leading_edge)
    x = result.chord_fraction[1:-1]
    top = np.interp(x, upper[::-1, 0], upper[::-1, 1])
    bottom = np.interp(x, lower[:, 0], lower[:, 1])
    near_nose = x < 0.01  # the nose curls back over x < 0: interp of a non-graph is off
    assert result.camber[1:-1, 1][~near_nose] == pytest.approx(
        ((top + bottom) / 2)[~near_nose], abs=1e-12)
    assert result.thickness[1:-1][~near_nose] == pytest.approx((top - bottom)[~near_nose],
                                                             abs=1e-12)
    assert result.max_camber == pytest.approx(0.04, abs=CAMBER_TOL)
    # A cut normal to the chord is longer than the inscribed diameter on a cambered section.
    assert result.max_thickness >= medial.max_thickness


def test_max_camber_of_a_kinked_line_is_its_vertex() -> None:
    """The polygon's chord-normal line bends at every vertex's station: its crest is one of
    its points, where a parabola through three of them would overshoot the line."""
    result = camberline.extract_camber(camberline.naca("4412", 30), convention="chord-normal",
                                       outline="polygon")
    chord = result.trailing_edge - result.leading_edge
    away = result.camber - result.leading_edge
    height = (chord[0] * away[:, 1] - chord[1] * away[:, 0]) / np.dot(chord, chord)
    assert result.max_camber == height.max()
    assert result.max_camber_at == result.chord_fraction[np.argmax(height)]


def test_plain_recipe_has_no_chord_normal_variant() -> None:
    with pytest.raises(camberline.OptionError, match="plain"):
        camberline.extract_camber(camberline.naca("4412", 60), plain=True,
                                  convention="chord-normal")


def test_too_coarse_grid_is_unresolved() -> None:
    thin = camberline.naca("0006", 100) * [1.0, 0.05]  # 0.3 % thick
    with pytest.raises(camberline.ContourError) as info:
        camberline.extract_camber(thin, resolution=16)
    assert info.value.code == "unresolved"


def test_admit_sees_the_grid_before_any_field_and_may_refuse() -> None:
    plans: list[camberline.GridPlan] = []
    result = camberline.extract_camber(camberline.naca("0012", 120), resolution=256,
                                       admit=plans.append)
    (plan,) = plans
    assert plan.shape == result.fields.grid.shape and plan.resolution == 256
    assert plan.points == result.points_used and plan.cells == result.fields.distance.size
    # The box is the section's thickness (12 %) in cells, with the box length 1.
    assert plan.across == pytest.approx(0.12 * 256 * result.chord / result.fields.grid.frame.scale,
                                        rel=0.02)

    class RefusedError(Exception):
        pass

    def refuse(_: camberline.GridPlan) -> None:
        raise RefusedError

    with pytest.raises(RefusedError):
        camberline.extract_camber(camberline.naca("0012", 120), admit=refuse)
