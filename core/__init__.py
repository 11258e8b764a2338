"""Mean camber line extraction by the distance-field method (TU Delft report 20-3).

The public API is what this module exports; the stage modules behind it are private.

>>> import core
>>> result = core.extract_camber(core.naca("4412"))
>>> round(result.max_camber, 3), round(result.max_camber_at, 1)
(0.04, 0.4)
"""

from .camber import CamberResult, Fields, extract_camber
from .contour import Contour, decode_text, prepare_contour, read_dat
from .errors import (
    AnswerWarning,
    CamberError,
    ContourError,
    ErrorCode,
    OptionError,
    WarningCode,
)
from .frame import Frame
from .grid import Grid
from .images import RIDGE_LEGEND, render_images
from .naca import naca, naca_surfaces
from .options import (
    N_POINTS_RANGE,
    RESOLUTION_RANGE,
    Convention,
    ImageKind,
    InputKind,
    IntRange,
    Method,
    Outline,
)
from .stations import Stations, sample_stations

__all__ = [
    "N_POINTS_RANGE",
    "RESOLUTION_RANGE",
    "RIDGE_LEGEND",
    "AnswerWarning",
    "CamberError",
    "CamberResult",
    "Contour",
    "ContourError",
    "Convention",
    "ErrorCode",
    "Fields",
    "Frame",
    "Grid",
    "ImageKind",
    "InputKind",
    "IntRange",
    "Method",
    "OptionError",
    "Outline",
    "Stations",
    "WarningCode",
    "decode_text",
    "extract_camber",
    "naca",
    "naca_surfaces",
    "prepare_contour",
    "read_dat",
    "render_images",
    "sample_stations",
]
