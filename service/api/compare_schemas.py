"""Request and response models of ``POST /v1/camber/compare``: a measured section against its
nominal, as strict as :mod:`.schemas` (whose building blocks it uses), held to
:func:`camberline.service.answer.comparison_answer` by the tests."""

from __future__ import annotations

from typing import Annotated

import numpy as np
from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, Json, model_validator

import camberline

from ..compute import compare as task
from ..compute.task import Section
from .schemas import (
    AnswerPart,
    AnswerWarning,
    CamberResponse,
    Outline,
    Points,
    RequestPart,
    SectionOptions,
    extraction_option,
    file_part,
    integer,
)
from .settings import Settings

__all__ = ["CompareOptions", "CompareRequest", "CompareResponse", "CompareUpload",
           "SectionSource"]

_OF_NOMINAL = "measured minus nominal, fraction of the nominal chord, at each station"
# A coarse NACA 2412 and the same moved and turned a little, for the documented example.
_NOMINAL = camberline.naca("2412", 17).round(4)
_TURN = np.radians(0.5)
_MEASURED = (_NOMINAL @ np.array([[np.cos(_TURN), np.sin(_TURN)],
                                  [-np.sin(_TURN), np.cos(_TURN)]]) + [0.002, -0.001]).round(4)
_STATIONS = camberline.N_POINTS_RANGE


class CompareOptions(SectionOptions):  # type: ignore[misc, valid-type]
    """How both sections are read, and where they are compared."""

    outline: Outline = extraction_option("outline")[1]
    stations: integer(ge=_STATIONS.lo, le=_STATIONS.hi) = Field(  # type: ignore[valid-type]
        camberline.COMPARISON_STATIONS,
        description="Cosine-spaced chord stations the deviations are given at, both edges "
        "included.")

    def to_task(self, nominal: Section, measured: Section) -> task.Comparison:
        """The compute task.

        Raises
        ------
        OptionError
            An extraction option is out of its range."""
        extraction, fields = self._task_fields()
        return task.Comparison(nominal, measured, extraction, stations=fields["stations"])


class SectionSource(RequestPart):
    """One section's outline: exactly one of ``points`` and ``dat``."""

    model_config = ConfigDict(
        json_schema_extra={
            "oneOf": [{"required": ["points"], "properties": {"points": {"type": "array"}}},
                      {"required": ["dat"], "properties": {"dat": {"type": "string"}}}],
        },
    )

    points: Points | None = Field(
        None,
        description="Outline coordinates [[x, y], ...] in any units, as /v1/camber takes them; "
        f"at most the service's limit ({Settings.model_fields['max_points'].default} by "
        "default).",
    )
    dat: str | None = Field(None, description="Text of a Selig or Lednicer .dat file.")

    @model_validator(mode="after")
    def _one_source(self) -> SectionSource:
        if (self.points is None) == (self.dat is None):
            raise ValueError("give exactly one of 'points' and 'dat'")
        return self

    def to_section(self) -> Section:
        """The compute task's input (its options are the comparison's)."""
        return Section(points=self.points, dat=self.dat)


class CompareRequest(RequestPart):
    """A measured section and its nominal, and options for both."""

    model_config = ConfigDict(
        json_schema_extra={"examples": [
            {"nominal": {"dat": "NACA 2412\n" + "".join(f"{x:.4f} {y:.4f}\n"
                                                        for x, y in _NOMINAL)},
             "measured": {"points": _MEASURED.tolist()}, "options": {"stations": 11}},
        ]},
    )

    nominal: SectionSource = Field(description="The section as designed.")
    measured: SectionSource = Field(description="The section as measured (a scan's points "
                                    "are read as measured ones by the automatic reading).")
    options: CompareOptions = Field(default_factory=CompareOptions)

    def to_task(self) -> task.Comparison:
        """The compute task."""
        return self.options.to_task(self.nominal.to_section(), self.measured.to_section())


class CompareUpload(BaseModel):
    """Both sections as ``.dat`` files (``multipart/form-data``), and options."""

    nominal: Annotated[bytes, BeforeValidator(file_part)] = Field(
        description="The nominal section's .dat file.")
    measured: Annotated[bytes, BeforeValidator(file_part)] = Field(
        description="The measured section's .dat file.")
    options: Json[CompareOptions] = Field(
        default_factory=CompareOptions,
        description='The options object of /v1/camber/compare as JSON text, e.g. '
        '{"stations": 51}.',
    )


class CompareResponse(AnswerPart):
    """A measured section against its nominal, each read in its own chord frame."""

    chord_fraction: list[float] = Field(
        description="The stations, leading edge 0 to trailing edge 1 of each chord.")
    camber_deviation: list[float | None] = Field(
        description=f"Camber line height above the chord, {_OF_NOMINAL}.")
    thickness_deviation: list[float | None] = Field(
        description=f"Local thickness (the reading's convention), {_OF_NOMINAL}.")
    upper_deviation: list[float | None] = Field(
        description=f"Upper surface height above the chord where the chord-normal line cuts "
        f"it, {_OF_NOMINAL}; null where a line misses a surface.")
    lower_deviation: list[float | None] = Field(
        description=f"Lower surface height, {_OF_NOMINAL}; null where a line misses it.")
    le_shift: tuple[float, float] = Field(
        description="Measured leading edge minus nominal, input units and axes.")
    te_shift: tuple[float, float] = Field(
        description="Measured trailing edge minus nominal, input units and axes.")
    twist_deg: float = Field(
        description="Measured chord angle minus nominal, counter-clockwise, degrees in "
        "(-180, 180].")
    chord_ratio: float = Field(description="Measured chord over nominal chord.")
    max_camber_delta: float = Field(
        description="Measured max camber minus nominal, each a fraction of its own chord.")
    max_thickness_delta: float = Field(
        description="Measured max thickness minus nominal, each a fraction of its own chord.")
    warnings: list[AnswerWarning] = Field(
        description="Both readings' warnings, the nominal's first, each detail prefixed by "
        "the section it is about (a scan read as a fit: noisy_outline).")
    nominal: CamberResponse = Field(
        description="The nominal section's answer, as /v1/camber gives it, with its contour.")
    measured: CamberResponse = Field(
        description="The measured section's answer, as /v1/camber gives it, with its contour.")
    timings_ms: dict[str, float] = Field(
        description="Wall time per phase in the worker: nominal, measured (each section read), "
        "compare.")
