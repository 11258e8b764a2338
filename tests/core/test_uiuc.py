"""Every real file of the UIUC sample: answered or refused, and on the smooth section's
medial axis."""

from __future__ import annotations

import numpy as np
import pytest

import camberline
from support.truth import SAMPLE, checked_points, medial_errors, spline_truth

FILES = sorted(SAMPLE.glob("*.dat")) if SAMPLE.is_dir() else []
pytestmark = pytest.mark.skipif(not FILES, reason=f"{SAMPLE} is absent")


@pytest.fixture(scope="module")
def outcomes() -> dict[str, tuple[np.ndarray, float, float] | str]:
    """Per file: the medial errors (chords) at the camber line's vertices and segment
    midpoints over 5-95 % chord, against a dense arc-length spline through the file's
    points, and the leading- and trailing-edge offsets (chords); or the refusal's code.

    The reference edges are the file's own: its smallest-x point, and the midpoint of its
    first and last points (Selig files start and end at the trailing edge).
    """
    found: dict[str, tuple[np.ndarray, float, float] | str] = {}
    for path in FILES:
        points = camberline.read_dat(camberline.decode_text(path.read_bytes()))
        try:
            result = camberline.extract_camber(points)
        except camberline.ContourError as error:
            found[path.name] = error.code
            continue
        upper, lower = spline_truth(points)
        leading = points[np.argmin(points[:, 0])]
        trailing = (points[0] + points[-1]) / 2
        found[path.name] = (
            medial_errors(checked_points(result.camber, result.chord_fraction), upper, lower,
                          result.chord),
            np.hypot(*(result.leading_edge - leading)) / result.chord,
            np.hypot(*(result.trailing_edge - trailing)) / result.chord,
        )
    return found


def test_every_file_is_answered(outcomes: dict) -> None:
    assert len(outcomes) == len(FILES) == 250
    assert [name for name, outcome in outcomes.items() if isinstance(outcome, str)] == []


def test_accuracy_distribution(outcomes: dict) -> None:
    """At least 99.5 % of the checked points within 1e-4 chord of the smooth reading's
    medial axis; the trailing edge within 1 % chord on every file, the leading edge on at
    least 96 % (highly cambered Goettingen sections, whose camber line meets the nose 1.2-1.8
    % chord down the lower surface from the file's smallest-x point, are the rest) and
    within 2 % on all."""
    answered = [o for o in outcomes.values() if not isinstance(o, str)]
    errors = np.concatenate([e for e, _, _ in answered])
    worst = np.array([e.max() for e, _, _ in answered])
    leading = np.array([le for _, le, _ in answered])
    trailing = np.array([te for _, _, te in answered])
    summary = (
        f"points within 1e-4 {np.mean(errors <= 1e-4):.2%}; files wholly within "
        f"{np.mean(worst <= 1e-4):.1%} (median worst {np.median(worst):.1e}, p95 "
        f"{np.percentile(worst, 95):.1e}); LE within 1 % {np.mean(leading <= 0.01):.1%} "
        f"(max {leading.max():.3f}), TE within 1 % {np.mean(trailing <= 0.01):.1%}"
    )
    assert np.mean(errors <= 1e-4) >= 0.995, summary
    assert np.mean(worst <= 1e-4) >= 0.99, summary
    assert trailing.max() <= 0.01, summary
    assert np.mean(leading <= 0.01) >= 0.96, summary
    assert leading.max() <= 0.02, summary


@pytest.fixture(scope="module")
def by_method() -> dict[str, dict[str, camberline.CamberResult]]:
    """Per file, its answer by fast marching and by the heat equation."""
    found: dict[str, dict[str, camberline.CamberResult]] = {}
    for path in FILES:
        points = camberline.read_dat(camberline.decode_text(path.read_bytes()))
        found[path.name] = {method: camberline.extract_camber(points, method=method)
                            for method in camberline.Method}
    return found


def test_both_distance_methods_find_the_same_section(by_method: dict) -> None:
    """The heat equation's distance field and fast marching's give the same leading and
    trailing edge (within 0.5 % chord) and max camber (1e-4) on every file: the ends are
    read off the outline, whichever field's ridge pointed at them (the heat equation's runs
    on into a blunt base, by a corner of it)."""
    apart = {}
    for name, answers in by_method.items():
        fmm, heat = answers["fmm"], answers["heat"]
        apart[name] = (np.hypot(*(fmm.leading_edge - heat.leading_edge)) / fmm.chord,
                       np.hypot(*(fmm.trailing_edge - heat.trailing_edge)) / fmm.chord,
                       abs(fmm.max_camber - heat.max_camber))
    ends = max(max(le, te) for le, te, _ in apart.values())
    camber = max(c for _, _, c in apart.values())
    off = {name: gaps for name, gaps in apart.items()
           if max(gaps[:2]) > 0.005 or gaps[2] > 1e-4}
    print(f"heat vs fmm over {len(apart)} files: ends within {ends:.1e} chord, max camber "
          f"within {camber:.1e}")
    assert len(apart) == 250
    assert off == {}
