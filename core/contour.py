"""Stage 1: read, validate and clean the airfoil outline.

``read_dat`` turns the text of a coordinate file into points; ``prepare_contour`` turns points
(an ordered outline in either direction, or an unordered cloud) into one simple,
counter-clockwise ring in a normalised frame, or raises :class:`~camberline.errors.ContourError`.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import shapely
from scipy.spatial import Delaunay, cKDTree

from . import _kernels
from .bodies import nearest_neighbours, renumbered, separate_bodies, triangulate
from .errors import ContourError, ErrorCode
from .frame import Frame, normalising_frame
from .measured import (
    MIN_MEASURED_POINTS,
    SCATTER_FLOOR,
    estimate_noise,
    measured_noise,
    order_cloud,
    printed_step,
)
from .options import InputKind
from .polyline import cyclic_shift, edge_lengths, extent, signed_area

__all__ = ["MIN_POINTS", "SEVERAL_BODIES", "Contour", "decode_text", "prepare_contour", "read_dat",
           "read_dat_elements"]

MIN_POINTS = 10
"""Fewest distinct points accepted: fewer cannot describe a leading edge and two surfaces."""
SEVERAL_BODIES = ("A section of several elements (slat, main element, flap) is read one "
                  "element at a time by camberline.extract_elements and POST "
                  "/v1/camber/elements.")
"""What a refusal of several bodies adds: where they are read."""

# Relative tolerances in the normalised frame (largest extent 1).
_DUPLICATE = 1e-12
_MIN_AREA = 1e-7
_MAX_FOLD = 16
"""Vertices either side of a tip that printed digits may round onto each other: a sharp
trailing edge printed to five decimals puts the last few stations of both surfaces on one
point (NACA 0006 from 400 cosine stations: the last on y = 0 each side)."""
# An ordered outline's path is about its convex hull's perimeter; a shuffled cloud's is many
# times longer. Between the two, an outline that crosses itself stays "ordered" and is
# reported as self-intersecting rather than silently re-ordered.
_CLOUD_PATH_RATIO = 3.0
# A scan scattered more than it is spaced has a longer path too, but the path through every
# k-th of its points is short again (k doubled while this many of them remain), where every
# k-th point of a shuffled cloud still jumps across the section.
_THINNED_PATH = 64
_JUMP = 3.0
"""An ordered path's step this many times longer than both steps beside it may cross from one
body to another (the path from an element's last point to the next's first)."""

_HULL_SAMPLE = 2048
"""Points of a path its convex hull is taken over (every k-th one, the last included)."""
_MANY_STEPS = 1000
"""An ordered path of this many steps has few enough steps between bodies to leave its 99th
percentile step a step along one (:func:`_jumps`)."""
_HULL_SCATTER = 0.25
"""A cloud whose tightest hull scatters by this share of the measured points' floor or
more is ordered along its spanning tree too: measured, it may seem to scatter less along
the hull than it does."""

_MSES_SEPARATOR = [999.0, 999.0]
"""The line MSES puts between the elements of a blade file."""
_FORTRAN_EXPONENT = re.compile(r"(?<=[\d.])[dD](?=[+-]?\d)")
_COMMENT_PREFIXES = ("#", "!", "%", "//")
_MINUS_SIGNS = dict.fromkeys(map(ord, "\u2010\u2011\u2012\u2013\u2014\u2015\u2212\ufe63\uff0d"),
                             "-")
"""Dashes and minus signs that text copied from PDFs and word processors puts for ``-``."""
_INVISIBLE = dict.fromkeys(map(ord, "\u200b\u200c\u200d\u2060\ufeff"))
"""Zero-width characters (and a byte-order mark left in the text): removed."""
_SEPARATOR_COMMA = re.compile(r"\s*,\s+|\s+,\s*|^,|,$")
_TOKEN_SPLIT = re.compile(r"[\s;]+")
_DECIMAL_COMMA = re.compile(r"[+-]?\d*,\d+(?:[eE][+-]?\d+)?")
_NUMBER = re.compile(r"[+-]?(?:(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?|nan|inf(?:inity)?)",
                     re.IGNORECASE)
"""A number as ``float`` reads it (NaN and infinities too: refused later as ``non_finite``)."""
_BOMS = ((b"\x00\x00\xfe\xff", "utf-32-be"), (b"\xff\xfe\x00\x00", "utf-32-le"),
         (b"\xef\xbb\xbf", "utf-8-sig"), (b"\xfe\xff", "utf-16-be"), (b"\xff\xfe", "utf-16-le"))
"""Byte-order marks, UTF-32's before UTF-16's (whose little-endian mark begins UTF-32's)."""


@dataclass(frozen=True, eq=False)
class Contour:
    """A validated airfoil outline.

    Attributes
    ----------
    ring : ndarray, shape (n, 2)
        Distinct vertices, counter-clockwise, in the normalised frame, closing edge implied.
    frame : Frame
        Normalised frame -> input coordinates.
    kind : InputKind
        How the input was read.
    open_gap : bool
        True when an ordered input did not return to its first point: the closing edge
        ``ring[-1] -> ring[0]`` was not drawn in the input (it may be an open trailing edge,
        or just the ring's last edge when the closing vertex was left out).
    noise : float
        The points' scatter about a smooth outline (normalised frame) when they read as
        measured ones (:func:`camberline.measured.measured_noise`), else 0.
    crossing : bool
        True when the ring of measured points crosses itself: only a fit through them may be
        an outline (if it is simple, the crossings lay within their scatter). Found when
        first asked: a fit through measured points does not ask.
    step : float
        The decimal step the input's coordinates are printed to
        (:func:`camberline.measured.printed_step`), normalised frame; 0 for computed ones.
    """

    ring: np.ndarray
    frame: Frame
    kind: InputKind
    open_gap: bool
    noise: float = 0.0
    step: float = 0.0

    @cached_property
    def crossing(self) -> bool:
        # Any other ring that crosses itself is refused as self-intersecting when prepared.
        return self.noise > 0 and not shapely.Polygon(self.ring).is_valid


def decode_text(data: bytes) -> str:
    """The text of a coordinate file from its bytes.

    A byte-order mark says the encoding (UTF-8, UTF-16 or UTF-32, either byte order);
    without one the bytes are UTF-8, or else Windows-1252 (the other encoding such files
    come in), where an undefined byte becomes U+FFFD and its line cannot be read.

    Parameters
    ----------
    data : bytes

    Returns
    -------
    str

    Examples
    --------
    >>> decode_text("1.0 \u22120.5".encode("utf-16"))
    '1.0 \u22120.5'
    >>> decode_text(b"0.5 0.06\\r\\n")
    '0.5 0.06\\r\\n'
    """
    for bom, encoding in _BOMS:
        if data.startswith(bom):
            return data.decode(encoding, errors="replace").removeprefix("\ufeff")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        return data.decode("cp1252", errors="replace")


def _tokens(line: str) -> list[str]:
    """Number-like tokens of a line: whitespace, semicolons and commas next to whitespace
    separate; a line of one token splits at its commas; a comma inside a token without a
    point is a decimal comma."""
    tokens = [t for t in _TOKEN_SPLIT.split(_SEPARATOR_COMMA.sub(" ", line)) if t]
    if len(tokens) == 1 and "," in tokens[0]:
        tokens = tokens[0].split(",")
    return [t.replace(",", ".") if _DECIMAL_COMMA.fullmatch(t) else t for t in tokens]


def _numbers(line: str) -> list[float] | None:
    """The numbers on a line, or None when it holds anything but numbers (text)."""
    line = _FORTRAN_EXPONENT.sub("e", line.translate(_MINUS_SIGNS))
    tokens = _tokens(line)
    if not tokens or not all(_NUMBER.fullmatch(t) for t in tokens):
        return None
    return [float(t) for t in tokens]


def read_dat(text: str) -> np.ndarray:
    """Read airfoil coordinates from the text of a Selig or Lednicer ``.dat`` file.

    Name and header lines, an ISES domain line (four numbers) before the coordinates,
    comment lines (``#``, ``!``, ``%``, ``//``), blank lines, tabs, commas or semicolons
    between numbers, decimal commas, Unicode minus signs and dashes, non-breaking and other
    Unicode spaces, Fortran ``D`` exponents, text footers after the last coordinate and a
    constant z column are all handled. No line of numbers is ever dropped: one that is not
    a coordinate pair (or triple) inside or after the coordinates is an error that names it.
    Bytes are turned into text by :func:`decode_text`.

    Parameters
    ----------
    text : str
        The file's content.

    Returns
    -------
    ndarray, shape (n, 2)
        The points in file order; a Lednicer file (a line of the two surfaces' point
        counts, then each surface from the leading edge) is rewritten in Selig order (upper
        surface trailing edge -> leading edge, then lower surface leading edge -> trailing
        edge).

    Raises
    ------
    ContourError
        ``parse_error`` when there are no coordinates, when a line inside the coordinate
        block is not a coordinate line, when a line of numbers after it is not one either, or
        when a Lednicer file's counts do not match the lines that follow; the message names
        the line.

    Examples
    --------
    >>> text = \'\'\'NACA 0012 (coarse)
    ... 1.0 0.0013
    ... 0.5 0.0529
    ... 0.0 0.0
    ... 0.5 \u22120.0529
    ... 1,0 \u20130,0013\'\'\'
    >>> read_dat(text)[3:].tolist()
    [[0.5, -0.0529], [1.0, -0.0013]]
    """
    rows: list[tuple[int, list[float] | None]] = []  # (line number, numbers or None for text)
    for number, raw in enumerate(text.translate(_INVISIBLE).splitlines(), start=1):
        line = raw.strip()
        if not line or line.startswith(_COMMENT_PREFIXES):
            continue
        rows.append((number, _numbers(line)))
    coordinate = [i for i, (_, v) in enumerate(rows) if v is not None and len(v) in (2, 3)]
    if not coordinate:
        raise ContourError(ErrorCode.PARSE_ERROR, f"no coordinates found: {_no_pairs(rows)}")
    first, last = coordinate[0], coordinate[-1]
    for number, values in rows[first : last + 1]:
        if values is None or len(values) not in (2, 3) or values == _MSES_SEPARATOR:
            _refuse_elements(text)
            what = "text" if values is None else f"{len(values)} numbers"
            raise ContourError(
                ErrorCode.PARSE_ERROR, f"line {number}: {what} inside the coordinate block"
            )
    for number, values in rows[last + 1 :]:
        if values is not None:  # text footers go; numbers never do
            raise ContourError(
                ErrorCode.PARSE_ERROR,
                f"line {number}: {len(values)} numbers after the coordinates, not a pair",
            )
    values = [rows[i][1] for i in range(first, last + 1)]
    widths = {len(v) for v in values}
    if len(widths) > 1:
        raise ContourError(ErrorCode.PARSE_ERROR, "coordinate lines mix two and three columns")
    points = np.array(values, dtype=float)
    if points.shape[1] == 3:
        points = _drop_constant_column(points)
    return _from_lednicer(points, rows[first][0])


def _no_pairs(rows: list[tuple[int, list[float] | None]]) -> str:
    """Why lines read hold no coordinates, in a file's terms."""
    if not rows:
        return "the text is empty"
    numbers = [(number, values) for number, values in rows if values is not None]
    if not numbers:
        return f"line {rows[0][0]} is not a coordinate line, nor is any other"
    widths = sorted({len(values) for _, values in numbers})
    number, values = numbers[0]
    counts = " or ".join(str(width) for width in widths)
    return (f"its lines of numbers hold {counts} numbers each (line {number}: {len(values)}); "
            "coordinates are two numbers a line (x y), or three (x y z) in a plane")


def _refuse_elements(text: str) -> None:
    """Refuse, as several outlines, a file of several elements' blocks
    (:func:`read_dat_elements`), each a closed outline of :data:`MIN_POINTS` points."""
    try:
        blocks = read_dat_elements(text)
    except ContourError:
        return
    if len(blocks) > 1 and all(len(points) >= MIN_POINTS and _closes(points)
                               for _, points in blocks):
        raise ContourError(ErrorCode.MULTIPLE_LOOPS, (
            f"the file holds {len(blocks)} blocks of coordinates, one element each "
            f"(separated by name lines, blank lines or MSES's 999.0 999.0 lines). "
            f"{SEVERAL_BODIES}"))


def read_dat_elements(text: str) -> list[tuple[str, np.ndarray]]:
    """Read the elements of a multi-element section from one ``.dat`` file: a block of
    coordinates per element, each after its name line, or the blocks separated by blank
    lines or by MSES's ``999.0 999.0`` lines (after a name line and an ISES domain line).

    Each block is read as :func:`read_dat` reads a file (Lednicer blocks included); blocks
    split by blank lines only are elements if each closes on itself (its first and last
    points within a tenth of its extent), else one outline (a Lednicer file's surfaces).
    The blocks are named by the name lines before them if each has one (else a name line
    is the file's title).

    Parameters
    ----------
    text : str
        The file's content.

    Returns
    -------
    list of (str, ndarray)
        Each element's name (its name line, or ``""`` for all) and points, in file order.

    Raises
    ------
    ContourError
        ``parse_error`` as :func:`read_dat`, naming the line.

    Examples
    --------
    >>> square = "0 0\\n1 0\\n1 1\\n0 1\\n0 0\\n"
    >>> text = "slat\\n" + square + "main\\n" + square.replace("1", "2")
    >>> [(name, len(points)) for name, points in read_dat_elements(text)]
    [('slat', 5), ('main', 5)]
    >>> mses = "two\\n" + square + "999.0 999.0\\n" + square
    >>> [len(points) for _, points in read_dat_elements(mses)]
    [5, 5]
    """
    groups: list[tuple[str, list[list[tuple[int, list[float]]]]]] = []
    name, runs, seen = "", [[]], False

    def close() -> None:
        if any(runs):
            groups.append((name, [run for run in runs if run]))

    for number, raw in enumerate(text.translate(_INVISIBLE).splitlines(), start=1):
        line = raw.strip()
        if line.startswith(_COMMENT_PREFIXES):
            continue
        if not line:
            if runs[-1]:
                runs.append([])
            continue
        values = _numbers(line)
        if values is None or values == _MSES_SEPARATOR:
            close()
            name, runs = ("" if values is not None else line), [[]]
            continue
        if len(values) == 4 and not seen:  # an ISES domain line
            continue
        seen = True
        runs[-1].append((number, values))
    close()
    blocks = []
    for block_name, block_runs in groups:
        points = [_block_points(run) for run in block_runs]
        if len(points) > 1 and not all(_closes(p) for p in points):
            points = [_block_points([row for run in block_runs for row in run])]
        blocks += [(block_name if k == 0 else "", p) for k, p in enumerate(points)]
    if not blocks:
        raise ContourError(ErrorCode.PARSE_ERROR, "no coordinates found: the text holds none")
    if not all(block_name for block_name, _ in blocks):  # a title line, not a name each
        blocks = [("", points) for _, points in blocks]
    return blocks


def _block_points(rows: list[tuple[int, list[float]]]) -> np.ndarray:
    """One block's lines of numbers as its points (as :func:`read_dat` reads them)."""
    for number, values in rows:
        if len(values) not in (2, 3):
            raise ContourError(ErrorCode.PARSE_ERROR, f"line {number}: {len(values)} numbers "
                               "inside a block of coordinates")
    if len({len(values) for _, values in rows}) > 1:
        raise ContourError(ErrorCode.PARSE_ERROR, f"lines {rows[0][0]}-{rows[-1][0]}: "
                           "coordinate lines mix two and three columns")
    points = np.array([values for _, values in rows], dtype=float)
    if points.shape[1] == 3:
        points = _drop_constant_column(points)
    return _from_lednicer(points, rows[0][0])


def _closes(points: np.ndarray) -> bool:
    """Whether a block's first and last points are within a tenth of its extent."""
    span = extent(points) if len(points) > 2 else 0.0
    return span > 0 and float(np.hypot(*(points[-1] - points[0]))) <= 0.1 * span


def _drop_constant_column(xyz: np.ndarray) -> np.ndarray:
    spans = np.ptp(xyz, axis=0)
    constant = np.flatnonzero(spans <= 1e-12 * max(float(spans.max()), 1e-300))
    if len(constant) != 1:
        raise ContourError(
            ErrorCode.PARSE_ERROR,
            "three-column coordinates must keep one column constant (a plane)",
        )
    return np.delete(xyz, constant[0], axis=1)


def _from_lednicer(points: np.ndarray, line: int) -> np.ndarray:
    """Rewrite a Lednicer file (counts line, upper LE->TE, lower LE->TE) in Selig order.

    The first row is a counts line when both its numbers are whole, at least 2 and larger
    than every coordinate after it (counts of points, not a point of the outline); then the
    counts must add up to the rows that follow.
    """
    counts, rest = points[0], points[1:]
    if not (len(rest) and np.all(counts >= 2) and np.all(counts == np.round(counts))
            and counts.min() > np.abs(rest).max()):
        return points
    n_upper, n_lower = (int(c) for c in counts)
    if n_upper + n_lower != len(rest):
        raise ContourError(
            ErrorCode.PARSE_ERROR,
            f"line {line}: Lednicer counts {n_upper} + {n_lower} = {n_upper + n_lower} points, "
            f"but {len(rest)} coordinate lines follow",
        )
    upper = rest[:n_upper]
    lower = rest[n_upper:]
    return np.concatenate([upper[::-1], lower])


def prepare_contour(points: np.ndarray) -> Contour:
    """Validate points and build the outline ring the pipeline works on.

    Parameters
    ----------
    points : array_like, shape (n, 2)
        An ordered outline (either direction, any start, closed or open) or an unordered
        cloud of outline points; which one it is, is detected.

    Returns
    -------
    Contour

    Points that scatter as measured ones do (:func:`camberline.measured.measured_noise`)
    carry their scatter as the contour's ``noise``; their polygon may cross itself
    (``crossing``: whether within their scatter, the fit through them tells), and an
    unordered cloud of them is ordered along the longest path of its
    spanning tree (:func:`camberline.measured.order_cloud`) where no hull passes through all
    of its points.

    Raises
    ------
    ContourError
        ``parse_error`` (not an (n, 2) array), ``non_finite``, ``too_few_points``,
        ``zero_area``, ``multiple_loops``, ``self_intersecting`` (crossings larger than the
        points' scatter), ``cloud_ambiguous``.

    Examples
    --------
    >>> import camberline
    >>> contour = prepare_contour(camberline.naca("0012", 40)[::-1])  # clockwise in, ccw out
    >>> contour.kind, len(contour.ring), contour.open_gap, contour.noise
    (<InputKind.ORDERED: 'ordered'>, 39, False, 0.0)
    >>> noisy = camberline.naca("0012", 2000) + np.random.default_rng(0).normal(0, 1e-4, (2000, 2))
    >>> contour = prepare_contour(noisy)
    >>> round(contour.noise / 1e-4, 1), contour.crossing
    (1.0, True)
    """
    points = np.asarray(points, dtype=float)
    if points.ndim != 2 or points.shape[1] != 2:
        raise ContourError(ErrorCode.PARSE_ERROR, "points must be a list of [x, y] pairs")
    if not np.all(np.isfinite(points)):
        raise ContourError(ErrorCode.NON_FINITE, "coordinates must be finite numbers")
    if len(points) < MIN_POINTS:
        raise ContourError(
            ErrorCode.TOO_FEW_POINTS, f"{len(points)} points given, at least {MIN_POINTS} needed"
        )
    frame = normalising_frame(points)
    if not np.isfinite(frame.scale) or frame.scale <= 0:
        raise ContourError(ErrorCode.ZERO_AREA, "all points coincide or their extent overflows")
    local = frame.to_local(points)
    path = _drop_repeats(local)
    if len(path) < MIN_POINTS:
        raise ContourError(
            ErrorCode.TOO_FEW_POINTS, f"{len(path)} distinct points, at least {MIN_POINTS} needed"
        )
    # The hull of the path's line is its points' hull; a line is built at once, a multipoint
    # point by point. A dense path's hull is its sample's to far below any use of it (its
    # perimeter against the path's, its area against nothing).
    sample = path[:: max(1, len(path) // _HULL_SAMPLE)]
    hull = shapely.convex_hull(shapely.linestrings(np.vstack([sample, path[-1:]])))
    step = printed_step(points) / frame.scale
    if _looks_unordered(path, hull):
        # One triangulation of the cloud for its bodies and its hull.
        twins = np.array(sorted(cKDTree(path).query_pairs(_DUPLICATE)), dtype=int)
        cloud = np.ascontiguousarray(np.delete(path, twins.reshape(-1, 2)[:, 1], axis=0))
        triangulation, nearest = triangulate(cloud), nearest_neighbours(cloud)
        _refuse_several_bodies(cloud, triangulation=triangulation, nearest=nearest[1])
        ring, noise = _cloud_outline(cloud, step, triangulation, nearest)
        kind, open_gap = InputKind.POINT_CLOUD, False
    else:
        if _jumps(path):
            _refuse_several_bodies(path, ordered=True)
        open_gap = bool(np.hypot(*(local[-1] - local[0])) > _DUPLICATE)
        ring, noise = _ordered_outline(path, float(shapely.area(hull)), step)
        kind = InputKind.ORDERED
    return Contour(ring=ring, frame=frame, kind=kind, open_gap=open_gap, noise=noise,
                   step=step)


def _unfolded(ring: np.ndarray) -> np.ndarray:
    """The ring without the vertices that fold back onto themselves round a tip: where the
    ``m``-th vertex before one is the ``m``-th after it, for ``m`` from 1 up to
    :data:`_MAX_FOLD`, the pairs are dropped and the tip kept (a zero-width spike of
    rounded stations, the surfaces' last points printed onto one).

    Examples
    --------
    >>> ring = np.array([[0.0, 0.0], [1.0, -0.1], [2.0, 0.0], [2.5, 0.0], [2.0, 0.0],
    ...                  [1.0, 0.1]])
    >>> _unfolded(ring).tolist()
    [[0.0, 0.0], [1.0, -0.1], [2.5, 0.0], [1.0, 0.1]]
    """
    n = len(ring)
    depth = np.zeros(n, dtype=int)
    folding = np.ones(n, dtype=bool)
    for m in range(1, min(_MAX_FOLD, (n - 1) // 2) + 1):
        folding &= np.all(cyclic_shift(ring, m) == cyclic_shift(ring, -m), axis=1)
        if not folding.any():
            break
        depth[folding] = m
    drop = np.zeros(n, dtype=bool)
    for tip in np.flatnonzero(depth):
        drop[(tip + np.concatenate([np.arange(1, depth[tip] + 1),
                                    -np.arange(1, depth[tip] + 1)])) % n] = True
    return ring[~drop]


def _drop_repeats(path: np.ndarray) -> np.ndarray:
    """Remove consecutive repeated points, including a closing copy of the first point."""
    return path[edge_lengths(path) > _DUPLICATE]


def _looks_unordered(path: np.ndarray, hull: shapely.Geometry) -> bool:
    perimeter = float(shapely.length(hull))
    if perimeter == 0:
        raise ContourError(ErrorCode.ZERO_AREA, "all points lie on one line")
    # Points scattered more than they are spaced lengthen their ordered path too; every
    # k-th of them does not, where a shuffled cloud's jumps stay long.
    step = 1
    while True:
        if float(edge_lengths(path[::step]).sum()) <= _CLOUD_PATH_RATIO * perimeter:
            return False
        step *= 2
        if len(path) // step < _THINNED_PATH:
            return True


def _ordered_outline(path: np.ndarray, hull_area: float, step: float
                     ) -> tuple[np.ndarray, float]:
    """The ring of an ordered path and the points' scatter if they are measured."""
    _reject_extra_loops(path)
    if hull_area < _MIN_AREA:
        raise ContourError(ErrorCode.ZERO_AREA, "the outline encloses no area")
    ring = _counter_clockwise(path)
    noise = measured_noise(ring, step)
    if noise > 0:
        # Measured points: whether their polygon crosses itself (within their scatter, the
        # fit through them tells) is asked only of a reading other than the fit.
        return ring, noise
    polygon = shapely.Polygon(path)
    valid = polygon.is_valid
    if valid and polygon.area < _MIN_AREA:
        raise ContourError(ErrorCode.ZERO_AREA, "the outline encloses no area")
    if valid:
        return ring, 0.0
    unfolded = _unfolded(ring) if step > 0 else ring
    if len(unfolded) < len(ring) and shapely.Polygon(unfolded).is_valid:
        return unfolded, 0.0
    # Points that scatter as measured ones do may cross their own polygon: whether the
    # crossings lie within their scatter is the fit's to tell (its outline is simple).
    noise = measured_noise(ring, step, crossing=True)
    if not noise > 0:
        reason = shapely.is_valid_reason(polygon).split("[")[0].strip().lower()
        raise ContourError(
            ErrorCode.SELF_INTERSECTING, f"the outline crosses or touches itself ({reason})"
        )
    return ring, noise


def _cloud_outline(cloud: np.ndarray, step: float, triangulation: Delaunay | None,
                   nearest: tuple[np.ndarray, np.ndarray]) -> tuple[np.ndarray, float]:
    """An unordered cloud (no two points within :data:`_DUPLICATE`, ``triangulation`` its
    Delaunay triangulation, ``nearest`` its points' nearest,
    :func:`camberline.bodies.nearest_neighbours`) in outline order (see
    :func:`prepare_contour`) and the points' scatter if they are measured. Of a measured
    cloud's orders (the tightest hull through all of its points, where one is, and its
    spanning tree's), the shorter round: a hull through every point of a band of scattered
    ones runs out along one side of the band and back along the other."""
    try:
        order = _concave_order(cloud, triangulation)
    except ContourError:
        ordered = order_cloud(cloud, nearest=nearest)
        if ordered is None:
            raise
        ring = _counter_clockwise(ordered)
        simple = bool(shapely.Polygon(ring).is_valid)
        noise = measured_noise(ring, step, crossing=not simple, cloud=True)
        if not noise > 0:
            raise
        return ring, noise
    ring = cloud[order]
    noise = measured_noise(ring, step, cloud=True)
    # A hull through every point of measured ones may fold where they lie closer than
    # their scatter, or cut across a stretch of them and come back; along such a hull they
    # seem to scatter less (by 0.6 of it, a cloud of 20,000 points).
    suspect = noise > 0 or (len(ring) >= MIN_MEASURED_POINTS
                            and estimate_noise(ring) > _HULL_SCATTER * SCATTER_FLOOR)
    ordered = order_cloud(ring, noise or None, nearest=(
        nearest[0][order], renumbered(nearest[1], order))) if suspect else None
    if ordered is not None and edge_lengths(ordered).sum() < edge_lengths(ring).sum():
        ordered = _counter_clockwise(ordered)
        scatter = measured_noise(ordered, step, cloud=True)
        if scatter > 0 or noise > 0:
            return ordered, scatter or noise
    return ring, noise


def _reject_extra_loops(path: np.ndarray) -> None:
    """An outline that returns to its start and goes on holds a second loop."""
    back_at_start = np.flatnonzero(np.hypot(*(path[1:] - path[0]).T) <= _DUPLICATE) + 1
    if len(back_at_start) and len(path) - back_at_start[0] >= 3:
        raise ContourError(ErrorCode.MULTIPLE_LOOPS, "the points return to their first point "
                           f"and go on: more than one closed outline. {SEVERAL_BODIES}")


def _jumps(path: np.ndarray) -> bool:
    """Whether an ordered path may step from one body to another somewhere: a step longer
    than :data:`_JUMP` times both steps beside it and a long step of the path's (one UIUC
    sample file has such a step; measured points, whose steps vary with their scatter, have
    many shorter ones). The long step is the median of a short path's, the 99th percentile
    of a path of :data:`_MANY_STEPS`, which the few steps between bodies leave in place."""
    steps = np.hypot(*np.diff(path, axis=0).T)
    if len(steps) < 3:
        return False
    beside = np.maximum(np.concatenate([[0.0], steps[:-1]]), np.concatenate([steps[1:], [0.0]]))
    candidates = steps[steps > _JUMP * beside]
    if not len(candidates):
        return False
    rank = int(0.99 * (len(steps) - 1)) if len(steps) >= _MANY_STEPS else len(steps) // 2
    return bool(np.any(candidates > _JUMP * np.partition(steps, rank)[rank]))


def _refuse_several_bodies(path: np.ndarray, ordered: bool = False,
                           triangulation: Delaunay | None = None,
                           nearest: np.ndarray | None = None) -> None:
    """Refuse points that fall into several bodies (:func:`camberline.bodies.separate_bodies`,
    with the triangulation and nearest points the caller has).
    In an ordered path each body is one run of it: pieces that interleave along the path are
    one outline whose points thin out across both surfaces at one station."""
    bodies = separate_bodies(path, MIN_POINTS, triangulation, nearest)
    if ordered and any(body[-1] - body[0] + 1 != len(body) for body in bodies):
        return
    if len(bodies) > 1:
        raise ContourError(ErrorCode.MULTIPLE_LOOPS, (
            f"the points fall into {len(bodies)} separate bodies of "
            f"{', '.join(str(len(body)) for body in bodies)} points. {SEVERAL_BODIES}"))


def _counter_clockwise(ring: np.ndarray) -> np.ndarray:
    return ring if signed_area(ring) > 0 else ring[::-1].copy()


def _with_left_out(points: np.ndarray, order: np.ndarray, left_out: np.ndarray) -> np.ndarray:
    """A ring's vertex order (``order``) with the points Qhull left out of its triangulation
    (``left_out``: its ``coplanar`` rows, each a point and its nearest vertex) put back,
    each beside its vertex on the side that lengthens the ring least. Qhull leaves out
    points by its precision in the lifted space, which at a dense outline's points is far
    coarser than round-off."""
    order = np.asarray(order)
    for point, _, vertex in left_out:
        at = int(np.flatnonzero(order == vertex)[0])
        before, after = order[at - 1], order[(at + 1) % len(order)]
        added = [np.hypot(*(points[a] - points[point])) + np.hypot(*(points[point] - points[b]))
                 - np.hypot(*(points[a] - points[b])) for a, b in ((before, vertex),
                                                                   (vertex, after))]
        order = np.insert(order, at + int(added[1] < added[0]), point)
    return order


def _concave_order(cloud: np.ndarray, triangulation: Delaunay | None) -> np.ndarray:
    """The cloud's points in the order of the tightest concave hull that passes through
    every one of them, counter-clockwise: the points' Delaunay ``triangulation`` eroded from
    its convex hull inwards, the triangle of the longest border edge first, while the region
    stays one polygon through every point it passed through (a chi-shape, as GEOS's concave hull of
    ratio 0, whose own triangulation takes time quadratic in a dense outline's points)."""
    if triangulation is not None:
        order = _kernels.eroded_hull(cloud, triangulation.simplices, triangulation.neighbors)
        if len(order) == len(cloud) - len(triangulation.coplanar):
            order = _with_left_out(cloud, order, triangulation.coplanar)
            ring = cloud[order]
            if signed_area(ring) >= _MIN_AREA:
                # From the point farthest from the middle, as a file starts at its tail.
                far = int(np.argmax(np.hypot(*(ring - ring.mean(axis=0)).T)))
                return np.roll(order, -far)
    raise ContourError(
        ErrorCode.CLOUD_AMBIGUOUS,
        "the unordered points do not lie on one closed outline; send them in outline order",
    )
