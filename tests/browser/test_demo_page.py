"""The demo page in headless Chromium, against a real server.

Needs Debian's ``chromium`` (``/usr/bin/chromium``) and the ``playwright`` package; never
``playwright install``, which downloads a browser of its own.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from pathlib import Path

import pytest

import core
from support.server import Server, camber_service
from support.truth import DATA

sync_api = pytest.importorskip("playwright.sync_api")

CHROMIUM = Path("/usr/bin/chromium")
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync"]

pytestmark = pytest.mark.skipif(not CHROMIUM.exists(), reason=f"{CHROMIUM} is absent")


@pytest.fixture(scope="module")
def server() -> Iterator[Server]:
    with camber_service("--workers", "2") as running:
        yield running


@pytest.fixture(scope="module")
def browser() -> Iterator[sync_api.Browser]:
    with sync_api.sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=str(CHROMIUM), args=ARGS)
        yield browser
        browser.close()


@pytest.fixture
def page(browser: sync_api.Browser, server: Server) -> Iterator[sync_api.Page]:
    """The demo page, loaded; fails the test on a script error or a request elsewhere."""
    page = browser.new_page(viewport={"width": 1280, "height": 1000})
    errors: list[str] = []
    page.on("pageerror", lambda error: errors.append(str(error)))
    # Chromium also logs each 4xx answer as a console error: those are the tests' own.
    page.on("console", lambda message: message.type == "error"
            and not message.text.startswith("Failed to load resource")
            and errors.append(message.text))
    requests: list[str] = []
    page.on("request", lambda request: requests.append(request.url))
    response = page.goto(server.url + "/")
    assert response is not None and response.ok
    yield page
    page.close()
    assert errors == []
    assert [url for url in requests
            if not url.startswith((server.url + "/", "data:"))] == []  # no CDN, nothing else


def submit(page: sync_api.Page) -> dict:
    """Click the button; the API's answer (or problem) once the page has shown it."""
    with page.expect_response(lambda response: response.url.endswith("/v1/camber")) as sent:
        page.click("#submit")
    # Locator waits run outside the page's world: a string evaluated in it would break the
    # page's Content-Security-Policy (no eval), as wait_for_function's polling does.
    sync_api.expect(page.locator("#submit")).to_be_enabled()
    return sent.value.json()


def shown(page: sync_api.Page, param: str) -> list[float]:
    """The numbers of one row of the parameter table."""
    text = page.text_content(f'td[data-param="{param}"]') or ""
    return [float(number) for number in re.findall(r"-?\d+\.\d+", text)]


def svg_point(text: str) -> tuple[float, float]:
    x, y = text.split(",")
    return float(x), float(y)


def test_uploaded_file_is_drawn_and_tabulated(page: sync_api.Page) -> None:
    page.set_input_files("#file", str(DATA / "e694.dat"))
    sync_api.expect(page.locator("#dat")).not_to_have_value("")
    answer = submit(page)
    assert page.is_visible("#result") and page.is_hidden("#error")
    expected = core.extract_camber(core.read_dat((DATA / "e694.dat").read_text()))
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
    text = "NACA 4412\n" + "\n".join(f"{x:.6f} {y:.6f}" for x, y in core.naca("4412"))
    page.fill("#dat", text)
    page.select_option("#convention", "chord-normal")
    answer = submit(page)
    expected = core.extract_camber(core.read_dat(text), convention="chord-normal")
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
    problem = submit(page)
    assert problem["code"] == code
    assert page.is_visible("#error") and page.is_hidden("#result")
    assert page.text_content("#error-code") == code
    assert page.text_content("#error-detail") == problem["detail"]
