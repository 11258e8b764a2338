"""The options of the pipeline, their vocabularies and ranges: the one place they are defined.

:class:`Options` declares each extraction option once, with its default, range and meaning;
the service's schemas, the command line and the demo page derive theirs from it, so an option
added to the core reaches every front without being spelled out again.
"""

from __future__ import annotations

import dataclasses
import functools
from dataclasses import dataclass, field
from enum import StrEnum
from numbers import Integral
from typing import Any

from .errors import OptionError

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
    "OptionInfo",
    "Options",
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

    AUTO = "auto"
    """As their source calls for: a section's points smooth, or fit where they scatter as
    measured points do (:func:`camberline.measured.measured_noise`); a mesh's cuts polygons."""
    SMOOTH = "smooth"
    """Samples of a smooth curve: arc-length cubic splines through them, broken at corners."""
    POLYGON = "polygon"
    """The vertices of a polygon: straight edges between them."""
    FIT = "fit"
    """Measured points: a penalised least-squares spline through them, broken at the real
    corners, its scatter estimated from the points themselves."""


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


@dataclass(frozen=True)
class OptionInfo:
    """What a front needs to know of one of :class:`Options`' fields.

    Attributes
    ----------
    name : str
    default : object
    help : str
        What the option does, in a sentence or two.
    choices : type of StrEnum, optional
        The vocabulary of a choice.
    bounds : IntRange, optional
        The range of an integer (None stays allowed where the default is None).
    """

    name: str
    default: Any
    help: str
    choices: type[StrEnum] | None = None
    bounds: IntRange | None = None


def _about(help: str, *, choices: type[StrEnum] | None = None,
           bounds: IntRange | None = None) -> dict[str, Any]:
    """A field's metadata: the rest of its :class:`OptionInfo`."""
    return {"info": {"help": help, "choices": choices, "bounds": bounds}}


@dataclass(frozen=True)
class Options:
    """How a section's camber line is extracted: checked when made (an enum's value is taken
    for its member).

    Raises
    ------
    OptionError
        An option is out of its range, or not of its kind.

    Examples
    --------
    >>> Options(method="heat").method
    <Method.HEAT: 'heat'>
    >>> Options(resolution=8)
    Traceback (most recent call last):
    ...
    camberline.errors.OptionError: resolution must be an integer between 16 and 4096
    >>> [info.name for info in Options.info()][:3]
    ['method', 'resolution', 'plain']
    """

    method: Method = field(default=Method.FMM, metadata=_about(
        "Distance field solver: fast marching (fmm) or the heat equation (heat), the report's "
        "Alg. 3.", choices=Method))
    resolution: int | None = field(default=None, metadata=_about(
        "Grid cells along the section's oriented box; by default chosen from the section's "
        f"thickness (at least {AUTO_RESOLUTION.lo}).", bounds=RESOLUTION_RANGE))
    plain: bool = field(default=False, metadata=_about(
        "The paper's plain recipe: ridge cell centres as the camber line, without sub-cell "
        "refinement or extension to the edges."))
    n_points: int | None = field(default=None, metadata=_about(
        "Camber points returned, at cosine-spaced chord stations; by default as many as keep "
        "the polyline on the medial axis between them.", bounds=N_POINTS_RANGE))
    convention: Convention = field(default=Convention.MEDIAL, metadata=_about(
        "medial: points equidistant from both sides, thickness twice the inscribed radius "
        "(the American definition). chord-normal: the midpoint of the outline's cut normal to "
        "the chord, the cut's length as thickness (as XFOIL reports them); not with plain.",
        choices=Convention))
    outline: Outline | None = field(default=Outline.AUTO, metadata=_about(
        "How the points are read: smooth, as samples of a smooth section (an arc-length "
        "spline through them, broken at real corners), whose medial axis the camber line "
        "follows along its whole length; polygon, as the straight segments between them; "
        "fit, as measured points scattered about the section (a penalised least-squares "
        "spline through them, broken at real corners); auto, smooth for design "
        "coordinates and fit for points that scatter more than their printed digits and the "
        "line's accuracy allow.", choices=Outline))
    """Auto (or None): as their source calls for, a section's points smooth or fit, a mesh's
    cuts polygons."""

    def __post_init__(self) -> None:
        for info in self.info():
            value = getattr(self, info.name)
            if info.choices is not None:
                # None leaves it to the source, as the reading's automatic default does.
                if value is None and info.default in (None, Outline.AUTO):
                    continue
                try:
                    object.__setattr__(self, info.name, info.choices(value))
                except ValueError:
                    raise OptionError(
                        f"{info.name} must be one of {', '.join(info.choices)}") from None
            elif info.bounds is not None:
                if value is not None and value not in info.bounds:
                    raise OptionError(f"{info.name} must be an integer between "
                                      f"{info.bounds.lo} and {info.bounds.hi}")
            elif not isinstance(value, bool):
                raise OptionError(f"{info.name} must be true or false")
        if self.plain and self.convention is not Convention.MEDIAL:
            raise OptionError("the plain recipe reports the ridge itself: convention 'medial'")

    @classmethod
    def given(cls, options: Options | None = None, /, **fields: Any) -> Options:
        """``options`` with ``fields`` over it (the defaults where it is None): how the
        functions that take both read them.

        Examples
        --------
        >>> given = Options.given(Options(method="heat"), n_points=11)
        >>> given.method, given.n_points
        (<Method.HEAT: 'heat'>, 11)
        """
        if options is None:
            return cls(**fields)
        return dataclasses.replace(options, **fields) if fields else options

    @classmethod
    @functools.cache
    def info(cls) -> tuple[OptionInfo, ...]:
        """Each option's :class:`OptionInfo`, in declaration order."""
        return tuple(OptionInfo(each.name, each.default, **each.metadata["info"])
                     for each in dataclasses.fields(cls))
