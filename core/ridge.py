"""Stage 5: the derivative of the distance field and the ridge that marks the camber line.

The ridge of the distance field is the medial axis: across it the cross-chord derivative
changes sign and the gradient's magnitude drops below one.
"""

from __future__ import annotations

import numpy as np

from . import _kernels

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
    return _kernels.central_gradient(distance, float(spacing))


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
    return _kernels.ridge_cells(np.ascontiguousarray(gradient, dtype=float),
                                np.ascontiguousarray(inside, dtype=np.bool_), subcell,
                                RIDGE_MAX_SLOPE)
