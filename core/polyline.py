"""Arrays along rings and polylines: shifts along a ring, runs of groups, and the distances
and crossings between grid cells, lines and a ring's edges.

The distances serve the level-set initialisation (:mod:`camberline.grid`), the crossings the
refinement against the exact contour (:mod:`camberline.refine`); both are compiled loops
(:mod:`camberline._kernels`), since the cells and stations are many and the edges each meets
few.
"""

from __future__ import annotations

import numpy as np

from . import _kernels

__all__ = [
    "bounds",
    "cyclic_shift",
    "distance_near_ring",
    "edge_lengths",
    "extent",
    "group_offsets",
    "lengths",
    "ring_segments",
    "signed_area",
    "vertical_crossings",
]


def cyclic_shift(values: np.ndarray, shift: int) -> np.ndarray:
    """``np.roll(values, shift, axis=0)``: a ring's values moved ``shift`` places along it,
    without np.roll's generic axis handling, five times its cost on a ring of a hundred
    points (and rings are rolled a score of times an extraction).

    Examples
    --------
    >>> cyclic_shift(np.arange(5), 1).tolist(), cyclic_shift(np.arange(5), -2).tolist()
    ([4, 0, 1, 2, 3], [2, 3, 4, 0, 1])
    >>> triangle = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    >>> cyclic_shift(triangle, -1).tolist()  # each vertex's successor
    [[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]]
    """
    cut = -shift % len(values) if len(values) else 0
    return np.concatenate((values[cut:], values[:cut]))


def bounds(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each coordinate's least and greatest value over points of shape (n, d), a column at
    a time: numpy reduces an (n, 2) array along its first axis many times slower than its
    columns one by one.

    Examples
    --------
    >>> lo, hi = bounds(np.array([[2.0, 1.0], [6.0, 3.0], [4.0, -1.0]]))
    >>> lo.tolist(), hi.tolist()
    ([2.0, -1.0], [6.0, 3.0])
    """
    columns = np.asarray(points, dtype=float).T
    return (np.array([float(column.min()) for column in columns]),
            np.array([float(column.max()) for column in columns]))


def extent(points: np.ndarray) -> float:
    """The largest of the points' spans along the coordinates (:func:`bounds`), 0 for none.

    Examples
    --------
    >>> extent(np.array([[2.0, 1.0], [6.0, 3.0]])), extent(np.zeros((0, 2)))
    (4.0, 0.0)
    """
    if not len(points):
        return 0.0
    lo, hi = bounds(points)
    return float(np.max(hi - lo))


def signed_area(ring: np.ndarray) -> float:
    """Area enclosed by a closed ring given without its closing vertex (the shoelace
    formula): positive when it runs counter-clockwise.

    Examples
    --------
    >>> square = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]])
    >>> signed_area(square), signed_area(square[::-1])
    (4.0, -4.0)
    """
    x, y = ring[:, 0], ring[:, 1]
    return 0.5 * float(np.dot(x, cyclic_shift(y, -1)) - np.dot(cyclic_shift(x, -1), y))


def edge_lengths(ring: np.ndarray) -> np.ndarray:
    """Length of each edge of a closed ring given without its closing vertex, edge ``k``
    running from vertex ``k`` to vertex ``k + 1`` (the last back to vertex 0).

    Examples
    --------
    >>> edge_lengths(np.array([[0.0, 0.0], [3.0, 0.0], [3.0, 4.0]])).tolist()
    [3.0, 4.0, 5.0]
    """
    return lengths(cyclic_shift(ring, -1) - ring)


def lengths(vectors: np.ndarray) -> np.ndarray:
    """Length of each of vectors of shape (n, 2): their squares summed in place, a column at a
    time (``np.hypot`` of the columns, or a sum along the rows, takes several times as long
    on a dense outline's edges).

    Examples
    --------
    >>> lengths(np.array([[3.0, 4.0], [0.0, -2.0]])).tolist()
    [5.0, 2.0]
    """
    vectors = np.asarray(vectors, dtype=float)
    squared = vectors[:, 0] * vectors[:, 0]
    squared += vectors[:, 1] * vectors[:, 1]
    return np.sqrt(squared, out=squared)


def group_offsets(counts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For groups of ``counts[i]`` consecutive items, each item's group and its offset in it.

    Examples
    --------
    >>> group, offset = group_offsets(np.array([2, 0, 3]))
    >>> group.tolist(), offset.tolist()
    ([0, 0, 2, 2, 2], [0, 1, 0, 1, 2])
    """
    group = np.repeat(np.arange(len(counts)), counts)
    return group, np.arange(len(group)) - np.repeat(np.cumsum(counts) - counts, counts)


def ring_segments(ring: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Start and end points of the edges of a closed ring given without its closing vertex.

    Examples
    --------
    >>> starts, ends = ring_segments(np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]))
    >>> ends.tolist()
    [[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]]
    """
    return ring, cyclic_shift(ring, -1)


def distance_near_ring(
    rows: np.ndarray, cols: np.ndarray, origin: np.ndarray, spacing: float, ring: np.ndarray
) -> np.ndarray:
    """Exact distance from grid cells next to a ring (within one cell of it) to the ring.

    Each edge is sampled every cell and stamps the 5 x 5 cells around each sample; a cell is
    measured against the edges that stamped it. That holds its nearest edge: the nearest
    point lies within one cell (a 4-neighbour is across the ring), a sample of its edge
    within half a cell of that, so the sample is within 1.5 cells along each axis and its
    cell at most two cells away.

    Parameters
    ----------
    rows, cols : ndarray of int, shape (m,)
        The cells, each within one cell (4-neighbour) of the ring.
    origin : ndarray, shape (2,)
        Centre of cell ``[0, 0]``.
    spacing : float
        Cell size.
    ring : ndarray, shape (n, 2)
        Closed ring without its closing vertex.

    Returns
    -------
    ndarray, shape (m,)

    Examples
    --------
    Two cells of 0.1, centred at (-0.05, -0.05) and (0.05, 0.05), by a triangle's corner:

    >>> triangle = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    >>> cells = np.array([0, 1])
    >>> distance_near_ring(cells, cells, np.array([-0.05, -0.05]), 0.1, triangle).round(6).tolist()
    [0.070711, 0.05]
    """
    if not len(rows):
        return np.empty(0)
    return _kernels.distance_near_ring(
        np.ascontiguousarray(rows, dtype=np.int64), np.ascontiguousarray(cols, dtype=np.int64),
        np.ascontiguousarray(origin, dtype=float), float(spacing),
        np.ascontiguousarray(ring, dtype=float))


def vertical_crossings(starts: np.ndarray, ends: np.ndarray, xs: np.ndarray) -> np.ndarray:
    """Heights at which segments cross the vertical lines ``x = xs``.

    A segment counts for the half-open interval [min x, max x), so that a line through a
    shared vertex sees each boundary passage exactly once.

    Returns
    -------
    ndarray, shape (len(xs), k)
        Crossing heights sorted ascending per line, padded with +inf; k is the largest number
        of crossings of any line (at least 1).

    Examples
    --------
    >>> square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    >>> vertical_crossings(*ring_segments(square), np.array([0.5, 2.0])).tolist()
    [[0.0, 1.0], [inf, inf]]
    """
    return _kernels.vertical_crossings(np.ascontiguousarray(starts, dtype=float),
                                       np.ascontiguousarray(ends, dtype=float),
                                       np.ascontiguousarray(xs, dtype=float))
