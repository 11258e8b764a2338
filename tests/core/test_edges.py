"""Tests for camberline.edges: trailing edge, farthest vertex, circle fit and the split into
sides."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import camberline
from camberline.contour import prepare_contour
from camberline.edges import (
    EndKind,
    SectionEnd,
    TrailingEdge,
    circle_fit,
    farthest_vertex,
    round_edges,
    section_ends,
    split_sides,
    trailing_edge,
)
from camberline.options import Outline
from camberline.outline import Side, find_corners, nearest_points, read_outline
from support import shapes
from support.blades import circular_arc, round_edged_blade
from support.truth import DATA

ALONG = np.array([1.0, 0.0])  # camber direction towards the trailing edge
EXACT = 1e-12  # O(1) coordinates, a few operations each
SIDE_POINTS = 20


def side(y_te: float, bulge: float) -> np.ndarray:
    """Interior vertices of a side from the leading edge (0, 0) to (1, y_te), LE -> TE."""
    x = np.linspace(0.0, 1.0, SIDE_POINTS + 1)[1:-1]
    return np.column_stack([x, y_te * x + bulge * np.sin(np.pi * x)])


def section(base: np.ndarray, y_upper: float = 0.03, y_lower: float = -0.02) -> np.ndarray:
    """Counter-clockwise outline starting at the leading edge (0, 0): lower side, the aft
    ``base`` vertices (lower to upper), upper side back towards the nose."""
    lower, upper = side(y_lower, -0.05), side(y_upper, 0.07)[::-1]
    return np.concatenate([[[0.0, 0.0]], lower, base, upper])


def tail(ring: np.ndarray, direction: np.ndarray = ALONG) -> SectionEnd:
    """The tail as :func:`section_ends` reads it, from a chain ending at x = 0.9."""
    chain = np.column_stack([np.linspace(0.1, 0.9, 9), np.full(9, 0.005)])
    return section_ends(ring, find_corners(ring), chain, np.full(9, 0.02), 0.05)[1]


def tilted(end: SectionEnd, direction: np.ndarray) -> SectionEnd:
    return SectionEnd(end.kind, end.corners, end.point, direction, end.radius, end.angle,
                      end.width)


def flat_back() -> tuple[np.ndarray, int, int]:
    """Section with a flat vertical base of five vertices at x = 1; its corner indices."""
    base = np.column_stack([np.ones(5), np.linspace(-0.02, 0.03, 5)])
    ring = section(base)
    first = SIDE_POINTS  # LE + (SIDE_POINTS - 1) lower vertices come before the base
    return ring, first, first + 4


def test_sharp_wedge_tip() -> None:
    ring = section(np.array([[1.0, 0.0]]), y_upper=0.0, y_lower=0.0)
    tip = SIDE_POINTS
    end = tail(ring)
    assert end.kind is EndKind.SHARP
    for angle in (0.0, 10.0, -15.0):  # any direction within the wedge finds the tip
        t = np.radians(angle)
        te = trailing_edge(ring, tilted(end, np.array([np.cos(t), np.sin(t)])))
        assert te.corners == (tip, tip)
        np.testing.assert_array_equal(te.point, [1.0, 0.0])
    te.point[0] = 5.0  # the point is a copy, not a view of the ring
    assert ring[tip, 0] == 1.0


def test_flat_back_base() -> None:
    """A blunt base: the steep edges at the aft end from corner to corner; the point is the
    midpoint of the corners, which lies on the flat base."""
    ring, first, last = flat_back()
    end = tail(ring)
    assert end.kind is EndKind.BASE and end.width == pytest.approx(0.05)
    te = trailing_edge(ring, end)
    assert te.corners == (first, last)
    np.testing.assert_allclose(te.point, [1.0, 0.005], rtol=0, atol=EXACT)
    # Tilting the camber direction keeps the same base and its middle.
    for angle in (-20.0, -5.0, 5.0, 20.0):
        t = np.radians(angle)
        other = trailing_edge(ring, tilted(end, np.array([np.cos(t), np.sin(t)])))
        assert other.corners == (first, last)
        np.testing.assert_allclose(other.point, [1.0, 0.005], rtol=0, atol=EXACT)


def test_flat_back_any_start_vertex() -> None:
    """The ring's starting vertex is arbitrary: corners follow the roll, the point doesn't
    move (also when the base wraps round index 0)."""
    ring, first, last = flat_back()
    n = len(ring)
    for k in range(n):
        rolled = np.roll(ring, -k, axis=0)
        te = trailing_edge(rolled, tail(rolled))
        assert te.corners == ((first - k) % n, (last - k) % n)
        np.testing.assert_allclose(te.point, [1.0, 0.005], rtol=0, atol=EXACT)


def test_open_gap() -> None:
    """Selig order from the upper trailing edge: the closing edge ring[-1] -> ring[0] is
    the opening; its ends are corners, it is the base, and its midpoint the trailing edge."""
    upper, lower = side(0.03, 0.07)[::-1], side(-0.02, -0.05)
    ring = np.concatenate([[[1.0, 0.03]], upper, [[0.0, 0.0]], lower, [[1.0, -0.02]]])
    n = len(ring)
    end = tail(ring)
    assert end.kind is EndKind.BASE
    te = trailing_edge(ring, end)
    assert te.corners == (n - 1, 0)
    np.testing.assert_allclose(te.point, [1.0, 0.005], rtol=0, atol=EXACT)


@pytest.mark.parametrize("count", [18, 19])
def test_rounded_cap(count: int) -> None:
    """A semicircular cap of radius r: the base is the part of the cap whose edges are
    within 30 degrees of normal to the camber direction, and the point is where the camber
    direction through the corners' midpoint meets the cap -- its aft vertex for an odd
    count, the chord between the two middle vertices (at 1 - r + r cos(dt / 2)) for even."""
    r = 0.02
    theta = np.linspace(-np.pi / 2, np.pi / 2, count)
    cap = np.column_stack([1 - r + r * np.cos(theta), r * np.sin(theta)])
    x = np.linspace(0.0, 1 - r, 25)[1:-1]
    lower = np.column_stack([x, -r * x / (1 - r)])
    upper = np.column_stack([x, r * x / (1 - r)])[::-1]
    ring = np.concatenate([[[0.0, 0.0]], lower, cap, upper])
    end = SectionEnd(EndKind.ROUND, (-1, -1), np.array([0.9, 0.0]), ALONG, r, np.pi, 0.0)
    assert find_corners(ring)[1 + len(lower): 1 + len(lower) + count].sum() == 0
    te = trailing_edge(ring, end)
    # An edge of the cap from theta_k to theta_k+1 is turned 90 deg - |its mid-angle| from
    # the camber direction: steep (more than 60 deg) when |mid-angle| < 30 deg.
    middle = (theta[:-1] + theta[1:]) / 2
    steep = np.flatnonzero(np.abs(middle) < np.pi / 6)
    start = 1 + len(lower)
    assert te.corners == (start + steep[0], start + steep[-1] + 1)
    dt = np.pi / (count - 1)
    expected_x = 1.0 if count % 2 else 1 - r + r * np.cos(dt / 2)
    np.testing.assert_allclose(te.point, [expected_x, 0.0], rtol=0, atol=EXACT)


def test_farthest_vertex() -> None:
    ring, first, last = flat_back()
    te = trailing_edge(ring, tail(ring))
    assert farthest_vertex(ring, te.point, te.corners) == 0  # the leading edge
    # From the nose the farthest vertices are on the base; excluded, the farthest other one
    # is chosen -- also when the base wraps round index 0.
    for k in (0, first + 2):
        rolled = np.roll(ring, -k, axis=0)
        corners = ((first - k) % len(ring), (last - k) % len(ring))
        nose = rolled[(-k) % len(ring)]
        distance = np.hypot(*(rolled - nose).T)
        base = [(corners[0] + i) % len(ring) for i in range(5)]
        assert int(np.argmax(distance)) in base
        allowed = np.delete(np.arange(len(ring)), base)
        expected = allowed[np.argmax(distance[allowed])]
        assert farthest_vertex(rolled, nose, corners) == expected
    # A sharp edge excludes nothing.
    sharp = section(np.array([[1.0, 0.0]]), y_upper=0.0, y_lower=0.0)
    tip = SIDE_POINTS
    assert farthest_vertex(sharp, np.array([0.0, 0.0]), (tip, tip)) == tip


def test_circle_fit_exact() -> None:
    centre, radius = np.array([0.3, -0.2]), 0.7
    for span in (2 * np.pi, np.pi / 3):
        t = np.linspace(0.1, 0.1 + span, 7, endpoint=span < 2 * np.pi)
        points = centre + radius * np.column_stack([np.cos(t), np.sin(t)])
        got_centre, got_radius = circle_fit(points)
        np.testing.assert_allclose(got_centre, centre, rtol=0, atol=EXACT)
        assert got_radius == pytest.approx(radius, abs=EXACT)
    # Three points determine the circle.
    points = centre + radius * np.array([[1.0, 0.0], [0.0, 1.0], [-0.6, 0.8]])
    got_centre, got_radius = circle_fit(points)
    np.testing.assert_allclose(got_centre, centre, rtol=0, atol=EXACT)
    assert got_radius == pytest.approx(radius, abs=EXACT)


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_circle_fit_noisy_arc(seed: int) -> None:
    """A quarter arc, 200 points with radial noise sigma = 1e-4 R. For small noise the
    algebraic fit agrees with the geometric one to O(sigma^2 / R), whose error covariance
    is sigma^2 (J^T J)^-1 with J the Jacobian of |p - c| - R in (c_x, c_y, R): each
    estimate must lie within 5 standard deviations."""
    rng = np.random.default_rng(seed)
    centre, radius, sigma = np.array([1.0, 2.0]), 0.5, 0.5e-4
    t = np.linspace(0.2, 0.2 + np.pi / 2, 200)
    unit = np.column_stack([np.cos(t), np.sin(t)])
    points = centre + (radius + sigma * rng.standard_normal(len(t)))[:, None] * unit
    got_centre, got_radius = circle_fit(points)
    jacobian = np.column_stack([-unit, -np.ones(len(t))])
    std = sigma * np.sqrt(np.diag(np.linalg.inv(jacobian.T @ jacobian)))
    error = np.abs(np.append(got_centre - centre, got_radius - radius))
    assert np.all(error <= 5 * std), (error, std)
    assert np.all(std < 1e-4)  # and the bound itself is tight: a quarter arc is well posed


def test_split_sides() -> None:
    """Both sides start at the leading edge; the one walked forward ends at the base's first
    corner, the other at its last; together with the base they cover the ring."""
    ring, first, last = flat_back()
    n = len(ring)
    for k in (0, 7, first + 2):  # base wraps round index 0 for the last roll
        rolled = np.roll(ring, -k, axis=0)
        curve = read_outline(rolled, Outline.POLYGON)
        leading, corners = (-k) % n, ((first - k) % n, (last - k) % n)
        s = curve.knots[leading]
        forward, backward = split_sides(curve, (s, s), TrailingEdge(rolled[corners[0]], corners))
        for side, end in ((forward, [1.0, -0.02]), (backward, [1.0, 0.03])):
            # The side's first and last point, by the pieces and offsets of its feet there.
            first_last = ([0.0, 0.0], end) if side is forward else (end, [0.0, 0.0])
            (found,) = nearest_points((side,), np.array(first_last))
            np.testing.assert_allclose(found.distance, 0.0, atol=EXACT)
            assert found.piece.tolist() == [0, len(side.t_hi) - 1]
            np.testing.assert_allclose(found.t, [side.t_lo[0], side.t_hi[-1]], atol=EXACT)
        assert len(forward.t_lo) + len(backward.t_lo) + 4 == n  # 4 base edges between


def test_side_over_more_than_a_period() -> None:
    """A square walked from half an edge before its first vertex to a lap and an edge past
    it: one piece per edge it covers, the first entered halfway."""
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    side = Side(read_outline(square, Outline.POLYGON), -0.5, 5.0)
    np.testing.assert_allclose(side.t_lo, [0.5, 0.0, 0.0, 0.0, 0.0, 0.0], atol=EXACT)
    np.testing.assert_allclose(side.t_hi, np.ones(6), atol=EXACT)
    (found,) = nearest_points((side,), np.array([[0.0, 0.75], [0.5, -0.1]]))
    np.testing.assert_allclose(found.distance, [0.0, 0.1], atol=EXACT)


@pytest.mark.parametrize(("lo", "hi"), [(0.0, np.inf), (np.nan, 1.0), (2.0, 1.0)])
def test_side_refuses_a_stretch_that_is_no_stretch(lo: float, hi: float) -> None:
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    with pytest.raises(ValueError, match="finite and ordered"):
        Side(read_outline(square, Outline.POLYGON), lo, hi)


@pytest.mark.parametrize("points", [shapes.square_plate(0.05), shapes.wedge_with_base(0.1)],
                         ids=["square plate", "wedge with base"])
def test_drawn_circles_at_every_vertex_of_straight_ends(points: np.ndarray) -> None:
    """The drawn-circle check finds none at a flat end or a sharp tip, and a straight arc
    fits no circle quietly (no division warning)."""
    ring = prepare_contour(points).ring
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        found = round_edges(ring, ring, drawn_only=True)
    assert all(circle is None for circle in found)


def _edge_circles(points: np.ndarray) -> tuple:
    """The frame :func:`camberline.prepare_contour` normalises a section to, and the circles
    :func:`round_edges` fits at its leading and trailing edge there."""
    contour = prepare_contour(points)
    result = camberline.extract_camber(points)
    ends = contour.frame.to_local(np.stack([result.leading_edge, result.trailing_edge]))
    return contour.frame, round_edges(contour.ring, ends)


@pytest.mark.parametrize("n", [600, 200])
def test_a_blades_edge_circles_are_drawn(n: int) -> None:
    """A blade's edge circles: exact, over 160 and 172 degrees of arc."""
    blade = round_edged_blade(circular_arc(80.0, -20.0), le_radius=0.02, te_radius=0.01,
                              le_wedge_deg=20.0, te_wedge_deg=8.0, max_thickness=0.12, n=n)
    frame, circles = _edge_circles(blade.outline)
    for circle, centre, radius, wedge in zip(circles, (blade.le_centre, blade.te_centre),
                                             (blade.le_radius, blade.te_radius), (20.0, 8.0),
                                             strict=True):
        assert circle.drawn
        assert np.hypot(*(frame.to_input(circle.centre) - centre)) <= 1e-9
        assert circle.radius * frame.scale == pytest.approx(radius, rel=1e-9)
        assert np.degrees(circle.span) == pytest.approx(180.0 - wedge, abs=1e-6)


@pytest.mark.parametrize(("name", "points", "drawn"), [
    ("round-ended plate", shapes.round_plate(0.05), (True, True)),
    ("NACA 4412, 301 points", camberline.naca("4412", 301), (False, None)),
    ("NACA 0012, 400 points", camberline.naca("0012", 400), (False, None)),
    ("NACA 0012 on a 110-degree arc", shapes.cambered_blade(110, 0.08), (False, None)),
])
def test_a_naca_nose_is_no_drawn_circle(name: str, points: np.ndarray, drawn: tuple) -> None:
    """A NACA nose stays on its best circle over 75-86 degrees only: its camber line is
    continued from farther back (to the analytic leading edge); a sharp tail has no circle."""
    _, circles = _edge_circles(points)
    assert tuple(None if circle is None else circle.drawn for circle in circles) == drawn, name


@pytest.mark.parametrize("resolution", [160, 256, 400, 512, 700])
def test_a_blunt_base_is_one_whichever_corner_the_ridge_runs_to(resolution: int) -> None:
    """s4094's base (2.5 % of the chord): the heat equation's ridge runs on into it, its
    last cells a corner's neighbours, where fast marching's stops short; both read the
    base, and the trailing edge is its middle at every resolution."""
    points = camberline.read_dat((DATA / "s4094.dat").read_text())
    fmm = camberline.extract_camber(points, resolution=resolution)
    heat = camberline.extract_camber(points, method="heat", resolution=resolution)
    assert heat.te_thickness == pytest.approx(fmm.te_thickness, rel=1e-9)
    assert np.hypot(*(heat.trailing_edge - fmm.trailing_edge)) <= 1e-9
    assert heat.max_camber == pytest.approx(fmm.max_camber, abs=1e-4)
