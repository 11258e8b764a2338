"""Tests for camberline.distance: fast marching from the sub-cell level set, and the heat method."""

from __future__ import annotations

import numpy as np
import pytest
import skfmm
from scipy.special import erfc, erfcinv

from camberline.distance import HEAT_SIGMA, HEAT_STOP, fast_marching, heat
from camberline.frame import Frame
from camberline.grid import Grid, cartesian_grid, inside_mask, interface_cells, signed_level_set

IDENTITY = Frame(origin=np.zeros(2), axes=np.eye(2), scale=1.0)


def strip(lower: float, upper: float, h: float) -> tuple[Grid, np.ndarray, np.ndarray]:
    """A long rectangle [0, 1] x [lower, upper] on a grid with rows at -0.2 + k h: grid,
    inside mask and exact level set."""
    grid = Grid(origin=np.array([-0.1, -0.2]), spacing=h, shape=(21, 61), frame=IDENTITY)
    ring = np.array([[0.0, lower], [1.0, lower], [1.0, upper], [0.0, upper]])
    inside = inside_mask(grid, ring)
    return grid, inside, signed_level_set(grid, ring, inside)


@pytest.mark.parametrize("fraction", [0.1, 0.3, 0.8])
def test_fast_marching_flat_walls_exact_and_mask_offset(fraction: float) -> None:
    """Walls parallel to a grid axis: the sub-cell level set gives the exact distance
    (fast marching is exact for a plane front along an axis), the +-1 mask puts each wall
    midway between cell centres and so is off by exactly (fraction - 1/2) h."""
    h = 1 / 50
    lower = -0.1 + fraction * h  # `fraction` of a cell above row 5
    upper = 0.1 + 0.37 * h  # 0.37 of a cell above row 15
    grid, inside, phi = strip(lower, upper, h)
    exact_fmm = fast_marching(phi, h)
    mask_fmm = fast_marching(np.where(inside, 1.0, -1.0), h)
    middle = (grid.x > 0.3) & (grid.x < 0.7)  # far from the short sides
    y = np.broadcast_to(grid.y[:, None], (grid.shape[0], middle.sum()))
    to_lower, to_upper = y - lower, upper - y
    exact = np.minimum(to_lower, to_upper)  # signed: negative outside
    # Within the layer where the long sides are nearest, inside and on the cells next to the
    # walls outside (farther out the field is not marched).
    near = (np.abs(exact) < 0.05) & (exact > -h)
    np.testing.assert_allclose(exact_fmm[:, middle][near], exact[near], rtol=0, atol=1e-12 * h)
    offset = np.where(to_lower < to_upper, (fraction - 0.5) * h, (0.5 - 0.37) * h)
    np.testing.assert_allclose((mask_fmm[:, middle] - exact)[near], offset[near], rtol=0,
                               atol=1e-12 * h)


def circle_case(cells: int) -> dict[str, np.ndarray | float]:
    radius, centre = 0.37, np.array([0.5013, 0.2371])
    t = np.linspace(0.0, 2 * np.pi, 4001)[:-1]
    ring = centre + radius * np.column_stack([np.cos(t), np.sin(t)])
    grid = cartesian_grid(ring, cells, IDENTITY)
    inside = inside_mask(grid, ring)
    xx, yy = np.meshgrid(grid.x, grid.y)
    r = np.hypot(xx - centre[0], yy - centre[1])
    return {"grid": grid, "ring": ring, "inside": inside, "r": r, "radius": radius}


@pytest.mark.parametrize("cells", [64, 128])
def test_fast_marching_circle_subcell_beats_mask(cells: int) -> None:
    """d = R - r inside a circle (R = 24 h and 47 h).

    Mask: the zero level sits midway between the cells either side of the outline, off the
    true outline by up to h/2 along an axis and about h/4 on average. Sub-cell level set: the
    zero crossings are located to O(h^2 / R); what remains is skfmm's own initialisation,
    which re-derives the interface cells' distances from those crossings along the grid axes
    (a cell crossed along one axis only gets the along-axis distance, up to ~0.15 h too far
    for an oblique outline) -- so 0.2 h for the largest error, 0.05 h on average. The cone
    tip at the centre (r < R / 5) is left out: fast marching rounds it off by ~h / 4.
    """
    case = circle_case(cells)
    grid, inside, r, radius = case["grid"], case["inside"], case["r"], case["radius"]
    h = grid.spacing
    exact = radius - r
    subcell = fast_marching(signed_level_set(grid, case["ring"], inside), h)
    mask = fast_marching(np.where(inside, 1.0, -1.0), h)
    away = inside & (r > radius / 5)
    sub_err, mask_err = np.abs(subcell - exact)[away] / h, np.abs(mask - exact)[away] / h
    assert sub_err.max() < 0.2
    assert sub_err.mean() < 0.05
    assert mask_err.max() > 0.3  # the mask is markedly worse ...
    assert mask_err.mean() > 0.15
    assert mask_err.mean() > 4 * sub_err.mean()  # ... by a factor of four and more
    # Signed: negative outside, with the same accuracy on the cells next to the outline,
    # and not marched farther out.
    next_to = interface_cells(inside) & ~inside
    assert np.all(subcell[~inside] < 0)
    assert np.max(np.abs(subcell - exact)[next_to]) < 0.2 * h
    np.testing.assert_array_equal(subcell[~inside & ~next_to], -h)


def reference_heat(inside: np.ndarray, spacing: float) -> tuple[np.ndarray, int, int]:
    """Alg. 3 written out step by step: the field, the steps taken (the stopping rule is
    checked every 8 steps) and the first step at which every interior cell reached
    HEAT_STOP."""
    u = np.where(inside, 0.0, 1.0)
    first, steps = None, 0
    while first is None or steps % 8:
        laplacian = np.zeros_like(u)
        laplacian[1:-1, 1:-1] = (u[:-2, 1:-1] + u[2:, 1:-1] + u[1:-1, :-2] + u[1:-1, 2:]
                                 - 4.0 * u[1:-1, 1:-1])
        u = np.where(inside, u + HEAT_SIGMA * laplacian, u)
        steps += 1
        if first is None and u[inside].min() >= HEAT_STOP:
            first = steps
    time = steps * HEAT_SIGMA * spacing**2
    field = np.where(inside, 2.0 * np.sqrt(time) * erfcinv(u), 0.0)
    return field, steps, first


def disc(n: int, radius_cells: float, shift: float) -> tuple[np.ndarray, np.ndarray]:
    """Inside mask of a disc on an n x n grid, centre ``shift`` cells off the middle cell;
    also each cell's distance from the centre, in cells."""
    yy, xx = np.mgrid[0:n, 0:n] - (n // 2 + shift)
    r = np.hypot(xx, yy)
    return r < radius_cells, r


def test_heat_matches_algorithm_and_stopping_rule() -> None:
    inside, _ = disc(41, 12.0, 0.3)
    h = 1 / 40
    field = heat(inside, h)
    expected, steps, first = reference_heat(inside, h)
    # Same explicit scheme, same arithmetic: equal to rounding (erfcinv's slope is O(1) here).
    np.testing.assert_allclose(field, expected, rtol=0, atol=1e-12 * h)
    # Stopped at the first multiple of 8 steps at or after the one where the coldest interior
    # cell reached HEAT_STOP: so the implied temperature is >= HEAT_STOP everywhere inside.
    assert steps == 8 * -(-first // 8)
    assert steps - 8 < first <= steps  # the previous check (steps - 8) still saw a cold cell
    # The field itself implies that temperature: u = erfc(d / (2 sqrt(t))) >= HEAT_STOP.
    implied = erfc(field[inside] / (2 * np.sqrt(steps * HEAT_SIGMA * h**2)))
    assert implied.min() >= HEAT_STOP - 1e-12

def test_heat_field_shape_on_a_disc() -> None:
    """Positive inside, zero outside, largest at the centre (within a cell) and falling
    monotonically along a radius."""
    n, radius_cells = 61, 22.0
    inside, r = disc(n, radius_cells, 0.35)
    h = 1 / 60
    field = heat(inside, h)
    assert np.all(field[inside] > 0)
    assert np.all(field[~inside] == 0)
    peak = np.unravel_index(np.argmax(field), field.shape)
    assert r[peak] < 1.0  # within one cell of the centre
    # Along the peak's row and column, outwards in all four directions: strictly falling.
    row, col = peak
    for line in (field[row, col:], field[row, col::-1], field[row:, col], field[row::-1, col]):
        inner = line[line > 0]
        assert len(inner) > radius_cells / 2
        assert np.all(np.diff(inner) < 0)
    # Over the whole disc the field is nearly a linear function of the distance to the
    # outline (the flat-wall conversion is exact at the wall, and bends only near the
    # centre): correlation with R - r above 0.99 (0.9987 measured).
    assert np.corrcoef(field[inside], radius_cells - r[inside])[0, 1] > 0.99


def test_heat_empty_mask_is_zero() -> None:
    field = heat(np.zeros((6, 7), dtype=bool), 0.1)
    assert field.shape == (6, 7)
    assert np.all(field == 0)


def test_fast_marching_with_cell_centres_on_the_contour() -> None:
    """A rectangle whose edges run through cell centres (the level set zero there): the
    inside's distances are those of the march over the whole grid."""
    box = np.array([[0.1, 0.1], [0.9, 0.1], [0.9, 0.4], [0.1, 0.4]])
    grid = cartesian_grid(box, 40, IDENTITY)
    x, y = grid.x[[6, 30]], grid.y[[4, 12]]
    ring = np.array([[x[0], y[0]], [x[1], y[0]], [x[1], y[1]], [x[0], y[1]]])
    inside = inside_mask(grid, ring)
    phi = signed_level_set(grid, ring, inside)
    assert not np.all(phi)  # the centres on the edges
    whole = skfmm.distance(phi, dx=grid.spacing, order=2)
    np.testing.assert_array_equal(fast_marching(phi, grid.spacing)[inside], whole[inside])
