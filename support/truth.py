"""Ground truth for the accuracy tests: the medial-axis error of camber lines.

A true camber point is equidistant from both surfaces, so ``|d(p, upper) - d(p, lower)| / 2``
is its error. The surfaces are those of the *smooth* section: the analytic NACA formulas
evaluated densely, or a dense arc-length cubic spline through a file's points (smooth
through the nose, ends at the file's first and last points). The polylines are dense enough
(chord / 20,000) that their own sagitta, below 1e-9 chord, does not count. The error is
measured at the camber line's vertices *and* at the midpoints of its segments, since a
polyline is read by linear interpolation between its points. The surfaces are needed here
only, for checking: the pipeline never splits the outline into upper and lower surfaces.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import shapely
from scipy.interpolate import CubicSpline
from scipy.spatial import cKDTree

from camberline import CamberResult
from camberline.naca import naca, naca_surfaces

SAMPLE = Path(__file__).resolve().parents[2] / "shared" / "airfoils" / "uiuc-sample"
DATA = Path(__file__).resolve().parents[1] / "tests" / "data"
_DENSE = 20_001
"""Points per surface of the analytic sections."""
_PER_INTERVAL = 40
"""Samples of the file spline between consecutive file points."""


def naca_sides(code: str, n: int, spacing: str) -> tuple[np.ndarray, np.ndarray]:
    """Upper (TE -> LE) and lower (LE -> TE) surfaces of :func:`camberline.naca.naca`'s points."""
    points = naca(code, n, spacing=spacing)
    leading = (n + 2) // 2 - 1  # naca() lists the upper surface first, LE shared
    return points[: leading + 1], points[leading:]


def naca_truth(code: str) -> tuple[np.ndarray, np.ndarray]:
    """The analytic section's upper (TE -> LE) and lower (LE -> TE) surfaces, dense
    (cosine stations, so the nose is as finely drawn as the rest)."""
    x = 0.5 * (1.0 - np.cos(np.linspace(0.0, np.pi, _DENSE)))
    upper, lower = naca_surfaces(code, x)
    return upper[::-1], lower


def naca_medial_camber(code: str) -> tuple[float, float]:
    """Max camber of the analytic section's medial axis (which peaks a little aft of the mean
    line's maximum: 0.41 chord for NACA 4412) and where it is: bisection for the point
    equidistant from the dense surfaces on every chord station 0.0005 apart."""
    upper, lower = naca_truth(code)
    trees = cKDTree(upper), cKDTree(lower)
    x = np.arange(0.05, 0.95, 0.0005)
    below = np.interp(x, lower[:, 0], lower[:, 1])
    above = np.interp(x, upper[::-1, 0], upper[::-1, 1])
    for _ in range(50):
        y = 0.5 * (below + above)
        points = np.column_stack([x, y])
        nearer_upper = trees[0].query(points)[0] < trees[1].query(points)[0]
        above = np.where(nearer_upper, y, above)
        below = np.where(nearer_upper, below, y)
    y = 0.5 * (below + above)
    i = int(np.argmax(np.abs(y)))
    return float(y[i]), float(x[i])


def selig_sides(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Split Selig-ordered file points at their smallest x (the file's leading edge)."""
    leading = int(np.argmin(points[:, 0]))
    return points[: leading + 1], points[leading:]


def spline_truth(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The smooth section through Selig-ordered file points: one arc-length cubic spline from
    the first point round the nose to the last, sampled densely and split at the sample
    nearest the file's leading edge (its smallest-x point)."""
    keep = np.concatenate([[True], np.hypot(*np.diff(points, axis=0).T) > 0])
    points = points[keep]
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(points, axis=0).T))])
    dense_arc = np.interp(np.linspace(0, len(arc) - 1, (len(arc) - 1) * _PER_INTERVAL + 1),
                          np.arange(len(arc)), arc)
    dense = CubicSpline(arc, points)(dense_arc)
    leading = int(np.searchsorted(dense_arc, arc[int(np.argmin(points[:, 0]))]))
    return dense[: leading + 1], dense[leading:]


def checked_points(camber: np.ndarray, fraction: np.ndarray, lo: float = 0.05,
                   hi: float = 0.95) -> np.ndarray:
    """A camber line's vertices and segment midpoints within ``[lo, hi]`` chord, its vertices
    at chord fractions ``fraction``."""
    points = np.concatenate([camber, 0.5 * (camber[1:] + camber[:-1])])
    at = np.concatenate([fraction, 0.5 * (fraction[1:] + fraction[:-1])])
    return points[(at >= lo) & (at <= hi)]


def medial_errors(points: np.ndarray, upper: np.ndarray, lower: np.ndarray,
                  chord: float) -> np.ndarray:
    """``|d(p, upper) - d(p, lower)| / 2`` at each point, as a fraction of the chord."""
    where = shapely.points(points)
    gap = shapely.distance(shapely.LineString(upper), where) - shapely.distance(
        shapely.LineString(lower), where)
    return np.abs(gap) / 2 / chord


def medial_error(result: CamberResult, upper: np.ndarray, lower: np.ndarray, lo: float = 0.05,
                 hi: float = 0.95, *, midpoints: bool = True) -> float:
    """Largest medial error over the camber line's vertices (and, by default, its segment
    midpoints) in ``[lo, hi]`` chord, as a fraction of the chord."""
    if midpoints:
        points = checked_points(result.camber, result.chord_fraction, lo, hi)
    else:
        keep = (result.chord_fraction >= lo) & (result.chord_fraction <= hi)
        points = result.camber[keep]
    return float(medial_errors(points, upper, lower, result.chord).max())
