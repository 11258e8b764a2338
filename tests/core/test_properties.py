"""Properties of the pipeline over random NACA 4-digit sections (hypothesis).

A camber line belongs to the section, not to how it is handed over: moving, turning, scaling
or reversing the points must leave it where it was (to round-off), and dropping points may
move it only as far as the outline itself moved. Every answer is finite.

Two outlines that once moved the leading edge (a steep camber line at the nose, a sparse
asymmetric nose) are pinned by the regression tests at the end.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest
import shapely
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

import camberline

STATIONS = np.linspace(0.02, 0.98, 25)
ROUND_OFF = 2e-6
"""Chord fractions. Coordinates reach 1e6 chords from the origin (translation 1e3 at scale
1e-3), where float64 resolves 2e-10 chord; the polygon reading's differences stay below
1e-10. The smooth reading's leading edge comes out of iterations (the nose tangent's fit,
the extreme point) whose stopping points round-off can shift: measured up to 5e-7 chord at
2 % chord (a known shortfall against the polygon reading's 1e-10)."""
THICKNESS_CREST = 7.5
"""Curvature of the NACA 4-digit thickness 2 y_t at its crest, per unit thickness ratio:
-2 y_t''(0.3) = 10 t (0.2969 / (4 0.3^1.5) + 2 0.3516 - 6 0.2843 0.3 + 12 0.1015 0.09)."""
NOSE = 0.2
"""Chord fraction ahead of which points are never dropped: the leading-edge choice reads the
outline there (see test_sparse_nose_keeps_its_leading_edge)."""
PROPERTY_SETTINGS = settings(max_examples=100, deadline=None,
                             suppress_health_check=[HealthCheck.too_slow])


@dataclass(frozen=True)
class Section:
    """A NACA 4-digit section as points, and what its designation says."""

    points: np.ndarray
    m: float
    p: float
    t: float


@st.composite
def sections(draw: st.DrawFn) -> Section:
    """A NACA 4-digit section with m in [0, 0.07], p in [0.2, 0.6], t in [0.06, 0.20], 30 to
    300 points, cosine or uniform spacing, closed or open trailing edge."""
    m, p, t = draw(st.integers(0, 7)), draw(st.integers(2, 6)), draw(st.integers(6, 20))
    points = camberline.naca(f"{m}{p}{t:02d}", draw(st.integers(30, 300)),
                             spacing=draw(st.sampled_from(["cosine", "uniform"])),
                             closed_te=draw(st.booleans()))
    return Section(points, m / 100, p / 10, t / 100)


@st.composite
def rigid_motions(draw: st.DrawFn) -> tuple[np.ndarray, float, np.ndarray, bool]:
    """Rotation matrix, scale in [1e-3, 1e4], translation in [-1e3, 1e3]^2, reversal."""
    angle = math.radians(draw(st.floats(-180.0, 180.0)))
    rotation = np.array([[math.cos(angle), -math.sin(angle)],
                         [math.sin(angle), math.cos(angle)]])
    scale = 10.0 ** draw(st.floats(-3.0, 4.0))
    shift = np.array(draw(st.tuples(st.floats(-1e3, 1e3), st.floats(-1e3, 1e3))))
    return rotation, scale, shift, draw(st.booleans())


def moved(points: np.ndarray, motion: tuple[np.ndarray, float, np.ndarray, bool]
          ) -> np.ndarray:
    """``points`` rotated, scaled, translated and, if asked, listed in reverse."""
    rotation, scale, shift, reverse = motion
    out = points @ rotation.T * scale + shift
    return out[::-1] if reverse else out


def nominal_leading_edge(result: camberline.CamberResult) -> bool:
    """Whether the core took the section's own leading-edge vertex, (0, 0), as its LE."""
    return bool(np.hypot(*result.leading_edge) < 1e-9)


def assert_finite(result: camberline.CamberResult) -> None:
    for array in (result.camber, result.chord_fraction, result.thickness,
                  result.leading_edge, result.trailing_edge):
        assert np.isfinite(array).all()
    assert all(math.isfinite(v) for v in (
        result.chord, result.angle_deg, result.max_camber, result.max_camber_at,
        result.max_thickness, result.max_thickness_at, result.le_radius, result.te_thickness))


def crest_shift(tolerance: float, curvature: float) -> float:
    """How far the peak of a crest of ``curvature`` can move when values move ``tolerance``.

    Near its peak a crest is ``f_max - curvature / 2 (x - x0)^2``; perturbed by at most
    ``tolerance`` everywhere, its maximum stays where ``f`` is within ``2 tolerance`` of
    ``f_max``: within ``2 sqrt(tolerance / curvature)`` of ``x0``.
    """
    return 2.0 * math.sqrt(tolerance / curvature)


def assert_same_line(section: Section, base: camberline.CamberResult,
                     other: camberline.CamberResult, moved_by: float) -> None:
    """``other`` is ``base``'s camber line for an outline at most ``moved_by`` chords away.

    The inscribed radius is 1-Lipschitz in the outline, so thicknesses move at most twice
    the outline's displacement; a camber point, the centre between both sides, moves about
    as far as they do. Factors 1.5 and 2.5 leave room for touching points sliding along
    curved sides; the round-off floor is that of rigid motions.
    """
    camber_tol = 1.5 * moved_by + ROUND_OFF
    thickness_tol = 2.5 * moved_by + ROUND_OFF
    assert other.max_camber == pytest.approx(base.max_camber, abs=camber_tol)
    assert other.max_thickness == pytest.approx(base.max_thickness, abs=thickness_tol)
    if section.m > 0:  # a symmetric section's camber has no crest to place
        camber_crest = 2 * section.m / max(section.p, 1 - section.p) ** 2
        assert other.max_camber_at == pytest.approx(
            base.max_camber_at, abs=crest_shift(camber_tol, camber_crest))
    assert other.max_thickness_at == pytest.approx(
        base.max_thickness_at, abs=crest_shift(thickness_tol, THICKNESS_CREST * section.t))
    ours = camberline.sample_stations(base, STATIONS)
    theirs = camberline.sample_stations(other, STATIONS)
    assert theirs.height == pytest.approx(ours.height, abs=camber_tol)
    assert theirs.thickness == pytest.approx(ours.thickness, abs=thickness_tol)


@PROPERTY_SETTINGS
@given(section=sections(), motion=rigid_motions())
def test_rigid_motions_leave_the_line_in_place(section: Section, motion: tuple) -> None:
    base = camberline.extract_camber(section.points, n_points=101)
    other = camberline.extract_camber(moved(section.points, motion), n_points=101)
    assert_finite(base)
    assert_finite(other)
    assert_same_line(section, base, other, moved_by=0.0)
    rotation, scale, shift, _ = motion
    assert other.chord == pytest.approx(scale * base.chord, rel=1e-9)
    assert other.leading_edge == pytest.approx(
        rotation @ base.leading_edge * scale + shift, abs=1e-9 * scale + 1e-12 * abs(shift).max())


@PROPERTY_SETTINGS
@given(section=sections(), motion=rigid_motions(), data=st.data())
def test_dropped_points_move_the_line_no_more_than_the_outline(
    section: Section, motion: tuple, data: st.DataObject
) -> None:
    points = section.points
    # The polygon reading, whose outline is the polygon the bound below measures.
    base = camberline.extract_camber(points, n_points=101, outline="polygon")
    # The property is about the line, given the same leading edge: see the tests at the end.
    assume(nominal_leading_edge(base))
    # The trailing edge points (first and last) and the whole nose stay.
    droppable = [i for i in range(1, len(points) - 1) if points[i, 0] >= NOSE]
    dropped = data.draw(st.sets(st.sampled_from(droppable), max_size=len(points) - 25)
                        if len(points) > 25 else st.just(set[int]()))
    kept = np.delete(points, sorted(dropped), axis=0)
    assert len(kept) >= 25
    other = camberline.extract_camber(moved(kept, motion), n_points=101, outline="polygon")
    assert_finite(other)
    outline_moved = shapely.LinearRing(kept).hausdorff_distance(shapely.LinearRing(points))
    assert_same_line(section, base, other, moved_by=outline_moved / base.chord)


def test_steep_nose_camber_keeps_its_leading_edge() -> None:
    # NACA 7218 with 81 uniform stations per side: cosine spacing answers 0.0700.
    points = camberline.naca("7218", 160, spacing="uniform")
    result = camberline.extract_camber(points, outline="polygon")
    assert np.hypot(*result.leading_edge) < 1e-9  # was (-0.0031, 0.0322), on the upper side
    assert result.max_camber == pytest.approx(0.07, abs=1e-3)  # was 0.0465
    smooth = camberline.extract_camber(points)  # a point between the vertices: see test_camber
    assert np.hypot(*smooth.leading_edge) < 4e-3
    assert smooth.max_camber == pytest.approx(0.07, abs=3e-3)


def test_sparse_nose_keeps_its_leading_edge() -> None:
    # NACA 0319 (symmetric), 27 cosine stations per side, open trailing edge; two points
    # near the nose removed (upper x = 0.057, lower x = 0.032): the outline moves by
    # 2e-3 chord, the answer once moved by 16e-3. Removing either point alone leaves max
    # camber 1e-3.
    points = np.delete(camberline.naca("0319", 53, closed_te=False), [22, 29], axis=0)
    polygon = camberline.extract_camber(points, outline="polygon")
    assert np.hypot(*polygon.leading_edge) < 1e-9  # was (0.0036, 0.0166)
    smooth = camberline.extract_camber(points)
    assert np.hypot(*smooth.leading_edge) < 1e-3
    for result in (polygon, smooth):
        assert result.max_camber == pytest.approx(0.0, abs=2e-3)  # was -0.0161
