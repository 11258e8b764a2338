"""Ground truth for the accuracy tests: the medial-axis error of camber points.

A true camber point is equidistant from both surfaces, so ``|d(p, upper) - d(p, lower)| / 2``
is its error. The surfaces are needed here only, for checking: the pipeline never splits the
outline into upper and lower surfaces.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import shapely

from core import CamberResult
from core.naca import naca

SAMPLE = Path(__file__).resolve().parents[2] / "shared" / "airfoils" / "uiuc-sample"
DATA = Path(__file__).resolve().parents[1] / "tests" / "data"


def naca_sides(code: str, n: int, spacing: str) -> tuple[np.ndarray, np.ndarray]:
    """Upper (TE -> LE) and lower (LE -> TE) surfaces of :func:`core.naca.naca`'s points."""
    points = naca(code, n, spacing=spacing)
    leading = (n + 2) // 2 - 1  # naca() lists the upper surface first, LE shared
    return points[: leading + 1], points[leading:]


def selig_sides(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Split Selig-ordered file points at their smallest x (the file's leading edge)."""
    leading = int(np.argmin(points[:, 0]))
    return points[: leading + 1], points[leading:]


def medial_error(
    result: CamberResult, upper: np.ndarray, lower: np.ndarray, lo: float = 0.05,
    hi: float = 0.95
) -> float:
    """Largest ``|d(p, upper) - d(p, lower)| / 2`` over camber points in ``[lo, hi]`` chord,
    as a fraction of the chord."""
    keep = (result.chord_fraction >= lo) & (result.chord_fraction <= hi)
    points = shapely.points(result.camber[keep])
    gap = shapely.distance(shapely.LineString(upper), points) - shapely.distance(
        shapely.LineString(lower), points)
    return float(np.max(np.abs(gap)) / 2 / result.chord)
