"""Every real file of the UIUC sample: answered, and on the medial axis."""

from __future__ import annotations

import numpy as np
import pytest

import core
from support.truth import SAMPLE, medial_error, selig_sides

FILES = sorted(SAMPLE.glob("*.dat")) if SAMPLE.is_dir() else []
pytestmark = pytest.mark.skipif(not FILES, reason=f"{SAMPLE} is absent")


@pytest.fixture(scope="module")
def outcomes() -> dict[str, tuple[float, float, float]]:
    """Per file: medial error over 5-95 % chord, leading- and trailing-edge offsets (chords).

    The reference edges are the file's own: its smallest-x point, and the midpoint of its
    first and last points (Selig files start and end at the trailing edge).
    """
    found = {}
    for path in FILES:
        points = core.read_dat(path.read_text(errors="replace"))
        result = core.extract_camber(points)
        upper, lower = selig_sides(points)
        leading = points[np.argmin(points[:, 0])]
        trailing = (points[0] + points[-1]) / 2
        found[path.name] = (
            medial_error(result, upper, lower),
            np.hypot(*(result.leading_edge - leading)) / result.chord,
            np.hypot(*(result.trailing_edge - trailing)) / result.chord,
        )
    return found


def test_every_file_is_answered(outcomes: dict) -> None:
    assert len(outcomes) == len(FILES) == 250


def test_accuracy_distribution(outcomes: dict) -> None:
    """At least 97 % of files within 1e-4 chord over 5-95 % chord with both ends within 1 %
    chord of the file's own edges; every file within 5 % (a few drooped, flat-fronted noses
    put the file's smallest-x point and the camber line's end a little apart)."""
    errors = np.array([e for e, _, _ in outcomes.values()])
    ends = np.array([max(le, te) for _, le, te in outcomes.values()])
    good = np.mean((errors <= 1e-4) & (ends <= 0.01))
    worst = sorted(outcomes, key=lambda name: -outcomes[name][0])[:5]
    summary = (
        f"good {good:.1%}; within 1e-4 {np.mean(errors <= 1e-4):.1%} (median "
        f"{np.median(errors):.1e}, p99 {np.percentile(errors, 99):.1e}, worst {worst}); ends "
        f"within 1 % {np.mean(ends <= 0.01):.1%} (p99 {np.percentile(ends, 99):.1e})"
    )
    assert good >= 0.97, summary
    assert ends.max() <= 0.05, summary
