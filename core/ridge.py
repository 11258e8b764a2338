"""Stage 5: the derivative of the distance field and the ridge that marks the camber line.

The ridge of the distance field is the medial axis: across it the cross-chord derivative
changes sign and the gradient's magnitude drops below one.
"""

from __future__ import annotations

import numba
import numpy as np

__all__ = ["RIDGE_MAX_SLOPE", "central_gradient", "ridge_cells"]

RIDGE_MAX_SLOPE = 0.95
"""Largest |grad d| on a ridge cell: away from the medial axis |grad d| = 1."""


def central_gradient(distance: np.ndarray, spacing: float) -> np.ndarray:
    """Central-difference derivative ``(d/dx, d/dy)``, shape (2, ny, nx) (one-sided at the
    border).

    Examples
    --------
    >>> distance = np.tile([[0.0], [1.0], [2.0], [1.5], [0.5]], (1, 3))  # a crest along row 2
    >>> gradient = central_gradient(distance, 1.0)
    >>> gradient.shape, gradient[1, :, 0].tolist(), bool(gradient[0].any())
    ((2, 5, 3), [1.0, 1.0, 0.25, -0.75, -1.0], False)
    """
    distance = np.ascontiguousarray(distance, dtype=float)
    if min(distance.shape) < 2:  # as numpy.gradient: a difference needs two cells
        raise ValueError(f"a field of shape {distance.shape} has no central difference")
    return _central_gradient(distance, float(spacing))


# Compiled, as numpy.gradient's formulas: its axis-by-axis slicing and a stack cost more
# than the differences on a grid of a few thousand cells.
@numba.njit(cache=True, nogil=True, error_model="numpy")
def _central_gradient(distance: np.ndarray, spacing: float) -> np.ndarray:
    ny, nx = distance.shape
    gradient = np.empty((2, ny, nx))
    for j in range(ny):
        for i in range(nx):
            if 0 < i < nx - 1:
                gradient[0, j, i] = (distance[j, i + 1] - distance[j, i - 1]) / (2.0 * spacing)
            elif i == 0:
                gradient[0, j, i] = (distance[j, 1] - distance[j, 0]) / spacing
            else:
                gradient[0, j, i] = (distance[j, i] - distance[j, i - 1]) / spacing
            if 0 < j < ny - 1:
                gradient[1, j, i] = (distance[j + 1, i] - distance[j - 1, i]) / (2.0 * spacing)
            elif j == 0:
                gradient[1, j, i] = (distance[1, i] - distance[0, i]) / spacing
            else:
                gradient[1, j, i] = (distance[j, i] - distance[j - 1, i]) / spacing
    return gradient


def ridge_cells(gradient: np.ndarray, inside: np.ndarray, *, subcell: bool = True
                ) -> tuple[np.ndarray, np.ndarray]:
    """Cells on the ridge and the ridge's height within each marked column pair.

    A ridge crosses a column between rows ``j`` and ``j + 1`` where ``d/dy`` goes from
    positive to non-positive; the cell of the pair nearer the crest is marked.

    Parameters
    ----------
    gradient : ndarray, shape (2, ny, nx)
        The distance field's central-difference derivative (:func:`central_gradient`).
    inside : ndarray of bool
        Interior cells; both cells of a pair must be inside.
    subcell : bool
        Locate the crest between the two rows by the zero of the linearly interpolated
        derivative (exact for a symmetric kink); otherwise report the marked cell's row.

    Returns
    -------
    mask : ndarray of bool, shape (ny, nx)
    offset : ndarray, shape (ny, nx)
        For marked cells, the crest's height in rows relative to the marked cell (in
        (-1, 1)); zero elsewhere.

    Examples
    --------
    ``d/dy`` falls from 0.25 to -0.75 between rows 2 and 3: the crest is a quarter row above
    row 2.

    >>> distance = np.tile([[0.0], [1.0], [2.0], [1.5], [0.5]], (1, 3))
    >>> gradient = central_gradient(distance, 1.0)
    >>> mask, offset = ridge_cells(gradient, np.ones((5, 3), dtype=bool))
    >>> mask[:, 1].tolist(), offset[:, 1].tolist()
    ([False, False, True, False, False], [0.0, 0.0, 0.25, 0.0, 0.0])
    """
    return _ridge_cells(np.ascontiguousarray(gradient, dtype=float),
                        np.ascontiguousarray(inside, dtype=np.bool_), subcell)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _ridge_cells(gradient: np.ndarray, inside: np.ndarray, subcell: bool
                 ) -> tuple[np.ndarray, np.ndarray]:
    """:func:`ridge_cells` compiled (a dozen whole-grid numpy passes before)."""
    _, ny, nx = gradient.shape
    mask = np.zeros((ny, nx), dtype=np.bool_)
    offset = np.zeros((ny, nx))
    crests = np.full((ny, nx), np.nan)  # of the pair each cell is the lower row of
    for j in range(ny - 1):
        for i in range(nx):
            below, above = gradient[1, j, i], gradient[1, j + 1, i]
            if below > 0 and above <= 0 and inside[j, i] and inside[j + 1, i]:
                crests[j, i] = below / (below - above)  # in [0, 1)
    # A cell is marked as the lower row of a pair whose crest is nearer it, then as the
    # upper row of one whose crest is nearer that (which gives its offset).
    for j in range(ny - 1):
        for i in range(nx):
            if crests[j, i] <= 0.5:
                mask[j, i] = True
                offset[j, i] = crests[j, i] if subcell else 0.0
    for j in range(ny - 1):
        for i in range(nx):
            if crests[j, i] > 0.5:
                mask[j + 1, i] = True
                offset[j + 1, i] = crests[j, i] - 1.0 if subcell else 0.0
    for j in range(ny):
        for i in range(nx):
            if not np.hypot(gradient[0, j, i], gradient[1, j, i]) < RIDGE_MAX_SLOPE:
                mask[j, i] = False
            if not mask[j, i]:
                offset[j, i] = 0.0
    return mask, offset
