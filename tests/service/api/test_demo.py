"""The demo page's routes (the page itself runs in tests/browser)."""

from __future__ import annotations

import httpx
import pytest

from service.api.app import create_app
from service.api.demo import STATIC

pytestmark = pytest.mark.anyio


async def test_page_and_assets_are_served() -> None:
    app = create_app()
    transport = httpx.ASGITransport(app=app)
    async with httpx.AsyncClient(transport=transport, base_url="http://test") as client:
        page = await client.get("/")
        script = await client.get("/static/app.js")
        style = await client.get("/static/style.css")
        metrics = (await client.get("/metrics")).text
    assert page.status_code == 200 and page.headers["content-type"].startswith("text/html")
    assert page.text == (STATIC / "index.html").read_text()
    assert "default-src 'self'" in page.headers["content-security-policy"]
    assert script.headers["content-type"].startswith(("text/javascript",
                                                      "application/javascript"))
    assert "v1/camber" in script.text
    assert style.headers["content-type"].startswith("text/css")
    assert 'route="/"' in metrics  # the page is labelled, not "unmatched"


def test_page_is_not_in_the_contract() -> None:
    paths = create_app().openapi()["paths"]
    assert "/" not in paths and not any(path.startswith("/static") for path in paths)


def test_page_loads_nothing_from_elsewhere() -> None:
    for name in ("index.html", "app.js", "style.css"):
        # The SVG namespace is a name, not a resource.
        text = (STATIC / name).read_text().replace('"http://www.w3.org/2000/svg"', "")
        assert "http://" not in text and "https://" not in text and "//cdn" not in text
