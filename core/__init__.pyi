"""The public API of :mod:`camberline`, read by ``lazy_loader`` (``__init__.py``) and by type
checkers alike: each name, and the stage it comes from."""

from .blade import BladeParameters, EdgeCircle, blade_parameters
from .camber import CamberResult, Fields, extract_camber, plan_extraction
from .compare import COMPARISON_STATIONS, SectionComparison, compare_readings, compare_sections
from .contour import Contour, decode_text, prepare_contour, read_dat, read_dat_elements
from .elements import MultiElementResult, extract_elements
from .errors import (
    AnswerWarning,
    CamberError,
    ContourError,
    ErrorCode,
    OptionError,
    WarningCode,
)
from .frame import Frame
from .grid import Grid, GridPlan
from .images import RIDGE_LEGEND, render_images
from .naca import naca, naca_half_thickness, naca_surfaces
from .options import (
    AUTO_RESOLUTION,
    DEFAULT_N_POINTS,
    N_POINTS_RANGE,
    RESOLUTION_RANGE,
    STATIONS_RANGE,
    Convention,
    Cut,
    ImageKind,
    InputKind,
    IntRange,
    MeshFormat,
    Method,
    OptionInfo,
    Options,
    Outline,
)
from .stations import Stations, sample_stations
from .surface import (
    DEFAULT_STATIONS,
    CamberSurface,
    SurfaceCut,
    SurfaceError,
    SurfaceStation,
    assemble_surface,
    camber_station,
    camber_surface,
    cut_surface,
    read_mesh,
)

__all__ = [
    "AUTO_RESOLUTION",
    "COMPARISON_STATIONS",
    "DEFAULT_N_POINTS",
    "DEFAULT_STATIONS",
    "N_POINTS_RANGE",
    "RESOLUTION_RANGE",
    "RIDGE_LEGEND",
    "STATIONS_RANGE",
    "AnswerWarning",
    "BladeParameters",
    "CamberError",
    "CamberResult",
    "CamberSurface",
    "Contour",
    "ContourError",
    "Convention",
    "Cut",
    "EdgeCircle",
    "ErrorCode",
    "Fields",
    "Frame",
    "Grid",
    "GridPlan",
    "ImageKind",
    "InputKind",
    "IntRange",
    "MeshFormat",
    "Method",
    "MultiElementResult",
    "OptionError",
    "OptionInfo",
    "Options",
    "Outline",
    "SectionComparison",
    "Stations",
    "SurfaceCut",
    "SurfaceError",
    "SurfaceStation",
    "WarningCode",
    "assemble_surface",
    "blade_parameters",
    "camber_station",
    "camber_surface",
    "compare_readings",
    "compare_sections",
    "cut_surface",
    "decode_text",
    "extract_camber",
    "extract_elements",
    "naca",
    "naca_half_thickness",
    "naca_surfaces",
    "plan_extraction",
    "prepare_contour",
    "read_dat",
    "read_dat_elements",
    "read_mesh",
    "render_images",
    "sample_stations",
]
