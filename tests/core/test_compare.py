"""A measured section compared with its nominal: the known changes given back."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import camberline
from camberline.naca import mean_line
from support.scans import added_camber, changed_naca

MOVE = np.array([0.05, -0.02])
TURN_DEG = 0.3


@pytest.fixture(scope="module")
def nominal() -> np.ndarray:
    return camberline.naca("4412", 200)


@pytest.fixture(scope="module", params=range(3))
def comparison(request, nominal) -> camberline.SectionComparison:
    """NACA 4412 against itself with camber +0.002 at 40 %, thickness x1.03, turned 0.3
    degrees counter-clockwise about its leading edge, moved by (0.05, -0.02) and measured
    at 2,000 points with 5e-5 chord of scatter (three seeds)."""
    return camberline.compare_sections(nominal, changed_naca("4412", 2000, seed=request.param))


def test_placement_is_given_back(comparison):
    """Twist within 0.02 degrees (measured: 0.0035), the edges' shifts within 5e-4 chord
    (1.0e-4), the chord unchanged within 1e-3."""
    assert comparison.twist_deg == pytest.approx(TURN_DEG, abs=0.02)
    turn = np.radians(TURN_DEG)
    rotation = np.array([[np.cos(turn), -np.sin(turn)], [np.sin(turn), np.cos(turn)]])
    for shift, edge in ((comparison.le_shift, comparison.nominal.leading_edge),
                        (comparison.te_shift, comparison.nominal.trailing_edge)):
        assert np.hypot(*(shift - (rotation @ edge + MOVE - edge))) <= 5e-4
    assert comparison.chord_ratio == pytest.approx(1.0, abs=1e-3)


def test_shape_changes_are_given_back(comparison):
    """Over 5-95 % chord the camber deviation is the added mean line within 2e-4 (measured:
    4.7e-5) and the thickness deviation 3 % of the nominal thickness within 4e-4 (2.2e-4);
    the max camber and thickness deltas are those of the changes."""
    x = comparison.chord_fraction
    inside = (x >= 0.05) & (x <= 0.95)
    assert np.abs(comparison.camber_deviation - added_camber(x))[inside].max() <= 2e-4
    nominal_thickness = camberline.sample_stations(comparison.nominal, x).thickness
    thickness = np.abs(comparison.thickness_deviation - 0.03 * nominal_thickness)[inside]
    assert thickness.max() <= 4e-4
    assert comparison.max_camber_delta == pytest.approx(0.002, abs=2e-4)
    assert comparison.max_thickness_delta == pytest.approx(0.03 * 0.12, abs=4e-4)


def test_surfaces_deviate_by_camber_and_thickness(comparison):
    """Over 10-90 % chord each surface moves by the added mean line plus 3 % of its height
    above the nominal mean line, within 3e-4."""
    x = comparison.chord_fraction
    inside = (x >= 0.1) & (x <= 0.9)
    dense = 0.5 * (1.0 - np.cos(np.linspace(0.0, np.pi, 4001)))
    upper, lower = camberline.naca_surfaces("4412", dense)
    mean, _ = mean_line("4412", x)
    for deviation, surface in ((comparison.upper_deviation, upper),
                               (comparison.lower_deviation, lower)):
        height = np.interp(x, surface[:, 0], surface[:, 1])
        expected = added_camber(x) + 0.03 * (height - mean)
        assert np.abs(deviation - expected)[inside].max() <= 3e-4


def test_warnings_are_both_readings(comparison):
    """The measured reading is a fit (its noisy_outline warning, noise about 5e-5), the
    nominal one is not."""
    assert comparison.nominal.noise == 0.0
    assert comparison.measured.noise == pytest.approx(5e-5, rel=0.5)
    codes = [warning.code for warning in comparison.warnings]
    assert codes.count(camberline.WarningCode.NOISY_OUTLINE) == 1


def test_a_section_against_itself_deviates_by_nothing(nominal):
    same = camberline.compare_sections(nominal, nominal)
    for field in ("camber_deviation", "thickness_deviation", "le_shift", "te_shift"):
        np.testing.assert_array_equal(getattr(same, field), 0.0)
    assert same.twist_deg == 0.0 and same.chord_ratio == 1.0
    assert len(same.chord_fraction) == camberline.COMPARISON_STATIONS


def test_comparison_is_frozen(nominal):
    same = camberline.compare_sections(nominal, nominal, stations=11)
    assert len(same.chord_fraction) == 11
    with pytest.raises(dataclasses.FrozenInstanceError):
        same.twist_deg = 1.0  # type: ignore[misc]
    assert not same.camber_deviation.flags.writeable


def test_an_unreadable_section_is_named(nominal):
    with pytest.raises(camberline.ContourError) as error:
        camberline.compare_sections(nominal, nominal[:2])
    assert error.value.code == camberline.ErrorCode.TOO_FEW_POINTS
    assert "measured" in error.value.message


def test_stations_are_checked(nominal):
    with pytest.raises(camberline.OptionError):
        camberline.compare_sections(nominal, nominal, stations=1)
