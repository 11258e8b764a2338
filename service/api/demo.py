"""The browser demo at ``/``: a static page that posts to ``/v1/camber`` and draws the answer.

The page and its script and style sheet ship in the package (``service/api/static``): no build
step, and nothing loaded from elsewhere, which its Content-Security-Policy enforces. It is
kept out of the OpenAPI document, which describes the API only.
"""

from __future__ import annotations

from pathlib import Path

from fastapi import APIRouter, FastAPI
from fastapi.responses import FileResponse
from fastapi.staticfiles import StaticFiles

__all__ = ["STATIC", "install_demo", "router"]

STATIC = Path(__file__).with_name("static")

# Scripts, styles and images from this origin only (the images the API returns are data:
# URLs): injected markup stays inert and a stray CDN link would fail loudly.
_POLICY = ("default-src 'self'; img-src 'self' data:; object-src 'none'; base-uri 'none'; "
           "form-action 'self'; frame-ancestors 'none'")

router = APIRouter(include_in_schema=False)


@router.get("/")
async def index() -> FileResponse:
    """The demo page."""
    return FileResponse(STATIC / "index.html", headers={"Content-Security-Policy": _POLICY})


def install_demo(app: FastAPI) -> None:
    """Serve the page at ``/`` and its assets under ``/static``."""
    app.include_router(router)
    app.mount("/static", StaticFiles(directory=STATIC), name="static")
