"""Stage 3: the Cartesian mesh and the contour's zero level set on it.

The grid lives in the oriented frame (box length 1). Cells cut by the contour carry the
signed distance to the exact outline, so the fast-marching solver starts from the contour's
sub-cell position instead of a mask snapped to cell centres.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
import shapely

from . import _kernels
from .frame import Frame
from .polyline import distance_near_ring, ring_segments

__all__ = [
    "Grid", "GridPlan", "cartesian_grid", "grid_plan", "inside_mask", "interface_cells",
    "signed_level_set",
]

MARGIN_CELLS = 3
"""Cells of outside space around the section's box, so the interface is never on the edge."""
_BEYOND = 1 + 2 * MARGIN_CELLS
"""Cells of a grid's side beyond the section's extent in cells: the margins and one more (the
extent's cells count its ends' centres)."""

_OUTSIDE, _INSIDE, _UNSURE = np.uint8(0), np.uint8(1), np.uint8(2)
"""A cell's state in the scanline fill: :func:`inside_mask` asks GEOS about the unsure ones."""

_CROSSING_ERROR = 16 * np.finfo(float).eps
"""A computed row crossing's error, over the ring's largest abscissa: ``x0 + (y - y0) (x1 - x0)
/ (y1 - y0)`` is off by at most 5.5 eps of it (five roundings of a term no larger than
``|x1 - x0|``, one of a sum no larger than the abscissa), for coordinates of order one; a
cell this close to a crossing may lie on either side of it, or on the edge."""


@dataclass(frozen=True, eq=False)
class Grid:
    """A uniform Cartesian grid.

    Attributes
    ----------
    origin : ndarray, shape (2,)
        Grid-frame coordinates of the centre of cell ``[0, 0]``.
    spacing : float
        Cell size ``h`` in grid-frame units.
    shape : tuple of int
        ``(ny, nx)``; arrays on the grid are indexed ``[row (y), column (x)]``.
    frame : Frame
        Grid frame -> input coordinates.
    """

    origin: np.ndarray
    spacing: float
    shape: tuple[int, int]
    frame: Frame

    @property
    def x(self) -> np.ndarray:
        """Cell-centre abscissae, shape (nx,)."""
        return self.origin[0] + self.spacing * np.arange(self.shape[1])

    @property
    def y(self) -> np.ndarray:
        """Cell-centre ordinates, shape (ny,)."""
        return self.origin[1] + self.spacing * np.arange(self.shape[0])


@dataclass(frozen=True)
class GridPlan:
    """The size of the work ahead, known once the grid is laid out and before any field is
    computed on it: what a caller needs to weigh a computation's cost.

    Attributes
    ----------
    points : int
        Distinct outline points.
    resolution : int
        Cells along the section's oriented box.
    shape : tuple of int
        ``(ny, nx)`` of the grid.
    across : float
        The oriented box's height in cells: the section is nowhere thicker, so no interior
        cell is farther than ``across / 2`` cells from the outline.
    """

    points: int
    resolution: int
    shape: tuple[int, int]
    across: float

    @property
    def cells(self) -> int:
        """Cells of the grid."""
        return self.shape[0] * self.shape[1]

    @classmethod
    def of_box(cls, thickness: float, resolution: int, points: int) -> GridPlan:
        """The plan of a section whose oriented box is ``thickness`` box lengths thick, its
        grid laid out as :func:`cartesian_grid` lays one over the box: what a computation
        will cost can be weighed before its outline is read.

        Examples
        --------
        >>> GridPlan.of_box(thickness=0.12, resolution=1000, points=160).shape
        (127, 1007)
        """
        across = thickness * resolution
        return cls(points=points, resolution=resolution,
                   shape=(math.ceil(across) + _BEYOND, resolution + _BEYOND), across=across)

    def at_resolution(self, resolution: int) -> GridPlan:
        """The same section's plan at another resolution: its extent in cells scales with
        the resolution, the margin does not.

        Examples
        --------
        >>> GridPlan.of_box(0.12, 1000, 160).at_resolution(500).shape
        (67, 507)
        """
        scale = resolution / self.resolution
        ny, nx = self.shape
        shape = (round((ny - _BEYOND) * scale) + _BEYOND, round((nx - _BEYOND) * scale) + _BEYOND)
        return dataclasses.replace(self, resolution=resolution, shape=shape,
                                   across=self.across * scale)


def grid_plan(grid: Grid, ring: np.ndarray, resolution: int) -> GridPlan:
    """The :class:`GridPlan` of ``grid`` laid over ``ring`` (grid frame).

    Examples
    --------
    >>> from camberline.frame import Frame
    >>> square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 0.5], [0.0, 0.5]])
    >>> frame = Frame(origin=np.zeros(2), axes=np.eye(2), scale=1.0)
    >>> plan = grid_plan(cartesian_grid(square, 16, frame), square, 16)
    >>> plan.shape, plan.cells, plan.across
    ((15, 23), 345, 8.0)
    """
    height = float(np.ptp(ring[:, 1]))
    return GridPlan(points=len(ring), resolution=resolution, shape=grid.shape,
                    across=height / grid.spacing)


def cartesian_grid(ring: np.ndarray, cells_along: int, frame: Frame) -> Grid:
    """Grid over the ring's bounding box plus a margin, ``cells_along`` cells per unit length.

    Parameters
    ----------
    ring : ndarray, shape (n, 2)
        Outline in the grid frame.
    cells_along : int
        Cells per unit length (the oriented box has length 1).
    frame : Frame
        Grid frame -> input coordinates, stored on the grid.

    Returns
    -------
    Grid
        Centred on the ring's bounding box, :data:`MARGIN_CELLS` cells beyond it each side.

    Examples
    --------
    >>> from camberline.frame import Frame
    >>> strip = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 0.3], [0.0, 0.3]])
    >>> grid = cartesian_grid(strip, 4, Frame(np.zeros(2), np.eye(2), 1.0))
    >>> grid.shape, grid.spacing, grid.x[[0, -1]].tolist(), grid.y[[0, -1]].round(6).tolist()
    ((9, 11), 0.25, [-0.75, 1.75], [-0.85, 1.15])
    """
    h = 1.0 / cells_along
    lo, hi = ring.min(axis=0), ring.max(axis=0)
    counts = np.ceil((hi - lo) / h).astype(int) + 1 + 2 * MARGIN_CELLS
    origin = (lo + hi) / 2 - h * (counts - 1) / 2  # centred: the margin is equal both sides
    return Grid(origin=origin, spacing=h, shape=(int(counts[1]), int(counts[0])), frame=frame)


def inside_mask(grid: Grid, ring: np.ndarray) -> np.ndarray:
    """Cells whose centre lies inside the ring (a centre on the ring is outside).

    GEOS's point-in-polygon test (``shapely.contains_xy``), as a scanline fill: each row is
    inside between pairs of its crossings with the ring's edges; GEOS decides the few cells
    within rounding of a crossing, or on a vertex or an edge along the row.

    Examples
    --------
    >>> from camberline.frame import Frame
    >>> strip = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 0.3], [0.0, 0.3]])
    >>> grid = cartesian_grid(strip, 4, Frame(np.zeros(2), np.eye(2), 1.0))
    >>> inside = inside_mask(grid, strip)
    >>> grid.x[inside.any(axis=0)].tolist(), grid.y[inside.any(axis=1)].round(6).tolist()
    ([0.25, 0.5, 0.75], [0.15])
    """
    xs, ys = grid.x, grid.y
    # The rows are the vertical lines of the ring mirrored about y = x, whose crossings count
    # an edge over [min y, max y), GEOS's rule: a row through a vertex meets it once, a
    # horizontal edge never.
    mirrored = np.ascontiguousarray(ring[:, ::-1], dtype=float)
    tolerance = _CROSSING_ERROR * float(np.abs(mirrored[:, 1]).max())
    state = _kernels.scan_rows(*ring_segments(mirrored), xs, ys, tolerance, _OUTSIDE, _INSIDE,
                               _UNSURE)
    inside = state == _INSIDE
    unsure = np.flatnonzero(state == _UNSURE)  # flat: a 2-d nonzero costs as much as the fill
    if len(unsure):
        rows, cols = np.divmod(unsure, len(xs))
        inside.flat[unsure] = shapely.contains_xy(shapely.Polygon(ring), xs[cols], ys[rows])
    return inside


def interface_cells(inside: np.ndarray) -> np.ndarray:
    """Cells with a 4-neighbour on the other side of the contour.

    Examples
    --------
    >>> inside = np.zeros((3, 4), dtype=bool)
    >>> inside[1, 1:3] = True
    >>> interface_cells(inside).astype(int).tolist()
    [[0, 1, 1, 0], [1, 1, 1, 1], [0, 1, 1, 0]]
    """
    edge = np.zeros_like(inside)
    across_x = inside[:, 1:] != inside[:, :-1]
    across_y = inside[1:, :] != inside[:-1, :]
    edge[:, 1:] |= across_x
    edge[:, :-1] |= across_x
    edge[1:, :] |= across_y
    edge[:-1, :] |= across_y
    return edge


def signed_level_set(grid: Grid, ring: np.ndarray, inside: np.ndarray) -> np.ndarray:
    """Level-set function: exact signed distance on interface cells, +-h elsewhere.

    Positive inside. Only the values next to a sign change locate the zero level set for the
    fast-marching solver, so the exact distance is computed there alone.

    Parameters
    ----------
    grid : Grid
    ring : ndarray, shape (n, 2)
        Outline in the grid frame.
    inside : ndarray of bool, shape (ny, nx)
        :func:`inside_mask` of the ring.

    Returns
    -------
    ndarray, shape (ny, nx)

    Examples
    --------
    The column through the middle of a strip 0.3 thick, cells of 0.25:

    >>> from camberline.frame import Frame
    >>> strip = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 0.3], [0.0, 0.3]])
    >>> grid = cartesian_grid(strip, 4, Frame(np.zeros(2), np.eye(2), 1.0))
    >>> phi = signed_level_set(grid, strip, inside_mask(grid, strip))
    >>> phi[2:7, 5].round(6).tolist()
    [-0.25, -0.1, 0.15, -0.1, -0.25]
    """
    phi = np.where(inside, grid.spacing, -grid.spacing)
    rows, cols = np.nonzero(interface_cells(inside))
    distance = distance_near_ring(rows, cols, grid.origin, grid.spacing, ring)
    phi[rows, cols] = np.where(inside[rows, cols], distance, -distance)
    return phi
