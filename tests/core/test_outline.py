"""Tests for camberline.outline: the smooth reading's splines are scipy's CubicSpline's, and the
nearest points of its sides are those of the densely sampled curve."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import CubicSpline
from scipy.spatial import cKDTree

import camberline
from camberline._kernels import cubic_spline, pieces
from camberline.options import Outline
from camberline.outline import Side, find_corners, nearest_points, read_outline
from camberline.polyline import edge_lengths
from support import shapes
from support.truth import DATA, SAMPLE

ROUND_OFF = 1e-12
"""Two solvers of the same equations, O(1) points: their terms differ by round-off."""


def scipy_spline(x: np.ndarray, y: np.ndarray, periodic: bool) -> np.ndarray:
    return CubicSpline(x, y, bc_type="periodic" if periodic else "not-a-knot").c


def assert_same_spline(ours: np.ndarray, theirs: np.ndarray, x: np.ndarray) -> None:
    """Each power's term over its piece (``c[k] dx ** (3 - k)``, a length) the same to
    round-off of the points' size: the coefficients are scipy's, in its layout. (Compared
    coefficient by coefficient, the cubic terms of a line or a parabola are round-off.)"""
    reach = np.diff(x)[None, :, None] ** np.arange(3.0, -1.0, -1.0)[:, None, None]
    np.testing.assert_allclose(ours * reach, theirs * reach, rtol=0.0,
                               atol=ROUND_OFF * np.abs(theirs[3]).max())


def scipy_reading(ring: np.ndarray) -> np.ndarray:
    """The smooth reading's coefficients built with scipy's splines: one periodic spline
    through a ring without corners, else one not-a-knot spline per run of two edges or more
    between corners (the edges of other runs straight)."""
    n, lengths = len(ring), edge_lengths(ring)
    knots = np.concatenate([[0.0], np.cumsum(lengths)])
    corners = np.flatnonzero(find_corners(ring))
    if not len(corners):
        return scipy_spline(knots, np.concatenate([ring, ring[:1]]), True)
    coefficients = read_outline(ring, Outline.POLYGON).coefficients
    for first, last in zip(corners, np.roll(corners, -1), strict=True):
        edges = (first + np.arange((last - first - 1) % n + 1)) % n
        if len(edges) > 1:
            run = np.concatenate([[0.0], np.cumsum(lengths[edges])])
            coefficients[:, edges] = scipy_spline(run, ring[np.append(edges, edges[-1] + 1) % n],
                                                  False)
    return coefficients


@pytest.mark.parametrize(("count", "periodic"),
                         [(2, False), (3, False), (4, False), (5, False),
                          (3, True), (4, True), (5, True)])
def test_spline_through_few_points_is_scipys(count: int, periodic: bool) -> None:
    """scipy's special cases: two points are a straight line and three the parabola through
    them (not-a-knot); a ring of two, three and four vertices (periodic)."""
    rng = np.random.default_rng(1234)
    x = np.cumsum(rng.uniform(0.05, 1.0, count))
    y = rng.normal(size=(count, 2))
    if periodic:
        y[-1] = y[0]
    ours = cubic_spline(x, y, periodic)
    assert_same_spline(ours, scipy_spline(x, y, periodic), x)
    if not periodic and count <= 3:
        np.testing.assert_allclose(ours[0], 0.0, atol=ROUND_OFF)  # no cubic term
        if count == 2:
            np.testing.assert_allclose(ours[1], 0.0, atol=ROUND_OFF)  # nor a square one


@pytest.mark.parametrize("periodic", [True, False])
def test_spline_through_a_random_ring_is_scipys(periodic: bool) -> None:
    """300 vertices at random angles and radii, knots at their arc length (as the smooth
    reading puts them): pieces of very different lengths; not-a-knot opens the ring at its
    first vertex."""
    rng = np.random.default_rng(1234)
    angle = np.sort(rng.uniform(0.0, 2.0 * np.pi, 300))
    ring = rng.uniform(0.5, 1.0, (300, 1)) * np.column_stack([np.cos(angle), np.sin(angle)])
    knots = np.concatenate([[0.0], np.cumsum(edge_lengths(ring))])
    closed = np.concatenate([ring, ring[:1]])
    assert_same_spline(cubic_spline(knots, closed, periodic),
                       scipy_spline(knots, closed, periodic), knots)


def random_ellipse() -> np.ndarray:
    """90 points at random angles round an ellipse: no corner, pieces of uneven lengths."""
    angle = np.sort(np.random.default_rng(1234).uniform(0.0, 2.0 * np.pi, 90))
    return np.column_stack([np.cos(angle), 0.2 * np.sin(angle)])


@pytest.mark.parametrize(("points", "corners"), [
    (random_ellipse(), 0),
    (camberline.naca("2412", 41), 1),
    (camberline.naca("4412", 41, closed_te=False), 2),
    (shapes.flatback("0012", 0.9)[0], 2),
    (shapes.square_plate(0.05), 4),
], ids=["ellipse", "sharp trailing edge", "blunt trailing edge", "flat back", "square plate"])
def test_smooth_reading_is_scipys_splines(points: np.ndarray, corners: int) -> None:
    """One periodic spline through a ring without corners, else not-a-knot runs between them
    (a blunt trailing edge's one edge straight)."""
    ring = camberline.prepare_contour(points).ring
    curve = read_outline(ring, Outline.SMOOTH)
    assert curve.corners.sum() == corners
    assert_same_spline(curve.coefficients, scipy_reading(ring), curve.knots)


DENSE_PER_PIECE = 4000
"""Samples of each piece for the brute-force nearest points: they miss the true nearest
point by at most the sagitta of a 1/4000 piece, under 1e-10 here."""
MISSED = 1e-10
"""Found no farther than the dense samples' nearest by more than this: nothing nearer missed."""


def dense_distances(side: Side, points: np.ndarray) -> np.ndarray:
    """Distance from each point to the nearest of the side's pieces sampled densely."""
    by_power = side.arrays.coefficients
    t = np.linspace(side.t_lo, side.t_hi, DENSE_PER_PIECE)[..., None]
    pieces = np.arange(len(side.t_lo))
    curve = sum(by_power[power][pieces] * t ** (3 - power) for power in range(4))
    return cKDTree(curve.reshape(-1, 2)).query(points)[0]


def nose_sides_and_points(path) -> tuple[tuple[Side, Side], np.ndarray]:
    """A file's smooth reading split at its smallest-x vertex into its two sides, and a grid
    of points over its nose, 7 by 8 % chord: they include points near and past the nose's
    centres of curvature, where the distance is flat along the curve and its nearest point
    need not lie next to the nearest sample (found in goe682.dat and goe257.dat)."""
    points = camberline.read_dat(camberline.decode_text(path.read_bytes()))
    ring = camberline.prepare_contour(points).ring
    curve = read_outline(ring, Outline.SMOOTH)
    nose = int(np.argmin(ring[:, 0]))
    split = curve.knots[nose]
    x, y = np.meshgrid(np.linspace(-0.01, 0.06, 36), np.linspace(-0.04, 0.04, 41))
    points = ring[nose] + np.column_stack([x.ravel(), y.ravel()])
    return (Side(curve, split, curve.length), Side(curve, 0.0, split)), points


@pytest.mark.parametrize("path", sorted(DATA.glob("*.dat")), ids=lambda path: path.name)
def test_nearest_points_over_the_nose_are_the_dense_curves(path) -> None:
    sides, points = nose_sides_and_points(path)
    for side, found in zip(sides, nearest_points(sides, points), strict=True):
        assert np.all(found.distance <= dense_distances(side, points) + MISSED)


@pytest.mark.skipif(not SAMPLE.is_dir(), reason=f"{SAMPLE} is absent")
def test_nearest_points_over_uiuc_noses_are_the_dense_curves() -> None:
    missed = []
    for path in sorted(SAMPLE.glob("*.dat"))[::5]:
        sides, points = nose_sides_and_points(path)
        for side, found in zip(sides, nearest_points(sides, points), strict=True):
            missed += [path.name] * int(np.sum(found.distance > dense_distances(side, points)
                                               + MISSED))
    assert not missed


def test_nearest_points_anywhere_round_a_section_are_the_dense_curves() -> None:
    """Random points over a sparse cambered section's box, its sides from the nose."""
    ring = camberline.prepare_contour(camberline.naca("6412", 30)).ring
    curve = read_outline(ring, Outline.SMOOTH)
    split = curve.knots[int(np.argmin(ring[:, 0]))]
    sides = Side(curve, split, curve.length), Side(curve, 0.0, split)
    points = np.random.default_rng(7).uniform([-0.1, -0.2], [1.1, 0.2], (4000, 2))
    for side, found in zip(sides, nearest_points(sides, points), strict=True):
        assert np.all(found.distance <= dense_distances(side, points) + MISSED)


def test_a_plates_flat_sides_stay_flat() -> None:
    """A round-ended plate 0.5 % thick, 40 points a side and 13 round each end: its flat
    sides are lines and its caps leave them along them, so the smooth reading stays within
    the plate (a spline through the whole outline bulged by a fifth of its thickness where
    the sides meet the caps); one flat run facing a curved side is the spline's as before."""
    h = 0.0025
    curve = read_outline(shapes.round_plate(2 * h, 40, 15), Outline.SMOOTH)
    s = np.linspace(0.0, curve.length, 20001)
    points = curve.at(s)
    assert np.abs(points[:, 1]).max() <= h * (1 + 1e-3)
    caps = np.hypot(points[:, 0] - np.clip(points[:, 0], h, 1 - h), points[:, 1])
    assert np.abs(caps - h).max() <= 1e-3 * h
    flat_bottom = camberline.naca("2412", 80)[:-1]
    flat_bottom[flat_bottom[:, 1] < 0, 1] = 0.0
    ring = camberline.prepare_contour(flat_bottom).ring
    lengths = edge_lengths(ring)
    knots = np.concatenate([[0.0], np.cumsum(lengths)])
    whole = pieces(ring, knots, lengths, find_corners(ring), True)
    assert np.array_equal(read_outline(ring, Outline.SMOOTH).coefficients, whole)
