"""Analytic NACA 4- and 5-digit sections: ground truth for tests and examples.

Thickness and mean lines follow Abbott & von Doenhoff, *Theory of Wing Sections* (1959),
§6.4 and §6.6; the surfaces are offset from the mean line along its normal.
"""

from __future__ import annotations

import numpy as np

from .spacing import cosine_spacing

__all__ = ["mean_line", "naca", "naca_half_thickness", "naca_surfaces"]

# Non-reflexed 5-digit mean lines, indexed by the second digit (max-camber position):
# (m, k1) for a design lift coefficient of 0.3.
_FIVE_DIGIT = {1: (0.0580, 361.4), 2: (0.1260, 51.640), 3: (0.2025, 15.957),
               4: (0.2900, 6.643), 5: (0.3910, 3.230)}


def _parse(code: str) -> tuple[str, float]:
    digits = code.strip().upper().removeprefix("NACA").strip()
    if not digits.isdigit() or len(digits) not in (4, 5):
        raise ValueError(f"not a NACA 4- or 5-digit designation: {code!r}")
    if len(digits) == 5 and (digits[2] != "0" or int(digits[1]) not in _FIVE_DIGIT):
        raise ValueError(f"only non-reflexed 5-digit sections (LP0TT) are supported: {code!r}")
    return digits, int(digits[-2:]) / 100.0


def mean_line(code: str, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Mean line height and slope at chord stations ``x`` for a NACA designation.

    Examples
    --------
    >>> height, slope = mean_line("4412", np.array([0.4]))
    >>> round(float(height[0]), 6), round(float(slope[0]), 6)
    (0.04, 0.0)
    """
    digits, _ = _parse(code)
    x = np.asarray(x, dtype=float)
    if len(digits) == 4:
        m, p = int(digits[0]) / 100.0, int(digits[1]) / 10.0
        if m == 0 or p == 0:
            return np.zeros_like(x), np.zeros_like(x)
        front = x < p
        yc = np.where(front, m / p**2 * (2 * p * x - x**2),
                      m / (1 - p) ** 2 * (1 - 2 * p + 2 * p * x - x**2))
        slope = np.where(front, 2 * m / p**2 * (p - x), 2 * m / (1 - p) ** 2 * (p - x))
        return yc, slope
    m, k1 = _FIVE_DIGIT[int(digits[1])]
    k1 *= int(digits[0]) * 0.15 / 0.3
    front = x < m
    yc = np.where(front, k1 / 6 * (x**3 - 3 * m * x**2 + m**2 * (3 - m) * x),
                  k1 * m**3 / 6 * (1 - x))
    slope = np.where(front, k1 / 6 * (3 * x**2 - 6 * m * x + m**2 * (3 - m)),
                     -k1 * m**3 / 6)
    return yc, slope


def naca_half_thickness(x: np.ndarray, thickness: float, *, closed_te: bool = True
                        ) -> np.ndarray:
    """Half-thickness of the NACA four-digit thickness form at chord stations ``x``: each
    surface's offset from the mean line.

    Parameters
    ----------
    x : ndarray
        Chord stations, fractions of the chord in [0, 1].
    thickness : float
        Largest thickness, a fraction of the chord (0.12 for NACA 0012).
    closed_te : bool
        Use the closed-trailing-edge coefficient (-0.1036) instead of -0.1015.

    Examples
    --------
    >>> naca_half_thickness(np.array([0.0, 0.3]), 0.12).round(4).tolist()  # thickest at 0.3
    [0.0, 0.06]
    """
    x = np.asarray(x, dtype=float)
    a4 = -0.1036 if closed_te else -0.1015
    return 5 * thickness * (0.2969 * np.sqrt(x) - 0.1260 * x - 0.3516 * x**2 + 0.2843 * x**3
                            + a4 * x**4)


def naca_surfaces(
    code: str, x: np.ndarray, *, closed_te: bool = True
) -> tuple[np.ndarray, np.ndarray]:
    """Upper and lower surfaces, each shape (len(x), 2), leading edge -> trailing edge.

    Examples
    --------
    >>> upper, lower = naca_surfaces("0012", np.array([0.0, 0.3, 1.0]))
    >>> round(float(upper[1, 1] - lower[1, 1]), 4)
    0.12
    """
    _, t = _parse(code)
    x = np.asarray(x, dtype=float)
    yt = naca_half_thickness(x, t, closed_te=closed_te)
    yc, slope = mean_line(code, x)
    theta = np.arctan(slope)
    upper = np.stack([x - yt * np.sin(theta), yc + yt * np.cos(theta)], axis=1)
    lower = np.stack([x + yt * np.sin(theta), yc - yt * np.cos(theta)], axis=1)
    return upper, lower


def naca(code: str, n: int = 100, *, spacing: str = "cosine", closed_te: bool = True
         ) -> np.ndarray:
    """A NACA section as ``n`` points in Selig order (TE -> upper -> LE -> lower -> TE).

    Parameters
    ----------
    code : str
        Four- or five-digit designation, e.g. ``"4412"`` or ``"23012"``.
    n : int
        Number of points (the leading edge is shared by both surfaces; a closed trailing
        edge is listed at both ends, as in Selig files).
    spacing : {"cosine", "uniform"}
        Distribution of chord stations.
    closed_te : bool
        Use the closed-trailing-edge thickness coefficient (-0.1036) instead of -0.1015.

    Examples
    --------
    >>> points = naca("4412", 50)
    >>> points.shape, points[25].round(4).tolist()  # the leading edge
    ((50, 2), [0.0, 0.0])
    """
    stations = {"cosine": cosine_spacing, "uniform": lambda k: np.linspace(0.0, 1.0, k)}
    if spacing not in stations:
        raise ValueError(f"unknown spacing {spacing!r}")
    n_upper = (n + 2) // 2  # the surfaces share the leading edge point
    upper, _ = naca_surfaces(code, stations[spacing](n_upper), closed_te=closed_te)
    _, lower = naca_surfaces(code, stations[spacing](n + 1 - n_upper), closed_te=closed_te)
    return np.concatenate([upper[::-1], lower[1:]])
