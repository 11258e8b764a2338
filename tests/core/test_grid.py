"""Tests for camberline.grid: the Cartesian grid, the inside mask, interface cells, the level
set."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

import camberline
from camberline.contour import prepare_contour
from camberline.frame import Frame, oriented_box
from camberline.grid import (
    MARGIN_CELLS,
    Grid,
    cartesian_grid,
    inside_mask,
    interface_cells,
    signed_level_set,
)
from camberline.naca import naca
from support.truth import SAMPLE

IDENTITY = Frame(origin=np.zeros(2), axes=np.eye(2), scale=1.0)
# Distances on O(1) coordinates, by a projection and a square root here and in GEOS: equal to
# a few ulps, so 1e-12 is generous.
EXACT = 1e-12


def ellipse_ring(a: float, b: float, centre: tuple[float, float], n: int = 400) -> np.ndarray:
    t = np.linspace(0.0, 2 * np.pi, n + 1)[:-1]
    return np.asarray(centre) + np.column_stack([a * np.cos(t), b * np.sin(t)])


def naca_grid(cells: int) -> tuple[np.ndarray, Grid]:
    """A NACA 4412 outline in its oriented frame, and a grid over it."""
    ring = naca("4412", 120)[:-1]
    frame = oriented_box(ring).frame
    ring_g = frame.to_local(ring)
    return ring_g, cartesian_grid(ring_g, cells, frame)


def test_grid_coordinates() -> None:
    grid = Grid(origin=np.array([-0.1, 0.2]), spacing=0.05, shape=(3, 4), frame=IDENTITY)
    np.testing.assert_allclose(grid.x, [-0.1, -0.05, 0.0, 0.05], atol=1e-15)
    np.testing.assert_allclose(grid.y, [0.2, 0.25, 0.3], atol=1e-15)


@pytest.mark.parametrize("cells", [16, 64, 100, 257])
def test_cartesian_grid_margins_centring_shape(cells: int) -> None:
    ring = np.array([[0.0, -0.03], [1.0, -0.03], [1.0, 0.053], [0.0, 0.053]])
    grid = cartesian_grid(ring, cells, IDENTITY)
    h = 1.0 / cells
    assert grid.spacing == h
    assert grid.frame is IDENTITY
    # counts = ceil(extent / h) + 1 + 2 * margin cells (the + 1: n cells span n - 1 steps).
    nx = int(np.ceil(1.0 / h)) + 1 + 2 * MARGIN_CELLS
    ny = int(np.ceil(0.083 / h)) + 1 + 2 * MARGIN_CELLS  # 0.083 * cells is never whole here
    assert grid.shape == (ny, nx)
    # Centred on the box: the first and last cell centres are symmetric about its middle.
    np.testing.assert_allclose((grid.x[0] + grid.x[-1]) / 2, 0.5, atol=EXACT)
    np.testing.assert_allclose((grid.y[0] + grid.y[-1]) / 2, 0.0115, atol=EXACT)
    # The span of centres exceeds the box by between 2 * margin and 2 * margin + 1 cells, so
    # each side has at least MARGIN_CELLS cells (centre to box) and less than half a cell more.
    for lo, hi, centres in ((0.0, 1.0, grid.x), (-0.03, 0.053, grid.y)):
        left, right = lo - centres[0], centres[-1] - hi
        assert left == pytest.approx(right, abs=EXACT)
        assert MARGIN_CELLS * h - EXACT <= left < (MARGIN_CELLS + 0.5) * h


def test_cartesian_grid_keeps_interface_off_the_border() -> None:
    ring_g, grid = naca_grid(128)
    inside = inside_mask(grid, ring_g)
    assert inside.any()
    border = np.concatenate([inside[0], inside[-1], inside[:, 0], inside[:, -1]])
    assert not border.any()
    rows, cols = np.nonzero(inside)
    # At least MARGIN_CELLS outside cells between any inside cell and the grid's edge.
    assert rows.min() >= MARGIN_CELLS and cols.min() >= MARGIN_CELLS
    assert rows.max() <= grid.shape[0] - 1 - MARGIN_CELLS
    assert cols.max() <= grid.shape[1] - 1 - MARGIN_CELLS


@pytest.mark.parametrize(
    "ring",
    [
        ellipse_ring(0.5, 0.5, (0.5, 0.013)),  # circle
        ellipse_ring(0.5, 0.12, (0.5, -0.02)),
        # A rectangle rotated by 20 degrees: no edge is aligned with the grid.
        np.array([[0, 0], [0.9, 0], [0.9, 0.3], [0, 0.3]]) @ np.array(
            [[np.cos(0.35), np.sin(0.35)], [-np.sin(0.35), np.cos(0.35)]]),
        naca("4412", 120)[:-1],
    ],
    ids=["circle", "ellipse", "rotated-rectangle", "naca4412"],
)
def test_inside_mask_area(ring: np.ndarray) -> None:
    """count * h^2 approximates the area: a cell can be misclassified only if the outline
    crosses it, and an outline of length P crosses at most about 2 P / h cells of area h^2,
    so |count h^2 - area| <= 2 P h. (In practice errors cancel and it is far smaller.)"""
    polygon = shapely.Polygon(ring)
    for cells in (64, 256):
        grid = cartesian_grid(ring, cells, IDENTITY)
        h = grid.spacing
        inside = inside_mask(grid, ring)
        assert abs(inside.sum() * h * h - polygon.area) <= 2 * polygon.length * h
    # And it is the cell-centre test, exactly.
    xx, yy = np.meshgrid(grid.x, grid.y)
    expected = shapely.contains(polygon, shapely.points(xx, yy))
    np.testing.assert_array_equal(inside, expected)


def test_inside_mask_circle_area_converges() -> None:
    """For a circle of radius 0.5 at 256 cells the count is within 0.3 % of pi / 4 (the
    bound 2 P h = 2 * pi / 256 ~ 2.5 % is loose: errors along the outline cancel)."""
    ring = ellipse_ring(0.5, 0.5, (0.5, 0.0), n=2000)
    grid = cartesian_grid(ring, 256, IDENTITY)
    inside = inside_mask(grid, ring)
    assert inside.sum() * grid.spacing**2 == pytest.approx(np.pi / 4, rel=3e-3)


def contains_xy(grid: Grid, ring: np.ndarray) -> np.ndarray:
    """Reference: GEOS's point-in-polygon test at every cell centre."""
    return shapely.contains_xy(shapely.Polygon(ring), grid.x[None, :], grid.y[:, None])


# Cell centres at multiples of 0.25 from 0 to 2, exactly: rings through them are degenerate.
LATTICE = Grid(origin=np.zeros(2), spacing=0.25, shape=(9, 9), frame=IDENTITY)
DEGENERATE = {
    # Bottom and top edges on rows 2 and 5, sides between columns.
    "edge-along-row": np.array([[0.4, 0.5], [1.6, 0.5], [1.6, 1.25], [0.4, 1.25]]),
    # Vertices on rows, between columns: the top and bottom ones are peaks of the row.
    "vertex-on-row": np.array([[1.1, 0.5], [1.6, 1.0], [1.1, 1.5], [0.6, 1.0]]),
    # Every vertex a cell centre, every edge through centres (slope 1).
    "centre-on-vertex": np.array([[1.0, 0.25], [1.75, 1.0], [1.0, 1.75], [0.25, 1.0]]),
    # An edge of slope 1/2 through the centres (0.5, 0.75), (1, 1), (1.5, 1.25); vertices off.
    "centre-on-edge": np.array([[0.0, 0.5], [2.0, 1.5], [2.1, 0.1]]),
    "repeated-vertices": np.array([[0.5, 0.5], [0.5, 0.5], [1.5, 0.5], [1.5, 1.5], [1.5, 1.5],
                                   [1.5, 1.5], [0.5, 1.5], [0.5, 0.5]]),
    # 2e-12 thick about row 4 (y = 1), holding its centres strictly.
    "sliver-along-row": np.array([[0.1, 1.0], [1.9, 1.0 - 1e-12], [1.9, 1.0 + 1e-12]]),
    # 1e-12 thick about the diagonal y = x, which holds a centre in every row.
    "sliver-along-diagonal": np.array([[0.1, 0.1], [1.9, 1.9 - 1e-12], [1.9, 1.9 + 1e-12]]),
}


@pytest.mark.parametrize("ring", DEGENERATE.values(), ids=DEGENERATE.keys())
def test_inside_mask_is_contains_xy_on_degenerate_rings(ring: np.ndarray) -> None:
    np.testing.assert_array_equal(inside_mask(LATTICE, ring), contains_xy(LATTICE, ring))


def test_inside_mask_centres_on_the_outline_are_outside() -> None:
    rows_on_edges = inside_mask(LATTICE, DEGENERATE["edge-along-row"])[[2, 5]]
    assert not rows_on_edges.any()
    on_row = inside_mask(LATTICE, DEGENERATE["edge-along-row"])[3]
    assert on_row.tolist() == [False] * 2 + [True] * 5 + [False] * 2  # 0.5 .. 1.5
    diamond = inside_mask(LATTICE, DEGENERATE["centre-on-vertex"])
    assert diamond.sum() == 13  # the centres |di| + |dj| < 3 cells from its own: 1 + 4 + 8
    slanted = inside_mask(LATTICE, DEGENERATE["centre-on-edge"])
    assert not slanted[[3, 4, 5], [2, 4, 6]].any()
    assert inside_mask(LATTICE, DEGENERATE["sliver-along-row"])[4].tolist() == (
        [False] + [True] * 7 + [False])


def test_inside_mask_strip() -> None:
    strip = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 0.3], [0.0, 0.3]])
    # The doctest's; then the bottom edge on a row of centres (10, 100), both (40); the sides
    # lie on columns at all but 40.
    for cells in (4, 10, 40, 100):
        grid = cartesian_grid(strip, cells, IDENTITY)
        np.testing.assert_array_equal(inside_mask(grid, strip), contains_xy(grid, strip))


def random_rings(rng: np.random.Generator, count: int) -> list[tuple[Grid, np.ndarray]]:
    """Grids with rings over them: star-shaped, self-crossing, and with every vertex on a
    cell centre of the grid (edges along rows and through centres)."""
    found = []
    for k in range(count):
        n = int(rng.integers(3, 40))
        if k % 3 == 0:
            angle, radius = np.sort(rng.uniform(0, 2 * np.pi, n)), rng.uniform(0.05, 1.0, n)
            ring = rng.uniform(-2, 2, 2) + np.column_stack([radius * np.cos(angle),
                                                            radius * np.sin(angle)])
            grid = cartesian_grid(ring, int(rng.integers(3, 60)), IDENTITY)
        elif k % 3 == 1:
            ring = rng.uniform(-1, 1, (n, 2))
            grid = cartesian_grid(ring, int(rng.integers(3, 60)), IDENTITY)
        else:
            shape = (int(rng.integers(3, 15)), int(rng.integers(3, 15)))
            grid = Grid(origin=np.full(2, -0.3), spacing=0.1, shape=shape, frame=IDENTITY)
            ring = np.column_stack([grid.x[rng.integers(0, shape[1], n)],
                                    grid.y[rng.integers(0, shape[0], n)]])
        found.append((grid, ring))
    return found


def test_inside_mask_is_contains_xy_on_random_rings() -> None:
    for grid, ring in random_rings(np.random.default_rng(1234), 600):
        np.testing.assert_array_equal(inside_mask(grid, ring), contains_xy(grid, ring))


UIUC = sorted(SAMPLE.glob("*.dat")) if SAMPLE.is_dir() else []


@pytest.mark.skipif(not UIUC, reason=f"{SAMPLE} is absent")
@pytest.mark.parametrize("cells", [128, 1024])
def test_inside_mask_is_contains_xy_on_uiuc_grids(cells: int) -> None:
    """The pipeline's grids: each file's outline in its oriented frame."""
    for path in UIUC:
        ring = prepare_contour(camberline.read_dat(camberline.decode_text(path.read_bytes()))).ring
        ring_g = oriented_box(ring).frame.to_local(ring)
        grid = cartesian_grid(ring_g, cells, IDENTITY)
        np.testing.assert_array_equal(inside_mask(grid, ring_g), contains_xy(grid, ring_g),
                                      err_msg=path.name)


def brute_interface(inside: np.ndarray) -> np.ndarray:
    """Reference: a cell loop over the four neighbours."""
    ny, nx = inside.shape
    out = np.zeros_like(inside)
    for r in range(ny):
        for c in range(nx):
            for dr, dc in ((0, 1), (0, -1), (1, 0), (-1, 0)):
                rr, cc = r + dr, c + dc
                if 0 <= rr < ny and 0 <= cc < nx and inside[rr, cc] != inside[r, c]:
                    out[r, c] = True
    return out


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_interface_cells_matches_cell_loop(seed: int) -> None:
    inside = np.random.default_rng(seed).uniform(size=(17, 23)) < 0.4
    np.testing.assert_array_equal(interface_cells(inside), brute_interface(inside))


def test_interface_cells_small_cases() -> None:
    single = np.zeros((5, 5), dtype=bool)
    single[2, 2] = True
    expected = np.zeros((5, 5), dtype=bool)
    expected[2, 2] = expected[1, 2] = expected[3, 2] = expected[2, 1] = expected[2, 3] = True
    np.testing.assert_array_equal(interface_cells(single), expected)  # no diagonals
    assert not interface_cells(np.zeros((4, 4), dtype=bool)).any()
    assert not interface_cells(np.ones((4, 4), dtype=bool)).any()
    assert interface_cells(single).dtype == bool


@pytest.mark.parametrize("cells", [48, 200])
def test_signed_level_set(cells: int) -> None:
    ring_g, grid = naca_grid(cells)
    h = grid.spacing
    inside = inside_mask(grid, ring_g)
    phi = signed_level_set(grid, ring_g, inside)
    edge = interface_cells(inside)
    # Sign: positive inside, negative outside, nowhere zero off the outline.
    assert np.all(phi[inside] > 0) and np.all(phi[~inside] < 0)
    # +-h away from the interface.
    np.testing.assert_array_equal(phi[~edge], np.where(inside[~edge], h, -h))
    # Exact distance to the outline on interface cells, which lie within h of it.
    rows, cols = np.nonzero(edge)
    centres = shapely.points(grid.x[cols], grid.y[rows])
    exact = shapely.distance(shapely.LinearRing(ring_g), centres)
    np.testing.assert_allclose(np.abs(phi[rows, cols]), exact, rtol=0, atol=EXACT)
    assert np.max(exact) <= h + EXACT


def test_signed_level_set_circle_is_radius_minus_r() -> None:
    """For a 2000-gon of radius R the ring is within R (1 - cos(pi / 2000)) ~ 5e-7 R of the
    circle, so interface values are R - r to that."""
    radius, centre = 0.45, np.array([0.5, 0.0])
    ring = ellipse_ring(radius, radius, tuple(centre), n=2000)
    grid = cartesian_grid(ring, 64, IDENTITY)
    inside = inside_mask(grid, ring)
    phi = signed_level_set(grid, ring, inside)
    rows, cols = np.nonzero(interface_cells(inside))
    r = np.hypot(grid.x[cols] - centre[0], grid.y[rows] - centre[1])
    sagitta = radius * (1 - np.cos(np.pi / 2000))
    np.testing.assert_allclose(phi[rows, cols], radius - r, rtol=0, atol=sagitta + EXACT)
