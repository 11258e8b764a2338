"""Stage 6: chain the ridge cells into one ordered polyline (paper §3.5).

The ridge mask's largest 8-connected component is a tree of cells; its longest path is the
camber line, and the short forks that a medial axis grows into a round leading edge, a blunt
trailing edge or a noisy outline fall away.
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage

from . import _kernels
from .grid import Grid

__all__ = ["chain_points", "longest_chain", "stray_extent"]


def longest_chain(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Cells of the longest path through the largest connected part of a mask.

    Parameters
    ----------
    mask : ndarray of bool, shape (ny, nx)

    Returns
    -------
    rows, cols : ndarray of int
        Cells on the path, ordered from one end to the other.
    step : ndarray of int
        Each cell's number of steps from the first end; cells of a two-cell-wide ridge share
        a step.

    Examples
    --------
    A row with a two-cell fork up from its middle, and a lone cell apart: both fall away.

    >>> mask = np.zeros((3, 7), dtype=bool)
    >>> mask[2, :] = mask[1, 3] = mask[0, 3] = mask[0, 6] = True
    >>> [part.tolist() for part in longest_chain(mask)]
    [[2, 2, 2, 1, 2, 2, 2, 2], [0, 1, 2, 3, 3, 4, 5, 6], [0, 1, 2, 3, 3, 4, 5, 6]]
    """
    rows, cols = np.nonzero(mask)
    if not len(rows):
        empty = np.empty(0, dtype=int)
        return empty, empty, empty
    order, step = _kernels.longest_path(_kernels.neighbours(*mask.shape, rows, cols), cols)
    return rows[order], cols[order], step


def chain_points(grid: Grid, distance: np.ndarray, mask: np.ndarray, offset: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray]:
    """Ridge chain as points (grid frame) and their distances, in chain order.

    Cells of a two-cell-wide stretch of ridge share a step along the chain and are averaged.

    Parameters
    ----------
    grid : Grid
    distance : ndarray, shape (ny, nx)
        Distance field on the grid.
    mask : ndarray of bool, shape (ny, nx)
        Ridge cells (:func:`camberline.ridge.ridge_cells`).
    offset : ndarray, shape (ny, nx)
        The crest's height in rows relative to each ridge cell.

    Returns
    -------
    points : ndarray, shape (k, 2)
        One point per step of :func:`longest_chain`, from one end to the other.
    distance : ndarray, shape (k,)
        The distance field, averaged over each point's cells.

    Examples
    --------
    >>> from camberline.frame import Frame
    >>> grid = Grid(np.zeros(2), 0.5, (3, 4), Frame(np.zeros(2), np.eye(2), 1.0))
    >>> mask = np.zeros((3, 4), dtype=bool)
    >>> mask[1] = True
    >>> points, distance = chain_points(grid, np.ones((3, 4)), mask, np.full((3, 4), 0.2))
    >>> points.tolist(), distance.tolist()
    ([[0.0, 0.6], [0.5, 0.6], [1.0, 0.6], [1.5, 0.6]], [1.0, 1.0, 1.0, 1.0])
    """
    rows, cols, step = longest_chain(mask)
    if len(rows) == 0:
        return np.empty((0, 2)), np.empty(0)
    count = np.bincount(step)
    keep = count > 0
    x = np.bincount(step, grid.x[cols])[keep] / count[keep]
    y = np.bincount(step, grid.y[rows] + grid.spacing * offset[rows, cols])[keep] / count[keep]
    d = np.bincount(step, distance[rows, cols])[keep] / count[keep]
    return np.stack([x, y], axis=1), d


def stray_extent(mask: np.ndarray) -> float:
    """Length in cells (the diagonal of its bounding box) of the longest 8-connected part of
    a mask but its largest: the ridge apart from the chain's. One section's medial axis is one
    tree of cells, whose forks fall apart from it within about an inscribed radius; a ridge
    apart from it and longer than the section is thick is another body's.

    Examples
    --------
    A chain, a five-cell ridge apart, and a lone cell:

    >>> mask = np.zeros((6, 12), dtype=bool)
    >>> mask[0, :] = mask[3, 2:7] = mask[5, 10] = True
    >>> round(stray_extent(mask), 3), stray_extent(mask[:1])
    (5.099, 0.0)
    """
    labels, count = ndimage.label(mask, structure=np.ones((3, 3), dtype=bool))
    if count < 2:
        return 0.0
    extents = np.array([np.hypot(rows.stop - rows.start, cols.stop - cols.start)
                        for rows, cols in ndimage.find_objects(labels)])
    extents[np.argmax(np.bincount(labels.ravel())[1:])] = 0.0
    return float(extents.max())
