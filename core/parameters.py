"""Section parameters read off a sampled camber or thickness line: extrema and where they are."""

from __future__ import annotations

import numpy as np

__all__ = ["extremum"]


def extremum(x: np.ndarray, values: np.ndarray, *, signed: bool) -> tuple[float, float]:
    """Largest value (largest magnitude, sign kept, when ``signed``) and where it occurs: the
    peak of a parabola through the best sample and its neighbours.

    The camber line's points are placed so that the polyline through them stays on the
    line (:func:`core.refine.until_straight`), so three of them pin the crest down.

    Parameters
    ----------
    x : ndarray, shape (m,)
        Chord fractions, increasing.
    values : ndarray, shape (m,)
    signed : bool
        Look for the largest magnitude and keep its sign (camber), or the largest value
        (thickness).

    Returns
    -------
    value, at : float

    Examples
    --------
    >>> x = np.linspace(0.0, 1.0, 21)
    >>> value, at = extremum(x, -4.0 * x * (1.0 - x), signed=True)
    >>> round(value, 6), round(at, 3)
    (-1.0, 0.5)
    """
    magnitude = np.abs(values) if signed else values
    i = int(np.argmax(magnitude))
    if not 0 < i < len(values) - 1:
        return float(values[i]), float(x[i])
    (x0, x1, x2), (v0, v1, v2) = x[i - 1 : i + 2] - x[i], values[i - 1 : i + 2]
    a = ((v2 - v1) / x2 - (v1 - v0) / (x1 - x0)) / (x2 - x0)  # x1 = 0: the best sample
    b = (v2 - v1) / x2 - a * x2
    top = -b / (2 * a) if a != 0 else 0.0
    if not x0 <= top <= x2:
        return float(values[i]), float(x[i])
    return float(v1 + b * top + a * top * top), float(x[i] + top)
