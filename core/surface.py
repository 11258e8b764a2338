"""Camber surfaces: the 2D pipeline run section by section along a wing or a blade.

The sections come either as a stack of outlines or from a triangle mesh. A mesh is cut by a
family of level surfaces of one scalar field over its vertices: the distance along the span
axis (planes) or the distance from it (cylinders, unrolled to axial position and arc length
``r * theta``: the sections a rotor blade is designed on). Every cut is one iso-contour of that
field over the triangles, found for all stations at once; its loops come from the mesh's
connectivity (each crossed edge is a node, each crossed triangle joins two), so no coordinate
tolerance decides what is connected, and a hole in the mesh shows up as an open chain.

Each station's outline, drawn in a 2D frame shared by all stations, goes through
:func:`camberline.extract_camber`; the results come back in 3D with the spanwise parameters. The
three steps (cut, stations, assembly) are public too, so that the stations of one surface can
be computed in parallel by other processes.
"""

from __future__ import annotations

import io
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import shapely
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import depth_first_order

from .blade import BladeParameters, blade_parameters
from .camber import CamberResult, extract_camber
from .errors import CamberError, ContourError, ErrorCode, OptionError
from .grid import GridPlan
from .options import DEFAULT_N_POINTS, STATIONS_RANGE, Cut, MeshFormat, Options, Outline
from .polyline import group_offsets
from .spacing import cosine_spacing
from .stations import sample_stations

if TYPE_CHECKING:
    import trimesh

__all__ = [
    "DEFAULT_STATIONS",
    "CamberSurface",
    "SurfaceCut",
    "SurfaceError",
    "SurfaceStation",
    "assemble_surface",
    "camber_station",
    "camber_surface",
    "cut_surface",
    "read_mesh",
]

DEFAULT_STATIONS = 20
_STRAY_LOOP = 0.01
"""A loop enclosing less than this share of the largest loop's area is mesh debris (a speck
left by a scan or a boolean), not a second section."""
_FACETS = 1e-6
"""Points of a cut that lie closer than this share of the outline's extent to the line through
their neighbours are dropped: a cut between the vertices of a faceted surface zigzags by about
that much (crossing each triangle's diagonal), and the 2D pipeline's edge fits read that as
geometry where the outline is finely sampled."""
_MAX_COORDINATE = 1e150
"""Largest coordinate magnitude of a given section: its squares must stay finite."""
_ON_STATION = 1e-4
"""A given section lies on its station when its points' spread in the cut's field (distance
along the axis, or radius) is at most this share of its extent."""


class SurfaceError(CamberError):
    """A mesh or a station cannot give a camber line.

    Codes (:class:`~camberline.ErrorCode`): fatal for the whole request: ``not_a_mesh`` (the data
    holds no triangles),
    ``unsupported_format``, ``too_many_stations``. Reported per station, the others going on:
    ``no_section`` (the cut meets no closed outline), ``open_section`` (the cut runs into a hole
    or a non-manifold edge of the mesh: its outline is not closed), ``several_loops`` (two or
    more outlines of comparable size), ``encircles_axis`` (a cylinder cut that goes all the
    way round the axis: not a blade section), ``not_planar`` / ``not_on_cylinder`` (a given
    section does not lie on one plane normal to the span axis / one cylinder about it). The
    2D pipeline's own refusals (:class:`ContourError`) are reported per station too.
    """


@dataclass(frozen=True, eq=False)
class CamberSurface:
    """Camber lines of a wing or blade at its span stations, in 3D, with the spanwise
    section parameters.

    Each station is drawn in a 2D frame shared by all stations: for plane cuts, the
    coordinates along ``reference_axis`` (u) and along ``span_axis x u`` (v), so that u, v and
    the span axis are right-handed (the section seen from the tip looking back, as an airfoil
    drawn in x, y is seen from +z); for cylinder cuts, the axial position along ``span_axis``
    and the arc length ``r * theta``, theta measured from ``reference_axis`` about the span
    axis (right hand). ``sections`` hold the 2D results in that frame; the arrays below are NaN
    at failed stations.

    Attributes
    ----------
    cut : Cut
    span_axis, axis_point, reference_axis : ndarray, shape (3,)
        Unit span axis, a point on it, and the unit in-plane reference direction (normal to the
        span axis) from which the 2D frame is drawn.
    stations : ndarray, shape (k,)
        Ascending span positions: distance along the span axis from ``axis_point`` (plane) or
        radius about the axis (cylinder).
    sections : tuple of CamberResult or None
    blades : tuple of BladeParameters or None
        Each station's blade parameters, when ``blade`` options were given.
    errors : tuple of CamberError or None
        Why a station has no section (``code`` and ``message``).
    camber : ndarray, shape (k, m, 3)
        Each camber line in 3D, leading -> trailing edge, at the same cosine-spaced chord
        fractions at every station.
    leading_edge, trailing_edge : ndarray, shape (k, 3)
    chord : ndarray, shape (k,)
        In the input's units (for cylinder cuts: in the unrolled plane).
    twist_deg : ndarray, shape (k,)
        Direction of the chord (leading -> trailing edge) in the 2D frame, counter-clockwise
        from its first axis: for plane cuts the chord's right-hand rotation about the span
        axis from the reference axis, for cylinder cuts its angle from the axial direction
        (the stagger angle as blade parameters measure it).
    max_camber, max_camber_at, max_thickness, max_thickness_at : ndarray, shape (k,)
        As in :class:`CamberResult`: fractions of the local chord, camber signed positive on
        the left of the leading -> trailing edge direction in the station's 2D frame.
    """

    cut: Cut
    span_axis: np.ndarray
    axis_point: np.ndarray
    reference_axis: np.ndarray
    stations: np.ndarray
    sections: tuple[CamberResult | None, ...]
    blades: tuple[BladeParameters | None, ...]
    errors: tuple[CamberError | None, ...]
    camber: np.ndarray
    leading_edge: np.ndarray
    trailing_edge: np.ndarray
    chord: np.ndarray
    twist_deg: np.ndarray
    max_camber: np.ndarray
    max_camber_at: np.ndarray
    max_thickness: np.ndarray
    max_thickness_at: np.ndarray

    @property
    def ok(self) -> np.ndarray:
        """Stations that have a camber line."""
        return np.array([section is not None for section in self.sections], dtype=bool)

    def to_mesh(self) -> trimesh.Trimesh:
        """The camber surface as triangles between neighbouring stations that both succeeded.

        A failed station leaves a gap rather than a bridge drawn over it. The mesh exports to
        any format ``trimesh`` writes (OBJ, STL, PLY, glTF).

        Examples
        --------
        >>> import camberline
        >>> sections = [np.column_stack([camberline.naca("2412", 80), np.full(80, z)])[:, [0, 2, 1]]
        ...             for z in (0.0, 1.0, 2.0)]
        >>> mesh = camberline.camber_surface(sections).to_mesh()
        >>> len(mesh.vertices), len(mesh.faces)
        (303, 400)
        """
        trimesh = _trimesh()
        ok = self.ok
        n_points = self.camber.shape[1]
        row = np.cumsum(ok) - 1  # vertex row of each successful station
        pairs = np.flatnonzero(ok[:-1] & ok[1:])
        j = np.arange(n_points - 1)
        lower = (row[pairs, None] * n_points + j).ravel()
        upper = lower + n_points
        faces = np.concatenate([np.column_stack([lower, upper, lower + 1]),
                                np.column_stack([lower + 1, upper, upper + 1])])
        vertices = self.camber[ok].reshape(-1, 3)
        # The plain recipe's lines stop short of the edges: NaN points there.
        faces = faces[np.isfinite(vertices).all(axis=1)[faces].all(axis=1)]
        mesh = trimesh.Trimesh(vertices, faces, process=False)
        mesh.remove_unreferenced_vertices()
        return mesh


@dataclass(frozen=True, eq=False)
class SurfaceCut:
    """A wing or blade cut into its stations' outlines, before any camber line.

    :func:`camber_surface` runs its three steps in one go: :func:`cut_surface` gives this,
    :func:`camber_station` computes each outline and :func:`assemble_surface` puts the results
    together; run apart, the stations can be computed in other processes (everything here,
    as in :class:`SurfaceStation`, pickles).

    Attributes
    ----------
    cut : Cut
    span_axis, axis_point, reference_axis : ndarray, shape (3,)
        As in :class:`CamberSurface`.
    stations : ndarray, shape (k,)
        Ascending span positions.
    outlines : tuple of (ndarray, shape (n, 2), or CamberError)
        Each station's outline in its 2D frame (see :class:`CamberSurface`), or why the cut
        gives none there.
    reading : Outline
        How :func:`camberline.extract_camber` should read the outlines unless told otherwise: a
        mesh's cuts as polygons (see :func:`camber_surface`), given sections as the automatic
        reading decides (smooth, or fit where they scatter as measured points do).
    """

    cut: Cut
    span_axis: np.ndarray
    axis_point: np.ndarray
    reference_axis: np.ndarray
    stations: np.ndarray
    outlines: tuple[np.ndarray | CamberError, ...]
    reading: Outline

    def read(self, options: Options) -> Options:
        """``options`` with the outlines' :attr:`reading` where they leave it to the source.

        Examples
        --------
        >>> import camberline
        >>> sections = [np.column_stack([camberline.naca("2412", 60), np.full(60, z)])
        ...             for z in (0.0, 1.0)]
        >>> cut_surface(sections).read(Options()).outline
        <Outline.AUTO: 'auto'>
        >>> cut_surface(sections).read(Options(outline="polygon")).outline
        <Outline.POLYGON: 'polygon'>
        """
        return options if options.outline not in (None, Outline.AUTO) else Options.given(
            options, outline=self.reading)


@dataclass(frozen=True, eq=False)
class SurfaceStation:
    """One station's 2D run (:func:`camber_station`): its result or why it has none.

    Attributes
    ----------
    section : CamberResult or None
    blade : BladeParameters or None
        When blade options were given and the station has a result.
    error : CamberError or None
        Why the station has no result.
    """

    section: CamberResult | None = None
    blade: BladeParameters | None = None
    error: CamberError | None = None


@dataclass(frozen=True, eq=False)
class _SpanFrame:
    """Where the stations are and how each is drawn in 2D (see :class:`CamberSurface`)."""

    cut: Cut
    axis: np.ndarray
    point: np.ndarray
    across: np.ndarray

    @property
    def second(self) -> np.ndarray:
        """The 2D frame's second direction (plane), or where theta = 90 deg (cylinder)."""
        return np.cross(self.axis, self.across)

    def field(self, points: np.ndarray) -> np.ndarray:
        """Span position of points: along the axis (plane) or the radius (cylinder)."""
        relative = points - self.point
        along = relative @ self.axis
        if self.cut is Cut.PLANE:
            return along
        return np.linalg.norm(relative - along[:, None] * self.axis, axis=1)

    def flat(self, points: np.ndarray) -> np.ndarray:
        """2D coordinates (plane), or (axial, theta) with theta in (-pi, pi] (cylinder)."""
        relative = points - self.point
        if self.cut is Cut.PLANE:
            return np.column_stack([relative @ self.across, relative @ self.second])
        theta = np.arctan2(relative @ self.second, relative @ self.across)
        return np.column_stack([relative @ self.axis, theta])

    def space(self, flat: np.ndarray, levels: np.ndarray) -> np.ndarray:
        """3D points of 2D station coordinates ``flat`` (..., 2) at span positions ``levels``
        (broadcast against ``flat[..., 0]``)."""
        first, second = flat[..., 0, None], flat[..., 1, None]
        level = np.asarray(levels, dtype=float)[..., None]
        if self.cut is Cut.PLANE:
            return self.point + level * self.axis + first * self.across + second * self.second
        theta = second / level
        return self.point + first * self.axis + level * (
            np.cos(theta) * self.across + np.sin(theta) * self.second)


def read_mesh(data: bytes, file_type: str) -> trimesh.Trimesh:
    """Read a triangle mesh from the bytes of a file, its shared vertices merged.

    Parameters
    ----------
    data : bytes
        The file's content (STL binary or ASCII, OBJ, PLY, OFF, GLB).
    file_type : str
        A :class:`~camberline.MeshFormat` (case and a leading dot ignored).

    Returns
    -------
    trimesh.Trimesh

    Raises
    ------
    SurfaceError
        ``unsupported_format``, or ``not_a_mesh`` when the data holds no triangles with finite
        vertices.

    Examples
    --------
    >>> import trimesh
    >>> stl = trimesh.creation.box().export(file_type="stl")
    >>> len(read_mesh(stl, "STL").faces)
    12
    >>> read_mesh(b"solid nothing", "stl")
    Traceback (most recent call last):
    ...
    camberline.surface.SurfaceError: the stl data holds no triangles
    """
    trimesh = _trimesh()
    kind = file_type.lower().lstrip(".")
    if kind not in tuple(MeshFormat):
        raise SurfaceError(ErrorCode.UNSUPPORTED_FORMAT,
                           f"mesh files are read as {', '.join(MeshFormat)}, not {kind!r}")
    try:
        mesh = trimesh.load_mesh(io.BytesIO(bytes(data)), file_type=kind)
    except Exception:  # parsers of untrusted bytes fail in many ways; all mean this
        raise SurfaceError(ErrorCode.NOT_A_MESH, f"the data is not a readable {kind} mesh: "
                           f"{_FORMAT_SHAPES[MeshFormat(kind)]}") from None
    faces = getattr(mesh, "faces", None)
    if faces is None or len(faces) == 0:
        raise SurfaceError(ErrorCode.NOT_A_MESH, f"the {kind} data holds no triangles")
    if not np.all(np.isfinite(mesh.vertices)):
        raise SurfaceError(ErrorCode.NOT_A_MESH, f"the {kind} data has non-finite vertices")
    if kind != "stl":  # STL has no texture seams or split normals: loading merged it all
        # Texture seams and split normals keep coincident vertices apart, which would read
        # as holes to the cut.
        mesh.merge_vertices(merge_tex=True, merge_norm=True)
    return mesh


_FORMAT_SHAPES = {
    MeshFormat.STL: "a binary STL is an 80-byte header, a triangle count and 50 bytes a "
                    "triangle, an ASCII one solid, facet and vertex lines",
    MeshFormat.OBJ: "an OBJ file is 'v x y z' vertex lines and 'f i j k' face lines",
    MeshFormat.PLY: "a PLY file is a 'ply' header declaring its vertex and face elements, "
                    "then those elements",
    MeshFormat.OFF: "an OFF file is an 'OFF' line, the counts of vertices and faces, then the "
                    "vertices and the faces",
    MeshFormat.GLB: "a GLB file is binary glTF: the 'glTF' magic, a JSON chunk and a binary "
                    "chunk",
}
"""What each mesh format's bytes must be, for a refusal's detail."""


def _trimesh() -> Any:
    """trimesh, which meshes need and sections do not: an optional dependency (the ``mesh``
    extra)."""
    try:
        import trimesh
    except ImportError as error:
        raise ImportError("triangle meshes need trimesh: pip install 'camberline[mesh]'",
                          name="trimesh") from error
    return trimesh


def camber_surface(
    source: trimesh.Trimesh | Sequence[np.ndarray],
    options: Options | None = None,
    *,
    stations: int | Sequence[float] | None = None,
    span_axis: Sequence[float] | None = None,
    cut: Cut | str = Cut.PLANE,
    axis_point: Sequence[float] | None = None,
    blade: Mapping[str, Any] | None = None,
    **fields: Any,
) -> CamberSurface:
    """Camber lines and section parameters along a wing or blade.

    The stations are computed one after the other, here; :func:`cut_surface`,
    :func:`camber_station` and :func:`assemble_surface` are its three steps, to run the
    stations elsewhere (in other processes, say).

    Parameters
    ----------
    source : trimesh.Trimesh or sequence of array_like, shape (n, 3)
        A triangle mesh whose adjacent faces share vertices (as :func:`read_mesh` and
        ``trimesh.load`` give), or sections: each the outline points of one station, in any
        order of stations (they are sorted by span position).
    options : Options, optional
        How every station is extracted (see :func:`camberline.extract_camber`, whose
        ``**fields`` this takes too). A mesh's cuts are read as polygons unless ``outline``
        says otherwise: a plane cuts a faceted surface in a polygon whose points lie on facet
        edges, not samples of the smooth section. Measured on the generated wing: leading
        edges within 0.11 % of the chord and twist within 0.07 deg read as polygons, 0.26 %
        and 0.15 deg read as splines (on the generated rotor blade's cylinder cuts: stagger
        within 0.12 deg as polygons, 0.05 as splines).
    stations : int or sequence of float, optional
        For a mesh: how many stations, spread evenly over the span (the mesh's extent along
        the cut's field, one station at the middle of each of as many equal parts), or the
        span positions themselves; default :data:`DEFAULT_STATIONS`. Not for sections, each
        of which is a station.
    span_axis : sequence of 3 floats, optional
        The span direction (plane cuts) or rotation axis (cylinder cuts). Default for plane
        cuts: a mesh's longest principal axis of its surface, or the sections' mean plane
        normal, signed with its largest component positive. Required for cylinder cuts.
    cut : Cut
        Plane cuts normal to the span axis, or cylinders about it.
    axis_point : sequence of 3 floats, optional
        A point of the axis, where span positions are measured from; default the origin.
    blade : mapping, optional
        Also compute each station's blade parameters: the keyword arguments of
        :func:`camberline.blade_parameters` (``axial``, ``pitch``), in the station's 2D frame (for
        cylinder cuts ``(1, 0)`` is the axial direction, the default).
    **fields
        Options given one by one, instead of or over ``options``.

    Returns
    -------
    CamberSurface

    Raises
    ------
    SurfaceError
        ``too_many_stations`` (more than :data:`camberline.STATIONS_RANGE` allows). Per-station
        problems are not raised: they are in ``CamberSurface.errors``.
    OptionError
        An option is out of range.
    ContourError
        ``parse_error``: a section is not a list of finite ``[x, y, z]`` points.

    Examples
    --------
    Three NACA 2412 sections, stacked along z with a chord tapering from 1 to 0.5:

    >>> import camberline
    >>> sections = [np.column_stack([camberline.naca("2412", 120) * c, np.full(120, z)])
    ...             for z, c in ((0.0, 1.0), (1.0, 0.75), (2.0, 0.5))]
    >>> surface = camberline.camber_surface(sections)
    >>> surface.stations.tolist(), np.round(surface.chord, 4).tolist()
    ([0.0, 1.0, 2.0], [1.0, 0.75, 0.5])
    >>> surface.camber.shape, np.round(surface.max_camber, 3).tolist()
    ((3, 101, 3), [0.02, 0.02, 0.02])
    """
    options = Options.given(options, **fields)
    found = cut_surface(source, stations=stations, span_axis=span_axis, cut=cut,
                        axis_point=axis_point)
    options = found.read(options)
    computed = [camber_station(outline, options, blade=blade) for outline in found.outlines]
    return assemble_surface(found, computed, n_points=options.n_points or DEFAULT_N_POINTS)


def cut_surface(
    source: trimesh.Trimesh | Sequence[np.ndarray],
    *,
    stations: int | Sequence[float] | None = None,
    span_axis: Sequence[float] | None = None,
    cut: Cut | str = Cut.PLANE,
    axis_point: Sequence[float] | None = None,
) -> SurfaceCut:
    """A wing or blade cut into its stations' 2D outlines: the first step of
    :func:`camber_surface`, whose parameters it takes (but the extraction's).

    Returns
    -------
    SurfaceCut

    Raises
    ------
    SurfaceError, OptionError, ContourError
        As :func:`camber_surface`; ``non_finite`` if the span positions overflow.

    Examples
    --------
    A box 4 long in z, cut at three stations: each outline is its 1 x 2 rectangle.

    >>> import trimesh
    >>> box = trimesh.creation.box(extents=(1.0, 2.0, 4.0))
    >>> found = cut_surface(box, stations=3, span_axis=(0.0, 0.0, 1.0))
    >>> np.round(found.stations, 3).tolist(), found.reference_axis.tolist()
    ([-1.333, 0.0, 1.333], [1.0, 0.0, 0.0])
    >>> [np.ptp(outline, axis=0).tolist() for outline in found.outlines]
    [[1.0, 2.0], [1.0, 2.0], [1.0, 2.0]]
    """
    try:
        cut = Cut(cut)
    except ValueError:
        raise OptionError(f"cut must be one of {', '.join(Cut)}") from None
    point = np.zeros(3) if axis_point is None else _vector(axis_point, "axis_point")
    if hasattr(source, "faces") and hasattr(source, "vertices"):
        vertices = np.asarray(source.vertices, dtype=float)
        faces = np.asarray(source.faces, dtype=np.int64).reshape(-1, 3)
        if len(faces) == 0:
            raise SurfaceError(ErrorCode.NOT_A_MESH, "the mesh has no triangles")
        reading = Outline.POLYGON
        axis = _axis(span_axis, cut, lambda: _principal_axis(vertices, faces))
        frame = _SpanFrame(cut, axis, point, _reference(axis))
        levels = _levels(stations, frame.field(vertices), cut)
        outlines = _mesh_outlines(vertices, faces, frame, levels)
    else:
        if stations is not None:
            raise OptionError("stations are the given sections; pass a mesh to choose them")
        points = [_section(points, i) for i, points in enumerate(source)]
        if not points:
            raise ContourError(ErrorCode.PARSE_ERROR, "no sections given")
        axis = _axis(span_axis, cut, lambda: _mean_normal(points))
        frame = _SpanFrame(cut, axis, point, _reference(axis))
        levels, outlines = _section_outlines(points, frame)
        reading = Outline.AUTO
    if not np.all(np.isfinite(levels)):  # finite coordinates, but past what a float squares
        raise ContourError(ErrorCode.NON_FINITE, "the span positions overflow: coordinates "
                           "too large")
    for array in (levels, frame.axis, frame.point, frame.across):
        array.flags.writeable = False
    return SurfaceCut(cut=cut, span_axis=frame.axis, axis_point=frame.point,
                      reference_axis=frame.across, stations=levels, outlines=tuple(outlines),
                      reading=reading)


def camber_station(outline: np.ndarray | CamberError, options: Options | None = None, /, *,
                   blade: Mapping[str, Any] | None = None,
                   admit: Callable[[GridPlan], None] | None = None,
                   **fields: Any) -> SurfaceStation:
    """One station of a :class:`SurfaceCut` through the 2D pipeline: the second step of
    :func:`camber_surface`, station by station.

    Parameters
    ----------
    outline : ndarray, shape (n, 2), or CamberError
        One of :attr:`SurfaceCut.outlines`.
    options : Options, optional
        How it is extracted (:func:`camberline.extract_camber`; read as the cut advises,
        :meth:`SurfaceCut.read`). ``n_points`` defaults to
        :data:`~camberline.DEFAULT_N_POINTS`, the chord fractions :func:`assemble_surface`
        keeps: an automatic count would be solved for, then resampled to them (on the
        benchmark's wing: 30 ms a station refining instead of 8, and within 0.5 % of the
        chord of the edges 2e-5 chord off the medial axis instead of 3e-6).
    blade : mapping, optional
        Also compute the blade parameters (see :func:`camber_surface`).
    admit : callable, optional
        As :func:`camberline.extract_camber`'s.
    **fields
        Options given one by one, instead of or over ``options``.

    Returns
    -------
    SurfaceStation
        The result, or why there is none: the cut's reason, or the 2D pipeline's refusal.

    Raises
    ------
    OptionError
        An option is out of range: no station could be computed with it.

    Examples
    --------
    >>> import camberline
    >>> station = camber_station(camberline.naca("2412", 120), blade={"pitch": 1.0})
    >>> round(station.section.max_camber, 3), round(station.blade.solidity, 2), station.error
    (0.02, 1.0, None)
    >>> camber_station(camberline.naca("2412")[:2]).error.code == "too_few_points"
    True
    """
    options = Options.given(options, **fields)
    if options.n_points is None:
        options = Options.given(options, n_points=DEFAULT_N_POINTS)
    if isinstance(outline, CamberError):
        return SurfaceStation(error=outline)
    try:
        result = extract_camber(outline, options, admit=admit)
    except OptionError:
        raise
    except CamberError as error:
        return SurfaceStation(error=error.with_traceback(None))
    return SurfaceStation(section=result,
                          blade=None if blade is None else blade_parameters(result, **blade))


def assemble_surface(cut: SurfaceCut, stations: Sequence[SurfaceStation], *,
                     n_points: int = DEFAULT_N_POINTS) -> CamberSurface:
    """The camber surface of a cut from its stations' results: the last step of
    :func:`camber_surface`.

    Parameters
    ----------
    cut : SurfaceCut
    stations : sequence of SurfaceStation
        One per station of the cut, in its order (:func:`camber_station` of each outline).
    n_points : int
        Camber points per station in 3D, at cosine-spaced chord fractions.

    Returns
    -------
    CamberSurface

    Examples
    --------
    The three steps, as :func:`camber_surface` runs them:

    >>> import camberline
    >>> sections = [np.column_stack([camberline.naca("2412", 120) * c, np.full(120, z)])
    ...             for z, c in ((0.0, 1.0), (1.0, 0.5))]
    >>> found = cut_surface(sections)
    >>> surface = assemble_surface(found, [camber_station(o) for o in found.outlines])
    >>> np.round(surface.chord, 4).tolist(), surface.camber.shape
    ([1.0, 0.5], (2, 101, 3))
    """
    if len(stations) != len(cut.stations):
        raise ValueError(f"{len(stations)} stations' results for a cut of "
                         f"{len(cut.stations)}")
    frame = _SpanFrame(cut.cut, cut.span_axis, cut.axis_point, cut.reference_axis)
    levels = cut.stations
    fractions = cosine_spacing(n_points)
    n = len(levels)
    flat = np.full((n, n_points, 2), np.nan)
    edges = np.full((n, 2, 2), np.nan)
    scalars = np.full((6, n), np.nan)
    for k, result in enumerate(station.section for station in stations):
        if result is None:
            continue
        # A refined line already sits at these fractions unless points were dropped.
        same = np.array_equal(result.chord_fraction, fractions)
        flat[k] = result.camber if same else sample_stations(result, fractions).camber
        edges[k] = result.leading_edge, result.trailing_edge
        scalars[:, k] = (result.chord, result.angle_deg, result.max_camber,
                         result.max_camber_at, result.max_thickness, result.max_thickness_at)
    camber = frame.space(flat, levels[:, None])
    leading, trailing = frame.space(edges, levels[:, None]).transpose(1, 0, 2)
    scalars.flags.writeable = False
    chord, twist, max_camber, max_camber_at, max_thickness, max_thickness_at = scalars
    # A cut sent from another process arrives with its arrays writeable again.
    for array in (camber, leading, trailing, levels, cut.span_axis, cut.axis_point,
                  cut.reference_axis):
        array.flags.writeable = False
    return CamberSurface(
        cut=cut.cut, span_axis=cut.span_axis, axis_point=cut.axis_point,
        reference_axis=cut.reference_axis, stations=levels,
        sections=tuple(station.section for station in stations),
        blades=tuple(station.blade for station in stations),
        errors=tuple(station.error for station in stations),
        camber=camber, leading_edge=leading, trailing_edge=trailing, chord=chord,
        twist_deg=twist, max_camber=max_camber, max_camber_at=max_camber_at,
        max_thickness=max_thickness, max_thickness_at=max_thickness_at)


def _vector(values: Sequence[float], name: str) -> np.ndarray:
    vector = np.array(values, dtype=float)
    if vector.shape != (3,) or not np.all(np.isfinite(vector)):
        raise OptionError(f"{name} must be three finite numbers")
    return vector


def _axis(span_axis: Sequence[float] | None, cut: Cut, default: Callable[[], np.ndarray]
          ) -> np.ndarray:
    if span_axis is None:
        if cut is Cut.CYLINDER:
            raise OptionError("a cylinder cut needs span_axis: the rotation axis")
        return default()
    axis = _vector(span_axis, "span_axis")
    length = float(np.linalg.norm(axis))
    if length == 0:
        raise OptionError("span_axis must not be zero")
    return axis / length


def _signed(direction: np.ndarray) -> np.ndarray:
    """The unit direction with its largest component positive: a reproducible sign."""
    direction = direction / np.linalg.norm(direction)
    return direction * np.sign(direction[np.argmax(np.abs(direction))])


def _principal_axis(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Direction of largest spread of the surface: its exact second moment of area, which
    unlike the solid's inertia needs no watertight mesh, and unlike the vertices' spread does
    not lean towards where the mesh is finest."""
    corners = vertices[faces]
    areas = 0.5 * np.linalg.norm(np.cross(corners[:, 1] - corners[:, 0],
                                          corners[:, 2] - corners[:, 0]), axis=1)
    mean = areas @ corners.mean(axis=1) / areas.sum()
    corners = corners - mean
    total = corners.sum(axis=1)
    # Over a triangle, the integral of x x^T is A / 12 (sum of p p^T + (sum p)(sum p)^T).
    moment = (np.einsum("f,fki,fkj->ij", areas, corners, corners)
              + np.einsum("f,fi,fj->ij", areas, total, total))
    return _signed(np.linalg.eigh(moment)[1][:, -1])


def _mean_normal(sections: list[np.ndarray]) -> np.ndarray:
    normals = np.array([np.linalg.svd(s - s.mean(axis=0), full_matrices=False)[2][-1]
                        for s in sections])
    normals *= np.sign(normals @ normals[0])[:, None]
    return _signed(normals.sum(axis=0))


def _reference(axis: np.ndarray) -> np.ndarray:
    """The coordinate axis least aligned with the span axis, made normal to it."""
    world = np.eye(3)[np.argmin(np.abs(axis))]
    across = world - (world @ axis) * axis
    return across / np.linalg.norm(across)


def _levels(stations: int | Sequence[float] | None, field: np.ndarray, cut: str) -> np.ndarray:
    """Span positions of the cuts, ascending."""
    stations = DEFAULT_STATIONS if stations is None else stations
    if np.ndim(stations) == 0:
        if isinstance(stations, bool) or not isinstance(stations, int | np.integer):
            raise OptionError("stations must be a count or a list of span positions")
        count = int(stations)
        if count < 1:
            raise OptionError("stations must be at least 1")
        _check_count(count)
        lo, hi = float(field.min()), float(field.max())
        return lo + (hi - lo) * (np.arange(count) + 0.5) / count
    levels = np.asarray(stations, dtype=float).reshape(-1)
    if len(levels) == 0 or not np.all(np.isfinite(levels)):
        raise OptionError("station positions must be finite numbers, at least one")
    _check_count(len(levels))
    if cut is Cut.CYLINDER and np.any(levels <= 0):
        raise OptionError("the stations of a cylinder cut are radii: positive numbers")
    return np.sort(levels)


def _check_count(count: int) -> None:
    if count > STATIONS_RANGE.hi:
        raise SurfaceError(ErrorCode.TOO_MANY_STATIONS,
                           f"{count} stations asked for, at most {STATIONS_RANGE.hi}")


def _section(points: np.ndarray, index: int) -> np.ndarray:
    points = np.asarray(points, dtype=float)
    if points.ndim != 2 or points.shape[1] != 3 or not np.all(np.isfinite(points)):
        raise ContourError(ErrorCode.PARSE_ERROR,
                           f"section {index}: points must be a list of finite [x, y, z]")
    if len(points) < 3:
        raise ContourError(ErrorCode.TOO_FEW_POINTS, f"section {index}: {len(points)} points")
    if np.abs(points).max() > _MAX_COORDINATE:  # squared in the plane fit, they overflow
        raise ContourError(ErrorCode.NON_FINITE,
                           f"section {index}: coordinates beyond {_MAX_COORDINATE:g} overflow")
    return points


def _section_outlines(sections: list[np.ndarray], frame: _SpanFrame
                      ) -> tuple[np.ndarray, list[np.ndarray | CamberError]]:
    """Station and 2D outline (or why not) of each given section, sorted by station."""
    fields = [frame.field(points) for points in sections]
    levels = np.array([field.mean() for field in fields])
    outlines: list[np.ndarray | CamberError] = []
    for points, field, level in zip(sections, fields, levels, strict=True):
        if np.ptp(field) > _ON_STATION * np.ptp(points, axis=0).max():
            code, where = ((ErrorCode.NOT_PLANAR, "in one plane normal to the span axis")
                           if frame.cut is Cut.PLANE else
                           (ErrorCode.NOT_ON_CYLINDER, "on one cylinder about the axis"))
            outlines.append(SurfaceError(code, f"the section at {level:.6g} does not lie "
                                         f"{where}"))
            continue
        flat = frame.flat(points)
        if frame.cut is Cut.CYLINDER:
            flat[:, 1] = level * _unwrap(flat[:, 1], np.zeros(1, dtype=np.int64))
        outlines.append(flat)
    order = np.argsort(levels, kind="stable")
    return levels[order], [outlines[i] for i in order]


def _unwrap(theta: np.ndarray, starts: np.ndarray) -> np.ndarray:
    """Angles of each group (``starts``: first index of each) made continuous about the
    group's mean direction, the mean in (-pi, pi]."""
    cos_sum = np.add.reduceat(np.cos(theta), starts)
    sin_sum = np.add.reduceat(np.sin(theta), starts)
    group = np.repeat(np.arange(len(starts)), np.diff(np.append(starts, len(theta))))
    mean = np.arctan2(sin_sum, cos_sum)[group]
    return mean + _wrap(theta - mean)


def _wrap(angle: np.ndarray) -> np.ndarray:
    return np.angle(np.exp(1j * angle))


@dataclass(frozen=True, eq=False)
class _Loops:
    """The cut's chains: node points in chain order, grouped by chain."""

    flat: np.ndarray  # (n, 2) 2D coordinates (cylinder: (axial, r * theta))
    starts: np.ndarray  # (c,) first node of each chain
    level: np.ndarray  # (c,) station index of each chain
    closed: np.ndarray  # (c,) every node of the chain has two neighbours
    area: np.ndarray  # (c,) enclosed area (closed chains)
    winding: np.ndarray  # (c,) turns about the axis (cylinder cuts)


def _mesh_outlines(vertices: np.ndarray, faces: np.ndarray, frame: _SpanFrame,
                   levels: np.ndarray) -> list[np.ndarray | CamberError]:
    """Each station's outline (the largest closed loop), or why there is none."""
    loops = _cut_loops(vertices, faces, frame, levels)
    ends = np.append(loops.starts[1:], len(loops.flat))
    by_chain = np.argsort(loops.level, kind="stable")
    by_level = np.searchsorted(loops.level[by_chain], np.arange(len(levels) + 1))
    outlines: list[np.ndarray | CamberError] = []
    for k, level in enumerate(levels):
        chains = by_chain[by_level[k] : by_level[k + 1]]
        where = f"the cut at {level:.6g}"
        if not loops.closed[chains].all():
            outlines.append(SurfaceError(
                ErrorCode.OPEN_SECTION, f"{where} runs into a hole or a non-manifold edge of "
                "the mesh: its outline is not closed"))
            continue
        if len(chains) == 0:
            outlines.append(SurfaceError(ErrorCode.NO_SECTION,
                                         f"{where} meets no part of the mesh"))
            continue
        if np.any(np.abs(loops.winding[chains]) > 0.5):
            outlines.append(SurfaceError(
                ErrorCode.ENCIRCLES_AXIS,
                f"{where} goes round the axis: it is not a blade section"))
            continue
        area = np.abs(loops.area[chains])
        largest = chains[np.argmax(area)]
        outlines_found = np.count_nonzero(area >= _STRAY_LOOP * area.max())
        if outlines_found > 1:
            outlines.append(SurfaceError(
                ErrorCode.SEVERAL_LOOPS, f"{where} gives {outlines_found} separate outlines; cut "
                "elsewhere or split the mesh"))
            continue
        outlines.append(_simplified(loops.flat[loops.starts[largest] : ends[largest]]))
    return outlines


def _simplified(loop: np.ndarray) -> np.ndarray:
    """The loop without the points that lie within :data:`_FACETS` of the line through their
    neighbours, listed back to its start (an outline that stops short reads as an open
    trailing edge)."""
    ring = shapely.LinearRing(loop)
    return np.asarray(shapely.simplify(ring, _FACETS * np.ptp(loop, axis=0).max()).coords)


def _cut_loops(vertices: np.ndarray, faces: np.ndarray, frame: _SpanFrame,
               levels: np.ndarray) -> _Loops:
    """The iso-contours ``field == level`` over the triangles, for every level at once.

    A vertex counts as above a level when its field is at least the level, so a triangle is
    crossed exactly when its vertices are on both sides, then through exactly two of its
    edges, even where a vertex lies on the cut.
    """
    faces = faces[(faces[:, 0] != faces[:, 1]) & (faces[:, 1] != faces[:, 2])
                  & (faces[:, 0] != faces[:, 2])]
    n_vertices = len(vertices)
    corners = np.sort(faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    edge_keys, face_edges = np.unique(corners[:, 0] * n_vertices + corners[:, 1],
                                      return_inverse=True)
    edges = np.column_stack(np.divmod(edge_keys, n_vertices))
    face_edges = face_edges.reshape(-1, 3)
    field = frame.field(vertices)
    edge_field = field[edges]
    low, high = edge_field.min(axis=1), edge_field.max(axis=1)

    # Nodes: (edge, level) for every level in (low, high], numbered level-major.
    node_edge, node_level = _crossed(low, high, levels)
    node_key = node_level * len(edges) + node_edge
    order = np.argsort(node_key)
    node_edge, node_level, node_key = node_edge[order], node_level[order], node_key[order]

    # Segments: each crossed triangle joins its two crossed edges.
    face_field = field[faces]
    crossed_face, face_level = _crossed(face_field.min(axis=1), face_field.max(axis=1), levels)
    candidates = face_edges[crossed_face]
    cut_value = levels[face_level][:, None]
    through = (low[candidates] < cut_value) & (cut_value <= high[candidates])
    ends = candidates[through].reshape(-1, 2)
    segments = np.searchsorted(node_key, ends + face_level[:, None] * len(edges))

    n_nodes = len(node_key)
    if n_nodes == 0:
        nothing = np.zeros(0)
        return _Loops(flat=np.zeros((0, 2)), starts=nothing.astype(np.int64),
                      level=nothing.astype(np.int64), closed=nothing.astype(bool),
                      area=nothing, winding=nothing)
    points = _crossing_points(frame, vertices[edges[node_edge]], field[edges[node_edge]],
                              levels[node_level])
    degree = np.bincount(segments.ravel(), minlength=n_nodes)

    # Depth-first from a root joined to every node walks each loop in order, loop by loop.
    root = n_nodes
    rows = np.concatenate([segments[:, 0], np.full(n_nodes, root)])
    cols = np.concatenate([segments[:, 1], np.arange(n_nodes)])
    graph = csr_matrix((np.ones(len(rows)), (rows, cols)), shape=(n_nodes + 1, n_nodes + 1))
    walk, parent = depth_first_order(graph, root, directed=False)
    walk = walk[1:]
    starts = np.flatnonzero(parent[walk] == root)
    closed = np.logical_and.reduceat(degree[walk] == 2, starts)
    chain_level = node_level[walk[starts]]

    flat = frame.flat(points[walk])
    following = np.arange(1, n_nodes + 1)
    following[np.append(starts[1:], n_nodes) - 1] = starts  # each loop closes on its start
    if frame.cut is Cut.CYLINDER:
        turn = _wrap(flat[following, 1] - flat[:, 1])
        winding = np.add.reduceat(turn, starts) / (2 * np.pi)
        flat[:, 1] = _unwrap(flat[:, 1], starts) * levels[node_level[walk]]
    else:
        winding = np.zeros(len(starts))
    x, y = flat[:, 0], flat[:, 1]
    cross = x * y[following] - x[following] * y
    area = 0.5 * np.add.reduceat(cross, starts)
    return _Loops(flat=flat, starts=starts, level=chain_level, closed=closed, area=area,
                  winding=winding)


def _crossed(low: np.ndarray, high: np.ndarray, levels: np.ndarray
             ) -> tuple[np.ndarray, np.ndarray]:
    """Pairs (item, level index) for every level in (low, high] of each item."""
    first = np.searchsorted(levels, low, side="right")
    count = np.searchsorted(levels, high, side="right") - first
    item, offset = group_offsets(count)
    return item, first[item] + offset


def _crossing_points(frame: _SpanFrame, ends: np.ndarray, field: np.ndarray,
                     level: np.ndarray) -> np.ndarray:
    """Where each edge (ends: (n, 2, 3), field at the ends: (n, 2)) meets its level, exactly:
    linear for planes, the root of a quadratic for cylinders."""
    swap = field[:, 0] > field[:, 1]  # from below to above
    start = np.where(swap[:, None], ends[:, 1], ends[:, 0])
    step = np.where(swap[:, None], ends[:, 0], ends[:, 1]) - start
    if frame.cut is Cut.PLANE:
        below, above = np.sort(field, axis=1).T
        t = (level - below) / (above - below)
    else:
        # |q0 + t dq|^2 = r^2 with q the parts normal to the axis: a t^2 + b t + c = 0 with
        # c < 0 <= a + b + c, so one root in (0, 1]; each branch avoids cancellation.
        q0 = start - frame.point
        q0 = q0 - (q0 @ frame.axis)[:, None] * frame.axis
        dq = step - (step @ frame.axis)[:, None] * frame.axis
        a = np.einsum("ij,ij->i", dq, dq)
        b = 2 * np.einsum("ij,ij->i", q0, dq)
        c = np.einsum("ij,ij->i", q0, q0) - level**2
        root = np.sqrt(b * b - 4 * a * c)
        with np.errstate(divide="ignore", invalid="ignore"):
            t = np.where(b >= 0, 2 * c / (-b - root), (root - b) / (2 * a))
    return start + np.clip(t, 0.0, 1.0)[:, None] * step
