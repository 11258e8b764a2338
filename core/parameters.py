"""Section parameters read off a sampled camber or thickness line: extrema and where they are."""

from __future__ import annotations

import numpy as np

__all__ = ["extremum"]


def extremum(x: np.ndarray, values: np.ndarray, *, signed: bool) -> tuple[float, float]:
    """Largest value (largest magnitude, sign kept, when ``signed``) and where it occurs.

    The value is the peak of a parabola through the best sample and its neighbours. The
    position is the maximum of a least-squares cubic over the crest (the contiguous
    samples within 10 % of the peak): a flat crest drawn from a sparse outline wobbles
    between the outline's points, and the wider fit averages that out.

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
    inside = abs(top) <= x2 - x0
    peak = float(v1 + b * top + a * top * top) if inside else float(values[i])
    crest = magnitude >= 0.9 * magnitude[i]
    edges = np.flatnonzero(~crest)
    lo = edges[edges < i].max(initial=-1) + 1
    hi = edges[edges > i].min(initial=len(values))
    if hi - lo < 5:
        return peak, float(x[i] + (top if inside else 0.0))
    # A cubic: crests are lopsided (a NACA 4-digit line bends 2.25 times harder ahead of
    # its maximum than behind it), and a parabola's vertex would drift aft.
    cubic = np.polyfit(x[lo:hi], values[lo:hi], 3)
    dense = np.linspace(x[lo], x[hi - 1], 512)
    fitted = np.polyval(cubic, dense)
    return peak, float(dense[np.argmax(np.abs(fitted) if signed else fitted)])
