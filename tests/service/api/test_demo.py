"""The demo page's routes and its rendered choices (the page itself runs in tests/browser)."""

from __future__ import annotations

import re

import httpx
import pytest

import camberline
from camberline.service.api.app import create_app
from camberline.service.api.demo import STATIC, render_page
from camberline.service.api.settings import Settings

pytestmark = pytest.mark.anyio


async def test_page_and_assets_are_served() -> None:
    app = create_app(Settings(max_resolution=1000))
    transport = httpx.ASGITransport(app=app)
    async with httpx.AsyncClient(transport=transport, base_url="http://test") as client:
        page = await client.get("/")
        script = await client.get("/static/app.js")
        style = await client.get("/static/style.css")
        metrics = (await client.get("/metrics")).text
    assert page.status_code == 200 and page.headers["content-type"].startswith("text/html")
    assert page.text == render_page(1000)
    assert "default-src 'self'" in page.headers["content-security-policy"]
    assert script.headers["content-type"].startswith(("text/javascript",
                                                      "application/javascript"))
    assert "v1/camber" in script.text
    assert style.headers["content-type"].startswith("text/css")
    assert 'route="/"' in metrics  # the page is labelled, not "unmatched"


def choices(page: str, select: str) -> list[tuple[str, bool]]:
    """The options of one ``<select>``: value, and whether it is selected."""
    body = re.search(rf'<select id="{select}">(.*?)</select>', page, flags=re.DOTALL)
    assert body is not None
    return [(value, bool(selected)) for value, selected in
            re.findall(r'<option value="([^"]+)"( selected)?>', body.group(1))]


def test_choices_are_the_cores_vocabularies() -> None:
    page = render_page(4096)
    assert choices(page, "method") == [(m, m == camberline.Method.FMM) for m in camberline.Method]
    assert choices(page, "convention") == [
        (c, c == camberline.Convention.MEDIAL) for c in camberline.Convention]
    images = re.findall(r'<input type="checkbox" name="image" value="([^"]+)" '
                        r'data-caption="[^"]+"( checked)?>', page)
    assert images == [(kind, " checked" if kind == "distance" else "")
                      for kind in camberline.ImageKind]
    assert "$" not in page  # every placeholder filled
    assert 'title="16 to 4096 cells' in page


def test_the_page_has_no_inline_script() -> None:
    # The Content-Security-Policy allows scripts from this origin only.
    page = render_page(4096)
    assert re.findall(r"<script[^>]*>", page) == ['<script src="static/common.js" defer>',
                                                  '<script src="static/app.js" defer>']
    assert not re.search(r"\bon\w+=", page)


def test_page_is_not_in_the_contract() -> None:
    paths = create_app().openapi()["paths"]
    assert "/" not in paths and not any(path.startswith("/static") for path in paths)


def test_page_loads_nothing_from_elsewhere() -> None:
    for text in (render_page(4096), *((STATIC / name).read_text()
                                      for name in ("common.js", "app.js", "style.css"))):
        # The SVG namespace is a name, not a resource.
        text = text.replace('"http://www.w3.org/2000/svg"', "")
        assert "http://" not in text and "https://" not in text and "//cdn" not in text
