"""The comparison page and a scan on the demo page, in headless Chromium against a real
server (see this folder's conftest)."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

import camberline
from support.scans import changed_naca, clean_section, scanned

from .conftest import PLAYWRIGHT_MISSING, submit

sync_api = pytest.importorskip("playwright.sync_api", reason=PLAYWRIGHT_MISSING)


def dat(points: np.ndarray, name: str) -> str:
    return name + "\n" + "".join(f"{x:.8f} {y:.8f}\n" for x, y in points)


@pytest.fixture
def page(open_page) -> sync_api.Page:
    """The comparison page, loaded."""
    return open_page("/compare", 1400)[0]


def shown(page: sync_api.Page, param: str) -> str:
    return page.text_content(f'td[data-param="{param}"]') or ""


def polyline(page: sync_api.Page, selector: str) -> np.ndarray:
    return np.array([[float(v) for v in p.split(",")]
                     for p in page.get_attribute(selector, "points").split()])


def test_sections_are_compared_drawn_and_offered(page: sync_api.Page, tmp_path: Path) -> None:
    nominal = tmp_path / "nominal.dat"
    nominal.write_text(dat(camberline.naca("4412", 200), "NACA 4412"))
    page.set_input_files("#nominal-file", str(nominal))
    sync_api.expect(page.locator("#nominal")).not_to_have_value("")
    page.fill("#measured", dat(changed_naca("4412", 2000), "scan"))
    answer = submit(page, "/v1/camber/compare")
    assert page.is_visible("#result") and page.is_hidden("#error")
    assert float(re.findall(r"-?\d+\.\d+", shown(page, "twist_deg"))[0]) == pytest.approx(
        0.3, abs=0.02)
    assert "fit outline" in shown(page, "measured_noise")
    assert "noisy_outline" in page.text_content("#params")
    # Both outlines and camber lines drawn, the measured one's as it came.
    assert len(polyline(page, "#measured-outline")) == len(answer["measured"]["contour"])
    assert len(polyline(page, "#nominal-camber")) == len(answer["nominal"]["camber"])
    # Exaggerated 50 times, the measured camber line (0.002 more camber) rises well above
    # the nominal one (SVG y runs down).
    page.fill("#exaggerate", "50")
    scale = page.locator("#overlay-scale")
    sync_api.expect(scale).to_have_text("measured deviations drawn \u00d750")
    crest = {name: polyline(page, f"#{name}-camber")[:, 1].min() for name in ("nominal",
                                                                              "measured")}
    assert crest["measured"] < crest["nominal"] - 20
    for kind in ("camber-deviation", "thickness-deviation", "upper-deviation",
                 "lower-deviation"):
        assert len(polyline(page, f"#{kind}")) >= len(answer["chord_fraction"]) - 2
    assert page.get_attribute("#download-json", "href").startswith("blob:")
    with page.expect_download() as download:
        page.click("#download-csv")
    lines = Path(download.value.path()).read_text().splitlines()
    assert lines[0] == "chord_fraction,camber,thickness,upper,lower"
    assert len(lines) == 1 + len(answer["chord_fraction"])


def test_an_unreadable_section_is_a_problem(page: sync_api.Page) -> None:
    page.fill("#nominal", dat(camberline.naca("4412", 200), "NACA 4412"))
    page.fill("#measured", "not an airfoil\n")
    answer = submit(page, "/v1/camber/compare")
    assert answer["status"] == 422 and "measured" in answer["detail"]
    assert page.is_visible("#error") and page.is_hidden("#result")


def test_a_scan_on_the_demo_page_shows_its_noise(open_page) -> None:
    page = open_page("/", 1000)[0]
    page.fill("#dat", dat(scanned(clean_section("sharp", 2000), 1e-4, "ordered"), "scan"))
    answer = submit(page, "/v1/camber")
    assert answer["outline"] == "fit" and answer["noise"] == pytest.approx(1e-4, rel=0.5)
    text = page.text_content('td[data-param="noise"]') or ""
    assert "measured" in text
    assert float(re.findall(r"\d\.\d+e-\d+", text)[0]) == pytest.approx(answer["noise"],
                                                                         rel=0.01)
