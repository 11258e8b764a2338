"""Mean camber line extraction by the distance-field method (TU Delft report 20-3).

>>> import core
>>> result = core.extract_camber(core.naca("4412"))
>>> round(result.max_camber, 3), round(result.max_camber_at, 1)
(0.04, 0.4)
"""

from .camber import CONVENTIONS, METHODS, CamberResult, Fields, extract_camber
from .contour import Contour, prepare_contour, read_dat
from .errors import CamberError, ContourError, OptionError
from .frame import Frame
from .grid import Grid
from .naca import naca, naca_surfaces
from .stations import Stations, sample_stations
from .surface import CamberSurface, SurfaceError, camber_surface, read_mesh

__all__ = [
    "CONVENTIONS",
    "METHODS",
    "CamberError",
    "CamberResult",
    "CamberSurface",
    "Contour",
    "ContourError",
    "Fields",
    "Frame",
    "Grid",
    "OptionError",
    "Stations",
    "SurfaceError",
    "camber_surface",
    "extract_camber",
    "naca",
    "naca_surfaces",
    "prepare_contour",
    "read_dat",
    "read_mesh",
    "sample_stations",
]
