"""Stage 1c: measured points, read as a least-squares fit that keeps the real corners.

Design coordinates sample a smooth section exactly, to their printed digits: the smooth
reading interpolates them. Measured ones (a scan, a probed part) scatter about it, and an
interpolation through every point follows the scatter: its polygon crosses itself where the
points are denser than their scatter, and its medial axis wanders by the scatter. Here the
scatter is estimated from the points themselves (:func:`estimate_noise`, the leave-one-out
cubics through each point's neighbours), the automatic reading decides from it whether the
points are measured (:func:`measured_noise`), and :func:`fit_outline` reads measured points as
a penalised spline between the real corners, resampled finely enough that the smooth reading
of the samples is that fit: the rest of the pipeline reads them as it reads design
coordinates. :func:`order_cloud` orders an unordered cloud that scatters about its outline.
"""

from __future__ import annotations

import itertools

import numpy as np
import shapely
from scipy.interpolate import BSpline
from scipy.ndimage import median_filter, uniform_filter1d
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components, dijkstra, minimum_spanning_tree
from scipy.spatial import cKDTree

from . import _kernels
from .bodies import nearest_neighbours
from .outline import BLUNT_TURN, CORNER_RATIO, CORNER_TURN, SHARP_TURN, find_spikes
from .polyline import edge_lengths, extent, lengths

__all__ = ["MIN_MEASURED_POINTS", "crossings_inside", "estimate_noise", "fit_outline",
           "measured_noise", "order_cloud", "printed_scatter", "printed_step"]

MIN_MEASURED_POINTS = 200
"""Fewer points than this are read as design coordinates unless the fit is asked for (or a
cloud's hull through them zig-zags, :func:`measured_noise`): at their spacing the cubics
through a point's neighbours miss a design file's own shape by as much as a scan scatters
(the UIUC sample's files of 30 to 140 points, by 1e-6 to 8e-4)."""
SCATTER_FLOOR = 1.5e-5
"""Points that scatter less than this (normalised frame: about chords) are read as design
coordinates unless their polygon crosses itself: every file of 200 points or more of the
UIUC sample scatters less (a smoothed or re-panelled one by up to 4e-6), an interpolation
through such points is within about twice that of the smooth section anyway, and a fit's
own error where the points are sparse about a small edge circle (a blade's of 0.008 chord
from 600 points) is larger..."""
_PRINTED_FACTOR = 4.0
"""...as are points whose scatter is within this factor of what their printed digits alone
make (a step ``q`` scatters by ``q / sqrt(12)``): files printed to four or five decimals
scatter by up to 2.9 times that (misfit of the shape included)..."""
_PRINTED_SAMPLE = 256
"""Values :func:`printed_step` tries each step on before all of them."""
_PRINTED_EXTENT = 0.01
"""A decimal step is read as the points' printed digits only when it is at most this share of
their extent."""
_ROUNDING_SEEN = 4.0
"""...but where two points lie within this many printed steps of each other, the rounding
bends their polygon as much as the section does: the points are fitted (5- and 6-decimal
files of thousands of points; the UIUC sample's closest pair is 6 steps apart). An
interpolation through them turns with the rounding, and a thick section's medial axis moves
with its sides' turn times its inscribed radius: NACA 0040 from 2,000 to 5,000 points at 6
decimals, their closest pairs 2.2 steps apart, read 7e-4 to 2e-3 chord off."""
_ESTIMATE_SPACING = 4.0
"""The scatter is read off every ``k``-th point, ``k`` doubled until those points lie this many
estimated scatters apart (at the median): among points denser than their scatter, the chord
of a point's neighbours turns with the scatter, and the cubic across it with it."""
_ESTIMATE_WINDOWS = 24
"""Fewest points in each thinned ring the scatter is read off."""
_RESIDUAL_SCALE = 1.944 * 0.455
"""The leave-one-out cubic's residual is ``(-1, 4, -6, 4, -1) / 6`` of evenly spaced
scatter, ``70 / 36`` of its variance; the median of a squared normal deviate is 0.455 of its
mean."""
_CORNER_GROUP = 8.0
"""Corners are found between the lines through the points within this many scatters behind
and ahead of each point (among denser points the scatter turns the outline from one point to
the next by more than its corners do; the lines through eight scatters, by a few degrees)..."""
_CORNER_POINTS = 4
"""...and through this many points at least on either side..."""
_TURN_SAMPLES = 8
"""...looked for at this many samples along each side's length at least..."""
_CORNER_SURE = 5.0
"""...by this many times as much as the points' scatter may turn them (from each side's
count and extent; half as many for a turn of :data:`camberline.outline.SHARP_TURN`): a
round nose's own bend adds to the scatter's turn there, over many points..."""
_CORNER_WIDER = 4.0
"""...and seen from this many times as far, as corners are and scattered points are not..."""
_CORNER_GROWTH = 1.5
"""...by no more than this many times as much as seen from the reach (a bend turns those
lines four times as much; scatter can make a nose as sharp as a corner at the reach)..."""
_CORNER_SIDES = 2.0
"""...between sides that quadratics follow to within this many scatters there (a round nose
as sharp as that scale does not; the first and last point of an open outline are corners of
their own)."""
_CORNERS_APART = 1.25
"""...corners found closer than this many reaches being one (a noisy sharp trailing edge,
whose surfaces meet over a few points)."""
_OPEN_BASE = 6.0
"""An open outline's ends are a base's corners where they lie this many scatters apart (two
ends of one sharp edge, each scattered, lie so far apart once in ten thousand)..."""
_OPEN_STEPS = 3.0
"""...and this many times the steps beside them (a closed ring given without its closing
point lies a step apart)..."""
_POINTS_PER_BASIS = (1, 2)
"""Measured points per B-spline coefficient of a run's fit: a knot at every point, as a
smoothing spline has, on runs of :data:`_LONG_RUN` points or more whose outline's points lie
farther apart than :data:`_APART_SCATTERS` scatters (each then tells its own station; a
knot at every other point left NACA four-digit sections a scatter off where their mean
line's curvature jumps, from 200 points at 2e-5); else at every other point (a cloud's
order is only as good as the scatter, and a short run's ends as its few points: with a knot
at each, they crossed themselves or curled into their corners)..."""
_LONG_RUN = 100
"""...(a run this long or longer)..."""
_APART_SCATTERS = 4.0
"""...the points' spacing taken as twice the outline's extent over their count (a thin
section's perimeter; the noisy points' own path is longer by their zig-zag)."""
_MAX_BASIS = 300
"""...and at most this many coefficients (the knots lie at the points' quantiles: where the
points are dense, as round a nose, the spline is supple)."""
_PENALTY_ORDER = 3
"""Differences of this order of the coefficients are penalised (a local quadratic; second
differences left the fits 20 % farther off the section on average)."""
_ADAPT_POWER = 3.0
"""A second round weights each penalised difference by the first fit's own, to this power
below its median (where the section bends fast, the fit may follow it)..."""
_ADAPT_MOST = 1.0
"""...and above it up to this many times (where the section runs straight, smoother)..."""
_ADAPT_WINDOW = 9
"""...its roughness the running median and mean over this many differences."""
_PROJECTIONS = 1
"""Rounds that reparameterise the points by where they fall on the fit so far (the arc
length at their nearest point), from the arc length of their running mean."""
_SEARCH = (-15.0, 20.0, 8, 14)
"""Natural logarithms of the smoothing weight searched (bounds, grid, golden-section steps)..."""
_SEARCH_NEAR = 3.0
"""...and, in a second round, how far about the first's."""
_KNOT_TURN = 0.05
"""Where the points are evenly spaced (as a scanner takes them, no denser round a nose than
along the surfaces), half the knots lie at their quantiles and half evenly in arc length plus
this many chords per radian of turn, after the first round..."""
_EVEN_SPACING = 0.3
"""...evenly meaning the twentieth shortest of their gaps at least this share of the median
(a NACA file's cosine stations are 30 times closer at the nose)."""
_SAMPLES = 240
"""Points the fit is resampled at for the smooth reading..."""
_SAMPLE_TURN = 0.05
"""...evenly in arc length plus this many chords per radian of turn (four times as dense
round a nose as along the surfaces)."""
_RUN_SAMPLES = (400, 8, 4000)
"""Samples of each fitted run, for its length, the corners' crossings and the resampling: so
many per point, within these bounds."""
_GAP_EDGES = 5.0
"""A stretch of an unordered cloud's first fit between two of its points this many times
longer than the stretches beside it (their median, :data:`_GAP_BESIDE` each side) is a gap
in the outline (a base given without its points), where longer than the corners' reach."""
_GAP_BESIDE = 2
_LOOP_BAND = 2.0
"""A loop within the scatter holds no more area than this many scatters times its length
(half its perimeter)."""
_CROSSING_REACH = 50.0
"""Two runs meeting at a corner are cut where they cross within this many scatters of it
(the surfaces of a sharp trailing edge of 15 degrees cross within 8 of it)..."""
_END_SHARE = 0.2
"""...and this share of either."""
_CLOUD_NEIGHBOURS = 8
"""Neighbours of each point a cloud's spanning tree is drawn from."""
_PROJECTION_VERTICES = 4
"""Vertices of a polyline nearest a point, beside which the point's nearest place on it is
sought."""
_CLOUD_REACH = 6.0
"""...those among them within this many scatters."""


def printed_step(points: np.ndarray) -> float:
    """The decimal step every coordinate is a whole multiple of (``1e-5`` for coordinates
    printed to five decimals), or 0 when they sit on no decimal grid (computed values).

    Examples
    --------
    >>> printed_step(np.array([[1.0, 0.00126], [0.5, -0.0625]]))
    1e-05
    >>> printed_step(np.array([[1 / 3, 0.1], [0.2, 0.7]]))
    0.0
    """
    points = np.asarray(points, dtype=float)
    values = np.abs(points).ravel()
    largest = float(values.max(initial=0.0))
    # A step is the points' digits where it is fine beside their extent (whole millimetres on
    # a section of 100 mm are; coordinates below one thousandth of the step are not).
    coarsest = _PRINTED_EXTENT * extent(points)

    def on_grid(values: np.ndarray, digits: np.ndarray) -> np.ndarray:
        # Parsed from d decimals, a value is a whole number of steps but for its round-off.
        scaled = values[None, :] * 10.0 ** digits[:, None]
        return np.all(np.abs(scaled - np.rint(scaled)) <= 1e-6 + 4e-16 * scaled, axis=1)

    tried = np.arange(13)
    # Steps fine beside the extent, of which the largest value holds no more than 13 digits.
    most = np.log10(1e13 / largest) if largest > 0 else np.inf
    tried = tried[(10.0**-tried <= coarsest) & (tried <= most)]
    # A sample rules most steps out before every value is checked.
    sample = values[:: max(1, len(values) // _PRINTED_SAMPLE)]
    for digits in tried[on_grid(sample, tried)] if len(tried) else ():
        if len(sample) == len(values) or on_grid(values, digits[None])[0]:
            return 10.0 ** -int(digits)
    return 0.0


def printed_scatter(step: float) -> float:
    """The scatter printed digits give coordinates: rounding to a step ``q`` moves each by
    a uniform error over ``q``, of standard deviation ``q / sqrt(12)``.

    Examples
    --------
    >>> round(printed_scatter(1e-5), 9)
    2.887e-06
    """
    return step / float(np.sqrt(12.0))


def estimate_noise(ring: np.ndarray) -> float:
    """Standard deviation of a ring's points about a smooth curve, from the median of their
    leave-one-out residuals (each point's distance across the cubic through its four
    neighbours), read off every ``k``-th point, ``k`` the least power of two that sets them
    :data:`_ESTIMATE_SPACING` estimates apart (searched from a guess; points denser than
    their scatter are thinned so). A design file's smooth shape contributes its misfit at the
    spacing, a scan's scatter its standard deviation (within a few per cent from 2,000 points).

    Examples
    --------
    >>> t = np.linspace(0.0, 2 * np.pi, 2000, endpoint=False)
    >>> ellipse = np.column_stack([0.5 * np.cos(t), 0.06 * np.sin(t)])
    >>> noisy = ellipse + np.random.default_rng(0).normal(0.0, 1e-4, ellipse.shape)
    >>> round(estimate_noise(noisy) / 1e-4, 1)
    1.0
    >>> estimate_noise(ellipse) < 1e-8
    True
    """
    ring = np.ascontiguousarray(ring, dtype=float)
    n = len(ring)
    rounds: dict[int, tuple[float, bool]] = {}

    def read(step: int) -> tuple[float, bool]:
        """The estimate at ``step``, and whether the points are as far apart as it needs."""
        if step not in rounds:
            residual, spacing = _kernels.leave_one_out(ring, step)
            residual = residual[np.isfinite(residual)]
            found = (float(np.sqrt(np.median(residual**2) / _RESIDUAL_SCALE)) if len(residual)
                     else 0.0)
            apart = float(np.median(spacing))
            rounds[step] = found, (apart >= _ESTIMATE_SPACING * found
                                   or n // (2 * step) < _ESTIMATE_WINDOWS)
        return rounds[step]

    found, done = read(1)
    if done:
        return found
    # The first step that passes, searched from where the outline's own spacing (a thinned
    # ring's length per point) reaches the first estimate's share: among points denser than
    # their scatter that estimate is up to twice the scatter.
    thinned = ring[:: max(1, n // 256)]
    spacing = float(edge_lengths(thinned).sum()) / n
    step = 2 ** int(np.ceil(np.log2(max(2.0, 0.5 * _ESTIMATE_SPACING * found
                                        / max(spacing, 1e-300)))))
    if read(step)[1]:
        while step > 2 and read(step // 2)[1]:
            step //= 2
    else:
        while not read(step)[1]:
            step *= 2
    return read(step)[0]


def measured_noise(ring: np.ndarray, step: float, crossing: bool = False,
                   cloud: bool = False) -> float:
    """The scatter of an outline's points if they read as measured, else 0: the automatic
    reading's decision.

    Points are measured when they scatter (:func:`estimate_noise`) more than design
    coordinates do: over :data:`SCATTER_FLOOR` (or crossing their own polygon) and over
    :data:`_PRINTED_FACTOR` times what their printed digits explain, from
    :data:`MIN_MEASURED_POINTS` points (fewer, for a cloud's outline that turns back and
    forth round points off it, :func:`camberline.outline.find_spikes`: a hull through
    scattered points does, one through design coordinates does not); or when their printed
    digits are coarser than their spacing (:data:`_ROUNDING_SEEN`), at least the rounding's
    scatter.

    Parameters
    ----------
    ring : ndarray, shape (n, 2)
        The outline's points in order, normalised frame.
    step : float
        Their coordinates' printed step (:func:`printed_step`), normalised frame.
    crossing : bool
        Whether their polygon crosses itself.
    cloud : bool
        Whether the points came unordered (``ring`` is the order found for them).

    Returns
    -------
    float
        Normalised frame.

    Examples
    --------
    >>> t = np.linspace(0.0, 2 * np.pi, 400, endpoint=False)
    >>> ellipse = np.column_stack([0.5 * np.cos(t), 0.06 * np.sin(t)])
    >>> noisy = ellipse + np.random.default_rng(1).normal(0.0, 5e-5, ellipse.shape)
    >>> measured_noise(ellipse, 0.0), round(measured_noise(noisy, 0.0) / 5e-5, 1)
    (0.0, 1.0)
    >>> measured_noise(np.round(noisy, 4), 1e-4)  # scatter as large as four decimals make
    0.0
    """
    n = len(ring)
    rounding = printed_scatter(step)
    if step > 0 and float(edge_lengths(ring).min()) <= _ROUNDING_SEEN * step:
        return max(estimate_noise(ring), rounding)
    if n < MIN_MEASURED_POINTS and not (cloud and len(find_spikes(ring))):
        return 0.0
    scatter = estimate_noise(ring)
    if scatter > _PRINTED_FACTOR * rounding and (crossing or scatter > SCATTER_FLOOR):
        return scatter
    return 0.0


def crossings_inside(path: np.ndarray, noise: float) -> bool:
    """Whether a closed path that crosses itself does so only within its points' scatter:
    each loop its crossings cut off (the faces of :func:`_faces` but the
    largest) holds no more area than a band of twice the scatter along its own length (a
    lens three scatters wide at most), as the zig-zags of scattered points and the fit's
    loops where two surfaces meet at a small angle do (0.3 of it at most) and a figure of
    eight, a twisted outline or surfaces crossed by 40 scatters (8 times it) do not.

    Examples
    --------
    >>> square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    >>> zigzag = np.insert(square, 1, [[0.5, 0.001], [0.5005, -0.001]], axis=0)
    >>> crossings_inside(zigzag, 0.001), crossings_inside(square[[0, 2, 1, 3]], 0.001)
    (True, False)
    """
    if not noise > 0:
        return False
    return _loops_inside(_faces(path), noise)


def _faces(path: np.ndarray) -> np.ndarray:
    """The polygons a closed path that crosses itself bounds: each face of its noded
    linework once (:func:`shapely.make_valid` builds its pieces from the same faces, at many
    times the cost where the path crosses itself often, as scattered points do)."""
    ring = shapely.LinearRing(path)
    return shapely.get_parts(shapely.polygonize(shapely.get_parts(shapely.node(ring))))


def _loops_inside(parts: np.ndarray, noise: float) -> bool:
    """Whether the pieces of a crossing path's valid polygon, but the largest, lie within
    the scatter (see :func:`crossings_inside`)."""
    parts = sorted(parts, key=lambda part: float(part.area))
    if not parts:
        return False
    return all(float(loop.area) <= _LOOP_BAND * noise * 0.5 * float(loop.length)
               for loop in parts[:-1])


def order_cloud(cloud: np.ndarray, noise: float | None = None,
                nearest: tuple[np.ndarray, np.ndarray] | None = None) -> np.ndarray | None:
    """An unordered cloud that scatters about one closed outline, in outline order.

    Each point is first moved onto the principal axis of its
    :data:`camberline.bodies.NEAREST` nearest points (``nearest``, their distances and
    indices, :func:`camberline.bodies.nearest_neighbours`, where the caller has them) within
    :data:`_CLOUD_REACH` scatters (``noise``, else estimated from the spread of each point's
    nearest neighbours across their principal axis), three at least: the band of scattered
    points thins to a curve, corners kept to within that reach. The spanning tree of the
    points' nearest neighbours, weighed by what they span once moved, leaves out the
    outline's widest gap (a blunt trailing edge's base, or a stretch where the points are
    sparse), and its longest path runs round the rest; the points are ordered by the path
    point nearest their moved selves and the offset along the path there. None when the
    tree falls apart (clusters far from each other).

    Examples
    --------
    >>> t = np.linspace(0.0, 2 * np.pi, 300, endpoint=False)
    >>> ring = np.column_stack([np.cos(t), 0.3 * np.sin(t)])
    >>> rng = np.random.default_rng(2)
    >>> ordered = order_cloud(rng.permutation(ring + rng.normal(0.0, 1e-3, ring.shape)))
    >>> turn = np.diff(np.unwrap(np.arctan2(ordered[:, 1] / 0.3, ordered[:, 0])))
    >>> bool(abs(turn.sum()) > 6.0), int(np.sum(turn * np.sign(turn.sum()) < -0.05))
    (True, 0)
    """
    cloud = np.asarray(cloud, dtype=float)
    n = len(cloud)
    k = min(_CLOUD_NEIGHBOURS, n - 1)
    distance, neighbour = nearest_neighbours(cloud) if nearest is None else nearest
    if noise is None:
        noise = float(np.median(_across_spread(cloud, neighbour[:, : k + 1])))
    near = (distance <= _CLOUD_REACH * noise) | (np.arange(neighbour.shape[1]) < 3)
    thinned = _on_local_lines(cloud, neighbour, near)
    # The cloud's own nearest neighbours hold it together (twice as many where a dense
    # stretch of it keeps to itself); the edges weigh what they span on the thinned curve
    # (a hair more, so that points moved onto one place stay apart).
    for count in (k, neighbour.shape[1] - 1):
        rows, cols = np.repeat(np.arange(n), count), neighbour[:, 1 : count + 1].ravel()
        weights = (np.hypot(*(thinned[rows] - thinned[cols]).T)
                   + 1e-6 * distance[:, 1 : count + 1].ravel())
        graph = coo_matrix((np.maximum(weights, 1e-300), (rows, cols)), shape=(n, n)).tocsr()
        graph = graph.maximum(graph.T)
        if connected_components(graph, directed=False)[0] == 1:
            break
    else:
        return None
    spanning = minimum_spanning_tree(graph)
    spanning = spanning.maximum(spanning.T)
    far = int(np.argmax(dijkstra(spanning, indices=0)))
    reach, before = dijkstra(spanning, indices=far, return_predecessors=True)
    end = int(np.argmax(reach))
    path, previous = [end], before.tolist()  # a list walks faster than an array's scalars
    while path[-1] != far:
        path.append(previous[path[-1]])
    return cloud[_projection_order(thinned, thinned[path[::-1]], closed=False)[0]]


def _on_local_lines(points: np.ndarray, neighbours: np.ndarray,
                    use: np.ndarray | None = None) -> np.ndarray:
    """Each point moved onto the principal axis of its neighbours (rows of indices, itself
    included; ``use`` marks those taken), through their mean."""
    mean, axis, _ = _local_axes(points, neighbours, use)
    along = np.einsum("ij,ij->i", points - mean, axis)
    return mean + along[:, None] * axis


def _across_spread(points: np.ndarray, neighbours: np.ndarray) -> np.ndarray:
    """The standard deviation of each point's neighbours across their principal axis."""
    return _local_axes(points, neighbours, None)[2]


def _local_axes(points: np.ndarray, neighbours: np.ndarray, use: np.ndarray | None
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mean, principal axis and spread across it of each row of neighbours."""
    weight = np.ones(neighbours.shape) if use is None else use.astype(float)
    count = weight.sum(axis=1)
    group = points[neighbours]
    mean = np.einsum("ij,ijk->ik", weight, group) / count[:, None]
    offset = (group - mean[:, None, :]) * np.sqrt(weight)[..., None]
    cxx = np.einsum("ij,ij->i", offset[..., 0], offset[..., 0]) / count
    cxy = np.einsum("ij,ij->i", offset[..., 0], offset[..., 1]) / count
    cyy = np.einsum("ij,ij->i", offset[..., 1], offset[..., 1]) / count
    angle = 0.5 * np.arctan2(2.0 * cxy, cxx - cyy)
    axis = np.column_stack([np.cos(angle), np.sin(angle)])
    across = np.sqrt(np.maximum(0.5 * (cxx + cyy) - np.hypot(0.5 * (cxx - cyy), cxy), 0.0))
    return mean, axis, across


def _projection_order(points: np.ndarray, spine: np.ndarray, closed: bool
                      ) -> tuple[np.ndarray, np.ndarray]:
    """The order of points by where they fall on a polyline (:func:`_projected`), and where
    each falls in that order. Points whose nearest point is one vertex (beyond both its
    edges: past a fit's tip, where it ends short of the points) are in the order round it,
    by the angle from its incoming edge (turned the way the polyline turns there)."""
    where = _projected(points, spine, closed)
    ring = np.vstack([spine, spine[:1]]) if closed else spine
    arc = _arc_length(ring)
    k = np.clip(np.searchsorted(arc, where), 1, len(arc) - 1)
    k -= (where - arc[k - 1]) < (arc[k] - where)
    at = np.flatnonzero(np.abs(where - arc[k]) <= 1e-12 * max(float(arc[-1]), 1e-300))
    key = np.zeros(len(points))
    if len(at):
        vertex = k[at] % len(spine) if closed else k[at]
        inner = (vertex > 0) | closed
        inner &= (vertex < len(spine) - 1) | closed
        at, vertex = at[inner], vertex[inner]
        incoming = spine[vertex] - spine[vertex - 1]
        outgoing = spine[(vertex + 1) % len(spine)] - spine[vertex]
        offset = points[at] - spine[vertex]
        angle = np.arctan2(incoming[:, 0] * offset[:, 1] - incoming[:, 1] * offset[:, 0],
                           np.einsum("ij,ij->i", incoming, offset))
        turn = incoming[:, 0] * outgoing[:, 1] - incoming[:, 1] * outgoing[:, 0]
        where[at] = arc[k[at]]
        key[at] = np.where(turn < 0, -angle, angle)
    order = np.lexsort((key, where))
    return order, where[order]


def _projected(points: np.ndarray, spine: np.ndarray, closed: bool) -> np.ndarray:
    """Where points fall on a polyline: its arc length at each point's nearest point on the
    edges beside its :data:`_PROJECTION_VERTICES` nearest vertices (the nearest alone may lie
    on the other side of a thin end, where the polyline's vertices are farther apart than
    its sides)."""
    count = len(spine)
    arc = _arc_length(np.vstack([spine, spine[:1]]) if closed else spine)
    _, nearest = cKDTree(spine).query(points, k=min(_PROJECTION_VERTICES, count))
    nearest = nearest.reshape(len(points), -1)
    # The edges before and after each near vertex, in that order.
    starts = np.stack([nearest - 1, nearest], axis=2).reshape(len(points), -1)
    if closed:
        starts %= count
        spine = np.vstack([spine, spine[:1]])
    else:
        starts = np.clip(starts, 0, count - 2)
    where = _kernels.nearest_feet(np.ascontiguousarray(points, dtype=float),
                                  np.ascontiguousarray(spine, dtype=float), arc, starts)
    return where


def fit_outline(ring: np.ndarray, noise: float, open_gap: bool | None = True) -> np.ndarray:
    """The outline of scattered points as a ring of points on their fit: a penalised cubic
    spline through each run of points between real corners, resampled for the smooth
    reading.

    Each run is fitted over the arc length of its points' running mean, then reparameterised
    by where the points fall on the fit (:data:`_PROJECTIONS`); the spline's knots lie at the
    points' quantiles and third differences of its coefficients are penalised, weighted a
    second time by the first fit's own (:data:`_ADAPT_POWER`), the weight chosen by the
    unbiased risk estimate (Mallows' Cp) with the estimated scatter. Runs meeting at a corner
    are cut where they cross near it, or joined halfway between their ends. The corners are
    :func:`camberline.outline.find_corners`' on the points averaged in runs spanning
    :data:`_CORNER_GROUP` scatters; an outline without any is fitted round as one periodic run.

    Parameters
    ----------
    ring : ndarray, shape (n, 2)
        The points in order, counter-clockwise (normalised frame); the closing edge between
        the last and first is implied.
    noise : float
        Their scatter (:func:`estimate_noise`), normalised frame.
    open_gap : bool or None
        Whether the points were given as an open outline, whose first and last points are
        corners of their own where they lie farther apart than the corners' reach (a blunt
        base given without its points). None: their order is only an estimate (an unordered
        cloud's, which strays within the scatter where two surfaces come close); they are
        fitted twice, the second time in the order of where they fall on the first fit,
        open at a gap between them along it.

    Returns
    -------
    ndarray, shape (m, 2)
        Counter-clockwise, starting where the points do (at their first point when it is a
        corner, so that an open outline's closing edge is still the ring's last).

    Examples
    --------
    A noisy ellipse with a sharp tail: the fit stays within a fraction of the scatter.

    >>> t = np.linspace(0.0, 2 * np.pi, 2000, endpoint=False)
    >>> outline = np.column_stack([0.5 * np.cos(t), 0.06 * np.sin(t) * (1 - np.cos(t)) / 2])
    >>> noisy = outline + np.random.default_rng(3).normal(0.0, 1e-4, outline.shape)
    >>> fitted = fit_outline(noisy, 1e-4)
    >>> off = shapely.distance(shapely.LinearRing(outline), shapely.points(fitted))
    >>> bool(off.max() < 1e-4), len(fitted)
    (True, 240)
    """
    return _fitted(np.ascontiguousarray(ring, dtype=float), noise, open_gap, _SAMPLES)


def _fitted(ring: np.ndarray, noise: float, open_gap: bool | None, samples: int
            ) -> np.ndarray:
    """:func:`fit_outline` resampled to so many points."""
    gap = None
    if open_gap is None:
        ring, gap = _in_fit_order(ring, noise)
    n = len(ring)
    apart = 2.0 * extent(ring) / n > _APART_SCATTERS * noise
    corners, blunt = _noisy_corners(ring, noise, open_gap if gap is None else gap, gap is True)
    if not len(corners):
        return _resample_runs([_periodic_run(ring, noise, apart)], closed=True,
                              samples_out=samples)
    start = int(corners[0])
    order = np.roll(np.arange(n), -start)
    rolled = ring[order]
    ends = np.append((corners - start) % n, n)
    runs = []
    for k, (first, last) in enumerate(itertools.pairwise(ends)):
        points = rolled[first : last + 1] if last < n else np.vstack([rolled[first:], rolled[:1]])
        # A blunt corner's point lies on one side or the other: neither fits it, and the
        # corner is where their fits meet.
        lo, hi = int(blunt[k]), len(points) - int(blunt[(k + 1) % len(blunt)])
        runs.append(_fit_run(points[lo:hi] if hi - lo >= 2 else points, noise, apart))
    joined = _joined(runs, _CROSSING_REACH * noise, blunt)
    if gap and len(joined) > 1:
        # A cloud's points nearest a gap are those that scatter farthest into it.
        joined[0] = _trimmed_start(joined[0], runs[0].points, noise)
        joined[-2] = _trimmed_start(joined[-2][::-1], runs[-2].points, noise)[::-1]
        joined[-1] = np.vstack([joined[-2][-1], joined[0][0]])
    resampled = _resample_runs(joined, closed=False, samples_out=samples)
    untangled = _untangled(resampled, noise)
    if len(untangled) < len(resampled):
        # The loops took a share of the samples by their turn (a cloud's fit through a sharp
        # edge's points, ordered only within the scatter, winds round them): untangled
        # before the resampling, the surfaces keep theirs.
        untangled = _untangled(_resample_runs(_untangled_runs(joined, noise), closed=False,
                                              samples_out=samples), noise)
    return untangled


def _untangled_runs(runs: list[np.ndarray], noise: float) -> list[np.ndarray]:
    """Sampled runs, each from its corner to the next's (the last back to the first's),
    :func:`_untangled` as one ring and cut again at the corners left on it."""
    ring = _untangled(np.vstack([run[:-1] for run in runs]), noise)
    at = sorted({int(found[0]) for run in runs
                 if len(found := np.flatnonzero(np.all(ring == run[0], axis=1)))} or {0})
    ring = np.roll(ring, -at[0], axis=0)
    bounds = [k - at[0] for k in at] + [len(ring)]
    return [np.vstack([ring[first:last], ring[last % len(ring)][None]])
            for first, last in itertools.pairwise(bounds)]


def _trimmed_start(samples: np.ndarray, points: np.ndarray, noise: float) -> np.ndarray:
    """A sampled run cut back to where its points start but for their scatter along it:
    past as many of them as would scatter back beyond a sharp end (density times
    ``noise`` over the square root of two pi), the density taken over four scatters from
    four scatters on."""
    where = np.sort(_projected(points, samples, closed=False))
    low, high = where[0] + 4.0 * noise, where[0] + 8.0 * noise
    density = np.count_nonzero((where >= low) & (where < high)) / (4.0 * noise)
    beyond = int(density * noise / np.sqrt(2.0 * np.pi))
    if beyond < 1 or beyond >= len(where):
        return samples
    arc = _arc_length(samples)
    cut = float(where[beyond])
    keep = np.flatnonzero(arc > cut)
    if len(keep) < 2:
        return samples
    head = np.array([np.interp(cut, arc, samples[:, 0]), np.interp(cut, arc, samples[:, 1])])
    return np.vstack([head, samples[keep]])


def _in_fit_order(ring: np.ndarray, noise: float) -> tuple[np.ndarray, bool]:
    """An unordered cloud's points in the order of where they fall on a first (closed) fit
    through them, started after a gap between them along it where there is one (a base
    given without its points): a stretch longer than half the corners' reach and
    :data:`_GAP_EDGES` times the median of the :data:`_GAP_BESIDE` stretches each side, over
    which (and as far again each side) the fit turns by
    :data:`camberline.outline.SHARP_TURN` or more; the one turning most."""
    # Sampled as densely as the points are (within bounds): a coarse polyline would stray
    # from the fit by more than the scatter round a nose.
    first = _fitted(ring, noise, False, int(np.clip(len(ring), _SAMPLES, _RUN_SAMPLES[2])))
    order, where = _projection_order(ring, first, closed=True)
    ring = np.ascontiguousarray(ring[order])
    arc = _arc_length(np.vstack([first, first[:1]]))
    gaps = np.append(np.diff(where), where[0] + arc[-1] - where[-1])
    count = min(_GAP_BESIDE, (len(ring) - 1) // 2)
    around = np.concatenate([gaps[-count:], gaps, gaps[:count]])
    window = np.lib.stride_tricks.sliding_window_view(around, 2 * count + 1)
    beside = np.median(np.delete(window, count, axis=1), axis=1)
    wide = np.flatnonzero(gaps > np.maximum(_GAP_EDGES * beside, 0.5 * _CORNER_GROUP * noise))
    if not len(wide):
        return ring, False
    # Holes left by chance where the points are dense sit on a smooth stretch of the fit.
    edges = np.diff(np.vstack([first, first[:1]]), axis=0)
    heading = np.arctan2(edges[:, 1], edges[:, 0])
    turning = np.concatenate([[0.0], np.cumsum(np.angle(np.exp(1j * np.diff(heading))))])
    period = arc[-1]

    def turned(at: np.ndarray) -> np.ndarray:
        laps = np.floor(at / period)
        return np.interp(at - laps * period, arc[:-1], turning) + laps * (turning[-1] + np.angle(
            np.exp(1j * (heading[0] - heading[-1]))))

    start = where[wide] - gaps[wide]
    turn = np.abs(turned(start + 3.0 * gaps[wide]) - turned(start))
    if turn.max() < SHARP_TURN:
        return ring, False
    last = int(wide[np.argmax(turn)])
    return np.ascontiguousarray(np.roll(ring, -(last + 1), axis=0)), True


def _untangled(ring: np.ndarray, noise: float) -> np.ndarray:
    """A fitted ring without the loops within the scatter that its runs' ends may still tie
    (where two surfaces meet at a small angle): the largest piece of its valid polygon,
    counter-clockwise, from its vertex nearest the ring's first; the ring as it is when it
    is simple, or when the loops are larger than that."""
    polygon = shapely.Polygon(ring)
    if polygon.is_valid or not noise > 0:
        return ring
    parts = _faces(ring)
    if not _loops_inside(parts, noise):
        return ring
    pieces = [g for g in parts if isinstance(g, shapely.Polygon)]
    outline = np.asarray(shapely.orient_polygons(max(pieces, key=lambda g: g.area))
                         .exterior.coords)[:-1]
    start = int(np.argmin(np.hypot(*(outline - ring[0]).T)))
    return np.roll(outline, -start, axis=0)


def _noisy_corners(ring: np.ndarray, noise: float, open_gap: bool = True,
                   gap_found: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Ring indices of the real corners of scattered points (see :func:`fit_outline`),
    increasing, and which are blunt (:func:`_blunt`): where the lines through the points
    within :data:`_CORNER_GROUP` scatters behind and ahead of a point turn by
    :data:`camberline.outline.CORNER_TURN` or more, and by
    :data:`camberline.outline.CORNER_RATIO` times more than two such reaches away on either
    side (or by :data:`camberline.outline.SHARP_TURN`): the largest turn of each run of such
    points. A bend turns those lines by its curvature over the reach, a corner by its angle."""
    n = len(ring)
    reach = max(_CORNER_GROUP * noise, 1e-12)
    turn, spread = _turns_near_corners(ring, reach)
    # The turn two reaches away, on either side: along the ring by the points' spacing there.
    arc = np.concatenate([[0.0], np.cumsum(edge_lengths(ring))])
    period = float(arc[-1])
    at = np.flatnonzero(turn >= CORNER_TURN)
    offset = np.searchsorted(arc, (arc[at] + 2.0 * reach) % period) % n
    before = np.searchsorted(arc, (arc[at] - 2.0 * reach) % period) % n
    seen = turn.copy()
    unknown = np.unique(np.concatenate([offset, before]))
    unknown = unknown[np.isinf(spread[unknown])]
    seen[unknown] = np.abs(_kernels.side_turns(ring, reach, _CORNER_POINTS, unknown, False)[0])
    away = np.zeros(n)
    away[at] = np.maximum(seen[offset], seen[before])
    candidate = (turn >= SHARP_TURN) | ((turn >= CORNER_TURN) & (turn >= CORNER_RATIO * away))
    candidate &= turn >= np.where(turn >= SHARP_TURN, 0.5, 1.0) * _CORNER_SURE * noise * spread
    # A corner turns the outline as much seen from farther: scattered points do not.
    at = np.flatnonzero(candidate)
    wide, _, rough = _kernels.side_turns(ring, _CORNER_WIDER * reach, 2 * _CORNER_POINTS, at,
                                         True)
    wide = np.abs(wide)
    candidate[at] = ((wide >= CORNER_TURN) & (wide <= _CORNER_GROWTH * turn[at])
                     & (rough <= _CORNER_SIDES * noise))
    # An open outline's ends are corners of their own across a closing edge wider than two
    # ends of one sharp edge scatter apart (a blunt base given without its points), or a gap
    # found in a cloud.
    closing = float(np.hypot(*(ring[-1] - ring[0])))
    beside = float(max(np.median(lengths(np.diff(ring[: _GAP_BESIDE + 1], axis=0))),
                       np.median(lengths(np.diff(ring[-_GAP_BESIDE - 1 :], axis=0)))))
    open_base = gap_found or (open_gap and closing > max(_OPEN_BASE * noise,
                                                         _OPEN_STEPS * beside))
    if open_base:
        candidate[[0, -1]] = False
    found = []
    if candidate.any():
        # Each run of candidates (round the ring) is one corner, at its largest turn.
        index = np.flatnonzero(candidate)
        runs = np.split(index, np.flatnonzero(np.diff(index) > 1) + 1)
        if len(runs) > 1 and runs[0][0] == 0 and runs[-1][-1] == n - 1:
            runs[0] = np.concatenate([runs.pop(), runs[0]])
        found = sorted(int(run[np.argmax(turn[run])]) for run in runs)
    # Corners closer than a reach are one (the larger turn kept); an open outline's ends stay,
    # and no other corner within their wide view, whose sides there look across the gap.
    pinned = [0, n - 1] if open_base else []
    keep: list[int] = []
    for corner in found:
        if any(np.hypot(*(ring[corner] - ring[p])) <= _CORNER_WIDER * reach for p in pinned):
            continue
        if keep and np.hypot(*(ring[corner] - ring[keep[-1]])) <= _CORNERS_APART * reach:
            if turn[corner] > turn[keep[-1]]:
                keep[-1] = corner
            continue
        keep.append(corner)
    if len(keep) > 1 and np.hypot(*(ring[keep[0]] - ring[keep[-1]])) <= _CORNERS_APART * reach:
        keep.pop(0 if turn[keep[0]] < turn[keep[-1]] else -1)
    keep += pinned
    corners = np.array(sorted(set(keep)), dtype=int)
    # The turns already found at the corners, but at an open outline's ends.
    unknown = corners[np.isinf(spread[corners])]
    if len(unknown):
        turn[unknown] = np.abs(_kernels.side_turns(ring, reach, _CORNER_POINTS, unknown,
                                                   False)[0])
    return corners, _blunt(corners, turn[corners], pinned)


def _turns_near_corners(ring: np.ndarray, reach: float) -> tuple[np.ndarray, np.ndarray]:
    """The turn (absolute) and its spread per unit scatter of the lines through each vertex's
    sides within ``reach`` (:func:`camberline._compiled.side_turns`) wherever the vertex may
    be a corner; 0 and infinity elsewhere. The ring is sampled as finely as its sides are long
    (:data:`_TURN_SAMPLES` samples a side) and every vertex is looked at between the samples
    either side of one that turns by half :data:`camberline.outline.CORNER_TURN`: a corner
    turns its neighbours within the reach by about as much, so that none is missed, and the
    dense ends of a long outline cost a few samples a side instead of a side each."""
    n = len(ring)
    at, sampled, spreads = _kernels.sampled_turns(ring, reach, _CORNER_POINTS, _TURN_SAMPLES)
    turn, spread = np.zeros(n), np.full(n, np.inf)
    turn[at], spread[at] = np.abs(sampled), spreads
    near = np.flatnonzero(np.abs(sampled) >= 0.5 * CORNER_TURN)
    if len(near):
        # The vertices strictly between each such sample's neighbours (round the ring), by
        # counting the spans that cover each place from -n to 2n.
        lows = np.where(near > 0, at[near - 1], at[-1] - n) + n
        highs = np.append(at, at[0] + n)[near + 1] + n
        cover = np.cumsum(np.bincount(lows + 1, minlength=3 * n + 1)
                          - np.bincount(highs, minlength=3 * n + 1))
        between = np.unique(np.flatnonzero(cover > 0) % n)
        between = between[np.isinf(spread[between])]
        turns, spreads, _ = _kernels.side_turns(ring, reach, _CORNER_POINTS, between, False)
        turn[between], spread[between] = np.abs(turns), spreads
    return turn, spread


class _Run:
    """A fitted run: its spline over the arc length ``[0, length]``."""

    def __init__(self, spline: BSpline | None, points: np.ndarray, length: float) -> None:
        self.spline, self.points, self.length = spline, points, length

    def at(self, s: np.ndarray) -> np.ndarray:
        if self.spline is None:  # too few points: the straight edge between its ends
            share = np.clip(np.asarray(s) / max(self.length, 1e-300), 0.0, 1.0)[:, None]
            return self.points[0] + share * (self.points[-1] - self.points[0])
        return self.spline(np.clip(s, 0.0, self.length))


def _fit_run(points: np.ndarray, noise: float, apart: bool) -> _Run:
    """The penalised spline of one run between corners (see :func:`fit_outline`), of an
    outline whose points lie ``apart`` (:data:`_POINTS_PER_BASIS`)."""
    m = len(points)
    if m < 2 * (_PENALTY_ORDER + 2):
        return _Run(None, points[[0, -1]], float(np.hypot(*(points[-1] - points[0]))))
    spacing = float(_arc_length(points)[-1]) / (m - 1)
    width = max(1, 2 * int(np.ceil(1.5 * noise / max(spacing, 1e-300))) + 1)
    s = _arc_length(_running_mean(points, width))
    per_basis = _POINTS_PER_BASIS[0 if apart and m >= _LONG_RUN else 1]
    basis = int(max(_PENALTY_ORDER + 5, min(m // per_basis, _MAX_BASIS)))
    weights, bend, log_weight = None, None, None
    for rounds in range(_PROJECTIONS + 1):
        spline, log_weight = _penalised_spline(s, points, basis, noise, weights, bend,
                                               log_weight)
        if rounds == _PROJECTIONS:
            break
        rough = np.hypot(*np.diff(spline.c, _PENALTY_ORDER, axis=0).T)
        rough = uniform_filter1d(median_filter(rough, size=_ADAPT_WINDOW, mode="nearest"),
                                 _ADAPT_WINDOW, mode="nearest")
        typical = float(np.median(rough))
        weights = (np.minimum((typical / np.maximum(rough, 1e-300)) ** _ADAPT_POWER, _ADAPT_MOST)
                   if typical > 0 else None)
        s = _reparameterised(spline, s, points)
        gaps = np.diff(s)
        if np.percentile(gaps, 5) > _EVEN_SPACING * np.median(gaps):
            dense_s = np.linspace(s[0], s[-1], _run_samples(m) + 1)
            bend = dense_s, _warped(spline(dense_s), _KNOT_TURN)
    length = float(_arc_length(spline(np.linspace(s[0], s[-1], _run_samples(m) + 1)))[-1])
    # The spline over its own arc length, near enough (the parameter is the fit's arc length).
    return _Run(_rescaled(spline, s[0], s[-1], length), points, length)


def _periodic_run(ring: np.ndarray, noise: float, apart: bool) -> np.ndarray:
    """Dense samples of a ring without corners, fitted as one run with a tenth of it (at
    least 16 points) wrapped on at either end, cut back to one turn from the fit's point
    nearest the ring's first point round to the next."""
    n = len(ring)
    pad = max(16, n // 10)
    wrapped = np.vstack([ring[-pad:], ring, ring[: pad + 1]])
    run = _fit_run(wrapped, noise, apart)
    dense = run.at(np.linspace(0.0, run.length, 8 * len(wrapped) + 1))
    arc = _arc_length(dense)
    distance = np.hypot(*(dense - ring[0]).T)
    lo = int(np.argmin(np.where(arc < 0.5 * arc[-1], distance, np.inf)))
    hi = int(np.argmin(np.where(arc >= 0.5 * arc[-1], distance, np.inf)))
    turn = dense[lo : hi + 1].copy()
    turn[-1] = turn[0]
    return turn


def _penalised_spline(s: np.ndarray, points: np.ndarray, basis: int, noise: float,
                      weights: np.ndarray | None,
                      bend: tuple[np.ndarray, np.ndarray] | None = None,
                      near: float | None = None) -> tuple[BSpline, float]:
    """The cubic B-spline of ``basis`` coefficients, knots at the parameters' quantiles
    (blended half and half with those of ``bend``'s measure, a warped arc length at
    parameters, when given), fitted to ``points`` with weighted third differences of its
    coefficients penalised, the penalty's weight minimising Mallows' Cp with scatter
    ``noise``."""
    degree = 3
    levels = np.linspace(0.0, 1.0, basis - degree + 1)
    if bend is None:
        # The parameters' quantiles (they increase: no sort needed).
        inner = np.interp(levels * (len(s) - 1), np.arange(len(s)), s)
    else:
        grid, warp = bend
        share = 0.5 * (np.searchsorted(np.sort(s), grid) / len(s) + warp / warp[-1])
        inner = np.interp(levels, np.maximum.accumulate(share), grid)
    inner[0], inner[-1] = s[0], s[-1]
    # Distinct knots (points tied in their parameter would stack them): a coefficient fewer
    # for each one dropped.
    inner = inner[np.concatenate([[True], np.diff(inner) > 1e-9 * (s[-1] - s[0])])]
    inner[-1] = s[-1]
    basis = len(inner) + degree - 1
    knots = np.concatenate([[s[0]] * degree, inner, [s[-1]] * degree])
    gram, rhs = _kernels.spline_normal_equations(np.ascontiguousarray(s, dtype=float), knots,
                                                 np.ascontiguousarray(points, dtype=float))
    # A ridge far below the data's weight keeps a coefficient that no point pins solvable.
    gram[0] += 1e-12 * float(gram[0].max())
    penalty = _difference_band(basis, _PENALTY_ORDER, weights)
    dims = points.shape[1]
    yty = float(np.sum(points * points))
    scale = float(gram[0].mean()) / max(float(penalty[0].mean()), 1e-300)

    def risk(log_weight: float) -> tuple[float, np.ndarray]:
        coef, trace, rss = _kernels.penalised_solve(gram, penalty, rhs,
                                                    scale * np.exp(log_weight), yty)
        value = max(rss, 0.0) + 2.0 * noise * noise * dims * trace
        return (value if np.isfinite(value) else np.inf), coef

    lo, hi, grid, steps = _SEARCH
    if near is None:
        logs = np.linspace(lo, hi, int(grid))
        values = [risk(x)[0] for x in logs]
        best = int(np.argmin(values))
        a, b = logs[max(best - 1, 0)], logs[min(best + 1, len(logs) - 1)]
    else:
        a, b = near - _SEARCH_NEAR, near + _SEARCH_NEAR
    # Golden-section search, one new evaluation a step.
    golden = 0.5 * (np.sqrt(5.0) - 1.0)
    c, d = b - golden * (b - a), a + golden * (b - a)
    fc, fd = risk(c)[0], risk(d)[0]
    for _ in range(int(steps)):
        if fc < fd:
            b, d, fd = d, c, fc
            c = b - golden * (b - a)
            fc = risk(c)[0]
        else:
            a, c, fc = c, d, fd
            d = a + golden * (b - a)
            fd = risk(d)[0]
    best = 0.5 * (a + b)
    return BSpline(knots, risk(best)[1], degree), best


def _difference_band(size: int, order: int, weights: np.ndarray | None) -> np.ndarray:
    """The lower band of ``D^T W D``, ``D`` the ``order``-th differences of ``size``
    coefficients and ``W`` the diagonal of ``weights`` (ones by default)."""
    stencil = np.diff(np.eye(order + 1), order, axis=0)[0]  # (-1, 3, -3, 1) for the third
    rows = size - order
    w = np.ones(rows) if weights is None else weights
    if len(w) != rows:  # a coefficient fewer or more than the round the weights came from
        w = np.interp(np.linspace(0.0, 1.0, rows), np.linspace(0.0, 1.0, len(w)), w)
    band = np.zeros((order + 1, size))
    for a in range(order + 1):
        for b in range(a, order + 1):
            np.add.at(band[b - a], np.arange(rows) + a, w * stencil[a] * stencil[b])
    return band


def _reparameterised(spline: BSpline, s: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Each point's parameter moved to its nearest point on the fit (searched on a dense
    polyline of it near its present parameter), as the fit's arc length there, increasing."""
    m = len(points)
    dense_s = np.linspace(s[0], s[-1], _run_samples(m) + 1)
    dense = spline(dense_s)
    arc = _arc_length(dense)
    at = np.clip(np.searchsorted(dense_s, s), 1, len(dense_s) - 1)
    starts = np.clip(at[:, None] + np.arange(-3, 1), 0, len(dense_s) - 2)
    found = _kernels.nearest_feet(np.ascontiguousarray(points, dtype=float),
                                  np.ascontiguousarray(dense), dense_s, starts)
    found[0], found[-1] = dense_s[0], dense_s[-1]
    found = np.interp(np.maximum.accumulate(found), dense_s, arc)
    # Strictly increasing: ties (points whose feet coincide) a hair apart.
    return found + 1e-9 * arc[-1] * np.arange(m) / m


def _rescaled(spline: BSpline, lo: float, hi: float, length: float) -> BSpline:
    """The same spline over ``[0, length]`` instead of ``[lo, hi]``."""
    factor = length / max(hi - lo, 1e-300)
    return BSpline((spline.t - lo) * factor, spline.c, spline.k)


def _blunt(corners: np.ndarray, turn: np.ndarray, pinned: list[int]) -> np.ndarray:
    """Which corners (ring indices, their ``turn``) are blunt, turning the outline by less
    than :data:`camberline.outline.BLUNT_TURN` (a base's, a plate's, not a sharp edge's) next
    to another such (a base has two), but for an open outline's ``pinned`` ends."""
    blunt = turn < BLUNT_TURN
    # A lone one is no base's: a noisy nose read as a corner, whose runs drawn on straight
    # would cut it.
    blunt &= np.roll(blunt, 1) | np.roll(blunt, -1)
    blunt &= len(corners) > 1
    return blunt & ~np.isin(corners, pinned)


def _joined(runs: list[_Run], near: float, blunt: np.ndarray) -> list[np.ndarray]:
    """Dense samples of each run, cut where consecutive runs cross within ``near`` of their
    shared corner or else joined halfway between their ends (the last run meets the
    first). Where the corner at a run's start is ``blunt`` (one flag a run), the two are
    drawn on straight past their ends, by twice the gap between them and a scatter more,
    to cross."""
    samples = [_unhooked(run.at(np.linspace(0.0, run.length, _run_samples(len(run.points)) + 1)))
               for run in runs]
    count = len(samples)
    for j in range(count):
        before, after = samples[j], samples[(j + 1) % count]
        cut = None
        if blunt[(j + 1) % count] and count > 1:
            reach = 2.0 * float(np.hypot(*(after[0] - before[-1]))) + near / _CROSSING_REACH
            longer_before, longer_after = _drawn_on(before, reach), _drawn_on(after[::-1], reach)
            cut = _crossing(longer_before, longer_after[::-1], max(near, 2.0 * reach))
            if cut is not None:
                before, after = longer_before, longer_after[::-1]
        if cut is None:
            cut = _crossing(before, after, near) if count > 1 or len(before) > 8 else None
        if cut is None:
            middle = 0.5 * (before[-1] + after[0])
            before[-1] = middle
            after[0] = middle
            continue
        i, k, point = cut
        samples[j] = np.vstack([before[: i + 1], point])
        if count == 1:
            samples[j] = np.vstack([point, samples[j][k + 1 :]])
        else:
            samples[(j + 1) % count] = np.vstack([point, after[k + 1 :]])
    return samples


def _drawn_on(samples: np.ndarray, reach: float) -> np.ndarray:
    """A sampled run's last ``reach`` (where a fit's end may curl into its corner) redrawn
    straight, along its chord over the ``reach`` before, and drawn on twice as far past."""
    def back_to(at: int) -> int:
        far = np.flatnonzero(np.hypot(*(samples[: at + 1] - samples[at]).T) >= reach)
        return int(far[-1]) if len(far) else 0

    behind = back_to(len(samples) - 1)
    direction = samples[behind] - samples[back_to(behind)]
    size = float(np.hypot(*direction))
    if size == 0:
        return samples
    steps = np.linspace(0.0, 3.0 * reach, 25)[1:, None]
    return np.vstack([samples[: behind + 1], samples[behind] + steps * direction / size])


def _unhooked(samples: np.ndarray) -> np.ndarray:
    """A sampled run without the hooks a fit may end in (its last few samples doubling back
    within the scatter): it starts at the sample farthest back along its first twentieth's
    chord, and ends at the one farthest on along its last's."""
    m = len(samples)
    reach = max(2, m // 20)
    ahead = samples[reach] - samples[0]
    first = int(np.argmin((samples[: reach + 1] - samples[0]) @ ahead))
    behind = samples[-1] - samples[-reach - 1]
    last = m - 1 - reach + int(np.argmax((samples[-reach - 1 :] - samples[-1]) @ behind))
    return samples[first : last + 1] if last - first >= 2 else samples


def _crossing(before: np.ndarray, after: np.ndarray, near: float
              ) -> tuple[int, int, np.ndarray] | None:
    """Where the end of one sampled run crosses the start of the next (segment indices and
    the point) within ``near`` of their shared corner and :data:`_END_SHARE` of either,
    nearest the runs' middles; None if they do not."""
    corner = 0.5 * (before[-1] + after[0])
    reach_a = _within(before[::-1], corner, near, _END_SHARE)
    reach_b = _within(after, corner, near, _END_SHARE)
    a0, a1 = before[-reach_a - 1 : -1], before[-reach_a:]
    b0, b1 = after[:reach_b], after[1 : reach_b + 1]
    r, q = (a1 - a0)[:, None, :], (b1 - b0)[None, :, :]
    gap = b0[None, :, :] - a0[:, None, :]
    den = r[..., 0] * q[..., 1] - r[..., 1] * q[..., 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (gap[..., 0] * q[..., 1] - gap[..., 1] * q[..., 0]) / den
        u = (gap[..., 0] * r[..., 1] - gap[..., 1] * r[..., 0]) / den
    hit = (den != 0) & (t >= 0) & (t <= 1) & (u >= 0) & (u <= 1)
    if not hit.any():
        return None
    ia, ib = np.nonzero(hit)
    # The crossing nearest both runs' middles: loops between it and the ends are cut off too.
    pick = int(np.argmin(ia + (reach_b - ib)))
    i, k = int(ia[pick]), int(ib[pick])
    point = a0[i] + t[i, k] * (a1[i] - a0[i])
    return len(before) - reach_a - 1 + i, k, point


def _within(samples: np.ndarray, corner: np.ndarray, near: float, share: float) -> int:
    """Samples from the first on that lie within ``near`` of ``corner``, within ``share`` of
    them (at least two)."""
    most = max(2, int(share * len(samples)))
    far = np.flatnonzero(np.hypot(*(samples[: most + 1] - corner).T) > near)
    return int(max(2, min(most, far[0] if len(far) else most)))


def _resample_runs(samples: list[np.ndarray], closed: bool, samples_out: int = _SAMPLES
                   ) -> np.ndarray:
    """The runs' samples (each from corner to corner) resampled to ``samples_out`` points in
    all, evenly in arc length plus :data:`_SAMPLE_TURN` per radian of turn, the corners kept;
    ``closed``: one run round the whole ring, its last sample its first."""
    measures = [_warped(run) for run in samples]
    total = sum(float(w[-1]) for w in measures)
    out = []
    for run, warped in zip(samples, measures, strict=True):
        count = max(2, round(samples_out * float(warped[-1]) / max(total, 1e-300)))
        at = np.linspace(0.0, float(warped[-1]), count + 1)[:-1]
        out.append(np.column_stack([np.interp(at, warped, run[:, 0]),
                                    np.interp(at, warped, run[:, 1])]))
    ring = np.vstack(out)
    if closed and len(ring) > 1 and np.hypot(*(ring[-1] - ring[0])) == 0:
        ring = ring[:-1]
    return ring


def _warped(samples: np.ndarray, turn_weight: float = _SAMPLE_TURN) -> np.ndarray:
    """Cumulative arc length plus ``turn_weight`` per radian of turn along samples."""
    edges = np.diff(samples, axis=0)
    lengths = np.hypot(*edges.T)
    heading = np.arctan2(edges[:, 1], edges[:, 0])
    turn = np.abs(np.angle(np.exp(1j * np.diff(heading))))
    turn[:2] = turn[-2:] = 0.0  # a run's ends, moved onto its corners, turn by nothing real
    per_edge = lengths + turn_weight * 0.5 * (np.append(turn, 0.0) + np.insert(turn, 0, 0.0))
    return np.concatenate([[0.0], np.cumsum(per_edge)])


def _run_samples(points: int) -> int:
    """Samples of a fitted run of ``points`` points (see :data:`_RUN_SAMPLES`)."""
    fewest, each, most = _RUN_SAMPLES
    return int(min(max(fewest, each * points), most))


def _running_mean(points: np.ndarray, width: int) -> np.ndarray:
    """Each point's mean with its neighbours, ``width`` in all (fewer at the ends)."""
    if width <= 1:
        return points
    return np.column_stack([uniform_filter1d(points[:, c], width, mode="nearest")
                            for c in range(points.shape[1])])


def _arc_length(points: np.ndarray) -> np.ndarray:
    return np.concatenate([[0.0], np.cumsum(lengths(np.diff(points, axis=0)))])
