"""The pipeline: coordinates in, mean camber line and section parameters out.

Stages follow TU Delft report 20-3 (contour -> oriented frame -> grid -> distance field ->
derivative -> ridge mask -> chain). The refined recipe then puts each camber point on the
exact outline's medial axis and continues the line to the leading and trailing edge;
``plain=True`` stops after the chain and reports the ridge cells as the paper does.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

import numpy as np
import shapely

from .chain import chain_points, stray_extent
from .contour import Contour, prepare_contour
from .distance import fast_marching, heat
from .edges import (
    EndKind,
    SectionEnd,
    TrailingEdge,
    farthest_vertex,
    le_radius,
    leading_edge,
    round_trailing_edge,
    section_ends,
    split_sides,
    trailing_edge,
)
from .errors import AnswerWarning, ContourError, ErrorCode, WarningCode
from .frame import Frame, OrientedBox, chord_frame, oriented_box
from .grid import Grid, GridPlan, cartesian_grid, grid_plan, inside_mask, signed_level_set
from .measured import estimate_noise, fit_outline, printed_scatter
from .options import (
    AUTO_RESOLUTION,
    N_POINTS_RANGE,
    Convention,
    InputKind,
    Method,
    Options,
    Outline,
)
from .outline import (
    Curve,
    find_corners,
    find_spikes,
    nearest_points,
    read_outline,
    restore_corners,
    thin_outline,
)
from .parameters import crest_rise, extremum
from .polyline import cyclic_shift, edge_lengths, signed_area
from .refine import chord_normal_points, medial_points, ridge_guess, until_straight
from .ridge import central_gradient, ridge_cells
from .spacing import cosine_spacing

__all__ = ["CamberResult", "Fields", "extract_camber", "plan_extraction"]

_CELLS_ACROSS = 8.0
"""Automatic resolution puts this many cells across the section's mean thickness."""
_MIN_CHAIN_CELLS = 4
_OVERHANG = 0.05
"""A cloud's outline reaching farther than this share of the chord ahead of the leading edge
or behind the trailing edge holds another body (see :func:`_refuse_overhang`)."""
_STRAY_RIDGE = 2.5
"""A cloud's ridge apart from its chain longer than this many of the section's largest
inscribed radii is another body's (see :func:`_refuse_stray_ridge`)."""
_NO_CHORD_THICKNESS = 0.85
"""An outline whose largest inscribed circle spans more than this share of its length has no
chord (NACA 0080, 80 % thick, has one)."""
_OPENING_EDGES = 3.0
"""An open input's closing edge this many times longer than the median edge is an opening,
not the last edge of a ring given without its closing vertex..."""
_OPENING_THICKNESS = 1.2
"""...and one wider than this many times the section's thickness is no trailing edge."""
_NOSE_POINTS = 3
"""Fewer outline points than this within a nose radius of the leading edge: a sparse nose."""
_BLUNT_NOSE = 0.03
"""Chords: a nose radius the points do not pin down, read from a circle, is flagged past this
(a circle over half a radius of arc reads NACA noses from 30 % thick on 3.5-14 % small: their
curvature falls off on the chord's scale, which a large radius spans)..."""
_COARSE_DIGITS = 1e-3
"""...and one whose points are rounded by their printed digits by more than this share of
its radius (NACA 0004 from 500 points at 5 decimals: its circle 3.2 % large; eight of the
UIUC sample's files, printed to four decimals or with small noses), or are exact (too sparse
for the series: NACA 23012 from 53 points, its circle 3.6 % small). Measured points are
flagged as such (``noisy_outline``)."""
_BLUNT_CORNER = np.radians(45.0)
"""A corner nose this blunt (included angle) is likelier a round nose sampled too sparsely."""
_READINGS_TOLERANCE = 5e-4
"""Chords: the smooth and polygon readings' lines may differ by this much unflagged (five
times the accuracy goal: files of 60 points differ by 1e-4 routinely, a sagitta's worth)."""
_READINGS_REACH = 0.75
"""A point's medial feet on either reading lie within this many of its thicknesses (half of
it, the inscribed radius, widened by half for the readings' own distance)."""
_APART_SHARE = 0.25
"""Readings of the outline closer than this share of :data:`_READINGS_TOLERANCE` have lines
closer than that tolerance: distances to two curves differ by at most the curves' distance
near the feet, so each reading's ``d_a - d_b`` is within twice that of the other's along a
station's line, and where it grows along the line at least half as fast as the distance
does (sides within 75 degrees of the chord), the lines' points are within four times it."""
_STRAY_MARGIN = 1.1
"""A thinned outline's polygon strays from its smooth reading by this much more than at its
edges' middles, where :func:`camberline.outline.thin_outline` measures it."""
_WAIST = 0.25
"""A cloud's outline thinner than this share of the thickness on both sides of it pinches
between two lobes (see :func:`_refuse_waist`)..."""
_WAIST_LOBE = 0.1
"""...each lobe at least this share of the section's thickness: a slat or a flap is a sixth
to a third as thick as the main element it may be joined to, where a section's own thickness
only falls towards its ends."""
_TE_GAP_WARNING = 0.5
"""A trailing-edge gap over this share of the max thickness is flagged."""
_CAP_MARGIN_CELLS = 3
"""The ridge chain stops a cell or two short of the section's ends: an end's cap reaches
this many cells farther."""
_THIN_ABOVE = 500
"""Outlines of more points than this are read through as few of them as keep the smooth
reading (:func:`camberline.outline.thin_outline`): scans and re-panelled sections..."""
_THIN_TOLERANCE = 1e-8
"""...within this distance (normalised frame: section length 1) of every point..."""
_THIN_STRAY = 0.25 * _APART_SHARE * _READINGS_TOLERANCE / _STRAY_MARGIN
"""...when their polygon strays less than this from the smooth reading: readings that
:func:`_loose_pieces` lets pass unsolved on a chord of a quarter of the section's length."""
_EXACT_SCATTER = 1e-9
"""A fit asked of exact points is fitted with at least this scatter (normalised frame)."""
_FIRST_STATIONS = 65
"""Cosine stations solved first when the count is automatic; more are added where needed."""
_CREST_RISE = 1e-6
"""Chords: a smooth crest whose parabola through its three best samples rises less above
the best is read off them (on the sample's files, within a twentieth of that); any other
gets stations of its own..."""
_CREST_STATIONS = 7
_CREST_ROUNDS = 2
"""...solved between its neighbours, in each round that reads the section's parameters: two
rounds of seven narrow a crest to a hundredth of the stations' spacing."""


@dataclass(frozen=True, eq=False)
class Fields:
    """What the grid stages computed, kept for pictures.

    Attributes
    ----------
    grid : Grid
    distance : ndarray, shape (ny, nx)
        Distance to the contour in grid-frame units, positive inside (fmm: negative on the
        cells next to the contour outside, one cell's width farther out, where it is not
        marched; heat: zero outside).
    gradient : ndarray, shape (2, ny, nx)
        Central-difference derivative ``(d/dx, d/dy)``.
    ridge_mask : ndarray of bool, shape (ny, nx)
    ridge : ndarray, shape (k, 2)
        The longest ridge chain, grid frame, leading edge end first.
    """

    grid: Grid
    distance: np.ndarray
    gradient: np.ndarray
    ridge_mask: np.ndarray
    ridge: np.ndarray


@dataclass(frozen=True, eq=False)
class CamberResult:
    """Mean camber line (medial axis) of an airfoil and its section parameters.

    Lengths in ``camber``, ``leading_edge``, ``trailing_edge``, ``contour`` and ``chord`` are
    in the input's units and coordinates; every other length is a fraction of the chord.

    Attributes
    ----------
    camber : ndarray, shape (m, 2)
        Leading edge -> trailing edge.
    chord_fraction : ndarray, shape (m,)
        Each camber point's position along the chord (0 at the leading edge, 1 at the
        trailing edge).
    thickness : ndarray, shape (m,)
        Local thickness at each camber point: twice the inscribed circle's radius.
    leading_edge, trailing_edge : ndarray, shape (2,)
    chord : float
    angle_deg : float
        Direction of the chord, leading -> trailing edge, against +x.
    max_camber, max_camber_at : float
        Largest distance of the camber line from the chord, signed (positive on the left of
        the leading -> trailing edge direction: upwards for an airfoil drawn nose left), and
        where it occurs.
    max_thickness, max_thickness_at : float
        Largest thickness (twice the largest inscribed radius) and where it occurs.
    le_radius : float
        Radius of the osculating circle at the leading edge: of the nose series (each side
        ``+-a sqrt(x)`` and powers of ``sqrt(x)``) fitted to the outline's points round it
        where they pin it down, else of the circle fitted to the smooth reading within half
        a nose radius of arc, flagged (``uncertain_le_radius``) where that may be several
        per cent off (see :func:`camberline.edges.le_radius`).
    te_thickness : float
        Trailing-edge gap: the distance between the corners of a blunt or open trailing
        edge (0 for a sharp edge).
    contour : ndarray, shape (n, 2)
        The outline used, counter-clockwise, closing vertex not repeated.
    input_kind : InputKind
    points_used : int
        Distinct outline points.
    method : Method
    resolution : int
        Grid cells along the section's oriented box.
    plain : bool
        The paper's plain recipe: cell-snapped mask, ridge cells, no refinement.
    convention : Convention
    fields : Fields or None
        The grid stages' arrays, for pictures; None in a result :meth:`without_fields`.
    warnings : tuple of AnswerWarning
        What looks wrong in this answer (code and detail): a spike, a sparse nose, a very
        large trailing-edge gap, readings of the points that disagree, points read as a fit
        because they scatter (``noisy_outline``).
    outline : Outline
        How the points were read (the plain recipe reads a polygon; the automatic reading
        smooth or fit).
    timings_ms : Mapping of str to float
        Wall time per stage.
    noise : float
        The points' estimated scatter about the section (standard deviation, fraction of the
        chord) where they were read as measured (a fit), else 0.
    """

    camber: np.ndarray
    chord_fraction: np.ndarray
    thickness: np.ndarray
    leading_edge: np.ndarray
    trailing_edge: np.ndarray
    chord: float
    angle_deg: float
    max_camber: float
    max_camber_at: float
    max_thickness: float
    max_thickness_at: float
    le_radius: float
    te_thickness: float
    contour: np.ndarray
    input_kind: InputKind
    points_used: int
    method: Method
    resolution: int
    plain: bool
    convention: Convention
    fields: Fields | None
    warnings: tuple[AnswerWarning, ...]
    outline: Outline
    timings_ms: Mapping[str, float]
    noise: float = 0.0

    def without_fields(self) -> CamberResult:
        """The same result without its grid arrays: small enough to keep many of or to send
        to another process (the arrays are megabytes at fine resolutions).

        Examples
        --------
        >>> import pickle, camberline
        >>> result = camberline.extract_camber(camberline.naca("4412"))
        >>> light = pickle.loads(pickle.dumps(result.without_fields()))
        >>> light.fields is None, light.max_camber == result.max_camber
        (True, True)
        >>> dict(light.timings_ms) == dict(result.timings_ms), type(light.timings_ms).__name__
        (True, 'mappingproxy')
        """
        return dataclasses.replace(self, fields=None)

    def __getstate__(self) -> dict[str, object]:
        # The timings are a read-only view, which does not pickle: they travel as a dict.
        return {**self.__dict__, "timings_ms": dict(self.timings_ms)}

    def __setstate__(self, state: dict[str, object]) -> None:
        self.__dict__.update(state, timings_ms=MappingProxyType(state["timings_ms"]))


class _Stopwatch:
    def __init__(self) -> None:
        self.laps: dict[str, float] = {}
        self._last = time.perf_counter()

    def lap(self, stage: str) -> None:
        now = time.perf_counter()
        self.laps[stage] = self.laps.get(stage, 0.0) + 1e3 * (now - self._last)
        self._last = now


@dataclass(frozen=True)
class _Solver:
    """A distance-field method: the level set it starts from, and the solver itself."""

    level_set: Callable[[Grid, np.ndarray, np.ndarray], np.ndarray]
    """``(grid, ring, inside) -> phi``: what the solver reads the outline from."""
    distance: Callable[[np.ndarray, float], np.ndarray]
    """``(phi, spacing) -> distance``, positive inside."""


def _cell_mask(grid: Grid, ring: np.ndarray, inside: np.ndarray) -> np.ndarray:
    return np.where(inside, 1.0, -1.0)  # the paper's +-1 mask: the interface snapped to cells


def _inside(grid: Grid, ring: np.ndarray, inside: np.ndarray) -> np.ndarray:
    return inside


_SOLVERS: Mapping[tuple[Method, bool], _Solver] = MappingProxyType({
    # (method, plain): the refined recipe gives fast marching the exact sub-cell interface.
    (Method.FMM, False): _Solver(signed_level_set, fast_marching),
    (Method.FMM, True): _Solver(_cell_mask, fast_marching),
    (Method.HEAT, False): _Solver(_inside, heat),
    (Method.HEAT, True): _Solver(_inside, heat),
})


@dataclass(frozen=True, eq=False)
class _Ridge:
    """What the grid stages found: the ridge chain and the fields it came from."""

    oriented: Frame
    """Oriented-box frame -> normalised frame."""
    cells: int
    """Grid cells along the oriented box."""
    fields: Fields
    points: np.ndarray
    """The chain, normalised frame, leading edge end first."""
    distance: np.ndarray
    """Distance-field value at each chain point, oriented-box units."""

    @property
    def radius(self) -> np.ndarray:
        """Inscribed radius at each chain point, normalised frame."""
        return self.distance * self.oriented.scale

    @property
    def spacing(self) -> float:
        """Grid cell, normalised frame."""
        return self.fields.grid.spacing * self.oriented.scale


@dataclass(frozen=True, eq=False)
class _Line:
    """A camber line in the chord frame (leading edge at 0, trailing edge at (1, 0))."""

    chord: Frame
    """Chord frame -> normalised frame."""
    points: np.ndarray
    thickness: np.ndarray
    le_radius: float
    """Outline units (normalised frame)."""
    te_thickness: float
    """Fraction of the chord."""
    warnings: tuple[AnswerWarning, ...] = ()
    measured: tuple[np.ndarray, np.ndarray] | None = None
    """The points and thickness the section's parameters are read off, where they are not
    ``points`` and ``thickness``: the line solved to its tolerance with more stations round
    its crests (:func:`_crests`)."""

    @property
    def parameters(self) -> tuple[float, float, float, float]:
        """Max camber and where, max thickness and where (fractions of the chord)."""
        points, thickness = self.measured or (self.points, self.thickness)
        return (*extremum(points[:, 0], points[:, 1], signed=True),
                *extremum(points[:, 0], thickness, signed=False))


def _auto_resolution(ring: np.ndarray) -> int:
    """Cells along the box so that the mean thickness spans :data:`_CELLS_ACROSS` cells,
    within :data:`camberline.AUTO_RESOLUTION`.

    Parameters
    ----------
    ring : ndarray, shape (n, 2)
        Outline in the oriented frame (box length 1), so that its area is its mean thickness.

    Returns
    -------
    int

    Examples
    --------
    >>> def strip(thickness):
    ...     return np.array([[0.0, 0.0], [1.0, 0.0], [1.0, thickness], [0.0, thickness]])
    >>> _auto_resolution(strip(0.01)), _auto_resolution(strip(0.1)), _auto_resolution(strip(1e-3))
    (800, 128, 1024)
    """
    mean_thickness = signed_area(ring)  # counter-clockwise; the box has length 1
    cells = float(np.ceil(_CELLS_ACROSS / mean_thickness))
    return int(min(max(cells, AUTO_RESOLUTION.lo), AUTO_RESOLUTION.hi))  # np.clip: 10 us more


def extract_camber(
    points: np.ndarray,
    options: Options | None = None,
    *,
    admit: Callable[[GridPlan], None] | None = None,
    **fields: Any,
) -> CamberResult:
    """Mean camber line of an airfoil by the distance-field method.

    Parameters
    ----------
    points : array_like, shape (n, 2)
        Outline points: ordered (either direction, any start, closed or open trailing edge)
        or an unordered cloud.
    options : Options, optional
        How to extract it (:class:`camberline.Options`): the distance field's ``method``
        (fast marching, or the heat equation of the report's Alg. 3), its ``resolution``,
        the ``plain`` recipe (a +-1 mask snapped to cells, the ridge cells' centres as the
        camber line, no refinement and no extension to the edges), ``n_points`` (cosine
        stations, both edges included; ignored by the plain recipe, which returns one point
        per ridge cell), the ``convention`` (``"medial"``: equidistant points, thickness
        twice the inscribed radius; ``"chord-normal"``: the midpoints of the outline's cuts
        normal to the chord, as XFOIL and AeroSandbox report them; both share the edges found
        from the ridge) and how the ``outline``'s points are read. Default: the defaults.
    admit : callable, optional
        Called with the :class:`~camberline.grid.GridPlan` once the grid is laid out, before any
        field is computed on it; whatever it raises (a refusal by cost, say) propagates.
    **fields
        Options given one by one, instead of or over ``options``: ``method="heat"``.

    Returns
    -------
    CamberResult

    Raises
    ------
    ContourError
        The points are not one simple closed outline (see :func:`camberline.prepare_contour`), or
        ``unresolved``: the grid holds no ridge (raise ``resolution``).
    OptionError
        An option is out of range.

    Examples
    --------
    >>> import camberline
    >>> result = camberline.extract_camber(camberline.naca("4412"))
    >>> round(result.max_camber, 3), round(result.max_camber_at, 1)
    (0.04, 0.4)
    >>> round(result.max_thickness, 2), result.method
    (0.12, <Method.FMM: 'fmm'>)
    """
    options = Options.given(options, **fields)
    method, resolution, plain = options.method, options.resolution, options.plain
    n_points, convention = options.n_points, options.convention
    watch = _Stopwatch()
    contour = prepare_contour(points)
    points_used = len(contour.ring)
    contour, outline, noise, reading = _read_points(contour, options.outline, plain)
    if outline is not Outline.POLYGON and not plain:
        contour = dataclasses.replace(contour, ring=restore_corners(contour.ring))
    kept = None
    if outline is Outline.SMOOTH and not plain and len(contour.ring) > _THIN_ABOVE:
        kept = thin_outline(contour.ring, _THIN_TOLERANCE, _THIN_STRAY)
    ring = contour.ring if kept is None else contour.ring[kept]
    watch.lap("contour")
    ridge = _distance_ridge(ring, contour.frame, method, resolution, plain, admit, watch)
    if contour.kind is InputKind.POINT_CLOUD:
        _refuse_stray_ridge(ridge.fields)
    corners = find_corners(ring)
    nose, tail = section_ends(ring, corners, ridge.points, ridge.radius,
                              _CAP_MARGIN_CELLS * ridge.spacing)
    ridge = _nose_first(ridge, nose)
    if kept is None:
        te = whole_te = trailing_edge(ring, tail)
    else:
        kept, nose, te, whole_te = _thinned_ends(contour.ring, kept, nose, tail)
        ring = contour.ring[kept]
    nose_base = None
    if nose.kind is EndKind.BASE:
        nose_base = nose.corners if kept is None else (int(kept[nose.corners[0]]),
                                                       int(kept[nose.corners[1]]))
    _check_whole(contour, whole_te, ridge, nose_base)
    if plain:
        line = _plain_line(ring, te, ridge, watch)
    else:
        curve = read_outline(ring, outline, corners if kept is None else None)
        if outline is Outline.FIT:  # edge circles drawn through the points, within their scatter
            curve = dataclasses.replace(curve, scatter=noise)
        # A thinned outline's polygon strays too little from its smooth reading for their
        # lines to differ: the readings are not compared.
        line = _refined_line(curve, nose, round_trailing_edge(curve, tail, te), ridge,
                             n_points, convention, watch, contour, noise,
                             outline_points=None if kept is None else contour.ring)

    if contour.kind is InputKind.POINT_CLOUD:
        _refuse_waist(line)
        _refuse_overhang(line, ring)
    to_input = contour.frame.then(line.chord)
    camber_c = line.points
    max_camber, max_camber_at, max_thickness, max_thickness_at = line.parameters
    notes = [*_spikes(contour), *line.warnings]
    noise_c = noise / line.chord.scale
    if reading is Outline.FIT:
        notes.append(AnswerWarning(WarningCode.NOISY_OUTLINE, (
            f"the points scatter about a smooth section by {noise_c:.1e} chord (estimated "
            "standard deviation): the outline is a penalised least-squares fit through them, "
            "its corners kept")))
    if line.te_thickness > _TE_GAP_WARNING * max_thickness:
        notes.append(AnswerWarning(WarningCode.LARGE_TE_GAP, (
            f"the trailing edge is {line.te_thickness:.3f} chord wide, "
            f"{line.te_thickness / max_thickness:.0%} of the max thickness")))
    watch.lap("parameters")
    return CamberResult(
        camber=_frozen(to_input.to_input(camber_c)),
        chord_fraction=_frozen(camber_c[:, 0]),
        thickness=_frozen(line.thickness),
        leading_edge=_frozen(to_input.to_input(np.zeros(2))),
        trailing_edge=_frozen(to_input.to_input(np.array([1.0, 0.0]))),
        chord=float(to_input.scale),
        angle_deg=to_input.angle_deg,
        max_camber=max_camber,
        max_camber_at=max_camber_at,
        max_thickness=max_thickness,
        max_thickness_at=max_thickness_at,
        le_radius=line.le_radius / line.chord.scale,
        te_thickness=line.te_thickness,
        contour=_frozen(contour.frame.to_input(contour.ring)),
        input_kind=contour.kind,
        points_used=points_used,
        method=method,
        resolution=ridge.cells,
        plain=plain,
        convention=convention,
        fields=ridge.fields,
        warnings=tuple(notes),
        outline=Outline.POLYGON if plain else reading,
        timings_ms=MappingProxyType(watch.laps),
        noise=float(noise_c),
    )


def plan_extraction(points: np.ndarray, options: Options | None = None, **fields: Any
                    ) -> GridPlan:
    """The grid an extraction of ``points`` would lay out, before any field is computed:
    what :func:`extract_camber` hands its ``admit``, to weigh many computations' cost at
    once (a surface's stations, say). An outline of many points may be read through fewer
    (the plan then counts them all: its cost is over-estimated, never under).

    Parameters
    ----------
    points, options, **fields
        As :func:`extract_camber` takes them.

    Returns
    -------
    GridPlan

    Raises
    ------
    ContourError, OptionError
        As :func:`extract_camber` would, before its grid.

    Examples
    --------
    >>> import camberline
    >>> plan = plan_extraction(camberline.naca("0012", 120), resolution=200)
    >>> plan.resolution, plan.shape
    (200, (31, 208))
    """
    options = Options.given(options, **fields)
    contour = prepare_contour(points)
    _, ring_g, cells, grid = _laid_grid(contour.ring, contour.frame, options.resolution)
    return grid_plan(grid, ring_g, cells)


def _laid_grid(ring: np.ndarray, normalised: Frame, resolution: int | None
               ) -> tuple[OrientedBox, np.ndarray, int, Grid]:
    """The oriented box of a ring (normalised frame), the ring in it, and the grid laid over
    it at ``resolution`` cells along it (or as many as its thickness asks for)."""
    box = oriented_box(ring)
    ring_g = box.frame.to_local(ring)
    cells = resolution if resolution is not None else _auto_resolution(ring_g)
    return box, ring_g, cells, cartesian_grid(ring_g, cells, normalised.then(box.frame))


def _read_points(contour: Contour, asked: Outline | None, plain: bool
                 ) -> tuple[Contour, Outline, float, Outline]:
    """How the points are read: the contour the rest reads (a fit's, for measured points),
    the curve's reading of it, the points' scatter (normalised frame; 0 unless they are read
    as a fit) and the reading reported. The automatic reading fits the points that scatter
    as measured ones do (:attr:`Contour.noise`) and reads the others smooth; a polygon that
    crosses itself within the scatter has no other reading than the fit."""
    if asked in (None, Outline.AUTO):
        asked = Outline.FIT if contour.noise > 0 and not plain else Outline.SMOOTH
    if (plain or asked is not Outline.FIT) and contour.crossing:
        raise ContourError(ErrorCode.SELF_INTERSECTING, (
            "the outline crosses itself within the points' scatter "
            f"({contour.noise:.1e} of its extent): read them as measured points, outline "
            "'auto' or 'fit'"))
    if asked is not Outline.FIT or plain:
        return contour, asked, 0.0, asked
    noise = contour.noise or estimate_noise(contour.ring)
    cloud = contour.kind is InputKind.POINT_CLOUD
    fitted = fit_outline(contour.ring, max(noise, _EXACT_SCATTER),
                         None if cloud else contour.open_gap)
    if not shapely.Polygon(fitted).is_valid:
        raise ContourError(ErrorCode.SELF_INTERSECTING, (
            "the fit through the points crosses itself: they do not scatter about one "
            "simple outline"))
    return dataclasses.replace(contour, ring=fitted), Outline.FIT, noise, Outline.FIT


def _distance_ridge(ring: np.ndarray, normalised: Frame, method: Method,
                    resolution: int | None, plain: bool,
                    admit: Callable[[GridPlan], None] | None, watch: _Stopwatch) -> _Ridge:
    """The report's grid stages: oriented frame, mesh, distance field, ridge, longest chain."""
    box, ring_g, cells, grid = _laid_grid(ring, normalised, resolution)
    oriented = box.frame
    watch.lap("frame")
    if admit is not None:
        admit(grid_plan(grid, ring_g, cells))
    inside = inside_mask(grid, ring_g)
    if not inside.any():
        raise _unresolved(cells)
    solver = _SOLVERS[method, plain]
    phi = solver.level_set(grid, ring_g, inside)
    watch.lap("grid")
    distance = solver.distance(phi, grid.spacing)
    watch.lap("distance")
    # Against the oriented box, whatever the grid's frame (a square's diameter is longer).
    thickness = 2.0 * float(distance.max()) / box.length
    if thickness > _NO_CHORD_THICKNESS:
        raise ContourError(
            ErrorCode.NO_CHORD,
            f"the outline is {thickness:.0%} as thick as it is long: it has no "
            "chord (a circle, a square or another shape without a leading and a trailing edge)",
        )

    gradient = central_gradient(distance, grid.spacing)
    mask, offset = ridge_cells(gradient, inside, subcell=not plain)
    watch.lap("ridge")

    chain, chain_distance = chain_points(grid, distance, mask, offset)
    if len(chain) < _MIN_CHAIN_CELLS:
        raise _unresolved(cells)
    watch.lap("chain")
    fields = Fields(grid=grid, distance=distance, gradient=gradient, ridge_mask=mask,
                    ridge=chain)
    return _Ridge(oriented=oriented, cells=cells, fields=fields,
                  points=oriented.to_input(chain), distance=chain_distance)


def _nose_first(ridge: _Ridge, nose: SectionEnd) -> _Ridge:
    """The ridge chain ordered from the nose, its fields frozen."""
    if np.array_equal(nose.point, ridge.points[-1]):
        chain = ridge.fields.ridge[::-1].copy()
        fields = dataclasses.replace(ridge.fields, ridge=chain)
        ridge = dataclasses.replace(ridge, fields=fields, points=ridge.points[::-1],
                                    distance=ridge.distance[::-1])
    _freeze_fields(ridge.fields)
    return ridge


def _plain_line(ring: np.ndarray, te: TrailingEdge, ridge: _Ridge,
                watch: _Stopwatch) -> _Line:
    """The paper's answer: the ridge cells themselves, thickness from the grid's distance;
    the leading edge is the vertex farthest from the trailing edge."""
    leading = farthest_vertex(ring, te.point, te.corners)
    chord = chord_frame(ring[leading], te.point)
    polygon = read_outline(ring, Outline.POLYGON)
    nose, _, _ = le_radius(polygon, float(polygon.knots[leading]))  # at the vertex's parameter
    watch.lap("edges")
    thickness = 2.0 * ridge.distance * ridge.oriented.scale / chord.scale
    line = _Line(chord=chord, points=chord.to_local(ridge.points), thickness=thickness,
                 le_radius=nose, te_thickness=_gap(chord.to_local(ring), te.corners))
    watch.lap("refine")
    return line


def _refined_line(curve: Curve, nose_end: SectionEnd, te: TrailingEdge, ridge: _Ridge,
                  n_points: int | None, convention: Convention, watch: _Stopwatch,
                  contour: Contour, noise: float, outline_points: np.ndarray | None = None
                  ) -> _Line:
    """Camber points with the edges, as many as keep the polyline on the line to
    :data:`camberline.refine.LINE_TOLERANCE` (or ``n_points`` cosine stations): equidistant from
    both sides (medial), or midway across the outline on each chord normal (chord-normal).
    ``contour``, ``noise``: the points read and their scatter as a fit reads it (normalised
    frame). ``outline_points``: all the outline's points, when ``curve`` was read through
    fewer of them (:func:`camberline.outline.thin_outline`); the readings are then not
    compared."""
    ring = curve.vertices
    nose, _, leading = leading_edge(curve, nose_end, te, ridge.points)
    chord = chord_frame(leading, te.point)
    notes = []
    radius = 0.0
    if nose_end.kind is EndKind.ROUND:
        # Points read smooth on request keep the scatter estimated.
        digits = printed_scatter(contour.step)
        scatter = noise if curve.reading is Outline.FIT else max(contour.noise, digits)
        radius, nose_points, pinned = le_radius(curve, nose[0], scatter)
        if nose_points < _NOSE_POINTS and outline_points is not None:
            nose_points = int(np.sum(np.hypot(*(outline_points - leading).T) <= radius))
        if nose_points < _NOSE_POINTS:
            notes.append(AnswerWarning(WarningCode.SPARSE_NOSE, (
                f"{nose_points} of the outline's points within a nose radius of the leading "
                f"edge (fewer than {_NOSE_POINTS}): the leading-edge radius, "
                f"{radius / chord.scale:.4f} chord, is the spline's between them")))
        elif not pinned:
            notes.extend(_circle_radius(radius / chord.scale, scatter / chord.scale,
                                        digits / chord.scale, curve.reading))
    elif nose_end.kind is EndKind.SHARP and nose_end.angle >= _BLUNT_CORNER:
        notes.append(AnswerWarning(WarningCode.SPARSE_NOSE, (
            f"the nose is one point where the outline turns by "
            f"{180 - np.degrees(nose_end.angle):.0f} degrees: read as a corner (leading-edge "
            "radius 0); a round nose needs more points round it")))
    watch.lap("edges")

    ring_c = chord.to_local(ring)
    ridge_c = chord.to_local(ridge.points)
    te_thickness = _gap(ring_c, te.corners)
    if convention is Convention.MEDIAL:
        sides = split_sides(curve.moved(chord), nose, te)

        def measure(xs: np.ndarray, guess: np.ndarray, enough: np.ndarray
                    ) -> tuple[np.ndarray, np.ndarray]:
            medial = medial_points(xs, guess, ring_c, *sides, enough)
            return medial.y, 2.0 * medial.radius
    else:

        def measure(xs: np.ndarray, guess: np.ndarray, enough: np.ndarray
                    ) -> tuple[np.ndarray, np.ndarray]:
            return chord_normal_points(xs, guess, ring_c)  # exact at once

    def solve(xs: np.ndarray, guess: np.ndarray | None, enough: np.ndarray
              ) -> tuple[np.ndarray, np.ndarray]:
        return measure(xs, ridge_guess(ridge_c, xs) if guess is None else guess, enough)

    # A square nose is as thick as its base, as a blunt trailing edge is.
    le_thickness = _gap(ring_c, nose_end.corners) if nose_end.kind is EndKind.BASE else 0.0
    ends = (np.array([0.0, 0.0, le_thickness]), np.array([1.0, 0.0, te_thickness]))
    # As many stations as keep the line straight, from a first cosine set: what the
    # section's parameters are read off, whatever count is asked for (a few points would
    # miss its crests).
    x, height, thickness = until_straight(solve, cosine_spacing(_FIRST_STATIONS)[1:-1], ends,
                                          N_POINTS_RANGE.hi)
    points = np.column_stack([x, height])
    if (outline_points is None and convention is Convention.MEDIAL
            and curve.reading is Outline.SMOOTH):
        notes.extend(_readings_disagree(curve, nose, te, chord, points, thickness))
    # The medial line of a smooth reading is smooth at its crests, which a parabola reads to
    # far less than its rise; a polygon's, and every chord-normal cut, may crest at a kink.
    smooth = convention is Convention.MEDIAL and curve.reading is Outline.SMOOTH
    measured = _crests(solve, x, height, thickness, _CREST_RISE if smooth else 0.0)
    if n_points is not None:  # the points asked for, each solved at its station
        x, height, thickness = until_straight(solve, cosine_spacing(n_points)[1:-1], ends,
                                              n_points)
        points = np.column_stack([x, height])
    watch.lap("refine")
    return _Line(chord=chord, points=points, thickness=thickness, le_radius=radius,
                 te_thickness=te_thickness, warnings=tuple(notes), measured=measured)


def _circle_radius(radius: float, scatter: float, digits: float, reading: Outline
                   ) -> list[AnswerWarning]:
    """The warning on a nose radius read from a circle (the points did not pin its series
    down), all in chords, where that may be several per cent off: a blunt nose, exact points
    (too sparse), or printed digits coarse beside it. A polygon's radius is its vertices'
    circle, never pinned: flagged where blunt only."""
    smooth = reading is not Outline.POLYGON
    if radius > _BLUNT_NOSE:
        why = f"a nose over {_BLUNT_NOSE:.0%} of the chord departs from it there"
    elif smooth and scatter == 0:
        why = "exact points, too few round the nose for its series"
    elif smooth and digits > _COARSE_DIGITS * radius:
        why = (f"the points' printed digits round them by {digits:.1e} chord, over "
               f"{_COARSE_DIGITS:.1%} of it")
    else:
        return []
    return [AnswerWarning(WarningCode.UNCERTAIN_LE_RADIUS, (
        f"the points do not pin the nose's osculating circle down: the leading-edge radius, "
        f"{radius:.4f} chord, is a circle's fitted over half a radius of arc ({why}), and "
        "may be several per cent off"))]


def _crests(solve: Callable[[np.ndarray, np.ndarray | None, np.ndarray],
                             tuple[np.ndarray, np.ndarray]],
            x: np.ndarray, height: np.ndarray, thickness: np.ndarray, rise: float
            ) -> tuple[np.ndarray, np.ndarray]:
    """The line's points and thickness with more stations round the crests of its height and
    thickness, each solved: what the section's parameters are read off. The line's
    stations keep its height straight, not its thickness: a thick symmetric section's first
    stations leave its thickness's crest so far apart that the parabola through the
    thickest three overshoots it. :data:`_CREST_ROUNDS` rounds of :data:`_CREST_STATIONS`
    between the crests' neighbours put them within the line's tolerance. A crest whose
    parabola rises ``rise`` or less above its best sample is left as it is."""
    for _ in range(_CREST_ROUNDS):
        stations = []
        for values, signed in ((height, True), (thickness, False)):
            best = int(np.argmax(np.abs(values) if signed else values))
            if 0 < best < len(x) - 1 and crest_rise(x, values, signed=signed) > rise:
                inside = np.linspace(x[best - 1], x[best + 1], _CREST_STATIONS + 2)[1:-1]
                stations.append(inside[inside != x[best]])  # the only station already solved
        if not stations:
            break
        xs = np.unique(np.concatenate(stations))  # two crests may share their stations
        found, value = solve(xs, np.interp(xs, x, height), np.zeros(len(xs)))
        solved = np.isfinite(found) & np.isfinite(value)
        x, height, thickness = (np.concatenate([a, b[solved]]) for a, b in (
            (x, xs), (height, found), (thickness, value)))
        order = np.argsort(x, kind="stable")
        x, height, thickness = x[order], height[order], thickness[order]
    return np.column_stack([x, height]), thickness


def _thinned_ends(ring: np.ndarray, kept: np.ndarray, nose: SectionEnd, tail: SectionEnd
                  ) -> tuple[np.ndarray, SectionEnd, TrailingEdge, TrailingEdge]:
    """The ends of a thinned outline (``kept`` of ``ring``'s vertices, on which ``nose`` and
    ``tail`` were found): a round tail's trailing edge is read off the steep edges round its
    tip, which the thinned vertices may sample unevenly (a symmetric section read
    asymmetrically), so it is read off all of them, its corners then kept too. Returns the
    vertices kept, the nose and the trailing edge numbered among them, and the trailing
    edge numbered among all of ``ring``'s."""
    if tail.kind is EndKind.ROUND:
        whole = trailing_edge(ring, tail)
    else:
        thinned = trailing_edge(ring[kept], tail)
        whole = dataclasses.replace(thinned, corners=tuple(
            int(kept[c]) for c in thinned.corners))
    more = np.union1d(kept, whole.corners)
    if nose.kind is not EndKind.ROUND:
        nose = dataclasses.replace(nose, corners=tuple(
            int(np.searchsorted(more, kept[c])) for c in nose.corners))
    te = dataclasses.replace(whole, corners=tuple(
        int(np.searchsorted(more, c)) for c in whole.corners))
    return more, nose, te, whole


def _readings_disagree(curve: Curve, nose: tuple[float, float], te: TrailingEdge, chord: Frame,
                       points: np.ndarray, thickness: np.ndarray) -> list[AnswerWarning]:
    """Measure the smooth reading's line against the polygon reading (5-95 % chord, the
    same edges): a warning when its points are off the polygon's medial axis by more than
    :data:`_READINGS_TOLERANCE`, by the medial error ``|d_a - d_b| / 2`` (the distance
    between the lines where the sides run along the chord, and no more than the height
    error where they do not: ahead of a nose's centre of curvature, where the height of an
    equidistant point is ill-conditioned). A point's medial error on the polygon is at most
    the readings' largest distance on the pieces that hold its feet (each distance moves by
    no more, and the smooth reading's are equal), and the feet lie within its inscribed
    circle (of diameter ``thickness``, at each point): only the points whose circle, widened
    by half, reaches a piece whose readings :func:`_loose_pieces` finds farther apart than
    the tolerance are measured; no other can be off by more."""
    low, high = _loose_pieces(curve, chord, _READINGS_TOLERANCE)
    inner = (points[:, 0] >= 0.05) & (points[:, 0] <= 0.95)
    checked, reach = points[inner], _READINGS_REACH * thickness[inner, None]
    near = (checked[:, :1] + reach >= low) & (checked[:, :1] - reach <= high)
    checked = checked[near.any(axis=1)]
    if not len(checked):
        return []
    polygon = read_outline(curve.vertices, Outline.POLYGON)  # the same vertices and knots
    sides = split_sides(polygon.moved(chord), nose, te)
    near_a, near_b = nearest_points(sides, checked)
    gap = 0.5 * np.abs(near_a.distance - near_b.distance)
    if not np.nanmax(gap, initial=0.0) > _READINGS_TOLERANCE:
        return []
    worst = int(np.nanargmax(gap))
    return [AnswerWarning(WarningCode.READINGS_DISAGREE, (
        f"the smooth reading's camber line is up to {gap[worst]:.1e} chord off the medial "
        f"axis of the polygon through the points (at {checked[worst, 0]:.2f} chord): the "
        f"points are too sparse for the line to be known to {_READINGS_TOLERANCE:.0e} "
        "chord"))]


def _loose_pieces(curve: Curve, chord: Frame, apart: float) -> tuple[np.ndarray, np.ndarray]:
    """The chord-frame x spans of the pieces on which the smooth and the polygon reading
    may be farther apart than ``apart`` (chords, at the same parameter,
    :meth:`camberline.outline.Curve.polygon_gap`): each piece's chord's, widened by that bound.
    """
    bound = curve.polygon_gap() / chord.scale
    loose = bound > apart
    x = chord.to_local(curve.vertices)[:, 0]
    x_next = cyclic_shift(x, -1)
    return ((np.minimum(x, x_next) - bound)[loose], (np.maximum(x, x_next) + bound)[loose])


def _check_whole(contour: Contour, te: TrailingEdge, ridge: _Ridge,
                 nose_corners: tuple[int, int] | None = None) -> None:
    """Refuse an open input whose opening is no trailing edge: one surface alone, a file cut
    short (the opening runs along the section, or spans more than its thickness).
    ``nose_corners``: a square nose's base (ring indices), which may hold the opening too (a
    plate's points given without their closing vertex)."""
    ring, n = contour.ring, len(contour.ring)
    if not contour.open_gap:
        return
    edges = edge_lengths(ring)
    opening = float(edges[-1])
    # As long as the edges beside it (a coarse nose on a dense plate), or as most are.
    if opening <= _OPENING_EDGES * max(float(np.median(edges)), edges[-2], edges[0]):
        return  # a ring given without its closing vertex: its last edge is an edge
    thickness = 2.0 * float(ridge.radius.max())
    at_base = te.corners in ((n - 1, 0), (0, n - 1)) or _closes_base(te.corners, n) or (
        nose_corners is not None and _closes_base(nose_corners, n))
    if at_base and opening <= _OPENING_THICKNESS * thickness:
        return
    where = "" if at_base else ", not across its trailing edge"
    raise ContourError(
        ErrorCode.INCOMPLETE_OUTLINE,
        f"the outline is open between its last and first point by {opening:.3g} of its length "
        f"({opening / thickness:.1f} times its thickness){where}: one surface only, or a file "
        "cut short",
    )


def _refuse_waist(line: _Line) -> None:
    """Refuse a cloud whose outline, as its order was recovered, pinches between two lobes:
    the thickness falls somewhere below :data:`_WAIST` of the thinner of the largest ahead
    and behind, each :data:`_WAIST_LOBE` of the section's thickness at least, over the
    stations between the edges (a section thickens from its nose and thins to its tail; an
    edge's own thickness is its base's, no lobe). Two bodies touching (a slat's tail on the
    main element's nose), or one outline crossing itself (a figure of eight), give such
    points."""
    points, thickness = line.measured or (line.points, line.thickness)
    order = np.argsort(points[:, 0], kind="stable")[1:-1]
    thickness = thickness[order]
    ahead = np.maximum.accumulate(thickness)
    behind = np.maximum.accumulate(thickness[::-1])[::-1]
    lobes = np.minimum(ahead[:-2], behind[2:])
    with np.errstate(divide="ignore", invalid="ignore"):
        depth = np.where(lobes >= _WAIST_LOBE * thickness.max(initial=0.0),
                         thickness[1:-1] / lobes, np.inf)
    if len(depth) and float(depth.min()) < _WAIST:
        k = int(np.argmin(depth)) + 1
        at = float(points[order[k], 0])
        raise ContourError(ErrorCode.CLOUD_AMBIGUOUS, (
            f"the unordered points, joined as tightly as they go, pinch to "
            f"{float(depth.min()):.0%} of the thickness on either side at {at:.2f} of the "
            "length: two bodies touching, or an outline that crosses itself (a figure of "
            "eight); send each outline's points in order"))


def _refuse_overhang(line: _Line, ring: np.ndarray) -> None:
    """Refuse a cloud whose outline, as its order was recovered, reaches along the chord
    farther than :data:`_OVERHANG` ahead of the leading edge or behind the trailing edge
    (``ring``: the outline, normalised frame). A section's outline ends about where its
    camber line meets it (a round edge reaches past it by a part of its radius); beyond it
    lies another body (a slat hung on the main element's nose) that the camber line does
    not enter."""
    along = line.chord.to_local(ring)[:, 0]
    ahead, behind = -float(along.min()), float(along.max()) - 1.0
    if max(ahead, behind) > _OVERHANG:
        where = ("ahead of the leading edge" if ahead >= behind
                 else "behind the trailing edge")
        raise ContourError(ErrorCode.CLOUD_AMBIGUOUS, (
            f"the unordered points, joined as tightly as they go, reach {max(ahead, behind):.2f}"
            f" of the chord {where}: a body the camber line does not enter, joined into one "
            "outline; send each outline's points in order"))


def _refuse_stray_ridge(fields: Fields) -> None:
    """Refuse a cloud whose outline, as its order was recovered, holds a second medial axis:
    a ridge apart from the chain (:func:`camberline.chain.stray_extent`) longer than
    :data:`_STRAY_RIDGE` of the largest inscribed radii. The outline was drawn round two
    bodies (a flap beside the main element's trailing edge, joined to it across their gap),
    or round two lobes that cross (a figure of eight), and the camber line runs from one
    into the other."""
    stray = stray_extent(fields.ridge_mask) * fields.grid.spacing
    radius = float(fields.distance.max())
    if stray > _STRAY_RIDGE * radius:
        raise ContourError(ErrorCode.CLOUD_AMBIGUOUS, (
            f"the unordered points, joined as tightly as they go, have a second medial axis "
            f"{stray / radius:.1f} times the largest inscribed radius long apart from the "
            "camber line's: two bodies joined into one outline, or an outline that crosses "
            "itself (a figure of eight); send each outline's points in order"))


def _closes_base(corners: tuple[int, int], n: int) -> bool:
    """Whether a base's stretch (its corners walked forward) holds the ring's closing edge."""
    first, last = corners
    return first != last and (n - 1 - first) % n < (last - first) % n


def _spikes(contour: Contour) -> list[AnswerWarning]:
    found = find_spikes(contour.ring)
    if not len(found):
        return []
    where = contour.frame.to_input(contour.ring[found])
    listed = ", ".join(f"({x:.4g}, {y:.4g})" for x, y in where[:3])
    return [AnswerWarning(WarningCode.SPIKE, (
        f"{len(found)} point{'s' if len(found) > 1 else ''} far off the curve through "
        f"{'their' if len(found) > 1 else 'its'} neighbours: {listed}"))]


def _gap(ring_c: np.ndarray, corners: tuple[int, int]) -> float:
    """Distance between the trailing edge's corners: 0 for a sharp edge."""
    return float(np.hypot(*(ring_c[corners[0]] - ring_c[corners[1]])))


def _unresolved(cells: int) -> ContourError:
    return ContourError(
        ErrorCode.UNRESOLVED,
        f"the grid ({cells} cells along the section) resolves no ridge: the section is too "
        "thin for it; raise the resolution",
    )


def _frozen(array: np.ndarray) -> np.ndarray:
    array = np.ascontiguousarray(array, dtype=float)
    array.flags.writeable = False
    return array


def _freeze_fields(fields: Fields) -> Fields:
    for array in (fields.distance, fields.gradient, fields.ridge_mask, fields.ridge):
        array.flags.writeable = False
    return fields
