"""Section parameters read off a sampled camber or thickness line: extrema and where they are."""

from __future__ import annotations

import numpy as np

__all__ = ["crest_rise", "extremum"]


_KINK_BEND = 10.0
"""Three samples bent this many times harder than those beside them on one side: a kink."""


def extremum(x: np.ndarray, values: np.ndarray, *, signed: bool) -> tuple[float, float]:
    """Largest value (largest magnitude, sign kept, when ``signed``) and where it occurs: the
    peak of a parabola through the best sample and its neighbours.

    The camber line's points are placed so that the polyline through them stays on the
    line (:func:`camberline.refine.until_straight`), so three of them pin the crest down.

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

    On a kink the crest is the best sample, where a parabola would overshoot:

    >>> extremum(x, 0.3 - np.abs(x - 0.51), signed=True)
    (0.29, 0.5)
    """
    magnitude = np.abs(values) if signed else values
    i = int(np.argmax(magnitude))
    if not 0 < i < len(values) - 1:
        return float(values[i]), float(x[i])
    # The parabola v1 + b t + a t^2 in t = x - x[i], through the best sample and its neighbours.
    x0, x2, v1, v2 = x[i - 1] - x[i], x[i + 1] - x[i], values[i], values[i + 1]
    a = _bend(x, values, i)
    b = (v2 - v1) / x2 - a * x2
    top = -b / (2 * a) if a != 0 else 0.0
    if not x0 <= top <= x2:
        return float(values[i]), float(x[i])
    # A crest on a kink (where a branch of the medial axis meets the line; the chord-normal
    # line at each vertex of the outline's polygon) bends the three samples far harder than
    # the samples beside them on one side bend: the crest is then the best sample itself,
    # which a parabola would overshoot.
    if 2 <= i <= len(values) - 3 and abs(a) > _KINK_BEND * min(
            abs(_bend(x, values, i - 1)), abs(_bend(x, values, i + 1))):
        return float(values[i]), float(x[i])
    return float(v1 + b * top + a * top * top), float(x[i] + top)


def crest_rise(x: np.ndarray, values: np.ndarray, *, signed: bool) -> float:
    """How far the parabola through the best sample (as :func:`extremum` takes it) and its
    neighbours rises above that sample: how far the samples may be from pinning the crest
    down (zero at an end, or where the parabola does not bend towards a crest).

    Examples
    --------
    >>> x = np.array([0.0, 0.4, 1.0])
    >>> round(crest_rise(x, 1.0 - (x - 0.5) ** 2, signed=False), 6)  # the top is at 0.5
    0.01
    """
    magnitude = np.abs(values) if signed else values
    i = int(np.argmax(magnitude))
    if not 0 < i < len(values) - 1:
        return 0.0
    a = _bend(x, magnitude, i)
    if not a < 0:
        return 0.0
    b = (magnitude[i + 1] - magnitude[i]) / (x[i + 1] - x[i]) - a * (x[i + 1] - x[i])
    return float(-b * b / (4 * a))


def _bend(x: np.ndarray, values: np.ndarray, i: int) -> float:
    """The second divided difference of the values at samples ``i - 1, i, i + 1``: the
    square coefficient of the parabola through them."""
    return float(((values[i + 1] - values[i]) / (x[i + 1] - x[i])
                  - (values[i] - values[i - 1]) / (x[i] - x[i - 1])) / (x[i + 1] - x[i - 1]))
