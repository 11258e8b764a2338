"""The comparison page at ``/compare``: paste or upload a section as designed and as measured,
see both drawn over each other in their chord frames and the deviations along the chord.

Like the demo page (:mod:`.demo`), whose style sheet and Content-Security-Policy it shares, its
choices are rendered from the core's vocabularies and its script ships in the package
(``static/compare.js``): nothing is loaded from elsewhere. Kept out of the OpenAPI document.
"""

from __future__ import annotations

from pathlib import Path
from string import Template

from fastapi import FastAPI

import camberline

from .compare_schemas import CompareOptions
from .demo import PROBLEM_PANEL, reading_selects, serve_page

__all__ = ["COMPARE_PAGE", "install_compare_page", "render_compare_page"]

COMPARE_PAGE = "/compare"
_PAGE = Path(__file__).with_name("compare.html")


def render_compare_page() -> str:
    """The comparison page.

    Examples
    --------
    >>> '<option value="fit">measured points (fit)</option>' in render_compare_page()
    True
    """
    defaults = CompareOptions()
    return Template(_PAGE.read_text()).substitute(
        readings=reading_selects(defaults),
        stations=defaults.stations,
        stations_help=f"Cosine-spaced chord stations of the deviations, "
                      f"{camberline.N_POINTS_RANGE.lo} to {camberline.N_POINTS_RANGE.hi}",
        problem_panel=PROBLEM_PANEL,
    )


def install_compare_page(app: FastAPI) -> None:
    """Serve the page at :data:`COMPARE_PAGE` (its assets are the demo page's ``/static``)."""
    serve_page(app, COMPARE_PAGE, render_compare_page())
