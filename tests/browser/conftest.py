"""What the browser tests share: Debian's Chromium driven by Playwright, one real server, and
pages that fail their test on a script error or on a request to anywhere else.

Needs Debian's ``chromium`` (``/usr/bin/chromium``) and the ``playwright`` package; never
``playwright install``, which downloads a browser of its own.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest

from support.server import Server, camber_service

CHROMIUM = Path("/usr/bin/chromium")
PLAYWRIGHT_MISSING = "playwright is not installed: pip install -e '.[test]'"
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync"]


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    if not CHROMIUM.exists():
        for item in items:
            if Path(item.fspath).parent == Path(__file__).parent:
                item.add_marker(pytest.mark.skip(reason=(
                    f"Debian's chromium ({CHROMIUM}) is not installed: apt-get install "
                    "chromium, as .ci/run does")))


@pytest.fixture(scope="package")
def server() -> Iterator[Server]:
    with camber_service("--workers", "2") as running:
        yield running


# Package scope, not session: while Playwright's sync API runs, its event loop is the
# thread's running loop, and every async test after it would fail to start its own.
@pytest.fixture(scope="package")
def browser() -> Iterator[Any]:
    sync_api = pytest.importorskip("playwright.sync_api", reason=PLAYWRIGHT_MISSING)
    with sync_api.sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=str(CHROMIUM), args=ARGS)
        yield browser
        browser.close()


@pytest.fixture
def open_page(browser: Any, server: Server) -> Iterator[Callable[..., tuple[Any, Any]]]:
    """``open_page(path, height, also=())`` loads a page of the server and returns it with
    its response; at the test's end the page must have logged no script error and asked
    nothing of anywhere but the server, ``data:`` URLs and the schemes in ``also``."""
    opened: list[tuple[Any, list[str], list[str], tuple[str, ...]]] = []

    def open_(path: str, height: int, also: tuple[str, ...] = ()) -> tuple[Any, Any]:
        page = browser.new_page(viewport={"width": 1280, "height": height})
        errors: list[str] = []
        page.on("pageerror", lambda error: errors.append(str(error)))
        # Chromium also logs each 4xx answer as a console error: those are the tests' own.
        page.on("console", lambda message: message.type == "error"
                and not message.text.startswith("Failed to load resource")
                and errors.append(message.text))
        requests: list[str] = []
        page.on("request", lambda request: requests.append(request.url))
        response = page.goto(server.url + path)
        assert response is not None and response.ok
        opened.append((page, errors, requests, also))
        return page, response

    yield open_
    for page, errors, requests, also in opened:
        page.close()
        assert errors == []
        assert [url for url in requests  # no CDN, nothing else
                if not url.startswith((server.url + "/", "data:", *also))] == []


def submit(page: Any, endpoint: str) -> dict:
    """Click the button; the API's answer (or problem) from ``endpoint`` (the end of its URL)
    once the page has shown it."""
    # Imported here: without playwright the tests skip (see ``browser``), this module loads.
    from playwright.sync_api import expect

    with page.expect_response(lambda response: response.url.endswith(endpoint)) as sent:
        page.click("#submit")
    # Locator waits run outside the page's world: a string evaluated in it would break the
    # page's Content-Security-Policy (no eval), as wait_for_function's polling does.
    expect(page.locator("#submit")).to_be_enabled()
    return sent.value.json()
