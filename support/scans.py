"""Measured sections: analytic sections scattered as a scanner or a probe leaves them, thick
flatback roots, and a nominal section changed by known amounts.

The clean sections' dense surfaces (upper from the trailing edge to the leading edge, lower
back) are the truth the medial errors of :mod:`support.truth` are measured against.
"""

from __future__ import annotations

import numpy as np

from camberline.naca import mean_line, naca_half_thickness, naca_surfaces
from camberline.spacing import cosine_spacing

KINDS = {"cambered": ("4412", 0.005), "sharp": ("0012", 0.0), "thick": ("4424", 0.0)}
"""The noisy sections' kinds: NACA code and trailing-edge gap (chords) opened about the mean
line, its base given without points (a cambered section with a 0.5 % blunt trailing edge, a
symmetric sharp one, a thicker sharp one)."""
ORDERS = ("ordered", "reversed", "shuffled")
_DENSE = 20_001


def kind_surfaces(kind: str, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Upper and lower surface points of a :data:`KINDS` section at chord stations ``x``
    (both from the leading edge)."""
    code, gap = KINDS[kind]
    upper, lower = naca_surfaces(code, x)
    if gap:
        # The gap grows linearly along the chord, about the mean line's normal.
        _, slope = mean_line(code, x)
        angle = np.arctan(slope)
        normal = np.column_stack([-np.sin(angle), np.cos(angle)]) * (0.5 * gap * x)[:, None]
        upper, lower = upper + normal, lower - normal
    return upper, lower


def clean_section(kind: str, n: int) -> np.ndarray:
    """``n`` points of a :data:`KINDS` section, cosine-spaced, in Selig order (trailing edge,
    upper surface, leading edge, lower surface; the leading edge listed once)."""
    count = (n + 2) // 2
    upper, _ = kind_surfaces(kind, cosine_spacing(count))
    _, lower = kind_surfaces(kind, cosine_spacing(n + 1 - count))
    return np.concatenate([upper[::-1], lower[1:]])


def kind_truth(kind: str) -> tuple[np.ndarray, np.ndarray]:
    """A :data:`KINDS` section's dense surfaces: upper (TE -> LE) and lower (LE -> TE)."""
    upper, lower = kind_surfaces(kind, 0.5 * (1.0 - np.cos(np.linspace(0.0, np.pi, _DENSE))))
    return upper[::-1], lower


def scanned(points: np.ndarray, sigma: float, order: str, seed: int = 7) -> np.ndarray:
    """Points with Gaussian scatter ``sigma`` (chords) on each coordinate, in their order,
    reversed, or shuffled (an unordered cloud)."""
    rng = np.random.default_rng(seed)
    scattered = points + rng.normal(0.0, sigma, points.shape)
    if order == "reversed":
        return scattered[::-1].copy()
    if order == "shuffled":
        return rng.permutation(scattered)
    return scattered


def rounded_naca(code: str, n: int, decimals: int) -> np.ndarray:
    """A NACA section at ``n`` cosine-spaced points, written with so many decimals."""
    count = (n + 2) // 2
    upper, _ = naca_surfaces(code, cosine_spacing(count))
    _, lower = naca_surfaces(code, cosine_spacing(n + 1 - count))
    return np.round(np.concatenate([upper[::-1], lower[1:]]), decimals)


def flatback_root(thickness: float, base: float, camber: float = 0.0, n: int = 200,
                  drawn: int = 0) -> np.ndarray:
    """A thick root section: NACA thickness of ``thickness`` thickened linearly along the
    chord to a flat base ``base`` wide at x = 1, on a NACA four-digit mean line of
    ``camber`` at 40 %; ``n`` cosine stations a side, Selig order, the base drawn with
    ``drawn`` points between its corners (0: given without points, the outline open)."""
    x = cosine_spacing(n)
    p = 0.4
    yc = np.where(x < p, camber / p**2 * (2 * p * x - x**2),
                  camber / (1 - p) ** 2 * ((1 - 2 * p) + 2 * p * x - x**2))
    yt = naca_half_thickness(x, thickness) + 0.5 * base * x
    upper = np.column_stack([x, yc + yt])
    lower = np.column_stack([x, yc - yt])
    ring = np.concatenate([upper[::-1], lower[1:]])
    if drawn:
        ring = np.concatenate([ring, np.linspace(lower[-1], upper[-1], drawn + 2)[1:-1]])
    return ring


def changed_naca(nominal: str, n: int, *, camber: float = 0.002, at: float = 0.4,
                 thickness_factor: float = 1.03, turn_deg: float = 0.3,
                 move: tuple[float, float] = (0.05, -0.02), sigma: float = 5e-5,
                 seed: int = 0) -> np.ndarray:
    """A measured NACA four-digit section made from its nominal with known changes: a
    four-digit mean line of ``camber`` peaking at ``at`` added, the thickness scaled,
    turned counter-clockwise by ``turn_deg`` about the nominal leading edge, moved, and
    scattered by ``sigma`` on ``n`` cosine-spaced points (Selig order)."""
    count = (n + 2) // 2

    def surfaces(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        yc, slope = mean_line(nominal, x)
        extra = added_camber(x, camber, at)
        extra_slope = np.where(x < at, 2 * camber / at**2 * (at - x),
                               2 * camber / (1 - at) ** 2 * (at - x))
        angle = np.arctan(slope + extra_slope)
        yt = thickness_factor * naca_half_thickness(x, int(nominal[2:]) / 100)
        offset = np.column_stack([-yt * np.sin(angle), yt * np.cos(angle)])
        centre = np.column_stack([x, yc + extra])
        return centre + offset, centre - offset

    upper, _ = surfaces(cosine_spacing(count))
    _, lower = surfaces(cosine_spacing(n + 1 - count))
    ring = np.concatenate([upper[::-1], lower[1:]])
    turn = np.radians(turn_deg)
    rotation = np.array([[np.cos(turn), -np.sin(turn)], [np.sin(turn), np.cos(turn)]])
    ring = ring @ rotation.T + np.asarray(move)
    return ring + np.random.default_rng(seed).normal(0.0, sigma, ring.shape)


def added_camber(x: np.ndarray, camber: float = 0.002, at: float = 0.4) -> np.ndarray:
    """The mean line :func:`changed_naca` adds, at chord fractions ``x``."""
    return np.where(x < at, camber / at**2 * (2 * at * x - x**2),
                    camber / (1 - at) ** 2 * ((1 - 2 * at) + 2 * at * x - x**2))
