"""Stage 6: chain the ridge cells into one ordered polyline (paper §3.5).

The ridge mask's largest 8-connected component is a tree of cells; its longest path is the
camber line, and the short forks that a medial axis grows into a round leading edge, a blunt
trailing edge or a noisy outline fall away.
"""

from __future__ import annotations

import numba
import numpy as np

from .grid import Grid

__all__ = ["chain_points", "longest_chain"]

_ROW_SHIFTS = np.array([-1, -1, -1, 0, 0, 1, 1, 1])
_COL_SHIFTS = np.array([-1, 0, 1, -1, 1, -1, 0, 1])
"""The 8-neighbourhood, as (row, column) shifts."""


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
    order, step = _longest_path(_neighbours(mask.shape, rows, cols), cols)
    return rows[order], cols[order], step


# Compiled: its dozen numpy calls on a few hundred cells cost more than the floods.
@numba.njit(cache=True, nogil=True, error_model="numpy")
def _longest_path(neighbours: np.ndarray, cols: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The cells (by number) of a longest path through the largest component, from one end,
    and their steps along it (cells of a two-cell-wide ridge in the order of their
    numbers)."""
    # Scalar loops only: numba compiles fancy indexing and np.flatnonzero seconds longer.
    member = _largest_component(neighbours)
    # Double sweep: the cell farthest from any cell ends a longest path. Start from the
    # leftmost and rightmost cells of the component (the first such by number), usually
    # the two ends already, and sweep again if not. Steps are -1 off the component, so the
    # farthest cell and the path test pick only its cells.
    left = right = -1
    for cell in range(len(neighbours)):
        if member[cell]:
            if left < 0 or cols[cell] < cols[left]:
                left = cell
            if right < 0 or cols[cell] > cols[right]:
                right = cell
    from_left, from_right = _steps(neighbours, left), _steps(neighbours, right)
    first = _farthest(from_right)
    if first == left:
        from_first = from_left
        last = _farthest(from_first)
        from_last = from_right if last == right else _steps(neighbours, last)
    else:
        from_first = _steps(neighbours, first)
        last = _farthest(from_first)
        from_last = _steps(neighbours, last)
    # The path's cells by step, a counting sort (numba's sorts cost seconds to compile).
    length = from_first[last]
    count = np.zeros(length + 2, dtype=np.int64)
    for cell in range(len(neighbours)):
        if from_first[cell] + from_last[cell] == length:
            count[from_first[cell] + 1] += 1
    for step in range(1, length + 2):
        count[step] += count[step - 1]
    order, step = np.empty(count[length + 1], np.int64), np.empty(count[length + 1], np.int64)
    for cell in range(len(neighbours)):
        if from_first[cell] + from_last[cell] == length:
            at = count[from_first[cell]]
            order[at], step[at] = cell, from_first[cell]
            count[from_first[cell]] += 1
    return order, step


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _farthest(steps: np.ndarray) -> int:
    """The first cell of the most steps (``np.argmax``)."""
    best = 0
    for cell in range(len(steps)):
        if steps[cell] > steps[best]:
            best = cell
    return best


# Compiled floods, not scipy.sparse.csgraph: a mask holds a few hundred cells, on which
# building and slicing sparse graphs cost ten times the search (0.4 ms a mask).
@numba.njit(cache=True, nogil=True, error_model="numpy")
def _neighbours(shape: tuple[int, int], rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
    """Each cell's 8-neighbours among the cells, as cell numbers (-1: none), shape (n, 8)."""
    index = np.full(shape, -1)
    for cell in range(len(rows)):
        index[rows[cell], cols[cell]] = cell
    neighbours = np.full((len(rows), 8), -1)
    for cell in range(len(rows)):
        for k in range(8):
            row, col = rows[cell] + _ROW_SHIFTS[k], cols[cell] + _COL_SHIFTS[k]
            if 0 <= row < shape[0] and 0 <= col < shape[1]:
                neighbours[cell, k] = index[row, col]
    return neighbours


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _flood(neighbours: np.ndarray, source: int, steps: np.ndarray, queue: np.ndarray) -> int:
    """Breadth-first from the source through the cells not reached yet (step -1): writes
    their steps from it and puts them at the queue's front, in the order reached; returns
    how many it reached."""
    queue[0], steps[source] = source, 0
    head, tail = 0, 1
    while head < tail:
        cell = queue[head]
        head += 1
        for other in neighbours[cell]:
            if other >= 0 and steps[other] < 0:
                steps[other] = steps[cell] + 1
                queue[tail] = other
                tail += 1
    return tail


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _largest_component(neighbours: np.ndarray) -> np.ndarray:
    """Whether each cell is in the largest 8-connected component. Of equally large ones, the
    one holding the lowest-numbered cell wins (components found in order of their first
    cell)."""
    steps = np.full(len(neighbours), -1)
    queue = np.empty(len(neighbours), dtype=np.int64)
    component = np.empty(len(neighbours), dtype=np.int64)
    largest, size, found = -1, 0, 0
    for seed in range(len(neighbours)):
        if steps[seed] < 0:
            reached = _flood(neighbours, seed, steps, queue)
            for j in range(reached):
                component[queue[j]] = found
            if reached > size:
                largest, size = found, reached
            found += 1
    member = np.zeros(len(neighbours), dtype=np.bool_)
    for cell in range(len(neighbours)):
        member[cell] = component[cell] == largest
    return member


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _steps(neighbours: np.ndarray, source: int) -> np.ndarray:
    """Breadth-first steps from the source to every cell (-1 where it does not reach)."""
    steps = np.full(len(neighbours), -1)
    _flood(neighbours, source, steps, np.empty(len(neighbours), dtype=np.int64))
    return steps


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
        Ridge cells (:func:`core.ridge.ridge_cells`).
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
    >>> from core.frame import Frame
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
