"""The demo page in headless Chromium, against a real server (see this folder's conftest)."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

import camberline
from support.configurations import as_dat, slat_main_flap
from support.sections import PRITCHARD_SAMPLE, blade_dat
from support.truth import DATA

from .conftest import PLAYWRIGHT_MISSING, submit

sync_api = pytest.importorskip("playwright.sync_api", reason=PLAYWRIGHT_MISSING)

@pytest.fixture
def page(open_page) -> sync_api.Page:
    """The demo page, loaded."""
    return open_page("/", 1000)[0]


def shown(page: sync_api.Page, param: str) -> list[float]:
    """The numbers of one row of the parameter table."""
    text = page.text_content(f'td[data-param="{param}"]') or ""
    return [float(number) for number in re.findall(r"-?\d+\.\d+", text)]


def shown_numbers(page: sync_api.Page, param: str) -> list[float]:
    """Every number of one row of the parameter table, as written."""
    text = page.text_content(f'td[data-param="{param}"]') or ""
    return [float(number) for number in re.findall(r"-?\d+(?:\.\d+)?(?:e-?\d+)?", text)]


def svg_point(text: str) -> tuple[float, float]:
    x, y = text.split(",")
    return float(x), float(y)


def test_uploaded_file_is_drawn_and_tabulated(page: sync_api.Page) -> None:
    page.set_input_files("#file", str(DATA / "e694.dat"))
    sync_api.expect(page.locator("#dat")).not_to_have_value("")
    answer = submit(page, "/v1/camber")
    assert page.is_visible("#result") and page.is_hidden("#error")
    expected = camberline.extract_camber(camberline.read_dat((DATA / "e694.dat").read_text()))
    value, at = shown(page, "max_camber")
    assert value == pytest.approx(expected.max_camber, abs=5e-4)
    assert at == pytest.approx(expected.max_camber_at, abs=5e-4)
    assert shown(page, "max_thickness")[0] == pytest.approx(expected.max_thickness, abs=5e-4)

    points = [svg_point(p) for p in page.get_attribute("#camber-line", "points").split()]
    assert len(points) == len(answer["camber"])
    marker = {name: (float(page.get_attribute(f"#{name}-marker", "cx")),
                     float(page.get_attribute(f"#{name}-marker", "cy"))) for name in ("le", "te")}
    assert points[0] == marker["le"] and points[-1] == marker["te"]
    # y up: the crest of this positively cambered line is drawn above the chord.
    crest = points[max(range(len(points)), key=lambda i: answer["camber"][i][1])]
    assert crest[1] < min(marker["le"][1], marker["te"][1]) - 10
    # True aspect: the drawing's width/height is the data's.
    outline = [svg_point(p) for p in page.get_attribute("#outline", "points").split()]
    assert len(outline) == answer["points_used"]
    _, _, width, height = map(float, page.get_attribute("#plot", "viewBox").split())
    xs, ys = zip(*answer["contour"], *answer["camber"], strict=False)
    assert (width - 48) / (height - 48) == pytest.approx(
        (max(xs) - min(xs)) / (max(ys) - min(ys)), rel=1e-2)

    image = page.locator("#image-distance")
    sync_api.expect(image).to_have_js_property("complete", True)
    assert image.evaluate("element => element.naturalWidth") > 0


def test_pasted_naca_4412(page: sync_api.Page) -> None:
    text = "NACA 4412\n" + "\n".join(f"{x:.6f} {y:.6f}" for x, y in camberline.naca("4412"))
    page.fill("#dat", text)
    page.select_option("#convention", "chord-normal")
    answer = submit(page, "/v1/camber")
    expected = camberline.extract_camber(camberline.read_dat(text), convention="chord-normal")
    assert answer["convention"] == "chord-normal"
    assert shown(page, "max_camber")[0] == pytest.approx(expected.max_camber, abs=5e-4)
    assert shown(page, "max_camber")[0] == pytest.approx(0.04, abs=5e-4)
    assert "chord-normal" in page.text_content('td[data-param="method"]')


@pytest.mark.parametrize("text, act, code", [
    ("hello, this is no airfoil", None, "parse_error"),
    (None, lambda page: page.fill("#resolution", "5"), "invalid_option"),
    (None, lambda page: page.check("#plain") or page.select_option("#convention",
                                                                   "chord-normal"),
     "invalid_option"),
])
def test_problems_are_shown_with_their_code(page: sync_api.Page, text, act, code: str) -> None:
    page.fill("#dat", text or (DATA / "e694.dat").read_text())
    if act:
        act(page)
    problem = submit(page, "/v1/camber")
    assert problem["code"] == code
    assert page.is_visible("#error") and page.is_hidden("#result")
    assert page.text_content("#error-code") == code
    assert page.text_content("#error-detail") == problem["detail"]


def svg_points(page: sync_api.Page, selector: str) -> np.ndarray:
    return np.array([svg_point(p) for p in page.get_attribute(selector, "points").split()])


def blade_shown(page: sync_api.Page, param: str) -> str:
    return page.text_content(f'#blade-params td[data-blade="{param}"]') or ""


@pytest.mark.parametrize("turn_deg", [0.0, 120.0])
def test_blade_cascade_is_drawn_and_tabulated(page: sync_api.Page, tmp_path: Path,
                                              turn_deg: float) -> None:
    # Pritchard's section, turned with its axial direction (given twice as long).
    _, truth = blade_dat()
    turn = np.radians(turn_deg)
    rotation = np.array([[np.cos(turn), -np.sin(turn)], [np.sin(turn), np.cos(turn)]])
    axial = 2 * rotation[:, 0]
    text = "Pritchard turbine, turned\n" + "".join(
        f"{x:.8f} {y:.8f}\n" for x, y in truth.outline @ rotation.T)
    pitch = PRITCHARD_SAMPLE.pitch
    page.fill("#dat", text)
    page.fill("#axial-x", f"{axial[0]:.12f}")
    page.fill("#axial-y", f"{axial[1]:.12f}")
    page.fill("#pitch", str(pitch))  # a pitch asks for the blade parameters
    assert page.is_checked("#blade")
    answer = submit(page, "/v1/camber")
    blade = answer["blade"]
    assert page.is_visible("#blade-view")
    page.screenshot(path=str(tmp_path / "cascade.png"), full_page=True)

    # The section, true to scale, and its neighbours one pitch away normal to axial.
    section = svg_points(page, "#cascade-section")
    contour = np.array(answer["contour"])
    assert len(section) == len(contour)
    scale = np.ptp(section[:, 0]) / np.ptp(contour[:, 0])
    assert np.ptp(section[:, 1]) == pytest.approx(scale * np.ptp(contour[:, 1]), abs=0.02)
    normal = rotation[:, 1]  # axial turned 90 degrees counter-clockwise
    for name, sign in (("plus", 1), ("minus", -1)):
        shift = svg_points(page, f"#neighbour-{name}") - section
        expected = sign * pitch * scale * np.array([normal[0], -normal[1]])  # SVG y is down
        np.testing.assert_allclose(shift, [expected] * len(section), atol=0.011)
    assert page.locator("#cascade polygon.neighbour").count() == 2

    # Edge circles and throat where the service put them.
    origin = section[0] - scale * np.array([contour[0, 0], -contour[0, 1]])

    def drawn(point) -> np.ndarray:
        return origin + scale * np.array([point[0], -point[1]])

    for name in ("le", "te"):
        circle = blade[f"{name}_circle"]
        attributes = [float(page.get_attribute(f"#{name}-circle", a)) for a in ("cx", "cy", "r")]
        np.testing.assert_allclose(attributes[:2], drawn(circle["centre"]), atol=0.02)
        assert attributes[2] == pytest.approx(circle["radius"] * scale, abs=0.006)
    ends = np.array([[float(page.get_attribute("#throat", f"{a}{i}")) for a in "xy"]
                     for i in (1, 2)])
    np.testing.assert_allclose(ends, [drawn(p) for p in blade["throat_points"]], atol=0.02)
    assert np.hypot(*(ends[1] - ends[0])) / scale == pytest.approx(truth.throat, rel=5e-3)
    assert page.locator("#axial-arrow").count() == 1

    # The table: Pritchard's parameters back.
    assert blade_shown(page, "inlet_angle_deg") == f"{blade['inlet_angle_deg']:.2f}°"
    assert float(blade_shown(page, "inlet_angle_deg")[:-1]) == pytest.approx(35.0, abs=0.5)
    assert float(blade_shown(page, "outlet_angle_deg")[:-1]) == pytest.approx(-57.0, abs=0.5)
    assert float(blade_shown(page, "throat")) == pytest.approx(truth.throat, rel=5e-3)
    assert blade_shown(page, "te_circle").startswith(
        f"radius {blade['te_circle']['radius']:.6g}"[:12])
    assert float(blade_shown(page, "solidity")) == pytest.approx(blade["solidity"], abs=1e-4)


def test_blade_without_pitch_is_a_single_section(page: sync_api.Page) -> None:
    page.fill("#dat", (DATA / "e694.dat").read_text())
    page.check("#blade")
    answer = submit(page, "/v1/camber")
    assert answer["blade"]["throat"] is None
    assert page.locator("#cascade polygon.neighbour").count() == 0
    assert page.locator("#throat").count() == 0 and page.locator("#te-circle").count() == 0
    assert blade_shown(page, "throat") == "no pitch given"
    assert blade_shown(page, "te_circle") == "none (sharp or square)"


@pytest.mark.parametrize("axial, pitch, code", [
    (("0", "0"), "", "invalid_option"),  # no direction: the core says so
    (("1", "0"), "0.01", "invalid_option"),  # the neighbours overlap
    (("1", ""), "", "invalid_request"),  # an empty box is sent as null
])
def test_blade_problems_are_shown(page: sync_api.Page, axial, pitch: str, code: str) -> None:
    page.fill("#dat", (DATA / "e694.dat").read_text())
    page.fill("#axial-x", axial[0])
    page.fill("#axial-y", axial[1])
    page.fill("#pitch", pitch)
    problem = submit(page, "/v1/camber")
    assert problem["code"] == code and page.text_content("#error-code") == code


def test_distribution_and_downloads(page: sync_api.Page) -> None:
    page.set_input_files("#file", str(DATA / "e694.dat"))
    sync_api.expect(page.locator("#dat")).not_to_have_value("")
    answer = submit(page, "/v1/camber")
    assert answer["blade"] is None and page.is_hidden("#blade-view")

    # Camber and thickness against the chord: the heights read back off the drawing.
    camber = svg_points(page, "#camber-curve")
    thickness = svg_points(page, "#thickness-curve")
    assert len(camber) == len(thickness) == len(answer["camber"])
    zero = float(page.get_attribute("#distribution-zero", "y1"))
    up = (zero - thickness[:, 1].min()) / answer["max_thickness"]["value"]
    assert (zero - camber[:, 1].min()) / up == pytest.approx(answer["max_camber"]["value"],
                                                             abs=2e-4)
    across = np.ptp(camber[:, 0])  # chord fractions 0 to 1
    at = (camber[np.argmin(camber[:, 1]), 0] - camber[0, 0]) / across
    assert at == pytest.approx(answer["max_camber"]["at"], abs=0.02)
    exaggeration = float(re.findall(r"\u00d7(\d+\.\d)", page.text_content("#exaggeration"))[0])
    assert exaggeration == pytest.approx(up / across, abs=0.06) and exaggeration > 2

    with page.expect_download() as download:
        page.click("#download-json")
    assert download.value.suggested_filename == "e694.json"
    assert json.loads(Path(download.value.path()).read_text()) == answer
    with page.expect_download() as download:
        page.click("#download-csv")
    assert download.value.suggested_filename == "e694.csv"
    header, *rows = Path(download.value.path()).read_text().splitlines()
    assert header == "chord_fraction,x,y,thickness"
    table = np.array([[float(v) for v in row.split(",")] for row in rows])
    np.testing.assert_array_equal(table[:, 0], answer["thickness"]["chord_fraction"])
    np.testing.assert_array_equal(table[:, 1:3], answer["camber"])
    np.testing.assert_array_equal(table[:, 3], answer["thickness"]["thickness"])


def test_a_multi_element_section_draws_every_element_and_the_gaps(page: sync_api.Page) -> None:
    """A file of a block per element: /v1/camber refuses several bodies, the page asks
    /v1/camber/elements and draws each element's outline, chord, camber line and edges, and
    a line for each gap between the trailing edge and the next element."""
    page.fill("#dat", as_dat(slat_main_flap(160), ["slat", "main", "flap"]))
    answer = submit(page, "/v1/camber/elements")
    sync_api.expect(page.locator("#result-title")).to_have_text(
        "Multi-element section: 3 elements, front to back")
    assert page.is_visible("#result") and page.is_hidden("#error")
    for k, element in enumerate(answer["elements"], start=1):
        outline = page.get_attribute(f"#element-{k}-outline", "points").split()
        assert len(outline) == element["points_used"]
        camber = page.get_attribute(f"#element-{k}-camber", "points").split()
        assert len(camber) == len(element["camber"])
        le = (float(page.get_attribute(f"#element-{k}-le", "cx")),
              float(page.get_attribute(f"#element-{k}-le", "cy")))
        assert svg_point(camber[0]) == le
    for k in (1, 2):
        # The gap's line starts where the upstream element's trailing edge is drawn.
        start = (float(page.get_attribute(f"#gap-{k}", "x1")),
                 float(page.get_attribute(f"#gap-{k}", "y1")))
        te = (float(page.get_attribute(f"#element-{k}-te", "cx")),
              float(page.get_attribute(f"#element-{k}-te", "cy")))
        assert start == pytest.approx(te, abs=0.02)
        assert shown_numbers(page, f"gap-{k}")[:2] == pytest.approx(
            [answer["gap"][k - 1], answer["overlap"][k - 1]], rel=1e-3)
    assert "main" in page.text_content("#params")
    assert page.locator("#plot .gap").count() == 2
