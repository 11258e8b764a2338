"""The compute task, called in-process: what it computes and refuses."""

from __future__ import annotations

import base64
import time
from typing import Any

import numpy as np
import orjson
import pytest

import camberline
from camberline import ContourError, OptionError
from camberline.service.compute import TooCostlyError, TooManyPointsError
from camberline.service.compute.cost import Budget
from camberline.service.compute.task import Limits, Options, Section, compute, compute_json
from support.sections import naca_points

LIMITS = Limits(max_points=20_000, max_resolution=4096)


CORE = {info.name for info in camberline.Options.info()}


def answer_of(points: Any = None, dat: str | None = None, **options: Any) -> dict[str, Any]:
    extraction = camberline.Options(**{name: options.pop(name) for name in CORE & set(options)})
    return compute(Section(points=points, dat=dat, options=Options(extraction, **options)),
                   LIMITS)


def test_naca4412_parameters() -> None:
    answer = answer_of(naca_points("4412"))
    assert answer["max_camber"]["value"] == pytest.approx(0.04, abs=5e-4)
    assert answer["max_camber"]["at"] == pytest.approx(0.4, abs=0.02)
    assert answer["max_thickness"]["value"] == pytest.approx(0.12, abs=5e-4)
    assert answer["max_thickness"]["at"] == pytest.approx(0.30, abs=0.01)
    assert answer["chord"] == pytest.approx(1.0, abs=1e-4)
    assert answer["angle_deg"] == pytest.approx(0.0, abs=0.01)
    assert answer["leading_edge"] == pytest.approx([0.0, 0.0], abs=1e-3)
    assert answer["trailing_edge"] == pytest.approx([1.0, 0.0], abs=1e-3)
    assert (answer["input_kind"], answer["points_used"]) == ("ordered", 159)
    assert (answer["method"], answer["resolution"], answer["plain"]) == ("fmm", 128, False)
    assert answer["convention"] == "medial"
    # As many points as keep the polyline on the medial axis (the core's automatic count).
    assert len(answer["camber"]) == len(answer["thickness"]["thickness"]) > 101
    assert answer["stations"] is None and answer["images"] is None  # asked for neither
    assert set(answer["timings_ms"]) >= {"contour", "distance", "ridge", "refine"}


def test_chord_normal_convention_is_the_cores() -> None:
    points = naca_points("4412")
    answer = answer_of(points, convention=camberline.Convention.CHORD_NORMAL)
    expected = camberline.extract_camber(np.array(points), convention="chord-normal")
    assert answer["convention"] == "chord-normal"
    assert answer["max_thickness"]["value"] == pytest.approx(expected.max_thickness, abs=1e-12)
    np.testing.assert_allclose(answer["camber"], expected.camber, rtol=0, atol=1e-12)
    # A cut normal to the chord is longer than the inscribed diameter on a cambered section.
    medial = answer_of(points)
    assert answer["max_thickness"]["value"] > medial["max_thickness"]["value"] + 1e-4
    assert answer["max_camber"]["value"] == pytest.approx(0.04, abs=5e-4)


def test_contour_on_request() -> None:
    points = naca_points("4412")
    assert answer_of(points)["contour"] is None
    clockwise = points[::-1]
    answer = answer_of(clockwise, contour=True)
    expected = camberline.extract_camber(np.array(clockwise))
    np.testing.assert_allclose(answer["contour"], expected.contour, rtol=0, atol=1e-12)
    assert len(answer["contour"]) == answer["points_used"] == 159
    x, y = np.array(answer["contour"]).T
    assert np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)) > 0  # counter-clockwise


def test_plain_recipe_refuses_chord_normal() -> None:
    with pytest.raises(OptionError) as caught:
        answer_of(naca_points("4412"), plain=True, convention=camberline.Convention.CHORD_NORMAL)
    assert caught.value.code == "invalid_option"


def test_input_units_are_kept() -> None:
    # Scaled by 250 and moved: lengths in input units, fractions unchanged.
    points = [[250 * x + 10, 250 * y - 5] for x, y in naca_points("4412")]
    answer = answer_of(points)
    assert answer["chord"] == pytest.approx(250, rel=1e-4)
    assert answer["leading_edge"] == pytest.approx([10, -5], abs=0.25)
    assert answer["max_camber"]["value"] == pytest.approx(0.04, abs=5e-4)


def test_dat_text_is_parsed_and_timed() -> None:
    text = "NACA 4412\n" + "\n".join(f"{x:.6f} {y:.6f}" for x, y in naca_points("4412"))
    answer = answer_of(dat=text)
    assert answer["max_camber"]["value"] == pytest.approx(0.04, abs=5e-4)
    assert answer["timings_ms"]["parse"] >= 0


def test_stations_interpolate_the_line() -> None:
    answer = answer_of(naca_points("4412"), stations=[0.0, 0.4, 1.0])
    stations = answer["stations"]
    assert stations["chord_fraction"] == [0.0, 0.4, 1.0]
    # NACA 4412 mean line: 0.04 at 40 % chord; thickness 12 % at 30 % is ~11.6 % at 40 %.
    assert stations["camber"] == pytest.approx([0.0, 0.04, 0.0], abs=5e-4)
    assert stations["thickness"][1] == pytest.approx(0.1159, abs=1e-3)
    assert stations["point"][0] == pytest.approx(answer["leading_edge"], abs=1e-9)
    assert stations["point"][2] == pytest.approx(answer["trailing_edge"], abs=1e-9)


@pytest.mark.parametrize("plain, tolerance", [(False, 1e-4), (True, 2e-3)])
def test_stations_agree_with_the_extrema(plain: bool, tolerance: float) -> None:
    # Linear interpolation between samples, against the core's fitted peaks.
    answer = answer_of(naca_points("4412"), plain=plain)
    camber, thickness = answer["max_camber"], answer["max_thickness"]
    stations = answer_of(naca_points("4412"), plain=plain,
                         stations=[camber["at"], thickness["at"]])["stations"]
    assert stations["camber"][0] == pytest.approx(camber["value"], abs=tolerance)
    assert stations["thickness"][1] == pytest.approx(thickness["value"], abs=tolerance)


def test_plain_stations_outside_the_line_are_null() -> None:
    answer = answer_of(naca_points("4412"), plain=True, stations=[0.0, 0.5])
    assert answer["plain"] is True
    assert answer["thickness"]["chord_fraction"][0] > 0  # the plain line stops short of the LE
    stations = answer["stations"]
    assert (stations["point"][0], stations["camber"][0], stations["thickness"][0]) == (
        None, None, None)
    assert None not in (stations["point"][1], stations["camber"][1], stations["thickness"][1])


def test_images_are_png_data_urls() -> None:
    answer = answer_of(naca_points("4412"),
                       images={camberline.ImageKind.RIDGE, camberline.ImageKind.DISTANCE})
    assert set(answer["images"]) == {"ridge", "distance"}
    for url in answer["images"].values():
        prefix, data = url.split(",", 1)
        assert prefix == "data:image/png;base64"
        assert base64.b64decode(data)[:8] == b"\x89PNG\r\n\x1a\n"
    assert answer["timings_ms"]["images"] > 0


def test_too_many_points() -> None:
    with pytest.raises(TooManyPointsError, match="200 points"):
        compute(Section(points=naca_points("4412", 200)),
                Limits(max_points=100, max_resolution=4096))


def test_too_many_points_in_a_dat_file() -> None:
    text = "\n".join(f"{x} {y}" for x, y in naca_points("4412", 200))
    with pytest.raises(TooManyPointsError):
        compute(Section(dat=text), Limits(max_points=100, max_resolution=64))


def test_resolution_over_the_service_limit() -> None:
    section = Section(points=naca_points(), options=Options(camberline.Options(resolution=1000)))
    with pytest.raises(OptionError) as caught:
        compute(section, Limits(max_points=100, max_resolution=512))
    assert caught.value.code == "invalid_option"


def test_core_refusals_propagate() -> None:
    with pytest.raises(ContourError) as caught:
        answer_of(dat="just a name line\n")
    assert caught.value.code == "parse_error"


def test_the_json_is_the_answer() -> None:
    section = Section(points=naca_points(), options=Options(stations=[0.5]))
    sent, answer = orjson.loads(compute_json(section, LIMITS)), compute(section, LIMITS)
    assert sent.keys() == answer.keys()
    assert {k: v for k, v in sent.items() if k != "timings_ms"} == {
        k: v for k, v in answer.items() if k != "timings_ms"}


def test_costly_work_is_refused_before_any_field_is_computed() -> None:
    limits = Limits(max_points=20_000, max_resolution=4096, budget=Budget(10.0, 4_000_000))
    heat = camberline.Options(method=camberline.Method.HEAT, resolution=4096)
    section = Section(points=naca_points("4412"), options=Options(heat))
    started = time.perf_counter()
    with pytest.raises(TooCostlyError) as caught:
        compute(section, limits)
    assert time.perf_counter() - started < 1  # hours of heat equation, never begun
    assert "ask for a resolution of at most" in str(caught.value)
    small = Section(points=naca_points("4412"), options=Options(camberline.Options(resolution=256)))
    assert compute(small, limits)["resolution"] == 256


def test_memory_is_admitted_by_grid_cells() -> None:
    limits = Limits(max_points=20_000, max_resolution=4096, budget=Budget(10.0, 100_000))
    with pytest.raises(TooCostlyError, match=r"cells, over the 100,000"):
        fine = Options(camberline.Options(resolution=2048))
        compute(Section(points=naca_points("4412"), options=fine), limits)
