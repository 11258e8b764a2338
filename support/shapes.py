"""Generated sections of every kind the pipeline must read: where their ends are is known.

Each generator returns the outline (counter-clockwise or not, closed or not, as stated) in
the frame where the leading edge is (0, 0) and the trailing edge (1, 0) unless said otherwise.
"""

from __future__ import annotations

import numpy as np

from camberline.naca import naca_half_thickness, naca_surfaces
from camberline.spacing import cosine_spacing


def wedge_with_base(base: float, n: int = 41) -> np.ndarray:
    """A sharp nose at (0, 0) opening to a flat base of width ``base`` at x = 1 (a triangle:
    the base as wide as the section is thick), counter-clockwise."""
    x = np.linspace(0.0, 1.0, n)
    lower = np.column_stack([x, -0.5 * base * x])
    upper = np.column_stack([x, 0.5 * base * x])[::-1][:-1]
    between = np.column_stack([np.ones(5), np.linspace(-0.5 * base, 0.5 * base, 7)[1:-1]])
    return np.concatenate([lower, between, upper])


def double_wedge(thickness: float, n: int = 21) -> np.ndarray:
    """A diamond: sharp nose (0, 0), sharp tail (1, 0), thickest at mid-chord."""
    x = np.linspace(0.0, 1.0, 2 * n - 1)
    y = 0.5 * thickness * (1.0 - np.abs(2.0 * x - 1.0))
    return np.concatenate([np.column_stack([x, -y]), np.column_stack([x, y])[::-1][1:-1]])


def biconvex(thickness: float, n: int = 60) -> np.ndarray:
    """Two circular arcs meeting at sharp edges (0, 0) and (1, 0)."""
    rho = (0.25 + (thickness / 2) ** 2) / thickness
    half = np.arcsin(0.5 / rho)
    theta = np.linspace(-half, half, n)
    upper = np.column_stack([0.5 + rho * np.sin(theta), rho * np.cos(theta) - (rho - thickness
                                                                              / 2)])
    upper[[0, -1]] = [[0.0, 0.0], [1.0, 0.0]]
    lower = upper * [1.0, -1.0]
    return np.concatenate([lower, upper[::-1][1:-1]])


def square_plate(thickness: float, n: int = 40, ends: int = 3) -> np.ndarray:
    """A flat plate with square ends: its chord runs from the middle of one end to the
    middle of the other, (0, 0) to (1, 0); ``ends`` points between the corners of each end,
    ``n`` along each side."""
    x = np.linspace(0.0, 1.0, n)
    h = 0.5 * thickness
    across = np.linspace(-h, h, ends + 2)[1:-1]
    return np.concatenate([np.column_stack([x, np.full(n, -h)]),
                           np.column_stack([np.ones(ends), across]),
                           np.column_stack([x[::-1], np.full(n, h)]),
                           np.column_stack([np.zeros(ends), across[::-1]])])


def round_plate(thickness: float, n: int = 40, cap: int = 15) -> np.ndarray:
    """A flat plate with semicircular ends, (0, 0) to (1, 0) at the caps' tips; ``n``
    points along each side, ``cap - 2`` round each end."""
    h = 0.5 * thickness
    x = np.linspace(h, 1.0 - h, n)
    t = np.linspace(-np.pi / 2, np.pi / 2, cap)[1:-1]
    tail = np.column_stack([1.0 - h + h * np.cos(t), h * np.sin(t)])
    nose = np.column_stack([h - h * np.cos(t), -h * np.sin(t)])
    return np.concatenate([np.column_stack([x, np.full(n, -h)]), tail,
                           np.column_stack([x[::-1], np.full(n, h)]), nose])


def flatback(code: str, cut: float, n: int = 100) -> tuple[np.ndarray, float]:
    """A NACA section cut at ``cut`` chord and closed by a flat base there: the outline
    (drawn base, closed, leading edge (0, 0), trailing edge at the base's middle) and the
    base's width. The chord is ``cut`` long."""
    x = cut * cosine_spacing(n)
    upper, lower = naca_surfaces(code, x)
    base = np.linspace(lower[-1], upper[-1], 7)[1:-1]
    ring = np.concatenate([lower, base, upper[::-1][:-1]])
    return ring, float(np.hypot(*(upper[-1] - lower[-1])))


def cambered_blade(turning_deg: float, thickness: float, n: int = 80) -> np.ndarray:
    """A turbine-like blade: NACA 00xx thickness laid along a circular-arc camber line from
    (0, 0) to (1, 0) that turns by ``turning_deg`` (round nose, sharp tail), Selig order.
    Its max camber is ``(1 - cos(half)) / (2 sin(half))`` for half the turning."""
    half = np.radians(turning_deg) / 2
    radius = 0.5 / np.sin(half)
    s = cosine_spacing(n)
    angle = -half + 2 * half * s
    normal = np.column_stack([np.sin(angle), np.cos(angle)])
    line = np.array([0.5, -radius * np.cos(half)]) + radius * normal
    t = naca_half_thickness(s, thickness)
    upper, lower = line + t[:, None] * normal, line - t[:, None] * normal
    return np.concatenate([upper[::-1], lower[1:]])


def evenly(ring: np.ndarray, n: int) -> np.ndarray:
    """A closed outline resampled at ``n`` points evenly along its perimeter from its first
    point, not repeated at the end (as a scanner or a CAD export samples it: its corners
    mostly fall between two points)."""
    closed = np.vstack([ring, ring[:1]])
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(closed, axis=0).T))])
    at = np.linspace(0.0, arc[-1], n, endpoint=False)
    return np.column_stack([np.interp(at, arc, closed[:, 0]), np.interp(at, arc, closed[:, 1])])
