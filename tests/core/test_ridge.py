"""Tests for camberline.ridge: the central-difference derivative and the ridge cells."""

from __future__ import annotations

import numpy as np
import pytest

from camberline.distance import fast_marching
from camberline.frame import Frame
from camberline.grid import Grid, inside_mask, signed_level_set
from camberline.ridge import RIDGE_MAX_SLOPE, central_gradient, ridge_cells

IDENTITY = Frame(origin=np.zeros(2), axes=np.eye(2), scale=1.0)
H = 1 / 100
HALF_HEIGHT = 0.05  # the strip is 10 cells tall


def grid_xy(ny: int = 20, nx: int = 110) -> tuple[Grid, np.ndarray, np.ndarray]:
    grid = Grid(origin=np.array([-0.0469, -10 * H]), spacing=H, shape=(ny, nx),
                frame=IDENTITY)
    xx, yy = np.meshgrid(grid.x, grid.y)
    return grid, xx, yy


def test_central_gradient_linear_field_exact() -> None:
    """Central (and, at the border, one-sided) differences of a linear field are exact."""
    _, xx, yy = grid_xy()
    field = 0.3 - 1.7 * xx + 0.45 * yy
    gradient = central_gradient(field, H)
    assert gradient.shape == (2, *field.shape)
    np.testing.assert_allclose(gradient[0], -1.7, rtol=0, atol=1e-12)  # d/dx first
    np.testing.assert_allclose(gradient[1], 0.45, rtol=0, atol=1e-12)


def test_central_gradient_quadratic_interior_exact() -> None:
    """Central differences are exact for quadratics: (f(x + h) - f(x - h)) / 2h = f'(x)."""
    _, xx, yy = grid_xy()
    field = xx**2 - 3 * xx * yy + 2 * yy**2
    d_dx, d_dy = central_gradient(field, H)
    interior = (slice(1, -1), slice(1, -1))
    np.testing.assert_allclose(d_dx[interior], (2 * xx - 3 * yy)[interior], atol=1e-12)
    np.testing.assert_allclose(d_dy[interior], (-3 * xx + 4 * yy)[interior], atol=1e-12)


def strip_distance(fraction: float) -> tuple[Grid, np.ndarray, np.ndarray, float]:
    """Fast-marching distance field of the strip [0, 1] x [c - 0.05, c + 0.05], whose
    centre line c lies ``fraction`` of a cell above row 10."""
    grid, _, _ = grid_xy()
    centre = grid.y[10] + fraction * H
    ring = np.array([[0.0, centre - HALF_HEIGHT], [1.0, centre - HALF_HEIGHT],
                     [1.0, centre + HALF_HEIGHT], [0.0, centre + HALF_HEIGHT]])
    inside = inside_mask(grid, ring)
    distance = fast_marching(signed_level_set(grid, ring, inside), H)
    return grid, inside, distance, centre


@pytest.mark.parametrize("fraction", [0.0, 0.1, 0.3, 0.77, 0.95])
def test_ridge_of_strip_subcell(fraction: float) -> None:
    """Away from the short ends the field is the tent c_w - |y - c|, exact from fast
    marching (plane fronts along an axis). The central derivative at the rows j, j + 1
    around the crest is then s and s - 1 (s = fraction), whose linear zero is at s exactly:
    the crest is recovered to rounding, far inside the ~1e-3 h the method promises."""
    grid, inside, distance, centre = strip_distance(fraction)
    gradient = central_gradient(distance, H)
    mask, offset = ridge_cells(gradient, inside)
    middle = np.flatnonzero((grid.x > 0.1) & (grid.x < 0.9))
    assert np.all(mask[:, middle].sum(axis=0) == 1)  # one cell per column
    rows = np.argmax(mask[:, middle], axis=0)
    nearer = 10 if fraction < 0.5 else 11  # the marked cell is the one nearer the crest
    assert np.all(rows == nearer)
    crest = grid.y[rows] + H * offset[rows, middle]
    np.testing.assert_allclose(crest, centre, rtol=0, atol=1e-6 * H)
    # Marked cells: inside, gentle, and offsets at most half a cell; zero elsewhere.
    assert np.all(inside[mask])
    assert np.all(np.hypot(*gradient)[mask] < RIDGE_MAX_SLOPE)
    assert np.all(np.abs(offset[mask]) <= 0.5)
    assert np.all(offset[~mask] == 0)

    plain_mask, plain_offset = ridge_cells(gradient, inside, subcell=False)
    np.testing.assert_array_equal(plain_mask, mask)
    assert np.all(plain_offset == 0)


def test_ridge_of_analytic_tent_and_slope_filter() -> None:
    """Directly on d = W - |y - c|: the same exact crest; tilting the field by a slope in x
    (d + x) keeps the sign change of d/dy but makes |grad d| = sqrt(2) > RIDGE_MAX_SLOPE, so
    nothing is marked; a valley (|y - c|) has the wrong sign change, so nothing is marked."""
    grid, xx, yy = grid_xy()
    centre = grid.y[10] + 0.23 * H
    tent = 0.05 - np.abs(yy - centre)
    inside = tent > 0
    mask, offset = ridge_cells(central_gradient(tent, H), inside)
    assert np.all(mask.sum(axis=0) == 1) and np.all(mask[10])
    np.testing.assert_allclose(grid.y[10] + H * offset[10], centre, rtol=0, atol=1e-9 * H)

    tilted = tent + xx
    assert not ridge_cells(central_gradient(tilted, H), inside)[0].any()
    valley = np.abs(yy - centre)
    assert not ridge_cells(central_gradient(valley, H), np.ones_like(inside))[0].any()


def test_ridge_needs_both_cells_inside() -> None:
    grid, _, yy = grid_xy()
    centre = grid.y[10] + 0.23 * H
    tent = 0.05 - np.abs(yy - centre)
    inside = tent > 0
    inside[11, 40:60] = False  # the upper cell of the crest pair is outside there
    mask, _ = ridge_cells(central_gradient(tent, H), inside)
    assert not mask[:, 40:60].any()
    assert mask[10, :40].all() and mask[10, 60:].all()


def test_central_gradient_needs_two_cells_each_way() -> None:
    with pytest.raises(ValueError, match="no central difference"):
        central_gradient(np.ones((1, 5)), 0.1)
