"""Stage 4: the distance field inside the section.

Two solvers, as in the paper: fast marching (scikit-fmm) from the sub-cell level set, and the
heat equation (Alg. 3) turned into a distance through the flat-wall solution.
"""

from __future__ import annotations

import numpy as np
import skfmm
from scipy.special import erfcinv

from .grid import interface_cells

__all__ = ["HEAT_SIGMA", "HEAT_STOP", "fast_marching", "heat"]

HEAT_SIGMA = 0.25
"""Explicit scheme's ``k dt / h^2`` (paper: k = 1, sigma = 0.25, dt = sigma h^2 / k)."""
HEAT_STOP = 0.1
"""Iterate until every interior cell has warmed to this value (paper, Alg. 3)."""


def fast_marching(phi: np.ndarray, spacing: float) -> np.ndarray:
    """Distance to the zero level set of ``phi`` where ``phi`` is positive (inside), and on
    the cells next to it outside (negative there).

    Only the inside is wanted, and the cells across the contour from it hold the zero level
    set, so the march is kept to them: the inside's values are the same as the whole grid's,
    in less than half the time. Farther outside the field is ``-spacing``. Where a cell's
    centre lies on the contour (``phi`` zero) its outer neighbours hold the level set too,
    and the whole grid is marched.

    Parameters
    ----------
    phi : ndarray, shape (ny, nx)
        Level-set function; its zero crossings between cells locate the contour.
    spacing : float
        Cell size.

    Returns
    -------
    ndarray, shape (ny, nx)

    Examples
    --------
    Only where ``phi`` changes sign matters, not its scale: a contour at x = 0.05.

    >>> phi = np.tile(0.2 * np.arange(5) - 0.05, (3, 1))
    >>> fast_marching(10.0 * phi, 0.2)[1].round(6).tolist()
    [-0.05, 0.15, 0.35, 0.55, 0.75]
    >>> fast_marching(np.array([[-1.0, -1.0, -1.0, 1.0, 1.0]]), 1.0).round(6).tolist()
    [[-1.0, -1.0, -0.5, 0.5, 1.5]]
    """
    if not np.all(phi):
        return np.asarray(skfmm.distance(phi, dx=spacing, order=2))
    inside = phi > 0
    marched = inside | interface_cells(inside)
    distance = skfmm.distance(np.ma.MaskedArray(phi, mask=~marched), dx=spacing, order=2)
    return np.where(marched, np.ma.getdata(distance), -spacing)


def heat(inside: np.ndarray, spacing: float) -> np.ndarray:
    """Distance-like field from the heat equation with the outline held at temperature 1.

    The interior starts at 0 and is stepped explicitly (five-point Laplacian) until its
    coldest cell reaches :data:`HEAT_STOP`. The temperature ``u`` after time ``t`` is turned
    into a length with the flat-wall solution ``u = erfc(d / (2 sqrt(k t)))``, so the field
    has the units and, near the wall, the values of a distance; zero outside.

    Parameters
    ----------
    inside : ndarray of bool, shape (ny, nx)
        Cells inside the section; the grid's border cells must be outside.
    spacing : float
        Cell size ``h``; with k = 1 the time step is ``sigma h^2``.

    Returns
    -------
    ndarray, shape (ny, nx)

    Examples
    --------
    A square of 5 x 5 interior cells: the field peaks in the middle, zero outside.

    >>> inside = np.zeros((7, 7), dtype=bool)
    >>> inside[1:-1, 1:-1] = True
    >>> heat(inside, 1.0)[3].round(2).tolist()
    [0.0, 0.63, 1.11, 1.32, 1.11, 0.63, 0.0]
    """
    u = np.where(inside, 0.0, 1.0)
    core = u[1:-1, 1:-1]  # a view: updated in place
    inner = inside[1:-1, 1:-1]
    steps = 0
    while inside.any() and core[inner].min() < HEAT_STOP:
        for _ in range(8):  # check the stopping rule every few steps: min() costs a step
            laplacian = u[:-2, 1:-1] + u[2:, 1:-1] + u[1:-1, :-2] + u[1:-1, 2:] - 4.0 * core
            core += HEAT_SIGMA * np.where(inner, laplacian, 0.0)
        steps += 8
    time = steps * HEAT_SIGMA * spacing**2
    return np.where(inside, 2.0 * np.sqrt(time) * erfcinv(np.clip(u, 1e-300, 1.0)), 0.0)
