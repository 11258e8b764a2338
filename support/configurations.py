"""Multi-element sections made of NACA sections: where each element is, and its camber, known.

``slat_main_flap()`` is a high-lift configuration in the manner of the 30P30N: a slat ahead of
and above the main element's nose, a flap below and behind its trailing edge, each element a
NACA 4-digit section scaled, turned about its leading edge and moved. ``as_dat`` writes the
elements as one ``.dat`` file with a block per element.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from camberline.naca import naca

__all__ = ["SLAT_MAIN_FLAP", "Element", "as_dat", "outline", "slat_main_flap"]


@dataclass(frozen=True)
class Element:
    """One element: a NACA 4-digit section of ``chord``, turned ``angle_deg``
    counter-clockwise about its leading edge, which is put at ``leading_edge``."""

    name: str
    code: str
    chord: float
    angle_deg: float
    leading_edge: tuple[float, float]

    @property
    def trailing_edge(self) -> np.ndarray:
        angle = np.radians(self.angle_deg)
        return np.asarray(self.leading_edge) + self.chord * np.array([np.cos(angle),
                                                                      np.sin(angle)])

    @property
    def max_camber(self) -> float:
        """The mean line's, a fraction of the chord (the medial axis's is within 1e-4)."""
        return int(self.code[0]) / 100


SLAT_MAIN_FLAP = (
    Element("slat", "4412", 0.15, 30.0, (-0.14, -0.045)),
    Element("main", "2412", 1.0, 0.0, (0.0, 0.0)),
    Element("flap", "4412", 0.3, -30.0, (0.88, -0.035)),
)
"""Slat, main element and flap: chords 0.15, 1 and 0.3, turned +30, 0 and -30 degrees."""


def outline(element: Element, n: int = 160) -> np.ndarray:
    """The element's points, Selig order (trailing edge, upper surface, nose, lower)."""
    angle = np.radians(element.angle_deg)
    turn = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    return element.chord * naca(element.code, n) @ turn.T + np.asarray(element.leading_edge)


def slat_main_flap(n: int = 160, elements: Sequence[Element] = SLAT_MAIN_FLAP
                   ) -> list[np.ndarray]:
    """The configuration's outlines, front to back, ``n`` points each."""
    return [outline(element, n) for element in elements]


def as_dat(outlines: Sequence[np.ndarray], names: Sequence[str], *, separator: str = "name"
           ) -> str:
    """The outlines as one ``.dat`` file: ``separator`` ``"name"`` puts each block's name
    line before it, ``"blank"`` a name line first and a blank line between blocks, ``"mses"``
    a name line, an ISES domain line and MSES's ``999.0 999.0`` line between blocks."""
    blocks = ["".join(f"{x:.7f} {y:.7f}\n" for x, y in points) for points in outlines]
    if separator == "name":
        return "".join(f"{name}\n{block}" for name, block in zip(names, blocks, strict=True))
    if separator == "blank":
        return " / ".join(names) + "\n" + "\n".join(blocks)
    if separator == "mses":
        return (" / ".join(names) + "\n-2.0 3.0 -2.5 2.5\n"
                + "999.0 999.0\n".join(blocks))
    raise ValueError(f"unknown separator {separator!r}")
