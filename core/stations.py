"""Camber and thickness at chosen chord stations, from a smooth fit of the camber line.

The camber points are fitted with cubic splines parameterised by arc length (camber height and
thickness against the distance along the line), so the line can be read at any chord fraction,
including where it bends steeply near the edges.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .camber import CamberResult
from .errors import OptionError
from .frame import chord_frame

__all__ = ["Stations", "sample_stations"]

_DENSE = 4096
"""Samples of the spline used to invert chord fraction -> arc length."""


@dataclass(frozen=True, eq=False)
class Stations:
    """The camber line read at chord fractions.

    Attributes
    ----------
    chord_fraction : ndarray, shape (k,)
    camber : ndarray, shape (k, 2)
        Points of the line, input coordinates.
    height : ndarray, shape (k,)
        Camber above the chord, fraction of chord (signed as ``max_camber``).
    thickness : ndarray, shape (k,)
        Local thickness, fraction of chord.

    NaN where a fraction lies beyond the line's ends (only the plain recipe's line stops
    short of the edges).
    """

    chord_fraction: np.ndarray
    camber: np.ndarray
    height: np.ndarray
    thickness: np.ndarray


def sample_stations(result: CamberResult, fractions: np.ndarray) -> Stations:
    """Read a camber line at chord fractions.

    Parameters
    ----------
    result : CamberResult
    fractions : array_like, shape (k,)
        Chord fractions in [0, 1].

    Raises
    ------
    OptionError
        A fraction is not a finite number in [0, 1].

    Examples
    --------
    >>> import camberline
    >>> found = sample_stations(camberline.extract_camber(camberline.naca("4412")), [0.25, 0.5])
    >>> found.height.round(3).tolist()
    [0.034, 0.039]
    """
    # Imported here: scipy.interpolate takes a sixth of a second to import, which every
    # command-line run would pay for a feature it seldom uses.
    from scipy.interpolate import CubicSpline

    fractions = np.asarray(fractions, dtype=float).reshape(-1)
    if not np.all(np.isfinite(fractions)) or np.any((fractions < 0) | (fractions > 1)):
        raise OptionError("stations must be chord fractions between 0 and 1")
    frame = chord_frame(result.leading_edge, result.trailing_edge)
    local = frame.to_local(result.camber)
    steps = np.hypot(*np.diff(local, axis=0).T)
    keep = np.concatenate([[True], steps > 0])
    local, thickness = local[keep], result.thickness[keep]
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(local, axis=0).T))])
    x_of_s, y_of_s = CubicSpline(arc, local[:, 0]), CubicSpline(arc, local[:, 1])
    t_of_s = CubicSpline(arc, thickness)
    dense = np.linspace(0.0, arc[-1], _DENSE)
    # The line advances along the chord: chord fraction is monotone in arc length.
    s = np.interp(fractions, np.maximum.accumulate(x_of_s(dense)), dense)
    # No guessing beyond the line's ends (the plain recipe stops short of the edges); the
    # refined line's ends are the edges themselves, up to the rounding of the frame change.
    reach = 1e-9
    beyond = (fractions < local[0, 0] - reach) | (fractions > local[-1, 0] + reach)
    height = np.where(beyond, np.nan, y_of_s(s))
    points = frame.to_input(np.column_stack([fractions, height]))
    return Stations(chord_fraction=fractions, camber=points, height=height,
                    thickness=np.where(beyond, np.nan, np.maximum(t_of_s(s), 0.0)))
