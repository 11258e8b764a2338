"""Arrays along rings and polylines: shifts along a ring, runs of groups, and the distances
and crossings between grid cells, lines and a ring's edges.

The distances serve the level-set initialisation (:mod:`core.grid`), the crossings the
refinement against the exact contour (:mod:`core.refine`); both are compiled loops, since
the cells and stations are many and the edges each meets few.
"""

from __future__ import annotations

import numba
import numpy as np

__all__ = [
    "cyclic_shift",
    "distance_near_ring",
    "edge_lengths",
    "group_offsets",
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
    return np.hypot(*(cyclic_shift(ring, -1) - ring).T)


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
    return _distance_near_ring(rows, cols, np.asarray(origin, dtype=float), float(spacing),
                               np.ascontiguousarray(ring, dtype=float))


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _distance_near_ring(rows: np.ndarray, cols: np.ndarray, origin: np.ndarray,
                        spacing: float, ring: np.ndarray) -> np.ndarray:
    """:func:`distance_near_ring`, compiled: the stamps are looked up in an image of the
    cells' numbers over the box that holds the cells."""
    top, left = rows.min(), cols.min()
    number = np.full((rows.max() - top + 1, cols.max() - left + 1), -1)
    for cell in range(len(rows)):
        number[rows[cell] - top, cols[cell] - left] = cell
    best = np.full(len(rows), np.inf)
    n = len(ring)
    for edge in range(n):
        ax, ay = ring[edge, 0], ring[edge, 1]
        ex, ey = ring[(edge + 1) % n, 0] - ax, ring[(edge + 1) % n, 1] - ay
        length2 = ex * ex + ey * ey
        safe = 1.0 if length2 == 0 else length2  # a zero-length edge is its start: t = 0
        pieces = max(np.ceil(np.hypot(ex, ey) / spacing), 1.0)
        for j in range(int(pieces)):
            fraction = j / pieces
            row = int(np.rint((ay + fraction * ey - origin[1]) / spacing)) - top
            col = int(np.rint((ax + fraction * ex - origin[0]) / spacing)) - left
            for r in range(max(row - 2, 0), min(row + 3, number.shape[0])):
                for c in range(max(col - 2, 0), min(col + 3, number.shape[1])):
                    cell = number[r, c]
                    if cell < 0:
                        continue
                    px, py = origin[0] + spacing * cols[cell], origin[1] + spacing * rows[cell]
                    t = min(max(((px - ax) * ex + (py - ay) * ey) / safe, 0.0), 1.0)
                    best[cell] = min(best[cell], (px - (ax + t * ex)) ** 2
                                     + (py - (ay + t * ey)) ** 2)
    return np.sqrt(best)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _argsort(values: np.ndarray) -> np.ndarray:
    """The indices that sort ``values`` (stably, NaN last), by merging runs of doubling
    width: numba's own sorts cost a second and a half of compiling."""
    n = len(values)
    order, merged = np.arange(n), np.empty(n, dtype=np.int64)
    width = 1
    while width < n:
        for lo in range(0, n, 2 * width):
            middle, hi = min(lo + width, n), min(lo + 2 * width, n)
            i, j = lo, middle
            for k in range(lo, hi):
                a_first = j >= hi or (i < middle and (values[order[i]] <= values[order[j]]
                                                       or np.isnan(values[order[j]])))
                merged[k] = order[i] if a_first else order[j]
                i, j = (i + 1, j) if a_first else (i, j + 1)
        order, merged = merged, order
        width *= 2
    return order


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _bisect_left(ordered: np.ndarray, value: float) -> int:
    """Where a finite ``value`` goes in ``ordered`` (NaN last), before its equals:
    ``np.searchsorted``'s left side, without its second of compiling."""
    lo, hi = 0, len(ordered)
    while lo < hi:
        mid = (lo + hi) // 2
        if ordered[mid] < value:
            lo = mid + 1
        else:
            hi = mid
    return lo


@numba.njit(cache=True, nogil=True, error_model="numpy")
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
    # Each segment's lines, found among the sorted stations (not a lines x segments loop).
    order = _argsort(xs)
    ranked = xs[order]
    first, stop = np.empty(len(starts), np.int64), np.empty(len(starts), np.int64)
    count = np.zeros(len(xs), dtype=np.int64)
    for segment in range(len(starts)):
        x0, x1 = starts[segment, 0], ends[segment, 0]
        first[segment] = _bisect_left(ranked, min(x0, x1))
        stop[segment] = _bisect_left(ranked, max(x0, x1))
        for j in range(first[segment], stop[segment]):
            count[order[j]] += 1
    most = 1
    for line in range(len(xs)):
        most = max(most, count[line])
    crossings = np.full((len(xs), most), np.inf)
    count[:] = 0
    for segment in range(len(starts)):
        x0, y0 = starts[segment, 0], starts[segment, 1]
        x1, y1 = ends[segment, 0], ends[segment, 1]
        for j in range(first[segment], stop[segment]):
            line = order[j]
            y = y0 + (xs[line] - x0) * (y1 - y0) / (x1 - x0)
            # Inserted in order: a line crosses a ring a few times (a generic sort of each
            # line's few would cost seconds more of compiling).
            k = count[line]
            while k > 0 and crossings[line, k - 1] > y:
                crossings[line, k] = crossings[line, k - 1]
                k -= 1
            crossings[line, k] = y
            count[line] += 1
    return crossings
