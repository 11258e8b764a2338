"""The browser demo at ``/``: a page that posts to ``/v1/camber`` and draws the answer.

The page's choices (distance field, camber points, images) are rendered into it from the
core's option vocabularies, so a method, convention or image kind added there appears here
too. Its script and style sheet ship in the package (``service/api/static``): no build step,
no inline script, and nothing loaded from elsewhere, which its Content-Security-Policy
enforces. It is kept out of the OpenAPI document, which describes the API only.
"""

from __future__ import annotations

from enum import StrEnum
from html import escape
from pathlib import Path
from string import Template
from typing import Any

from fastapi import FastAPI
from fastapi.responses import HTMLResponse
from fastapi.staticfiles import StaticFiles

import camberline

from .schemas import CamberOptions

__all__ = ["POLICY", "PROBLEM_PANEL", "STATIC", "install_demo", "option_tags", "reading_selects",
           "render_page", "serve_page"]

STATIC = Path(__file__).with_name("static")
_PAGE = Path(__file__).with_name("demo.html")

# Scripts, styles and images from this origin only (the images the API returns are data:
# URLs): injected markup stays inert and a stray CDN link would fail loudly.
POLICY = ("default-src 'self'; img-src 'self' data:; object-src 'none'; base-uri 'none'; "
           "form-action 'self'; frame-ancestors 'none'")

PROBLEM_PANEL = """\
      <div id="error" class="problem" role="alert" hidden>
        <h2 id="error-title">Error</h2>
        <p><code id="error-code"></code> <span id="error-detail"></span></p>
        <ul id="error-fields"></ul>
      </div>"""
"""The problem panel of both pages, which ``showProblem`` in ``static/common.js`` fills."""

# How the page names a choice; one without a label here shows its value.
_LABELS: dict[type[StrEnum], dict[str, str]] = {
    camberline.Method: {camberline.Method.FMM: "fast marching",
                        camberline.Method.HEAT: "heat equation"},
    camberline.Convention: {camberline.Convention.MEDIAL: "medial axis",
                            camberline.Convention.CHORD_NORMAL: "chord-normal midpoints"},
    camberline.Outline: {camberline.Outline.AUTO: "automatic (design or measured)",
                         camberline.Outline.SMOOTH: "smooth section",
                         camberline.Outline.POLYGON: "polygon",
                         camberline.Outline.FIT: "measured points (fit)"},
    camberline.Cut: {camberline.Cut.PLANE: "planes across the span",
                     camberline.Cut.CYLINDER: "cylinders about the axis"},
}
_CAPTIONS: dict[camberline.ImageKind, str] = {
    camberline.ImageKind.DISTANCE: "Distance field (viridis: 0 on the outline, yellow at the "
                                   "largest inscribed circle)",
    camberline.ImageKind.GRADIENT: "Gradient magnitude of the distance field (the ridge shows "
                                   "dark)",
    camberline.ImageKind.RIDGE: "Ridge cells with the outline, camber line and edges",
}
_ASKED = {camberline.ImageKind.DISTANCE}
"""The images the page asks for unless unticked."""
_INDENT = " " * 12
_ELEMENT_IDS = {"outline": "outline-reading"}
"""The page's id of a field's control, where it is not the field's name."""


def render_page(max_resolution: int) -> str:
    """The demo page, for a service whose resolution limit is ``max_resolution``.

    Examples
    --------
    >>> '<option value="heat">heat equation</option>' in render_page(4096)
    True
    """
    defaults = CamberOptions()
    return Template(_PAGE.read_text()).substitute(
        readings=reading_selects(defaults),
        problem_panel=PROBLEM_PANEL,
        resolution=f"{camberline.RESOLUTION_RANGE.lo} to {max_resolution} cells along the section; "
                   "empty: chosen from its thickness",
        images="\n".join(
            f'{_INDENT}<label class="check"><input type="checkbox" name="image" '
            f'value="{kind}" data-caption="{escape(_CAPTIONS.get(kind, kind))}"'
            f'{" checked" if kind in _ASKED else ""}> {escape(kind)}</label>'
            for kind in camberline.ImageKind),
    )


_READINGS = (("method", "Distance field", camberline.Method),
             ("convention", "Camber points", camberline.Convention),
             ("outline", "Points read as", camberline.Outline))
"""The reading options both section pages offer: the field, its label, its vocabulary."""


def reading_selects(defaults: Any) -> str:
    """The label and ``<select>`` of each of :data:`_READINGS` (the demo and compare pages'),
    the choice of ``defaults`` (an options model) selected."""
    return "\n\n".join(
        f'          <label for="{_ELEMENT_IDS.get(field, field)}">{label}</label>\n'
        f'          <select id="{_ELEMENT_IDS.get(field, field)}">\n'
        f"{option_tags(vocabulary, getattr(defaults, field))}\n          </select>"
        for field, label, vocabulary in _READINGS)


def option_tags(vocabulary: type[StrEnum], default: StrEnum | None) -> str:
    """The ``<option>`` lines of a ``<select>`` offering ``vocabulary``, ``default`` selected.

    Examples
    --------
    >>> option_tags(camberline.Cut, camberline.Cut.PLANE).splitlines()[0].strip()
    '<option value="plane" selected>planes across the span</option>'
    """
    labels = _LABELS.get(vocabulary, {})
    return "\n".join(
        f'{_INDENT}<option value="{member}"{" selected" if member == default else ""}>'
        f"{escape(labels.get(member, member))}</option>" for member in vocabulary)


def serve_page(app: FastAPI, path: str, page: str) -> None:
    """Serve the rendered ``page`` at ``path`` under the pages' Content-Security-Policy
    (:data:`POLICY`), out of the OpenAPI document."""

    async def rendered() -> HTMLResponse:
        return HTMLResponse(page, headers={"Content-Security-Policy": POLICY})

    app.add_api_route(path, rendered, methods=["GET"], include_in_schema=False)


def install_demo(app: FastAPI, max_resolution: int) -> None:
    """Serve the page at ``/`` and its assets under ``/static``."""
    serve_page(app, "/", render_page(max_resolution))
    app.mount("/static", StaticFiles(directory=STATIC), name="static")
