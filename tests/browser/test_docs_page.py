"""The API docs pages in headless Chromium: they render the contract from files the service
serves itself (the page fixture fails on any request to anywhere else)."""

from __future__ import annotations

import pytest

from .conftest import PLAYWRIGHT_MISSING

sync_api = pytest.importorskip("playwright.sync_api", reason=PLAYWRIGHT_MISSING)


def test_swagger_ui_renders_the_contract_offline(open_page) -> None:
    page, response = open_page("/docs", 1000)
    assert response.status == 200
    sync_api.expect(page.locator(".swagger-ui .info .title")).to_contain_text(
        "Camber line service")
    sync_api.expect(page.locator(".opblock-summary-path").first).to_be_visible()

