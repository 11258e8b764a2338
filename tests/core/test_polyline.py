"""Tests for camberline.polyline: shifts along a ring, groups, near-ring distances, vertical
crossings."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from camberline._kernels import argsort
from camberline.naca import naca
from camberline.polyline import (
    cyclic_shift,
    distance_near_ring,
    group_offsets,
    ring_segments,
    vertical_crossings,
)

# Distances are a projection and a square root on O(1) numbers: both this code and GEOS are
# exact to a few ulps (~1e-16), so 1e-12 leaves plenty of room and still catches any wrong
# segment or foot.
EXACT = 1e-12


def circle_ring(n: int, radius: float = 0.4, centre: tuple[float, float] = (0.5, 0.1)
                ) -> np.ndarray:
    t = np.linspace(0.0, 2 * np.pi, n + 1)[:-1]
    return np.asarray(centre) + radius * np.column_stack([np.cos(t), np.sin(t)])


def star_ring(n: int, seed: int) -> np.ndarray:
    """A random star-shaped (generally non-convex) simple polygon."""
    rng = np.random.default_rng(seed)
    t = np.sort(rng.uniform(0, 2 * np.pi, n))
    r = rng.uniform(0.3, 1.0, n)
    return np.column_stack([r * np.cos(t), r * np.sin(t)])


def test_ring_segments_close_the_ring() -> None:
    ring = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]])
    starts, ends = ring_segments(ring)
    np.testing.assert_array_equal(starts, ring)
    np.testing.assert_array_equal(ends, [[1, 0], [1, 1], [0, 0]])


def interface(ring: np.ndarray, origin: np.ndarray, spacing: float, shape: tuple[int, int]
              ) -> tuple[np.ndarray, np.ndarray]:
    """Rows and columns of the cells of a grid with a 4-neighbour across the ring."""
    ny, nx = shape
    x, y = origin[0] + spacing * np.arange(nx), origin[1] + spacing * np.arange(ny)
    inside = shapely.contains_xy(shapely.Polygon(ring), x[None, :], y[:, None])
    edge = np.zeros_like(inside)
    edge[:, 1:] |= inside[:, 1:] != inside[:, :-1]
    edge[:, :-1] |= inside[:, 1:] != inside[:, :-1]
    edge[1:] |= inside[1:] != inside[:-1]
    edge[:-1] |= inside[1:] != inside[:-1]
    return np.nonzero(edge)


@pytest.mark.parametrize(
    ("ring", "spacing"),
    [
        (circle_ring(200), 1 / 64),
        (circle_ring(12), 1 / 128),  # edges much longer than the spacing
        (naca("4412", 100)[:-1], 1 / 256),  # cosine spacing: short edges at both ends
        (naca("0012", 400)[:-1], 1 / 128),
        (star_ring(60, 3), 1 / 50),
    ],
    ids=["circle200", "circle12", "naca4412", "naca0012-dense", "star"],
)
def test_distance_near_ring_matches_shapely(ring: np.ndarray, spacing: float) -> None:
    """The cells next to the ring (what the level set asks for): exact, not approximate."""
    origin = ring.min(axis=0) - 3 * spacing + 0.37 * spacing  # cells off the vertices
    shape = tuple(np.ceil((ring.max(axis=0) - origin) / spacing).astype(int)[::-1] + 4)
    rows, cols = interface(ring, origin, spacing, shape)
    got = distance_near_ring(rows, cols, origin, spacing, ring)
    points = origin + spacing * np.column_stack([cols, rows])
    assert len(points) > 20
    expected = shapely.distance(shapely.LinearRing(ring), shapely.points(points))
    np.testing.assert_allclose(got, expected, rtol=0, atol=EXACT)


def test_distance_near_ring_with_a_repeated_vertex() -> None:
    """A zero-length edge (a vertex given twice) is a point: it neither hides the edges
    round it nor divides by zero."""
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    origin, spacing = np.array([-0.07, -0.13]), 0.1
    rows, cols = interface(square, origin, spacing, (14, 14))
    got = distance_near_ring(rows, cols, origin, spacing, square)
    points = origin + spacing * np.column_stack([cols, rows])
    expected = shapely.distance(shapely.LinearRing(square), shapely.points(points))
    np.testing.assert_allclose(got, expected, rtol=0, atol=EXACT)


def test_distance_near_ring_dense_side_facing_long_edge() -> None:
    """A strip 0.7 h thick: the lower side is one long edge, the upper side has 2000
    vertices. The cell at x = 0.505, 0.3 h above the long edge, must be measured against
    the long edge (0.3 h), however many upper-side vertices lie around it."""
    h = 0.01
    upper = np.column_stack([np.linspace(1.0, 0.0, 2001), np.full(2001, 0.7 * h)])
    ring = np.concatenate([[[0.0, 0.0], [1.0, 0.0]], upper])
    origin = np.array([0.505 - 60 * h, 0.3 * h - 3 * h])
    rows, cols = interface(ring, origin, h, (8, 120))
    got = distance_near_ring(rows, cols, origin, h, ring)
    at = np.flatnonzero((rows == 3) & (cols == 60))
    assert len(at) == 1
    assert got[at[0]] == pytest.approx(0.3 * h, abs=EXACT)


def test_vertical_crossings_square() -> None:
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    xs = np.array([-0.5, 0.0, 0.3, 0.999, 1.0, 2.0])
    got = vertical_crossings(*ring_segments(square), xs)
    assert got.shape == (6, 2)
    # Interval [min x, max x): the line x = 0 meets bottom and top once each (the vertical
    # edge never counts); x = 1 lies outside every half-open interval.
    inf = np.inf
    np.testing.assert_array_equal(
        got, [[inf, inf], [0, 1], [0, 1], [0, 1], [inf, inf], [inf, inf]])


def test_vertical_crossings_through_vertices() -> None:
    """A diamond: a line through two vertices sees each boundary passage once; a line
    touching the leftmost vertex sees it twice (even, as a tangent should)."""
    diamond = np.array([[0.0, -1.0], [1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]])
    got = vertical_crossings(*ring_segments(diamond), np.array([0.0, -1.0, 1.0, 0.5, -0.25]))
    inf = np.inf
    np.testing.assert_allclose(got, [[-1, 1], [0, 0], [inf, inf], [-0.5, 0.5], [-0.75, 0.75]],
                               atol=EXACT)


def test_vertical_crossings_concave_shape() -> None:
    """A C opening to the right: lines through the opening cross four times."""
    c_shape = np.array([[0.0, 0.0], [3.0, 0.0], [3.0, 1.0], [1.0, 1.0], [1.0, 2.0], [3.0, 2.0],
                        [3.0, 3.0], [0.0, 3.0]])
    got = vertical_crossings(*ring_segments(c_shape), np.array([0.5, 2.0, 2.5, 4.0]))
    inf = np.inf
    np.testing.assert_array_equal(
        got, [[0, 3, inf, inf], [0, 1, 2, 3], [0, 1, 2, 3], [inf, inf, inf, inf]])


def test_vertical_crossings_no_lines_cross() -> None:
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    got = vertical_crossings(*ring_segments(square), np.array([5.0, 6.0]))
    assert got.shape == (2, 1)  # at least one column
    assert np.all(np.isinf(got))


@pytest.mark.parametrize("seed", [4, 5])
def test_vertical_crossings_match_shapely_on_star(seed: int) -> None:
    ring = star_ring(50, seed)
    xs = np.random.default_rng(seed).uniform(-1.1, 1.1, 60)  # generic: no vertex is hit
    got = vertical_crossings(*ring_segments(ring), xs)
    boundary = shapely.LinearRing(ring)
    for x, heights in zip(xs, got, strict=True):
        line = shapely.LineString([(x, -2.0), (x, 2.0)])
        expected = np.sort(shapely.get_coordinates(shapely.intersection(boundary, line))[:, 1])
        finite = heights[np.isfinite(heights)]
        assert len(finite) % 2 == 0
        np.testing.assert_allclose(finite, expected, rtol=0, atol=1e-12)


@pytest.mark.parametrize("shape", [(0,), (1,), (2,), (7,), (5, 2)])
@pytest.mark.parametrize("shift", [-9, -1, 0, 1, 3, 12])
def test_cyclic_shift_is_np_roll(shape: tuple[int, ...], shift: int) -> None:
    values = np.arange(int(np.prod(shape)), dtype=float).reshape(shape)
    np.testing.assert_array_equal(cyclic_shift(values, shift), np.roll(values, shift, axis=0))


def test_group_offsets_number_each_group_from_zero() -> None:
    group, offset = group_offsets(np.array([3, 0, 1, 2]))
    assert group.tolist() == [0, 0, 0, 2, 3, 3]
    assert offset.tolist() == [0, 1, 2, 0, 0, 1]


def test_argsort_is_numpys_stable_sort_nan_last() -> None:
    """The compiled sort behind vertical_crossings: ties in order, NaN last, any length."""
    rng = np.random.default_rng(1234)
    for n in [*range(12), 100, 257]:
        ties = rng.integers(0, 5, n).astype(float)
        ties[rng.integers(0, max(n, 1), min(n, 2))] = np.nan
        for values in (ties, rng.normal(size=n)):
            np.testing.assert_array_equal(argsort(values), np.argsort(values, kind="stable"))
