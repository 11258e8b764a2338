"""The option vocabularies and ranges of the pipeline: the one place they are defined.

The service's schemas, the command line and the demo page all take their choices from here,
so an option added to the core reaches every front without being spelled out again.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum
from numbers import Integral

__all__ = [
    "AUTO_RESOLUTION",
    "DEFAULT_N_POINTS",
    "N_POINTS_RANGE",
    "RESOLUTION_RANGE",
    "STATIONS_RANGE",
    "Convention",
    "Cut",
    "ImageKind",
    "InputKind",
    "IntRange",
    "MeshFormat",
    "Method",
    "Outline",
]


class Method(StrEnum):
    """How the distance field is computed."""

    FMM = "fmm"
    """Fast marching (scikit-fmm) from a sub-cell level set."""
    HEAT = "heat"
    """The heat equation, explicit finite differences (the report's Alg. 3)."""


class Convention(StrEnum):
    """Which camber line and thickness are reported."""

    MEDIAL = "medial"
    """Points equidistant from both sides, thickness twice the inscribed radius (American)."""
    CHORD_NORMAL = "chord-normal"
    """The midpoint of the outline's cut normal to the chord, the cut's length as thickness
    (as XFOIL and AeroSandbox report them)."""


class Outline(StrEnum):
    """How the outline's points are read."""

    SMOOTH = "smooth"
    """Samples of a smooth curve: arc-length cubic splines through them, broken at corners."""
    POLYGON = "polygon"
    """The vertices of a polygon: straight edges between them."""


class ImageKind(StrEnum):
    """Diagnostic pictures of the grid stages."""

    DISTANCE = "distance"
    GRADIENT = "gradient"
    RIDGE = "ridge"


class InputKind(StrEnum):
    """How the points were read."""

    ORDERED = "ordered"
    POINT_CLOUD = "point_cloud"


class Cut(StrEnum):
    """How a wing or blade mesh is cut into sections."""

    PLANE = "plane"
    """Planes normal to the span axis."""
    CYLINDER = "cylinder"
    """Cylinders about the span axis, unrolled to (axial, r theta): a rotor's design sections."""


class MeshFormat(StrEnum):
    """Triangle mesh files that are read."""

    STL = "stl"
    OBJ = "obj"
    PLY = "ply"
    OFF = "off"
    GLB = "glb"


@dataclass(frozen=True)
class IntRange:
    """Inclusive bounds of an integer option.

    Examples
    --------
    >>> 512 in RESOLUTION_RANGE, 8 in RESOLUTION_RANGE
    (True, False)
    """

    lo: int
    hi: int

    def __contains__(self, value: object) -> bool:
        # numpy integers are Integral too; a bool is not a count.
        return (isinstance(value, Integral) and not isinstance(value, bool)
                and self.lo <= value <= self.hi)


RESOLUTION_RANGE = IntRange(16, 4096)
"""Grid cells along the section's oriented box that a caller may ask for."""
N_POINTS_RANGE = IntRange(3, 5001)
"""Camber points a caller may ask for."""
DEFAULT_N_POINTS = 101
"""Camber points at every station of a camber surface unless asked otherwise (one section's
line gets as many points as keep its polyline on the medial axis)."""
STATIONS_RANGE = IntRange(1, 1000)
"""Span stations of a camber surface that are computed at once."""
AUTO_RESOLUTION = IntRange(128, 1024)
"""Automatic cells along the box: at least 128, more for thin sections, at most 1024."""
