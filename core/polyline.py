"""Vectorised distances and crossings between points, lines and polylines.

Shared by the level-set initialisation (:mod:`core.grid`) and the refinement against the
exact contour (:mod:`core.refine`). Polylines are given as segment start and end arrays.
"""

from __future__ import annotations

import numba
import numpy as np

__all__ = [
    "distance_near_ring",
    "project_onto_segments",
    "ring_segments",
    "vertical_crossings",
]


def ring_segments(ring: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Start and end points of the edges of a closed ring given without its closing vertex.

    Examples
    --------
    >>> starts, ends = ring_segments(np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]))
    >>> ends.tolist()
    [[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]]
    """
    return ring, np.roll(ring, -1, axis=0)


def project_onto_segments(px: np.ndarray, py: np.ndarray, starts: np.ndarray,
                          ends: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Squared distance and nearest point (its x and y) from points to segments.

    Point coordinates ``px``, ``py`` broadcast against the segments' ``starts``/``ends``
    (which carry a trailing axis of 2), e.g. shape (m, 1) against (n, 2) for all pairs.

    Parameters
    ----------
    px, py : ndarray
        The points' coordinates.
    starts, ends : ndarray, shape (..., 2)
        The segments' end points.

    Returns
    -------
    distance2, x, y : ndarray
        Squared distance to each segment and the nearest point on it, in the broadcast shape.

    Examples
    --------
    The point (0.5, -1) against each edge of a triangle:

    >>> triangle = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    >>> distance2, x, y = project_onto_segments(0.5, -1.0, *ring_segments(triangle))
    >>> distance2.round(6).tolist(), x.tolist(), y.tolist()
    ([1.0, 1.25, 1.25], [0.5, 1.0, 0.0], [0.0, 0.0, 0.0])
    """
    ax, ay = starts[..., 0], starts[..., 1]
    ex, ey = ends[..., 0] - ax, ends[..., 1] - ay
    length2 = ex * ex + ey * ey
    safe = np.where(length2 == 0, 1.0, length2)  # a zero-length segment is its start: t = 0
    t = np.clip(((px - ax) * ex + (py - ay) * ey) / safe, 0.0, 1.0)
    fx, fy = ax + t * ex, ay + t * ey
    return (px - fx) ** 2 + (py - fy) ** 2, fx, fy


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
    starts, ends = ring_segments(ring)
    lengths = np.hypot(*(ends - starts).T)
    pieces = np.maximum(np.ceil(lengths / spacing), 1).astype(int)
    edge = np.repeat(np.arange(len(ring)), pieces)
    first = np.repeat(np.cumsum(pieces) - pieces, pieces)
    fraction = (np.arange(len(edge)) - first) / np.repeat(pieces, pieces)
    samples = starts[edge] + fraction[:, None] * (ends - starts)[edge]
    cell = np.rint((samples - origin) / spacing).astype(np.int64)
    shift = np.arange(-2, 3)
    stamp_row = (cell[:, 1:] + np.repeat(shift, 5)).ravel()
    stamp_col = (cell[:, :1] + np.tile(shift, 5)).ravel()
    stamp_edge = np.repeat(edge, 25)
    # Keep the stamps that land on a wanted cell, numbered by its position in rows/cols.
    width = max(int(cols.max(initial=0)), int(stamp_col.max(initial=0))) + 3
    key = (rows.astype(np.int64) + 2) * width + cols + 2
    order = np.argsort(key)
    stamp_key = (stamp_row + 2) * width + stamp_col + 2
    found = np.minimum(np.searchsorted(key[order], stamp_key), len(key) - 1)
    hit = key[order][found] == stamp_key
    target = order[found[hit]]
    x = origin[0] + spacing * cols[target]
    y = origin[1] + spacing * rows[target]
    dist2, _, _ = project_onto_segments(x, y, starts[stamp_edge[hit]], ends[stamp_edge[hit]])
    best = np.full(len(rows), np.inf)
    np.minimum.at(best, target, dist2)
    return np.sqrt(best)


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
    order = np.argsort(xs, kind="mergesort")
    ranked = xs[order]
    first = np.searchsorted(ranked, np.minimum(starts[:, 0], ends[:, 0]), side="left")
    stop = np.searchsorted(ranked, np.maximum(starts[:, 0], ends[:, 0]), side="left")
    count = np.zeros(len(xs), dtype=np.int64)
    for segment in range(len(starts)):
        for j in range(first[segment], stop[segment]):
            count[order[j]] += 1
    crossings = np.full((len(xs), max(count.max() if len(xs) else 0, 1)), np.inf)
    count[:] = 0
    for segment in range(len(starts)):
        x0, y0 = starts[segment, 0], starts[segment, 1]
        x1, y1 = ends[segment, 0], ends[segment, 1]
        for j in range(first[segment], stop[segment]):
            line = order[j]
            crossings[line, count[line]] = y0 + (xs[line] - x0) * (y1 - y0) / (x1 - x0)
            count[line] += 1
    for line in range(len(xs)):
        crossings[line, : count[line]] = np.sort(crossings[line, : count[line]])
    return crossings
