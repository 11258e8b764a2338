"""Request and response models of ``POST /v1/camber/surface``: the contract's part for
surfaces, as strict as :mod:`.schemas` (whose building blocks it uses), held to
:func:`camberline.service.answer.surface_answer` by the tests."""

from __future__ import annotations

from typing import Annotated

from pydantic import BaseModel, BeforeValidator, ConfigDict, Discriminator, Field, Json, Tag

import camberline

from ..compute import surface as task
from .schemas import (
    AnswerPart,
    AnswerWarning,
    BladeOptions,
    BladeParameters,
    Coordinate,
    Outline,
    RequestPart,
    SectionOptions,
    choice,
    extraction_option,
    file_part,
    integer,
    point_array,
)
from .settings import Settings

__all__ = [
    "StationError",
    "SurfaceMesh",
    "SurfaceOptions",
    "SurfaceRequest",
    "SurfaceResponse",
    "SurfaceUpload",
]

Cut = choice(camberline.Cut)
MeshFormat = choice(camberline.MeshFormat)
Point3 = tuple[Coordinate, Coordinate, Coordinate]
XYZ = tuple[float, float, float]

Stations = Annotated[
    Annotated[integer(ge=1), Tag("count")]
    | Annotated[Annotated[list[Coordinate], Field(min_length=1)], Tag("positions")],
    # A list is positions, anything else must be a count: one error, named after either.
    Discriminator(lambda value: "positions" if isinstance(value, list) else "count"),
]

_DEFAULTS = Settings.model_fields
_FRAME = ("each station's 2D frame (plane cuts: the coordinates along reference_axis and "
          "along span_axis x reference_axis; cylinder cuts: the axial position and the arc "
          "length r theta)")
_PER_STATION = "one per station; null where the station failed"


class SurfaceOptions(SectionOptions):  # type: ignore[misc, valid-type]
    """How to cut the wing or blade into sections, and extract each one's camber line."""

    outline: Outline | None = extraction_option(
        "outline", remark=" Auto or null: a mesh's cuts as polygons (a plane cuts a faceted "
        "surface in a polygon whose points lie on facet edges, not samples of the smooth "
        "section), given sections as the automatic reading decides.")[1]

    stations: Stations | None = Field(
        None,
        description="For a mesh: how many stations, spread evenly over the span (one at the "
        "middle of each of as many equal parts of the mesh's extent), or the span positions "
        "themselves (distances along span_axis from axis_point, or radii for cylinder cuts); "
        f"null: {camberline.DEFAULT_STATIONS}. At most the service's limit "
        f"({_DEFAULTS['max_stations'].default} by default). Not for given sections, each of "
        "which is a station.",
        examples=[20, [0.5, 1.0, 2.0]],
    )
    span_axis: Point3 | None = Field(
        None,
        description="The span direction (plane cuts) or the rotation axis (cylinder cuts), of "
        "any non-zero length. Null for plane cuts: a mesh's longest principal axis, or the "
        "sections' mean plane normal; required for cylinder cuts.",
        examples=[[0.0, 0.0, 1.0]],
    )
    cut: Cut = Field(
        camberline.Cut.PLANE,
        description="plane: sections in planes normal to span_axis. cylinder: sections on "
        "cylinders about the axis, unrolled to (axial position, r theta), the sections a "
        "rotor blade is designed on.",
    )
    axis_point: Point3 | None = Field(
        None, description="A point of the axis, where span positions are measured from; null: "
        "the origin.", examples=[[0.0, 0.0, 0.0]],
    )
    blade: BladeOptions | None = Field(
        None,
        description=f"Also return each station's blade parameters, in {_FRAME}: for cylinder "
        "cuts the default axial [1, 0] is the axis direction. Null: not computed.",
        examples=[None, {"axial": [1.0, 0.0], "pitch": 0.3}],
    )
    export: MeshFormat | None = Field(
        None,
        description="Also return the camber surface as a triangle mesh file of this format "
        "(base64): triangles between neighbouring stations that both have a camber line.",
        examples=[None, "obj"],
    )

    def to_options(self) -> task.SurfaceOptions:
        """The compute task's options."""
        extraction, fields = self._task_fields()
        return task.SurfaceOptions(extraction, **fields)


class SurfaceRequest(RequestPart):
    """A wing or blade as stacked sections, and options."""

    model_config = ConfigDict(
        json_schema_extra={"examples": [{
            "sections": [[[1.0, 0.0, z], [0.5, 0.06, z], [0.0, 0.0, z], [0.5, -0.04, z]]
                         for z in (0.0, 1.0)],
            "options": {"blade": {"pitch": 0.8}},
        }]},
    )

    sections: list[point_array(3, Point3)] = Field(  # type: ignore[valid-type]
        min_length=1, max_length=camberline.STATIONS_RANGE.hi,
        description="The sections, in any order: each the outline points [[x, y, z], ...] of "
        "one station, lying in one plane normal to the span axis (or, for cylinder cuts, on "
        "one cylinder about it), ordered or not, as an airfoil's.",
    )
    options: SurfaceOptions = Field(default_factory=SurfaceOptions)

    def to_surface(self) -> task.Surface:
        """The compute task's input."""
        return task.Surface(sections=self.sections, options=self.options.to_options())


class SurfaceUpload(BaseModel):
    """A wing or blade as a triangle mesh file (``multipart/form-data``), and options."""

    file: Annotated[bytes, BeforeValidator(file_part)] = Field(
        description="The mesh file, its format told by the file name's suffix: .stl (binary "
        "or ASCII), .obj, .ply, .off or .glb. Its triangles share their vertices: a closed "
        "surface, or at least one closed around each station."
    )
    options: Json[SurfaceOptions] = Field(
        default_factory=SurfaceOptions,
        description='The options object of /v1/camber/surface as JSON text, e.g. '
        '{"stations": 20, "export": "obj"}.',
    )


class StationError(AnswerPart):
    """Why a station has no camber line."""

    code: str = Field(
        description="A core code: the cut's (no_section, open_section, several_loops, "
        "encircles_axis), a given section's (not_planar, not_on_cylinder), or the 2D "
        "pipeline's refusal of its outline (self_intersecting, unresolved, ...).",
        examples=["open_section"],
    )
    detail: str = Field(description="Explanation of this occurrence.")


class SurfaceMesh(AnswerPart):
    """The camber surface as a triangle mesh file."""

    format: MeshFormat
    data: str = Field(description="The file's bytes, base64.")
    vertices: int
    faces: int


class SurfaceResponse(AnswerPart):
    """The camber lines of a wing or blade at its span stations, in 3D, with the spanwise
    section parameters (parallel lists, one entry per station, root to tip)."""

    cut: Cut
    span_axis: XYZ = Field(description="Unit span (plane cuts) or rotation (cylinder) axis.")
    axis_point: XYZ = Field(description="The point of the axis span positions start from.")
    reference_axis: XYZ = Field(
        description="Unit direction normal to the span axis that each station's 2D frame is "
        "drawn from: its first axis (plane cuts), or where theta = 0 (cylinder cuts)."
    )
    stations: list[float] = Field(
        description="Ascending span positions: distance along the span axis from axis_point "
        "(plane cuts), or radius about the axis (cylinder cuts)."
    )
    chord: list[float | None] = Field(
        description=f"Leading to trailing edge distance, input units; {_PER_STATION}."
    )
    twist_deg: list[float | None] = Field(
        description="Direction of the chord (leading -> trailing edge), counter-clockwise from "
        f"the first axis of {_FRAME}, degrees: for plane cuts the rotation about span_axis, "
        f"for cylinder cuts the stagger from the axial direction; {_PER_STATION}."
    )
    max_camber: list[float | None] = Field(
        description="Largest distance of the camber line from the chord, fraction of the local "
        f"chord, positive on the left of the leading -> trailing edge direction in {_FRAME}; "
        f"{_PER_STATION}."
    )
    max_camber_at: list[float | None] = Field(
        description=f"Chord fraction where it occurs; {_PER_STATION}."
    )
    max_thickness: list[float | None] = Field(
        description=f"Largest thickness, fraction of the local chord; {_PER_STATION}."
    )
    max_thickness_at: list[float | None] = Field(
        description=f"Chord fraction where it occurs; {_PER_STATION}."
    )
    leading_edge: list[XYZ | None] = Field(description=f"Input coordinates; {_PER_STATION}.")
    trailing_edge: list[XYZ | None] = Field(description=f"Input coordinates; {_PER_STATION}.")
    camber: list[list[XYZ | None] | None] = Field(
        description="Each station's camber line [[x, y, z], ...], leading to trailing edge, at "
        "the same cosine-spaced chord fractions at every station (a point beyond the plain "
        f"recipe's line is null); {_PER_STATION}."
    )
    errors: list[StationError | None] = Field(
        description="Why each station failed; null where it has a camber line."
    )
    warnings: list[list[AnswerWarning]] = Field(
        description="What each station's answer looks wrong for, as the warnings of POST "
        "/v1/camber; empty where nothing does, or where the station failed."
    )
    blades: list[BladeParameters | None] | None = Field(
        description=f"Each station's blade parameters in {_FRAME}, when blade was asked; "
        f"{_PER_STATION}."
    )
    mesh: SurfaceMesh | None = Field(description="The camber surface, when export was asked.")
    timings_ms: dict[str, float] = Field(
        description="Wall time per phase: read (the mesh file), cut, stations (all of them, "
        "on the workers at once), assemble, export."
    )
