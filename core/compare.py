"""A measured section against its nominal: camber, thickness and surfaces compared.

Each section is read on its own (:func:`camberline.extract_camber`, the same options for both)
and measured in its own chord frame, so that the deviations are those of the shape, not of
where the part sat on the machine: that placement is what ``le_shift``, ``te_shift``,
``twist_deg`` and ``chord_ratio`` say.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ._kernels import interval
from .camber import CamberResult, extract_camber
from .errors import AnswerWarning, ContourError, OptionError
from .frame import chord_frame
from .options import N_POINTS_RANGE, Options
from .spacing import cosine_spacing
from .stations import sample_stations

__all__ = ["COMPARISON_STATIONS", "SectionComparison", "compare_readings", "compare_sections"]

COMPARISON_STATIONS = 101
"""Cosine-spaced chord stations the deviations are given at, both edges included."""


@dataclass(frozen=True, eq=False)
class SectionComparison:
    """A measured section against its nominal, each in its own chord frame.

    Deviations are measured minus nominal, as fractions of the nominal chord, at the
    stations ``chord_fraction`` of both chords (``camber_deviation[i]`` compares the two
    camber lines at the same share of each chord).

    Attributes
    ----------
    chord_fraction : ndarray, shape (k,)
        Stations, leading edge 0 to trailing edge 1.
    camber_deviation : ndarray, shape (k,)
        Height of the measured camber line above its chord less the nominal's.
    thickness_deviation : ndarray, shape (k,)
        Local thickness (the reading's convention) less the nominal's.
    upper_deviation, lower_deviation : ndarray, shape (k,)
        Height of the upper (lower) surface above the chord, where the chord-normal line
        through the station cuts it, less the nominal's (NaN where a line misses one).
    le_shift, te_shift : ndarray, shape (2,)
        Measured leading (trailing) edge less the nominal's, input units and axes.
    twist_deg : float
        Measured chord's angle less the nominal's, counter-clockwise, in (-180, 180].
    chord_ratio : float
        Measured chord over nominal chord.
    max_camber_delta, max_thickness_delta : float
        Measured max camber (max thickness) less the nominal's, each a fraction of its own
        chord.
    nominal, measured : CamberResult
        Both readings, without their grid arrays.
    warnings : tuple of AnswerWarning
        The nominal reading's warnings, then the measured's (each detail says which).
    """

    chord_fraction: np.ndarray
    camber_deviation: np.ndarray
    thickness_deviation: np.ndarray
    upper_deviation: np.ndarray
    lower_deviation: np.ndarray
    le_shift: np.ndarray
    te_shift: np.ndarray
    twist_deg: float
    chord_ratio: float
    max_camber_delta: float
    max_thickness_delta: float
    nominal: CamberResult
    measured: CamberResult
    warnings: tuple[AnswerWarning, ...]


def compare_sections(nominal: np.ndarray, measured: np.ndarray, options: Options | None = None,
                     *, stations: int = COMPARISON_STATIONS, **fields: Any) -> SectionComparison:
    """Compare a measured section with its nominal one.

    Parameters
    ----------
    nominal, measured : array_like, shape (n, 2)
        Outline points of each (as :func:`camberline.extract_camber` takes them; a scan is
        read as measured points by the automatic reading).
    options : Options, optional
        How both are read (:class:`camberline.Options`).
    stations : int
        Cosine-spaced chord stations of the deviations, both edges included (as many as
        ``n_points`` may ask for).
    **fields
        Options given one by one, instead of or over ``options``.

    Returns
    -------
    SectionComparison

    Raises
    ------
    ContourError
        Either outline cannot be read (the error says which).
    OptionError
        An option is out of range.

    Examples
    --------
    The nominal NACA 4412 against the same section with 3 % more thickness, turned by half a
    degree:

    >>> import camberline
    >>> nominal = camberline.naca("4412", 160)
    >>> x = 0.5 * (1 - np.cos(np.linspace(0, np.pi, 80)))
    >>> upper, lower = camberline.naca_surfaces("4412", x)
    >>> mean = 0.5 * (upper + lower)
    >>> upper, lower = mean + 1.03 * (upper - mean), mean + 1.03 * (lower - mean)
    >>> ring = np.concatenate([upper[::-1], lower[1:]])
    >>> turn = np.radians(0.5)
    >>> turned = ring @ np.array([[np.cos(turn), np.sin(turn)], [-np.sin(turn), np.cos(turn)]])
    >>> found = compare_sections(nominal, turned)
    >>> round(found.twist_deg, 3), round(found.max_thickness_delta, 4)
    (0.5, 0.0036)
    """
    options = Options.given(options, **fields)
    if stations not in N_POINTS_RANGE:
        raise OptionError(f"stations must be an integer between {N_POINTS_RANGE.lo} and "
                          f"{N_POINTS_RANGE.hi}")
    readings: list[CamberResult] = []
    for name, points in (("nominal", nominal), ("measured", measured)):
        try:
            readings.append(extract_camber(points, options).without_fields())
        except ContourError as error:
            raise ContourError(error.code, f"the {name} section: {error.message}") from None
    return compare_readings(*readings, stations=stations)


def compare_readings(nominal: CamberResult, measured: CamberResult, *,
                     stations: int = COMPARISON_STATIONS) -> SectionComparison:
    """:func:`compare_sections` of two sections already read (by
    :func:`camberline.extract_camber`, each with its contour).

    Examples
    --------
    >>> import camberline
    >>> nominal = camberline.extract_camber(camberline.naca("2412", 120))
    >>> found = compare_readings(nominal, nominal, stations=5)
    >>> found.chord_fraction.round(4).tolist(), float(np.abs(found.camber_deviation).max())
    ([0.0, 0.1464, 0.5, 0.8536, 1.0], 0.0)
    """
    if stations not in N_POINTS_RANGE:
        raise OptionError(f"stations must be an integer between {N_POINTS_RANGE.lo} and "
                          f"{N_POINTS_RANGE.hi}")
    first, second = nominal.without_fields(), measured.without_fields()
    x = cosine_spacing(stations)
    here, there = sample_stations(first, x), sample_stations(second, x)
    upper_a, lower_a = _surfaces(first, x, here.height)
    upper_b, lower_b = _surfaces(second, x, there.height)
    twist = second.angle_deg - first.angle_deg
    twist = float((twist + 180.0) % 360.0 - 180.0)
    if twist == -180.0:
        twist = 180.0
    warnings = tuple(AnswerWarning(note.code, f"{name}: {note.detail}")
                     for name, reading in (("nominal", first), ("measured", second))
                     for note in reading.warnings)
    ratio = second.chord / first.chord
    return SectionComparison(
        chord_fraction=_frozen(x),
        camber_deviation=_frozen(ratio * there.height - here.height),
        thickness_deviation=_frozen(ratio * there.thickness - here.thickness),
        upper_deviation=_frozen(ratio * upper_b - upper_a),
        lower_deviation=_frozen(ratio * lower_b - lower_a),
        le_shift=_frozen(second.leading_edge - first.leading_edge),
        te_shift=_frozen(second.trailing_edge - first.trailing_edge),
        twist_deg=twist,
        chord_ratio=float(ratio),
        max_camber_delta=float(second.max_camber - first.max_camber),
        max_thickness_delta=float(second.max_thickness - first.max_thickness),
        nominal=first,
        measured=second,
        warnings=warnings,
    )


def _surfaces(result: CamberResult, x: np.ndarray, height: np.ndarray
              ) -> tuple[np.ndarray, np.ndarray]:
    """Heights of the upper and lower surface above the chord (fractions of it) where the
    chord-normal lines through the stations cut the outline used, the cut holding the camber
    point (NaN where there is none)."""
    frame = chord_frame(result.leading_edge, result.trailing_edge)
    ring = np.ascontiguousarray(frame.to_local(result.contour), dtype=float)
    # The edges themselves: a hair inside, where the cut still has two sides.
    xs = np.clip(x, 1e-9, 1.0 - 1e-9)
    guess = np.nan_to_num(height, nan=0.0)
    lo, hi = interval(ring, np.ascontiguousarray(xs), np.ascontiguousarray(guess))
    return np.asarray(hi), np.asarray(lo)


def _frozen(array: np.ndarray) -> np.ndarray:
    array = np.ascontiguousarray(array, dtype=float)
    array.flags.writeable = False
    return array
