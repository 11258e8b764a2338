"""The surface page at ``/surface``: upload a mesh or a sections file, see the camber surface
turned on a canvas and the section parameters along the span.

Like the demo page (:mod:`.demo`), whose style sheet and Content-Security-Policy it shares, its
choices are rendered from the core's vocabularies and its script ships in the package
(``static/surface.js``): nothing is loaded from elsewhere. Kept out of the OpenAPI document.
"""

from __future__ import annotations

from pathlib import Path
from string import Template

from fastapi import FastAPI

import camberline

from .demo import PROBLEM_PANEL, option_tags, serve_page
from .surface_schemas import SurfaceOptions

__all__ = ["SURFACE_PAGE", "install_surface_page", "render_surface_page"]

SURFACE_PAGE = "/surface"
_PAGE = Path(__file__).with_name("surface.html")


def render_surface_page(max_resolution: int) -> str:
    """The surface page, for a service whose resolution limit is ``max_resolution``.

    Examples
    --------
    >>> '<option value="cylinder">cylinders about the axis</option>' in render_surface_page(4096)
    True
    """
    defaults = SurfaceOptions()
    return Template(_PAGE.read_text()).substitute(
        stations=camberline.DEFAULT_STATIONS,
        cut=option_tags(camberline.Cut, defaults.cut),
        method=option_tags(camberline.Method, defaults.method),
        convention=option_tags(camberline.Convention, defaults.convention),
        outline=option_tags(camberline.Outline, defaults.outline),
        resolution=f"{camberline.RESOLUTION_RANGE.lo} to {max_resolution} cells along each "
                   "section; empty: chosen from its thickness",
        export=option_tags(camberline.MeshFormat, defaults.export),
        problem_panel=PROBLEM_PANEL,
    )


def install_surface_page(app: FastAPI, max_resolution: int) -> None:
    """Serve the page at :data:`SURFACE_PAGE` (its assets are the demo page's ``/static``)."""
    serve_page(app, SURFACE_PAGE, render_surface_page(max_resolution))
