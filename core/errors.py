"""Errors raised by the camber pipeline, each with a stable machine-readable ``code``.

The codes are :class:`ErrorCode` members, defined here once: the service's problem documents,
its OpenAPI contract and the README list them from this enum.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

__all__ = ["AnswerWarning", "CamberError", "ContourError", "ErrorCode", "OptionError",
           "WarningCode"]


class _DescribedCode(StrEnum):
    """A stable code with a sentence that says what it means."""

    description: str

    def __new__(cls, value: str, description: str) -> _DescribedCode:
        member = str.__new__(cls, value)
        member._value_ = value
        member.description = description
        return member


class ErrorCode(_DescribedCode):
    """Why the pipeline refused an input; ``description`` says it in a sentence.

    Examples
    --------
    >>> ErrorCode.SELF_INTERSECTING == "self_intersecting"
    True
    >>> ErrorCode("zero_area").description
    'the outline encloses no area'
    """

    PARSE_ERROR = "parse_error", "the text or the array holds no readable outline"
    TOO_FEW_POINTS = "too_few_points", "fewer distinct points than an outline needs"
    NON_FINITE = "non_finite", "a coordinate is NaN or infinite"
    ZERO_AREA = "zero_area", "the outline encloses no area"
    SELF_INTERSECTING = "self_intersecting", "the outline crosses or touches itself"
    MULTIPLE_LOOPS = ("multiple_loops", "the points describe more than one closed outline "
                      "(several bodies: see extract_elements and /v1/camber/elements)")
    CLOUD_AMBIGUOUS = "cloud_ambiguous", "an unordered cloud that is not one closed outline"
    UNRESOLVED = "unresolved", "the grid resolves no ridge: raise the resolution"
    INCOMPLETE_OUTLINE = ("incomplete_outline", "the points are not a whole section: one "
                          "surface only, a file cut short, an opening that spans the chord")
    NO_CHORD = "no_chord", "the outline has no chord: a circle or another shape as thick as long"
    INVALID_OPTION = "invalid_option", "an option is outside its documented range"
    NOT_A_MESH = "not_a_mesh", "the data is not a readable triangle mesh"
    UNSUPPORTED_FORMAT = "unsupported_format", "a mesh format that is not read"
    TOO_MANY_STATIONS = "too_many_stations", "more span stations than are computed at once"
    NO_SECTION = "no_section", "a station's cut meets no closed outline"
    OPEN_SECTION = "open_section", "a station's cut runs into a hole: its outline is not closed"
    SEVERAL_LOOPS = "several_loops", "a station's cut gives several outlines of comparable size"
    ENCIRCLES_AXIS = "encircles_axis", "a cylinder cut goes round the axis: not a blade section"
    NOT_PLANAR = "not_planar", "a given section does not lie in one plane normal to the span"
    NOT_ON_CYLINDER = "not_on_cylinder", "a given section does not lie on one cylinder"


class WarningCode(_DescribedCode):
    """What looks wrong in an answer that was given; ``description`` says it in a sentence.

    Examples
    --------
    >>> WarningCode.SPIKE.description
    'a point lies far off the curve through its neighbours'
    """

    SPIKE = "spike", "a point lies far off the curve through its neighbours"
    SPARSE_NOSE = ("sparse_nose", "too few points round the nose: the leading-edge radius is "
                   "read from the spline between them")
    UNCERTAIN_LE_RADIUS = ("uncertain_le_radius", "the points do not pin the leading-edge "
                           "radius of a blunt nose, of a sparse one or of one small beside "
                           "their scatter down: it is read from a circle, and may be several "
                           "per cent off")
    LARGE_TE_GAP = ("large_te_gap", "the trailing edge is open or blunt by more than half the "
                    "section's thickness")
    READINGS_DISAGREE = ("readings_disagree", "the smooth and the polygon reading of the points "
                         "give camber lines farther apart than the tolerance")
    NOISY_OUTLINE = ("noisy_outline", "the points scatter about a smooth section as measured "
                     "points do: the outline is a least-squares fit through them")


@dataclass(frozen=True)
class AnswerWarning:
    """Something that looks wrong in an answer: a stable code and a sentence about this case.

    Examples
    --------
    >>> AnswerWarning(WarningCode.LARGE_TE_GAP, "gap 0.21 chord").code
    <WarningCode.LARGE_TE_GAP: 'large_te_gap'>
    """

    code: WarningCode
    detail: str


class CamberError(Exception):
    """Base class: the pipeline cannot honestly answer this request.

    Parameters
    ----------
    code : str
        Stable identifier (snake_case) that clients may branch on: an :class:`ErrorCode`
        for the pipeline's own refusals.
    message : str
        Human-readable explanation; never contains the submitted data.
    """

    def __init__(self, code: str, message: str) -> None:
        super().__init__(message)
        self.code = code
        self.message = message

    def __reduce__(self):  # keep code and message across process-pool pickling
        return (type(self), (self.code, self.message))


class ContourError(CamberError):
    """The coordinates do not describe one simple closed airfoil outline."""


class OptionError(CamberError, ValueError):
    """An option is outside its documented range (:attr:`ErrorCode.INVALID_OPTION`)."""

    def __init__(self, message: str) -> None:
        super().__init__(ErrorCode.INVALID_OPTION, message)

    def __reduce__(self):
        return (type(self), (self.message,))
