"""Stage 5: the derivative of the distance field and the ridge that marks the camber line.

The ridge of the distance field is the medial axis: across it the cross-chord derivative
changes sign and the gradient's magnitude drops below one.
"""

from __future__ import annotations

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
    d_dy, d_dx = np.gradient(distance, spacing)
    return np.stack([d_dx, d_dy])


def ridge_cells(
    distance: np.ndarray, gradient: np.ndarray, inside: np.ndarray, *, subcell: bool = True
) -> tuple[np.ndarray, np.ndarray]:
    """Cells on the ridge and the ridge's height within each marked column pair.

    A ridge crosses a column between rows ``j`` and ``j + 1`` where ``d/dy`` goes from
    positive to non-positive; the cell of the pair nearer the crest is marked.

    Parameters
    ----------
    distance, gradient : ndarray
        Field and its central-difference derivative.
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
    >>> mask, offset = ridge_cells(distance, gradient, np.ones((5, 3), dtype=bool))
    >>> mask[:, 1].tolist(), offset[:, 1].tolist()
    ([False, False, True, False, False], [0.0, 0.0, 0.25, 0.0, 0.0])
    """
    d_dx, d_dy = gradient
    below, above = d_dy[:-1], d_dy[1:]
    pair = (below > 0) & (above <= 0) & inside[:-1] & inside[1:]
    crest = np.where(pair, below / np.where(pair, below - above, 1.0), 0.0)  # in [0, 1)
    upper_nearer = crest > 0.5
    slope = np.hypot(d_dx, d_dy)
    mask = np.zeros_like(inside)
    offset = np.zeros(distance.shape)
    lower_rows = pair & ~upper_nearer
    upper_rows = pair & upper_nearer
    mask[:-1] |= lower_rows
    mask[1:] |= upper_rows
    if subcell:
        offset[:-1] = np.where(lower_rows, crest, 0.0)
        offset[1:] = np.where(upper_rows, crest - 1.0, offset[1:])
    mask &= slope < RIDGE_MAX_SLOPE
    offset[~mask] = 0.0
    return mask, offset
