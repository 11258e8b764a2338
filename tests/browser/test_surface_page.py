"""The surface page in headless Chromium, against a real server: a generated wing's STL and
sections file uploaded, the spanwise plots and the turned camber surface drawn.

Needs Debian's ``chromium`` and the ``playwright`` package, as the demo page's test. Each test
leaves a screenshot in its temporary folder (``--basetemp`` to keep them).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from support.server import Server
from support.wings import RotorBlade, Wing

from .conftest import PLAYWRIGHT_MISSING, submit

sync_api = pytest.importorskip("playwright.sync_api", reason=PLAYWRIGHT_MISSING)

WING = Wing()
PLOTS = ("chord", "twist_deg", "max_camber", "max_thickness")



@pytest.fixture
def page(open_page) -> sync_api.Page:
    """The surface page, loaded, under the demo page's Content-Security-Policy."""
    page, response = open_page("/surface", 1200, also=("blob:",))
    assert "default-src 'self'" in response.headers["content-security-policy"]
    return page


def canvas_pixels(page: sync_api.Page) -> tuple[int, int]:
    """How many pixels of the canvas are painted, and a checksum of them (the drawing is
    requested on the next animation frame)."""
    return tuple(page.locator("#view").evaluate("""canvas => new Promise(resolve =>
        requestAnimationFrame(() => requestAnimationFrame(() => {
            const data = canvas.getContext("2d").getImageData(
                0, 0, canvas.width, canvas.height).data;
            let painted = 0, sum = 0;
            for (let i = 0; i < data.length; i += 4) {
                if (data[i + 3]) painted += 1;
                sum = (sum * 31 + data[i] + 7 * data[i + 1] + 13 * data[i + 2]) % 1000000007;
            }
            resolve([painted, sum]);
        })))"""))


def test_a_wing_mesh_is_plotted_and_turned(page: sync_api.Page, tmp_path: Path) -> None:
    path = tmp_path / "wing.stl"
    WING.mesh().export(path)
    page.set_input_files("#file", str(path))
    page.fill("#stations", "16")
    page.fill("#span-axis", "0, 0, 1")
    page.select_option("#export", "obj")
    answer = submit(page, "/v1/camber/surface")
    assert page.is_visible("#result") and page.is_hidden("#error")
    assert page.text_content("#result-title") == "wing.stl: 16 of 16 stations, plane cuts"

    for key in PLOTS:  # one point a station in each spanwise plot
        plot = page.locator(f"#plot-{key}")
        assert plot.get_attribute("data-points") == "16"
        assert len(plot.locator("circle.dot").all()) == 16
        assert plot.locator("path.series").get_attribute("d").count("L") == 15
    rows = page.locator("#stations-table tbody tr").all()
    assert len(rows) == 16
    span, chord, twist = map(float, rows[0].locator("td").all_text_contents()[:3])
    assert (span, chord, twist) == pytest.approx(
        (answer["stations"][0], answer["chord"][0], answer["twist_deg"][0]), rel=1e-4, abs=6e-3)

    view = page.locator("#view")
    assert view.get_attribute("data-quads") == str(15 * 100)
    view.screenshot(path=str(tmp_path / "surface-view.png"))
    before = canvas_pixels(page)
    assert before[0] > 15_000  # the surface is drawn
    rotation = view.get_attribute("data-rotation")
    box = view.bounding_box()
    assert box is not None
    page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    page.mouse.down()
    page.mouse.move(box["x"] + box["width"] / 2 + 120, box["y"] + box["height"] / 2 + 40,
                    steps=6)
    page.mouse.up()
    sync_api.expect(view).not_to_have_attribute("data-rotation", rotation)
    assert canvas_pixels(page) != before
    assert json.loads(view.get_attribute("data-rotation"))[0][0] < 0.99  # turned about y

    link = page.locator("#download")
    assert link.is_visible() and link.get_attribute("download") == "camber-surface.obj"
    assert link.get_attribute("href").startswith("blob:")
    page.screenshot(path=str(tmp_path / "surface-wing.png"), full_page=True)


def test_a_blade_sections_file_with_a_failed_station(page: sync_api.Page,
                                                     tmp_path: Path) -> None:
    blade = RotorBlade()
    sections = [section.tolist() for section in blade.sections()]
    sections[3] = [[1.1 * x, 1.1 * y, z] if i % 2 else [x, y, z]  # off its cylinder
                   for i, (x, y, z) in enumerate(sections[3])]
    spiked = np.array(sections[6])  # a point flung along its cylinder, a fifth of a chord
    x, y, _ = spiked[len(spiked) // 4]
    turn = 0.2 * np.ptp(spiked[:, :2], axis=0).max() / np.hypot(x, y)
    spiked[len(spiked) // 4, :2] = [x * np.cos(turn) - y * np.sin(turn),
                                    x * np.sin(turn) + y * np.cos(turn)]
    sections[6] = spiked.tolist()
    path = tmp_path / "blade.json"
    path.write_text(json.dumps({"sections": sections}))
    page.set_input_files("#file", str(path))
    page.select_option("#cut", "cylinder")
    page.fill("#span-axis", "0,0,1")
    page.check("#blade")
    answer = submit(page, "/v1/camber/surface")
    assert [error and error["code"] for error in answer["errors"]] == [
        None, None, None, "not_on_cylinder", *[None] * 7]
    assert page.text_content("#result-title") == "blade.json: 10 of 11 stations, cylinder cuts"
    assert page.locator("#plot-chord").get_attribute("data-points") == "10"
    assert len(page.locator("#plot-chord circle.failed").all()) == 1
    assert page.locator("#plot-metal_angles").get_attribute("data-points") == "20"
    (failed,) = page.locator("#stations-table td.error").all()
    assert failed.text_content().startswith(answer["errors"][3]["code"] + ": ")
    (warned,) = page.locator("#stations-table td.warning").all()
    assert warned.text_content().startswith("warning spike: 1 point far off")
    assert [len(found) for found in answer["warnings"]] == [0] * 6 + [1] + [0] * 4
    assert page.is_hidden("#download")
    page.screenshot(path=str(tmp_path / "surface-blade.png"), full_page=True)


def test_a_file_that_is_not_a_mesh_shows_its_code(page: sync_api.Page, tmp_path: Path) -> None:
    path = tmp_path / "notes.stl"
    path.write_text("not a mesh")
    page.set_input_files("#file", str(path))
    assert submit(page, "/v1/camber/surface")["code"] == "not_a_mesh"
    assert page.is_visible("#error") and page.is_hidden("#result")
    assert page.text_content("#error-code") == "not_a_mesh"


def test_the_main_page_links_here(open_page, server: Server) -> None:
    page, _ = open_page("/", 720)  # a new page's default viewport
    page.click("#surface-link")
    page.wait_for_url(server.url + "/surface")
    assert page.text_content("h1") == "Camber surface"
