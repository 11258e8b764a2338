"""Request and response models: the service's public contract (see ``openapi/openapi.json``).

Numbers are strict: strings are not coerced, and NaN or infinities (which Python's JSON parser
accepts as ``NaN``/``Infinity`` literals or as overflowing exponents) are rejected. The choices
are the core's vocabularies (``camberline.Method``, ...). Validation costs milliseconds and yields a
bounded list of errors whatever the body: the points are checked as one array, lists are
measured before their items are validated, and unknown fields are refused in one error. The
answers are built by :mod:`camberline.service.answer` and :mod:`camberline.service.problems`,
not by these models, which describe them strictly: a key served but not declared here fails
the tests.
"""

from __future__ import annotations

import itertools
import sys
from collections.abc import Callable, Iterator, Mapping, Sequence
from enum import StrEnum
from itertools import compress, repeat
from operator import gt, is_, le
from typing import Annotated, Any, ClassVar, Literal

import numpy as np
from pydantic import (
    AfterValidator,
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    PlainValidator,
    StrictBool,
    ValidationError,
    create_model,
    model_validator,
)
from pydantic_core import PydanticCustomError, PydanticKnownError

import camberline

from ..compute.cost import SAFETY, Budget, largest_resolution
from ..compute.task import Blade, Elements, Options, Section
from ..problems import CODES, MAX_LISTED_ERRORS, InvalidRequestError, ServiceCode
from .settings import BATCH_LIMIT_MAX, POINTS_LIMIT_MAX, Settings

__all__ = [
    "MAX_ELEMENTS",
    "AnswerPart",
    "BatchItemResult",
    "BatchRequest",
    "BatchResponse",
    "BladeOptions",
    "BladeParameters",
    "CamberOptions",
    "CamberRequest",
    "CamberResponse",
    "EdgeCircle",
    "ElementsRequest",
    "ElementsResponse",
    "Extremum",
    "FieldError",
    "Problem",
    "RequestPart",
    "SectionOptions",
    "Stations",
    "Status",
    "ThicknessDistribution",
    "choice",
    "field_errors",
    "file_part",
    "invalid_request",
    "point_array",
]


def choice(kind: type[StrEnum]) -> Any:
    """A field taking the values of ``kind`` and giving its members.

    A ``Literal`` of the values rather than the enum itself: the contract then lists them
    inline, as an enum of strings, and a wrong value is a ``literal_error`` naming them.
    """
    return Annotated[Literal[tuple(member.value for member in kind)], AfterValidator(kind)]


Method = choice(camberline.Method)
Convention = choice(camberline.Convention)
Outline = choice(camberline.Outline)
WarningCode = choice(camberline.WarningCode)
ImageKind = choice(camberline.ImageKind)
InputKind = choice(camberline.InputKind)

def _integral(value: Any) -> Any:
    """A float with no fractional part as its integer: JSON Schema counts 2.0 an integer (a
    generated client may send it so); any other value goes on as it is, to be refused."""
    return int(value) if isinstance(value, float) and value.is_integer() else value


def integer(**bounds: int) -> Any:
    """A strict integer within ``bounds`` (``ge``, ``le``...), 2.0 taken for 2 (strings and
    booleans refused). The bounds come before the validator, so that the contract states them
    (``minimum``...)."""
    return Annotated[int, Field(strict=True, **bounds), BeforeValidator(_integral)]


Integer = integer()
Coordinate = Annotated[float, Field(strict=True, allow_inf_nan=False)]
Point = tuple[Coordinate, Coordinate]
_FLOAT_MAX = sys.float_info.max
_MORE_ERRORS = "more_errors"
_MAX_IMAGE_KINDS = 16
ChordFraction = Annotated[float, Field(strict=True, allow_inf_nan=False, ge=0.0, le=1.0)]
Length = Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0.0)]
XY = tuple[float, float]

# A coarse NACA 0012 for the documented examples.
_NACA0012 = [
    [1.0, 0.0013], [0.5, 0.0529], [0.25, 0.0595], [0.1, 0.0468], [0.025, 0.0257], [0.0, 0.0],
    [0.025, -0.0257], [0.1, -0.0468], [0.25, -0.0595], [0.5, -0.0529], [1.0, -0.0013],
]
_NACA0012_DAT = "NACA 0012\n" + "".join(f"{x:.4f} {y:.4f}\n" for x, y in _NACA0012)


class AnswerPart(BaseModel):
    """A part of an answer: every key the service sends is declared, and only those."""

    model_config = ConfigDict(extra="forbid")


class FieldError(AnswerPart):
    """One schema violation; the offending value is deliberately not echoed."""

    loc: list[str | int] = Field(description="Path to the offending field.",
                                 examples=[["body", "points", 3, 0]])
    msg: str = Field(description="What is wrong.", examples=["Input should be a finite number"])
    type: str = Field(description="Pydantic error type.", examples=["finite_number"])


def _repeats_allowed(schema: dict[str, Any]) -> None:
    """Drop the ``uniqueItems`` that pydantic gives a set: repeats are merged, not refused."""
    schema.pop("uniqueItems")


def field_errors(errors: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """Pydantic error dicts as :class:`FieldError` documents without the client's data: no
    ``input``, no ``ctx`` (every ``loc`` is made of the schema's own names and of indices)."""
    return [{"loc": list(e["loc"]), "msg": e["msg"], "type": e["type"]} for e in errors]


def invalid_request(errors: Sequence[Mapping[str, Any]]) -> InvalidRequestError:
    """The refusal of a request with these pydantic ``errors``: the first
    :data:`~camberline.service.problems.MAX_LISTED_ERRORS` listed, and the count of them all
    (an array of points lists its first errors and counts the others in one more).

    Examples
    --------
    >>> refusal = invalid_request([{"loc": ("body", "dat"), "msg": "x", "type": "string_type"}])
    >>> refusal.count, refusal.errors[0]["loc"]
    (1, ['body', 'dat'])
    """
    listed = [error for error in errors if error["type"] != _MORE_ERRORS]
    unlisted = sum(error["ctx"]["count"] for error in errors if error["type"] == _MORE_ERRORS)
    return InvalidRequestError(field_errors(listed[:MAX_LISTED_ERRORS]), len(listed) + unlisted)


def point_array(dims: int, input_type: Any) -> Any:
    """A field of points of ``dims`` coordinates, validated as one array (see
    :func:`_points`); ``input_type`` is the contract's description of one point."""

    def validate(value: Any) -> np.ndarray:
        return _points(value, dims)

    return Annotated[np.ndarray, PlainValidator(validate, json_schema_input_type=Annotated[
        list[input_type], Field(max_length=POINTS_LIMIT_MAX)])]


def _points(value: Any, dims: int) -> np.ndarray:
    """Points of ``dims`` coordinates as a read-only ``(n, dims)`` float array, checked as
    one array.

    Pydantic validates a list of pairs item by item and lists every error: 0.2 s of the
    event loop and 600,000 errors (2 s more to list, 45 MB to send) for a 0.9 MB body of
    empty points. Here the errors are counted by loops that run in C (``map``,
    ``compress``), finiteness is numpy's, and only the first
    :data:`~camberline.service.problems.MAX_LISTED_ERRORS` errors are looked for one point at a
    time: tens of milliseconds for the largest array. The errors are pydantic's own (types and
    messages), the listed ones followed by one that counts the rest. Points of floats, the
    common case, are recognised first by a plain loop.
    """
    if type(value) is not list:
        raise PydanticKnownError("list_type")
    _points_at_most(value)
    if _all_floats(value, dims) or not (count := _count_point_errors(value, dims)):
        points = np.fromiter(itertools.chain.from_iterable(value), dtype=float,
                             count=dims * len(value)).reshape(-1, dims)
        if np.isfinite(points).all():
            points.flags.writeable = False
            return points
        non_finite = np.argwhere(~np.isfinite(points))
        errors = [((int(i), int(j)), "finite_number")
                  for i, j in non_finite[:MAX_LISTED_ERRORS]]
        count = len(non_finite)
    else:
        errors = list(itertools.islice(itertools.chain.from_iterable(
            map(_point_errors, itertools.count(), value, repeat(dims))), MAX_LISTED_ERRORS))
    line_errors = [_point_error(loc, kind, value, dims) for loc, kind in errors]
    if count > len(errors):
        line_errors.append({"type": PydanticCustomError(
            _MORE_ERRORS, "{count} more errors in this array, not listed",
            {"count": count - len(errors)}), "loc": (), "input": None})
    raise ValidationError.from_exception_data("points", line_errors)


def _all_floats(points: list[Any], dims: int) -> bool:
    """Whether every point is a list of ``dims`` floats: the common case, checked first by
    the quickest loop (9 µs for 160 pairs, 5 ms for 100,000)."""
    for point in points:
        if type(point) is not list or len(point) != dims:
            return False
        for number in point:
            if type(number) is not float:
                return False
    return True


def _count_point_errors(points: list[Any], dims: int) -> int:
    """How many errors pydantic would report: points that are no lists or have more than
    ``dims`` items, coordinates missing, coordinates that are no numbers (or past the float
    range). Each step is one pass of a C loop over the list."""
    lists = list(compress(points, map(is_, map(type, points), repeat(list))))
    lengths = list(map(len, lists))
    short = list(map(le, lengths, repeat(dims)))
    kept = list(compress(lists, short))
    numbers = list(itertools.chain.from_iterable(kept))
    kinds = list(map(type, numbers))
    ints = kinds.count(int)
    huge = sum(map(gt, map(abs, compress(numbers, map(is_, kinds, repeat(int)))),
                   repeat(_FLOAT_MAX))) if ints else 0
    return ((len(points) - len(lists)) + (len(lists) - len(kept))
            + (dims * len(kept) - sum(compress(lengths, short)))
            + (len(numbers) - kinds.count(float) - ints) + huge)


def _point_errors(index: int, point: Any, dims: int) -> Iterator[tuple[tuple[int, ...], str]]:
    """``(loc, error type)`` of each error of one point, as :func:`_count_point_errors`
    counts them."""
    if type(point) is not list:
        yield (index,), "tuple_type"
        return
    if len(point) > dims:
        yield (index,), "too_long"
        return
    for axis in range(dims):
        if axis >= len(point):
            yield (index, axis), "missing"
            continue
        kind = type(point[axis])
        if not (kind is float or (kind is int and -_FLOAT_MAX <= point[axis] <= _FLOAT_MAX)):
            yield (index, axis), "float_type"


def _point_error(loc: tuple[int, ...], kind: str, points: list[Any], dims: int
                 ) -> dict[str, Any]:
    error: dict[str, Any] = {"type": kind, "loc": loc, "input": None}
    if kind == "too_long":
        error["ctx"] = {"field_type": "Tuple", "max_length": dims,
                        "actual_length": len(points[loc[0]])}
    return error


Points = point_array(2, Point)


def _at_most(limit: int) -> Callable[[Any], Any]:
    """A check of a list's length before its items are validated (pydantic measures a set
    only once it has validated every item)."""

    def check(value: Any) -> Any:
        if isinstance(value, list) and len(value) > limit:
            raise PydanticKnownError("too_long", {"field_type": "List", "max_length": limit,
                                                  "actual_length": len(value)})
        return value

    return check


_points_at_most = _at_most(POINTS_LIMIT_MAX)
"""The points arrays' length check, built once (it runs on every array validated)."""


def file_part(value: Any) -> Any:
    """A multipart body's file part, refused if it is a text field (a form's values are
    the one or the other): the ``BeforeValidator`` of an uploaded file.

    Examples
    --------
    >>> file_part(b"solid wing")
    b'solid wing'
    >>> try:
    ...     file_part("solid wing")
    ... except PydanticCustomError as refusal:
    ...     print(refusal.type, "-", refusal.message())
    file_type - Expected a file part (with a filename), not a text field
    """
    # FastAPI's own message for a text field names Python's type for it.
    if isinstance(value, str):
        raise PydanticCustomError("file_type", "Expected a file part (with a filename), not a "
                                  "text field")
    return value


class RequestPart(BaseModel):
    """A part of a request: an unknown field is refused, in one error for them all at the
    object that holds them (pydantic's own check lists each, under its name: whatever the
    client wrote, 200,000 of them in the body limit)."""

    model_config = ConfigDict(extra="forbid")
    _fields: ClassVar[frozenset[str]]

    @classmethod
    def __pydantic_init_subclass__(cls, **kwargs: Any) -> None:
        super().__pydantic_init_subclass__(**kwargs)
        cls._fields = frozenset(cls.model_fields)  # read once: a class property's cost

    @model_validator(mode="before")
    @classmethod
    def _known_fields_only(cls, data: Any) -> Any:
        if isinstance(data, dict) and (unknown := len(data.keys() - cls._fields)):
            raise PydanticCustomError(
                "extra_forbidden", "Extra inputs are not permitted ({count} unknown field(s))",
                {"count": unknown})
        return data


class Problem(AnswerPart):
    """An error, as RFC 9457 ``application/problem+json``, with a stable ``code``."""

    type: str = Field(description="URI identifying the problem type.",
                      examples=["urn:camberline:problem:self_intersecting"])
    title: str = Field(description="Short summary of the problem type.",
                       examples=["Invalid airfoil geometry"])
    status: int = Field(description="HTTP status code.", examples=[422])
    detail: str = Field(description="Explanation of this occurrence.",
                        examples=["the outline crosses itself"])
    code: str = Field(
        description=f"Stable machine-readable code: {', '.join(CODES)}.",
        examples=["self_intersecting"],
    )
    errors: list[FieldError] | None = Field(
        None, description=f"Schema violations, for code invalid_request only: the first "
        f"{MAX_LISTED_ERRORS}."
    )
    error_count: int | None = Field(
        None, description="How many schema violations there are in all, for code "
        "invalid_request only."
    )


class BladeOptions(RequestPart):
    """Read the section as a turbomachinery blade: the direction its angles are measured
    from and, for a cascade, the spacing of its blades."""

    axial: Point = Field(
        (1.0, 0.0),
        description="The axial direction [ax, ay], of any non-zero length: angles are "
        "measured counter-clockwise from it and the cascade is stacked normal to it.",
        examples=[[1.0, 0.0], [0.0, -1.0]],
    )
    pitch: Length | None = Field(
        None,
        description="Spacing of the cascade normal to axial, input units: the neighbours are "
        "the section moved by +-pitch along axial turned 90 degrees counter-clockwise. Gives "
        "throat and solidity; one at which the section overlaps a neighbour is refused "
        "(invalid_option).",
        examples=[None, 0.8],
    )

    def to_blade(self) -> Blade:
        """The compute task's blade option."""
        return Blade(axial=self.axial, pitch=self.pitch)


def _admission() -> str:
    """What the cost admission of the default settings lets through, in the contract's words:
    the largest resolutions admitted, by the very function that admits them."""
    defaults = Settings.model_fields
    budget = Budget(defaults["task_timeout_s"].default, defaults["max_grid_cells"].default)

    def largest(thickness: float) -> str:
        plan = camberline.GridPlan.of_box(thickness, camberline.RESOLUTION_RANGE.hi, points=200)
        return " and ".join(f"{largest_resolution(plan, method, budget)} ({method})"
                            for method in camberline.Method)

    return (f"A computation the service estimates would take over 1/{SAFETY:g} of its time "
            f"limit, or a grid of over {budget.cells:,} cells, is refused at once with "
            f"{ServiceCode.TOO_COSTLY}, naming the largest resolution that would do: with the "
            f"default settings about {largest(0.12)} for a section 12 % thick, {largest(0.24)} "
            "for one 24 % thick.")


_ADMISSION = _admission()


_EXTRACTION = {info.name: info for info in camberline.Options.info()}


def extraction_option(name: str, *, remark: str = "", **field: Any) -> tuple[Any, Any]:
    """The annotation and field of the core's extraction option ``name``
    (:class:`camberline.Options`): its vocabulary, default and meaning are the core's,
    ``remark`` adds what the service adds and ``field`` overrides (a default, examples). Its
    range is the core's to check (``invalid_option``)."""
    info = _EXTRACTION[name]
    kind = (choice(info.choices) if info.choices is not None
            else Integer if info.bounds is not None else StrictBool)
    default = field.pop("default", info.default)
    return (kind | None if default is None else kind,
            Field(default, description=info.help + remark, **field))


class _Extraction(RequestPart):
    """Options of which some are the core's extraction options."""

    def _task_fields(self) -> tuple[camberline.Options, dict[str, Any]]:
        """The core's options, checked by the core, and the others as the compute task's
        options take them: the blade option as the task's
        :class:`~camberline.service.compute.task.Blade`.

        Raises
        ------
        OptionError
            An extraction option is out of its range."""
        fields = dict(self)
        extraction = camberline.Options(**{name: fields.pop(name) for name in _EXTRACTION
                                            if name in fields})
        if fields.get("blade") is not None:
            fields["blade"] = fields["blade"].to_blade()
        return extraction, fields


SectionOptions = create_model(
    "SectionOptions",
    __base__=_Extraction,
    __module__=__name__,
    __doc__="How each section's camber line is extracted: the core's options that "
    "``/v1/camber`` and ``/v1/camber/surface`` share.",
    method=extraction_option("method"),
    resolution=extraction_option(
        "resolution", remark=f" At most {camberline.RESOLUTION_RANGE.hi}, and the service's "
        f"limit ({Settings.model_fields['max_resolution'].default} by default). {_ADMISSION}",
        examples=[None, 512]),
    plain=extraction_option("plain"),
    n_points=extraction_option(
        "n_points", remark=f" From {camberline.N_POINTS_RANGE.lo} to "
        f"{camberline.N_POINTS_RANGE.hi}.", examples=[None, 101]),
    convention=extraction_option("convention"),
)


class CamberOptions(SectionOptions):  # type: ignore[misc, valid-type]
    """How to extract the camber line."""

    outline: Outline = extraction_option("outline")[1]
    images: Annotated[set[ImageKind], BeforeValidator(_at_most(_MAX_IMAGE_KINDS))] = Field(
        default_factory=set,
        max_length=_MAX_IMAGE_KINDS,
        description="Diagnostic PNG images to return as data URLs: the distance field, its "
        "gradient magnitude, the ridge with the camber line. A repeated kind counts once.",
        examples=[["ridge"]],
        json_schema_extra=_repeats_allowed,
    )
    stations: list[ChordFraction] | None = Field(
        None,
        max_length=1000,
        description="Chord fractions in [0, 1] at which to also report camber and thickness.",
        examples=[[0.25, 0.5, 0.75]],
    )
    contour: StrictBool = Field(
        False,
        description="Also return the outline as it was used: ordered (a point cloud's order "
        "recovered), duplicates dropped, input coordinates; for drawing the answer.",
    )
    blade: BladeOptions | None = Field(
        None,
        description="Also return the blade parameters (metal angles, edge circles, wedges, "
        "area properties; with a pitch, the cascade's throat); null: not computed.",
        examples=[None, {"axial": [1.0, 0.0], "pitch": 0.8}],
    )

    def to_options(self) -> Options:
        """The compute task's options.

        Raises
        ------
        OptionError
            An extraction option is out of its range."""
        extraction, fields = self._task_fields()
        return Options(extraction, **fields)


class CamberRequest(RequestPart):
    """One airfoil section: exactly one of ``points`` and ``dat``, and options."""

    model_config = ConfigDict(
        json_schema_extra={
            # The "exactly one" rule of _one_source, in the contract: a null counts as absent.
            "oneOf": [{"required": ["points"], "properties": {"points": {"type": "array"}}},
                      {"required": ["dat"], "properties": {"dat": {"type": "string"}}}],
            "examples": [
                {"dat": _NACA0012_DAT, "options": {"stations": [0.25, 0.5]}},
                {"points": _NACA0012, "options": {"method": "heat", "images": ["ridge"]}},
            ],
        },
    )

    points: Points | None = Field(
        None,
        description="Outline coordinates [[x, y], ...] in any units: an ordered outline (either "
        "direction, any start, closed or open trailing edge) or an unordered point cloud; at "
        f"most the service's limit ({Settings.model_fields['max_points'].default} by default).",
    )
    dat: str | None = Field(None, description="Text of a Selig or Lednicer .dat file.")
    options: CamberOptions = Field(default_factory=CamberOptions)

    @model_validator(mode="after")
    def _one_source(self) -> CamberRequest:
        if (self.points is None) == (self.dat is None):
            raise ValueError("give exactly one of 'points' and 'dat'")
        return self

    def to_section(self) -> Section:
        """The compute task's input."""
        return Section(points=self.points, dat=self.dat, options=self.options.to_options())


class Extremum(AnswerPart):
    """A largest value along the chord and where it occurs."""

    value: float = Field(description="Fraction of the chord.")
    at: float = Field(description="Chord fraction where it occurs.")


class ThicknessDistribution(AnswerPart):
    """Local thickness at each camber point (parallel arrays, leading to trailing edge)."""

    chord_fraction: list[float] = Field(description="Position of each camber point on the chord.")
    thickness: list[float] = Field(
        description="Twice the inscribed circle's radius there, fraction of chord."
    )


class Stations(AnswerPart):
    """Camber and thickness interpolated at the requested chord fractions (parallel arrays).

    A station outside the span of the camber line (possible with ``plain``) is null.
    """

    chord_fraction: list[float] = Field(description="The requested chord fractions.")
    point: list[XY | None] = Field(description="Camber line point there, input coordinates.")
    camber: list[float | None] = Field(
        description="Camber line height above the chord, signed like max_camber, fraction of "
        "chord."
    )
    thickness: list[float | None] = Field(description="Local thickness, fraction of chord.")


class EdgeCircle(AnswerPart):
    """The circle fitted (Taubin's least squares) to the arc of a rounded edge."""

    centre: XY = Field(description="Input coordinates.")
    radius: float = Field(description="Input units.")
    residual: float = Field(
        description="Root-mean-square distance of the arc's outline points from the circle, "
        "input units."
    )


_ANGLE = "degrees, counter-clockwise from axial, in (-180, 180]"


class BladeParameters(AnswerPart):
    """What a blade designer reads off the section (the fields of camberline.BladeParameters).

    Angles are in degrees, signed, counter-clockwise from the ``axial`` direction; lengths
    are in the input's units (not fractions of the chord), areas in its units squared and
    second moments in its fourth power.
    """

    inlet_angle_deg: float = Field(
        description="Inlet metal angle: the camber line's direction (leading -> trailing "
        f"edge) where it leaves the leading-edge circle, at its centre (at the edge itself for "
        f"a sharp or square one); {_ANGLE}."
    )
    outlet_angle_deg: float = Field(
        description="Outlet metal angle: the camber line's direction where it enters the "
        f"trailing-edge circle, at its centre (at a sharp or square edge itself); {_ANGLE}."
    )
    camber_angle_deg: float = Field(
        description="inlet_angle_deg - outlet_angle_deg, degrees, within +-180."
    )
    stagger_deg: float = Field(
        description=f"Direction of the chord line, leading -> trailing edge; {_ANGLE}."
    )
    le_circle: EdgeCircle | None = Field(
        description="Circle of the rounded leading edge; null for a sharp or square edge."
    )
    te_circle: EdgeCircle | None = Field(
        description="Circle of the rounded trailing edge; null for a sharp or square edge."
    )
    le_wedge_deg: float = Field(
        description="Angle between the two surfaces where they leave the leading-edge circle "
        "(where they meet at a sharp edge; at the corners of a square one), degrees."
    )
    te_wedge_deg: float = Field(
        description="The same at the trailing edge, degrees."
    )
    chord: float = Field(
        description="Length of the chord line between the edge points (where the camber line, "
        "continued along its metal angle, meets each edge circle), input units."
    )
    axial_chord: float = Field(description="Extent of the outline along axial, input units.")
    camber_length: float = Field(description="Arc length of the camber line, input units.")
    max_thickness: float = Field(
        description="Largest thickness (twice the largest inscribed radius), input units."
    )
    max_thickness_at: float = Field(
        description="Where it occurs, fraction of the chord from the leading edge."
    )
    area: float = Field(description="Area of the section, input units squared.")
    centroid: XY = Field(description="Centroid of the area, input coordinates.")
    ixx: float = Field(
        description="Second moment of area about the centroid, int y^2 dA, with x along axial "
        "and y along axial turned 90 degrees counter-clockwise; input units to the fourth."
    )
    iyy: float = Field(description="int x^2 dA, as ixx.")
    ixy: float = Field(description="Product of area int x y dA, as ixx.")
    throat: float | None = Field(
        description="With a pitch: the shortest distance from the trailing-edge circle (or "
        "the trailing edge of a sharp or square section) to the outlines of the two "
        "neighbours, input units; else null."
    )
    throat_points: tuple[XY, XY] | None = Field(
        description="The throat's ends [[x, y], [x, y]]: on the trailing edge, then on the "
        "neighbour, input coordinates; null without a pitch."
    )
    solidity: float | None = Field(description="chord / pitch; null without a pitch.")


class AnswerWarning(AnswerPart):
    """Something that looks wrong in an answer that was given."""

    code: WarningCode = Field(description="Stable code: " + "; ".join(
        f"{code}: {code.description}" for code in camberline.WarningCode) + ".")
    detail: str = Field(description="What was seen in this section.")


class CamberResponse(AnswerPart):
    """The mean camber line and section parameters of one airfoil."""

    camber: list[XY] = Field(
        description="Camber line points [[x, y], ...], leading to trailing edge, input units."
    )
    leading_edge: XY = Field(description="Input coordinates.")
    trailing_edge: XY = Field(description="Input coordinates.")
    chord: float = Field(description="Leading to trailing edge distance, input units.")
    angle_deg: float = Field(description="Chord direction, leading to trailing edge, against +x.")
    max_camber: Extremum = Field(
        description="Largest distance of the camber line from the chord, positive on the left "
        "of the leading -> trailing edge direction."
    )
    max_thickness: Extremum = Field(description="Largest thickness.")
    thickness: ThicknessDistribution
    le_radius: float = Field(description="Leading edge radius, fraction of chord.")
    te_thickness: float = Field(description="Trailing edge thickness, fraction of chord.")
    input_kind: InputKind = Field(
        description="How the points were read: an ordered outline or an unordered cloud."
    )
    points_used: int = Field(description="Distinct outline points used.")
    method: Method
    resolution: int = Field(description="Grid cells along the oriented box actually used.")
    plain: bool
    convention: Convention
    outline: Outline = Field(description="How the points were read: smooth, polygon, or fit "
                             "(the automatic reading's for measured points).")
    noise: float = Field(
        description="The points' estimated scatter about the section (standard deviation, "
        "fraction of the chord) where they were read as measured (outline fit); 0 for design "
        "coordinates."
    )
    warnings: list[AnswerWarning] = Field(
        description="What was answered but looks wrong (a spike, a sparse nose, a very large "
        "trailing-edge gap, readings that disagree, points read as a fit); empty when nothing "
        "does."
    )
    stations: Stations | None = Field(None, description="Present when stations were asked.")
    images: dict[ImageKind, str] | None = Field(
        None, description="data:image/png;base64 URLs, when images were asked."
    )
    contour: list[XY] | None = Field(
        None, description="The outline used [[x, y], ...], counter-clockwise, closing point not "
        "repeated, input units; when asked."
    )
    blade: BladeParameters | None = Field(
        None, description="The blade parameters, when blade was asked."
    )
    timings_ms: dict[str, float] = Field(
        description="Wall time per stage in the worker: parse (dat input), contour, frame, "
        "grid, distance, ridge, chain, edges, refine, parameters, blade, images."
    )


MAX_ELEMENTS = 64
"""Elements a multi-element request may hold (its points are bounded by the service's limit)."""


class ElementsRequest(RequestPart):
    """A multi-element section: exactly one of ``elements``, ``dat`` and ``points``, and the
    options each element is extracted with."""

    model_config = ConfigDict(
        json_schema_extra={
            # The "exactly one" rule of _one_source, in the contract: a null counts as absent.
            "oneOf": [
                {"required": ["elements"], "properties": {"elements": {"type": "array"}}},
                {"required": ["dat"], "properties": {"dat": {"type": "string"}}},
                {"required": ["points"], "properties": {"points": {"type": "array"}}}],
            "examples": [
                {"elements": [_NACA0012, [[x * 0.3 + 1.02, y * 0.3 - 0.05] for x, y in
                                          _NACA0012]]},
                {"dat": "main\n" + _NACA0012_DAT.split("\n", 1)[1] + "flap\n" + "".join(
                    f"{x * 0.3 + 1.02:.4f} {y * 0.3 - 0.05:.4f}\n" for x, y in _NACA0012),
                 "options": {"method": "heat"}},
            ],
        },
    )

    elements: list[Points] | None = Field(
        None, min_length=1, max_length=MAX_ELEMENTS,
        description="Each element's outline coordinates [[x, y], ...], as the points of "
        "/v1/camber (ordered or a cloud); in any order of elements; at most "
        f"{MAX_ELEMENTS} elements, and the service's limit of points in all "
        f"({Settings.model_fields['max_points'].default} by default).")
    dat: str | None = Field(
        None, description="Text of a .dat file with a block of coordinates per element, "
        "each after its name line, or the blocks separated by blank lines or by MSES's "
        "999.0 999.0 lines.")
    points: Points | None = Field(
        None, description="All the elements' points at once: an unordered cloud, or their "
        "closed outlines one after another; split into the bodies they fall into.")
    options: CamberOptions = Field(default_factory=CamberOptions)

    @model_validator(mode="after")
    def _one_source(self) -> ElementsRequest:
        if sum(source is not None for source in (self.elements, self.dat, self.points)) != 1:
            raise ValueError("give exactly one of 'elements', 'dat' and 'points'")
        return self

    def to_elements(self) -> Elements:
        """The compute task's input."""
        return Elements(elements=self.elements, dat=self.dat, points=self.points,
                        options=self.options.to_options())


class ElementsResponse(AnswerPart):
    """The camber lines of a multi-element section's elements, front to back, and the
    configuration; lengths in the input's units."""

    elements: list[CamberResponse] = Field(
        description="Each element as /v1/camber answers it, front to back (by its leading "
        "edge's position along the main chord).")
    names: list[str] = Field(
        description="Each element's name: its .dat block's name line, or \"\" (for all, "
        "where the blocks are not each named).")
    main: int = Field(description="Index of the main element: the longest chord.")
    angle_deg: list[float] = Field(
        description="Each element's chord angle relative to the main element's, degrees, "
        "counter-clockwise, in (-180, 180]: a flap turned down is negative when the section "
        "is drawn nose left.")
    gap: list[float] = Field(
        description="For each element and the next: the shortest distance from its trailing "
        "edge to the next element's outline (its smooth reading).")
    gap_points: list[tuple[XY, XY]] = Field(
        description="The gap's ends [[x, y], [x, y]]: the trailing edge, then the nearest "
        "point of the next outline.")
    overlap: list[float] = Field(
        description="For each element and the next: the distance along the main chord from "
        "the next element's leading edge to this one's trailing edge; positive where the "
        "trailing edge lies behind it (over the next element), negative for a gap along the "
        "chord.")
    timings_ms: dict[str, float] = Field(
        description="Wall time in the worker: split (reading the input into elements), "
        "elements (their extractions), configuration, total.")


def _item_or_errors(value: Any) -> CamberRequest | InvalidRequestError:
    # Each batch item is validated on its own so that one malformed item is reported in its
    # place instead of rejecting the whole batch.
    try:
        return CamberRequest.model_validate(value)
    except ValidationError as error:
        return invalid_request(error.errors())


class BatchRequest(RequestPart):
    """Several sections, computed independently."""

    items: list[
        Annotated[
            CamberRequest | InvalidRequestError,
            PlainValidator(_item_or_errors, json_schema_input_type=CamberRequest),
        ]
    ] = Field(min_length=1, max_length=BATCH_LIMIT_MAX,
              description="Requests, at most the service's batch limit "
              f"({Settings.model_fields['batch_limit'].default} by default).")


class BatchItemResult(AnswerPart):
    """Outcome of one batch item: exactly one of ``result`` and ``error`` is set."""

    result: CamberResponse | None = None
    error: Problem | None = None


class BatchResponse(AnswerPart):
    """One outcome per request item, in the same order."""

    items: list[BatchItemResult]


class Status(AnswerPart):
    """Liveness or readiness."""

    status: Literal["ok", "ready"]
