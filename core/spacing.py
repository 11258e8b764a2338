"""Chord stations: where along the chord the camber line is sampled."""

from __future__ import annotations

import numpy as np

__all__ = ["cosine_spacing"]


def cosine_spacing(n: int) -> np.ndarray:
    """``n`` chord stations in [0, 1], clustered at both ends.

    Examples
    --------
    >>> cosine_spacing(5).round(4).tolist()
    [0.0, 0.1464, 0.5, 0.8536, 1.0]
    """
    return 0.5 * (1.0 - np.cos(np.linspace(0.0, np.pi, n)))
