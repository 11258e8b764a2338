"""Tests for core.outline: the smooth reading's splines are scipy's CubicSpline's."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

import core
from core.options import Outline
from core.outline import _cubic_spline, find_corners, read_outline
from core.polyline import edge_lengths
from support import shapes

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
    ours = _cubic_spline(x, y, periodic)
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
    assert_same_spline(_cubic_spline(knots, closed, periodic),
                       scipy_spline(knots, closed, periodic), knots)


def random_ellipse() -> np.ndarray:
    """90 points at random angles round an ellipse: no corner, pieces of uneven lengths."""
    angle = np.sort(np.random.default_rng(1234).uniform(0.0, 2.0 * np.pi, 90))
    return np.column_stack([np.cos(angle), 0.2 * np.sin(angle)])


@pytest.mark.parametrize(("points", "corners"), [
    (random_ellipse(), 0),
    (core.naca("2412", 41), 1),
    (core.naca("4412", 41, closed_te=False), 2),
    (shapes.flatback("0012", 0.9)[0], 2),
    (shapes.square_plate(0.05), 4),
], ids=["ellipse", "sharp trailing edge", "blunt trailing edge", "flat back", "square plate"])
def test_smooth_reading_is_scipys_splines(points: np.ndarray, corners: int) -> None:
    """One periodic spline through a ring without corners, else not-a-knot runs between them
    (a blunt trailing edge's one edge straight)."""
    ring = core.prepare_contour(points).ring
    curve = read_outline(ring, Outline.SMOOTH)
    assert curve.corners.sum() == corners
    assert_same_spline(curve.coefficients, scipy_reading(ring), curve.knots)
