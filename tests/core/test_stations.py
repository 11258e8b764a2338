"""Reading the camber line at chosen chord stations."""

from __future__ import annotations

import numpy as np
import pytest

import camberline
from camberline.naca import mean_line


@pytest.mark.parametrize("code", ["4412", "23012", "9612"])
def test_stations_follow_the_mean_line(code: str) -> None:
    result = camberline.extract_camber(camberline.naca(code, 200))
    fractions = np.linspace(0.05, 0.95, 37)
    stations = camberline.sample_stations(result, fractions)
    expected, _ = mean_line(code, fractions)
    # The medial axis and the NACA mean line differ by under 1e-4 chord away from the nose.
    assert stations.height == pytest.approx(expected, abs=2e-4)
    assert np.array_equal(stations.chord_fraction, fractions)


def test_stations_hit_the_camber_points_and_edges() -> None:
    result = camberline.extract_camber(camberline.naca("2412", 160) * 3.0 + [10.0, -4.0])
    inner = result.chord_fraction[1:-1]
    stations = camberline.sample_stations(result, np.concatenate([[0.0], inner, [1.0]]))
    # Inverting chord fraction -> arc length on a dense sampling costs a few 1e-9.
    assert stations.camber == pytest.approx(result.camber, abs=1e-8)
    assert stations.thickness[1:-1] == pytest.approx(result.thickness[1:-1], abs=1e-8)
    assert stations.camber[0] == pytest.approx(result.leading_edge)
    assert stations.camber[-1] == pytest.approx(result.trailing_edge)


@pytest.mark.parametrize("bad", [[-0.1], [1.5], [np.nan], [np.inf]])
def test_stations_outside_the_chord_are_refused(bad: list[float]) -> None:
    result = camberline.extract_camber(camberline.naca("0012", 60))
    with pytest.raises(camberline.OptionError):
        camberline.sample_stations(result, bad)


def test_plain_line_is_not_extrapolated() -> None:
    result = camberline.extract_camber(camberline.naca("4412", 160), plain=True, resolution=128)
    stations = camberline.sample_stations(result, [0.0, 0.5, 1.0])
    assert np.isnan(stations.height[[0, 2]]).all() and np.isnan(stations.thickness[[0, 2]]).all()
    assert stations.height[1] == pytest.approx(0.039, abs=0.01)


@pytest.mark.parametrize("angle", [0.0, 17.0, 123.0, 250.0])
def test_stations_at_the_edges_survive_the_rounding_of_the_frame(angle: float) -> None:
    # The line's last chord fraction comes back from a rotated frame as 1 - 2e-16 or so.
    turn = np.radians(angle)
    rotation = np.array([[np.cos(turn), -np.sin(turn)], [np.sin(turn), np.cos(turn)]])
    points = camberline.naca("4412", 120) @ rotation.T * 0.37 + [3.0, 1.0]
    result = camberline.extract_camber(points)
    stations = camberline.sample_stations(result, [0.0, 1.0])
    assert np.isfinite(stations.height).all() and np.isfinite(stations.thickness).all()
    assert stations.camber == pytest.approx(np.stack([result.leading_edge, result.trailing_edge]))
