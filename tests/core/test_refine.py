"""Tests for camberline.refine: points equidistant from the two sides on chord-normal lines."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from camberline.edges import TrailingEdge, split_sides
from camberline.naca import naca_surfaces
from camberline.options import Outline
from camberline.outline import Side, read_outline
from camberline.refine import TOLERANCE, chord_normal_points, medial_points, until_straight
from camberline.spacing import cosine_spacing

# The iteration stops when |d_a - d_b| <= TOLERANCE (1e-12); the difference falls at a rate
# |d/dy (d_a - d_b)| ~ 2 cos(angle of the sides) ~ 2 near y = 0, so the height is within
# TOLERANCE / 2 of the root (less for a symmetric shape, whose root is y = 0 exactly).
HEIGHT_TOL = 1e-12


def polygon_sides(upper: np.ndarray, lower: np.ndarray) -> tuple[Side, Side]:
    """The two sides (LE -> TE polylines sharing both ends) as the pipeline hands them to
    :func:`medial_points`: the polygon reading of the ring they bound, split at the leading
    and trailing edge."""
    ring = np.concatenate([upper[::-1], lower[1:-1]])
    curve = read_outline(ring, Outline.POLYGON)
    leading = curve.knots[len(upper) - 1]
    return split_sides(curve, (leading, leading), TrailingEdge(point=ring[0], corners=(0, 0)))


def lens(thickness: float, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, float, float]:
    """Symmetric biconvex lens on the chord [0, 1]: two circular arcs of radius rho whose
    centres are at (0.5, -+a); sides (LE -> TE), ring, rho and a."""
    rho = (0.25 + (thickness / 2) ** 2) / thickness
    a = rho - thickness / 2
    half = np.arcsin(0.5 / rho)
    theta = np.linspace(-half, half, n)
    upper = np.column_stack([0.5 + rho * np.sin(theta), -a + rho * np.cos(theta)])
    upper[[0, -1]] = [[0.0, 0.0], [1.0, 0.0]]  # exactly on the chord
    lower = upper * [1.0, -1.0]
    ring = np.concatenate([upper[::-1], lower[1:-1]])
    return upper, lower, ring, rho, a


def test_lens_medial_axis_and_inscribed_radius() -> None:
    """The medial axis of the lens is the chord, y = 0, and the inscribed circle at (x, 0)
    touches the upper arc along the line from its centre: radius rho - |(x, 0) - centre|.
    The sides are 2000-edge polygons inscribed in the arcs, whose chords lie inside by at
    most the sagitta rho (1 - cos(dtheta / 2)) ~ 1.3e-8."""
    upper, lower, ring, rho, a = lens(0.1, 2001)
    xs = np.linspace(0.02, 0.98, 49)
    medial = medial_points(xs, np.full_like(xs, 0.01), ring, *polygon_sides(upper, lower))
    assert np.max(np.abs(medial.y)) <= HEIGHT_TOL
    exact = rho - np.hypot(xs - 0.5, a)
    dtheta = 2 * np.arcsin(0.5 / rho) / 2000
    sagitta = rho * (1 - np.cos(dtheta / 2))
    assert np.all(medial.radius <= exact + 1e-15)  # inscribed polygon: never farther out
    assert np.max(exact - medial.radius) <= sagitta + 1e-15
    # And exactly the distance to the polygonal sides.
    points = shapely.points(xs, medial.y)
    np.testing.assert_allclose(medial.radius, shapely.distance(shapely.LineString(upper), points),
                               rtol=0, atol=1e-12)


def test_ellipse_inscribed_radius() -> None:
    """Ellipse with semi-axes a = 0.5, b = 0.1 on the chord [0, 1]: its medial axis is
    |x - 0.5| <= (a^2 - b^2) / a on y = 0, and the inscribed radius at distance x0 from the
    centre is b sqrt(1 - x0^2 / (a^2 - b^2)). The 4000-gon lies inside the ellipse by at
    most its largest edge's sagitta, measured below."""
    a, b, n = 0.5, 0.1, 4000
    t = np.linspace(np.pi, 0.0, n // 2 + 1)  # LE (t = pi) -> TE (t = 0)
    upper = np.column_stack([0.5 + a * np.cos(t), b * np.sin(t)])
    upper[[0, -1]] = [[0.0, 0.0], [1.0, 0.0]]
    lower = upper * [1.0, -1.0]
    ring = np.concatenate([upper[::-1], lower[1:-1]])
    xs = np.linspace(0.05, 0.95, 37)  # |x0| <= 0.45 < 0.48: on the medial axis
    medial = medial_points(xs, np.zeros_like(xs), ring, *polygon_sides(upper, lower))
    assert np.max(np.abs(medial.y)) <= HEIGHT_TOL
    x0 = xs - 0.5
    exact = b * np.sqrt(1 - x0**2 / (a * a - b * b))
    # Sagitta of every edge: the largest distance from the arc it cuts off to its line,
    # sampled at 20 points along each arc.
    start, end = upper[:-1], upper[1:]
    between = t[:-1, None] + np.linspace(0.0, 1.0, 21) * (t[1:] - t[:-1])[:, None]
    arc = np.stack([0.5 + a * np.cos(between), b * np.sin(between)], axis=-1)
    chord = (end - start)[:, None, :]
    offset = arc - start[:, None, :]
    cross = chord[..., 0] * offset[..., 1] - chord[..., 1] * offset[..., 0]
    deviation = np.max(np.abs(cross) / np.hypot(chord[..., 0], chord[..., 1]))
    assert deviation < 1e-6
    assert np.max(np.abs(medial.radius - exact)) <= deviation + 1e-15


def naca_4412() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Upper and lower sides (LE -> TE, sharp shared trailing edge) and the ring."""
    upper, lower = naca_surfaces("4412", cosine_spacing(101))
    ring = np.concatenate([upper[::-1], lower[1:-1]])
    return upper, lower, ring


def assert_equidistant(xs: np.ndarray, y: np.ndarray, radius: np.ndarray,
                       upper: np.ndarray, lower: np.ndarray) -> None:
    """Independent check with shapely: both sides at the same distance, that distance the
    radius; the chord-normal slope of d_a - d_b is O(1), so 1e-12 in f is ~1e-12 in both."""
    points = shapely.points(xs, y)
    d_upper = shapely.distance(shapely.LineString(upper), points)
    d_lower = shapely.distance(shapely.LineString(lower), points)
    assert np.max(np.abs(d_upper - d_lower)) <= 1e-10
    np.testing.assert_allclose(radius, d_upper, rtol=0, atol=1e-10)


def test_naca_4412_equidistant() -> None:
    upper, lower, ring = naca_4412()
    xs = cosine_spacing(41)[1:-1]
    medial = medial_points(xs, np.zeros_like(xs), ring, *polygon_sides(upper, lower))
    assert np.all(np.isfinite(medial.y))
    assert_equidistant(xs, medial.y, medial.radius, upper, lower)
    assert np.all(shapely.contains_xy(shapely.Polygon(ring), xs, medial.y))
    # Cambered: the medial axis rises well above the chord mid-section (max camber 4 %).
    assert medial.y.max() == pytest.approx(0.04, abs=2e-3)


@pytest.mark.parametrize("guess", [1.0, -3.0, 0.2])
def test_guess_outside_outline_converges(guess: float) -> None:
    """A guess above, below or otherwise outside the section starts from the middle of the
    interior interval and reaches the same points."""
    upper, lower, ring = naca_4412()
    xs = cosine_spacing(41)[1:-1]
    reference = medial_points(xs, np.zeros_like(xs), ring, *polygon_sides(upper, lower))
    medial = medial_points(xs, np.full_like(xs, guess), ring, *polygon_sides(upper, lower))
    assert_equidistant(xs, medial.y, medial.radius, upper, lower)
    # Both are roots within TOLERANCE / slope of the same equidistant point.
    np.testing.assert_allclose(medial.y, reference.y, rtol=0, atol=2 * TOLERANCE)


def test_a_guess_within_enough_is_settled_by_one_newton_step() -> None:
    """Stations whose first Newton step is shorter than ``enough`` come back as that step's
    estimate (radius NaN), good to its square; a guess farther off, or ``enough`` zero, is
    solved to the tolerance as before."""
    upper, lower, ring = naca_4412()
    xs = cosine_spacing(41)[1:-1]
    exact = medial_points(xs, np.zeros_like(xs), ring, *polygon_sides(upper, lower))
    near = exact.y + 1e-6 * np.cos(7 * xs)  # within the line's tolerance
    enough = np.where(np.arange(len(xs)) % 2 == 0, 2e-6, 0.0)  # even stations only checked
    found = medial_points(xs, near, ring, *polygon_sides(upper, lower), enough)
    estimated = np.isnan(found.radius)
    assert estimated[1::2].sum() == 0 and estimated[::2].mean() > 0.8
    np.testing.assert_allclose(found.y, exact.y, rtol=0, atol=1e-11)
    np.testing.assert_allclose(found.radius[~estimated], exact.radius[~estimated], rtol=0,
                               atol=1e-11)
    far = medial_points(xs, exact.y + 1e-4, ring, *polygon_sides(upper, lower),
                        np.full_like(xs, 2e-6))
    assert not np.isnan(far.radius).any()
    np.testing.assert_allclose(far.y, exact.y, rtol=0, atol=2 * TOLERANCE)


def test_station_outside_outline_is_nan() -> None:
    upper, lower, ring = naca_4412()
    xs = np.array([-0.1, 0.3, 1.2, 5.0])
    medial = medial_points(xs, np.zeros_like(xs), ring, *polygon_sides(upper, lower))
    assert np.isnan(medial.y[[0, 2, 3]]).all() and np.isnan(medial.radius[[0, 2, 3]]).all()
    assert np.isfinite(medial.y[1]) and np.isfinite(medial.radius[1])
    assert_equidistant(xs[1:2], medial.y[1:2], medial.radius[1:2], upper, lower)


def test_stations_and_guesses_of_different_lengths_are_refused() -> None:
    """The compiled loops read a guess per station unchecked: a short guess is an error, not
    an answer made of whatever lies past its end."""
    upper, lower, ring = naca_4412()
    with pytest.raises(ValueError, match="guesses"):
        medial_points(np.array([0.2, 0.5, 0.8]), np.zeros(2), ring, *polygon_sides(upper, lower))
    with pytest.raises(ValueError, match="guesses"):
        chord_normal_points(np.array([0.2, 0.5, 0.8]), np.zeros(2), ring)
    height, _ = chord_normal_points([0.5], [0.0], ring)  # lists are arrays
    assert np.isfinite(height).all()


def test_orientation_independent_of_vertex_density() -> None:
    """A thin, strongly cambered section (camber line 0.2 sin(pi x), 2 % thick) whose upper
    side has its vertices crowded at both ends: the upper side's mean vertex height (0.025)
    is below the lower side's (0.12), although the upper side is above the lower one at
    every station. The equidistant points exist (found with a uniformly sampled upper
    side), but every station comes back NaN."""

    def side(x: np.ndarray, s: float) -> np.ndarray:
        return np.column_stack([x, (0.2 + s * 0.01) * np.sin(np.pi * x)])

    ends = np.linspace(0.0, 0.02, 100)
    upper = side(np.r_[ends, np.linspace(0.05, 0.95, 31), 1 - ends[::-1]], +1.0)
    lower = side(np.linspace(0.0, 1.0, 101), -1.0)
    ring = np.concatenate([upper[::-1], lower[1:-1]])
    assert shapely.Polygon(ring).is_valid
    xs = np.array([0.25, 0.5, 0.75])
    medial = medial_points(xs, 0.2 * np.sin(np.pi * xs), ring, *polygon_sides(upper, lower))
    assert np.all(np.isfinite(medial.y))
    assert_equidistant(xs, medial.y, medial.radius, upper, lower)


ENDS = (np.zeros(3), np.array([1.0, 0.0, 0.0]))


def line_solver(line, calls: list[int] | None = None):
    """``solve`` for until_straight from a function of x (NaN where it has no point); counts
    the stations asked for, and checks each guess is the height of the line so far."""

    def solve(xs: np.ndarray, guess: np.ndarray | None, enough: np.ndarray
              ) -> tuple[np.ndarray, np.ndarray]:
        assert guess is None or (guess.shape == xs.shape and np.all(np.isfinite(guess)))
        if calls is not None:
            calls.append(len(xs))
        return line(xs), 2.0 * line(xs)

    return solve


def gaps(x: np.ndarray, y: np.ndarray, line) -> np.ndarray:
    """The polyline's gap from the line at each segment's middle."""
    middle = 0.5 * (x[:-1] + x[1:])
    return np.abs(line(middle) - 0.5 * (y[:-1] + y[1:]))


@pytest.mark.parametrize("tolerance", [1e-4, 2e-6])
def test_until_straight_keeps_every_segment_within_tolerance(tolerance: float) -> None:
    """A smooth line of varying curvature: every segment's middle within the tolerance, the
    values carried along, stations increasing, and no more points than a margin over the
    fewest that could do (the gap of a segment h long is |y''| h^2 / 8)."""
    def line(x: np.ndarray) -> np.ndarray:
        return (0.1 * np.sin(3.0 * x) + 0.05 * x**2) * (1 - x)

    x, y, v = until_straight(line_solver(line), cosine_spacing(17)[1:-1], ENDS, 10_000,
                             tolerance)
    assert np.all(np.diff(x) > 0) and x[0] == 0.0 and x[-1] == 1.0
    np.testing.assert_array_equal(y[1:-1], line(x[1:-1]))
    np.testing.assert_array_equal(v[1:-1], 2.0 * line(x[1:-1]))
    assert gaps(x, y, line).max() <= tolerance
    fine = np.linspace(0.0, 1.0, 100_001)
    curvature = np.abs(np.gradient(np.gradient(line(fine), fine), fine))
    fewest = np.trapezoid(np.sqrt(curvature / (8 * tolerance)), fine)
    assert len(x) <= 2.0 * fewest + 20


def test_until_straight_solves_again_an_estimated_middle_that_joins_the_line() -> None:
    """A solver that answers the stations only checked with an estimate (value NaN, a hair
    off the line): the estimates decide the gaps, and each that joins the line is asked for
    again, so every vertex returned is exact and carries its value."""
    def line(x: np.ndarray) -> np.ndarray:
        return (0.1 * np.sin(3.0 * x) + 0.05 * x**2) * (1 - x)

    asked: list[np.ndarray] = []
    estimated: list[np.ndarray] = []

    def solve(xs: np.ndarray, guess: np.ndarray | None, enough: np.ndarray
              ) -> tuple[np.ndarray, np.ndarray]:
        checked = enough > 0
        asked.append(xs[~checked])
        estimated.append(xs[checked])
        return (line(xs) + np.where(checked, 1e-12, 0.0),
                np.where(checked, np.nan, 2.0 * line(xs)))

    x, y, v = until_straight(solve, cosine_spacing(17)[1:-1], ENDS, 10_000, 2e-6)
    np.testing.assert_array_equal(y[1:-1], line(x[1:-1]))
    np.testing.assert_array_equal(v[1:-1], 2.0 * line(x[1:-1]))
    assert gaps(x, y, line).max() <= 2e-6
    assert np.isin(x[1:-1], np.concatenate(asked)).all()  # none kept from an estimate
    assert np.isin(x, np.concatenate(estimated)).any()  # some middle did join the line


def test_until_straight_puts_a_vertex_on_a_kink() -> None:
    """A line with a kink at x = 0.3 (the medial axis meeting a branch): a vertex lands on
    the kink itself, not a swarm of splits around it."""
    def line(x: np.ndarray) -> np.ndarray:
        return np.where(x < 0.3, 0.2 * x, 0.06 * (1 - x) / 0.7)

    calls: list[int] = []
    x, y, _ = until_straight(line_solver(line, calls), cosine_spacing(9)[1:-1], ENDS, 1000,
                             1e-6)
    assert np.abs(x - 0.3).min() <= 1e-12
    assert gaps(x, y, line).max() <= 1e-6
    assert len(x) <= 20 and len(calls) <= 4


def test_until_straight_drops_stations_without_a_point_and_respects_the_budget() -> None:
    """Stations where the line has no point (NaN) are left out; once the budget is spent no
    segment is split further, and every first station is kept."""
    def line(x: np.ndarray) -> np.ndarray:
        return np.where((x > 0.45) & (x < 0.55), np.nan, x * (1 - x))

    x, y, _ = until_straight(line_solver(line), cosine_spacing(17)[1:-1], ENDS, 10_000, 1e-6)
    assert not np.any((x > 0.45) & (x < 0.55)) and np.all(np.isfinite(y))
    solve = line_solver(lambda x: x * (1 - x))
    x, _, _ = until_straight(solve, cosine_spacing(17)[1:-1], ENDS, 60, 1e-8)
    assert 17 <= len(x) <= 60
    x, _, _ = until_straight(solve, cosine_spacing(17)[1:-1], ENDS, 17, 1e-8)
    np.testing.assert_array_equal(x, cosine_spacing(17))


def test_until_straight_spends_a_budget_too_small_for_the_first_splits() -> None:
    """When no first split fits the budget, the next round's smaller splits still spend it
    (a line with a kink at 0.37, three stations, twelve points at most)."""
    def line(x: np.ndarray) -> np.ndarray:
        return 0.3 * np.abs(x - 0.37) + 0.01 * x**2

    x, _, _ = until_straight(line_solver(line), np.array([1 / 3, 2 / 3]),
                             (np.zeros(3), np.array([1.0, 0.0, 1.0])), 12, 2e-6)
    assert 4 < len(x) <= 12
