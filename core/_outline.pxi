# The kernels of camberline.outline: the corners, the splines and pieces of a reading, and the
# nearest point of a side.

cdef enum:
    _SAMPLES_PER_PIECE = 1
    # Samples of each piece kept for the nearest-point searches (each interval's bound makes
    # the search exact however few: fewer, the searches scan less and polish a little more)...
    _BLOCK = 8
    # Samples per block of the nearest-point search, which skips a block wholly too far.
    _MAX_NEWTON_STEPS = 16
    # Newton steps at most from a sample interval's chord to the nearest point on it, until
    # they settle...
    _SPREAD_STARTS = 4
    # Starts spread over an interval on which the distance is not convex, besides its ends.

cdef double _MAX_SAMPLE_SPACING = 0.05
# ...and at most this far apart (normalised frame, section length 1), for long edges.
cdef double _SETTLED = 1e-8
# ...to this share of the interval: the distance is then off by about the step squared over
# the distance, under 1e-16 (the steps shrink quadratically, or linearly where the distance
# is flat along the curve).

ctypedef (double, double, double, double, double, double) Jet
# A point of a cubic piece, its first and second derivative: x, y, dx, dy, ddx, ddy.
ctypedef (double, double, double, Py_ssize_t, double) Foot
# A nearest point: distance, foot (x, y), piece and offset in it.


def corners(const double[::1] turn, double corner_turn, double corner_ratio,
            double sharp_turn):
    """:func:`camberline.outline.find_corners` from the ring's signed turn at each vertex:
    one pass over the turns, which numpy spends a dozen calls' overhead on, twice an
    extraction (the section's ends, then its smooth reading)."""
    cdef Py_ssize_t n = turn.shape[0], i
    found_ = np.empty(n, dtype=np.bool_)
    cdef unsigned char[::1] found = found_
    cdef double here, before, after
    for i in range(n):
        here, before, after = fabs(turn[i]), fabs(turn[wrap(i - 1, n)]), fabs(turn[(i + 1) % n])
        if here >= sharp_turn:  # a sharp neighbour of a sharp corner does not drown it
            before = 0.0 if before >= sharp_turn else before
            after = 0.0 if after >= sharp_turn else after
        found[i] = here >= corner_turn and here >= corner_ratio * max(before, after)
    return found_


cdef inline Jet cubic_at(const double[:, :, ::1] by_power, Py_ssize_t k, double t) noexcept:
    """Point, first and second derivative of piece ``k`` at offset ``t``."""
    cdef double c0x = by_power[0, k, 0], c0y = by_power[0, k, 1]
    cdef double c1x = by_power[1, k, 0], c1y = by_power[1, k, 1]
    cdef double c2x = by_power[2, k, 0], c2y = by_power[2, k, 1]
    cdef double c3x = by_power[3, k, 0], c3y = by_power[3, k, 1]
    return (((c0x * t + c1x) * t + c2x) * t + c3x, ((c0y * t + c1y) * t + c2y) * t + c3y,
            (3.0 * c0x * t + 2.0 * c1x) * t + c2x, (3.0 * c0y * t + 2.0 * c1y) * t + c2y,
            6.0 * c0x * t + 2.0 * c1x, 6.0 * c0y * t + 2.0 * c1y)


cdef inline (Py_ssize_t, double) piece_at(const double[::1] knots, double s) noexcept:
    """The piece of a curve (by its knots) holding parameter ``s``, taken modulo the period,
    and the offset in it."""
    cdef Py_ssize_t n = knots.shape[0], lo = 0, hi = n, mid
    cdef double u = py_mod(s, knots[n - 1])
    while lo < hi:  # np.searchsorted's right side
        mid = (lo + hi) // 2
        if u < knots[mid]:
            hi = mid
        else:
            lo = mid + 1
    cdef Py_ssize_t k = min(max(lo - 1, 0), n - 2)
    return k, u - knots[k]


def locate(const double[::1] knots, const double[::1] s):
    """:func:`piece_at` of each parameter: pieces and offsets."""
    cdef Py_ssize_t i, m = s.shape[0]
    piece_, t_ = np.empty(m, dtype=np.int64), np.empty(m)
    cdef int64_t[::1] piece = piece_
    cdef double[::1] t = t_
    for i in range(m):
        piece[i], t[i] = piece_at(knots, s[i])
    return piece_, t_


def points_on(const double[:, :, ::1] by_power, const int64_t[::1] piece,
              const double[::1] t, bint derivatives):
    """Points of cubic pieces (coefficients by power first) at offsets ``t`` in them, and
    their first and second derivatives (empty unless asked for), each shape (m, 2)."""
    cdef Py_ssize_t m = t.shape[0], i, asked = m if derivatives else 0
    point_, d1_, d2_ = np.empty((m, 2)), np.empty((asked, 2)), np.empty((asked, 2))
    cdef double[:, ::1] point = point_, d1 = d1_, d2 = d2_
    cdef double x, y, dx, dy, ddx, ddy
    for i in range(m):
        x, y, dx, dy, ddx, ddy = cubic_at(by_power, piece[i], t[i])
        point[i, 0], point[i, 1] = x, y
        if derivatives:
            d1[i, 0], d1[i, 1], d2[i, 0], d2[i, 1] = dx, dy, ddx, ddy
    return point_, d1_, d2_


def off_reading(const double[:, :, ::1] by_power, const double[::1] knots,
                const int64_t[::1] kept, const double[::1] length,
                const double[:, ::1] points, const double[::1] along):
    """The distance of points of a ring from a curve read through the ring's vertices
    ``kept`` (its coefficients by power first, and knots), to first order, in one pass: each
    is taken at its share of its piece's length along the ring (``along``, increasing;
    ``length``: the ring's cumulative lengths, its perimeter last) and measured along the
    normal there (:func:`camberline.outline.thin_outline`)."""
    cdef Py_ssize_t m = points.shape[0], pieces = kept.shape[0], i, k = 0
    cdef double start = length[kept[0]], end, t, x, y, dx, dy, unused
    off_ = np.empty(m)
    cdef double[::1] off = off_
    end = length[kept[1]] if pieces > 1 else length[length.shape[0] - 1]
    for i in range(m):
        while k + 1 < pieces and along[i] >= end:
            k += 1
            start = end
            end = length[kept[k + 1]] if k + 1 < pieces else length[length.shape[0] - 1]
        t = (along[i] - start) / (end - start) * (knots[k + 1] - knots[k])
        x, y, dx, dy, unused, unused = cubic_at(by_power, k, t)
        off[i] = fabs((x - points[i, 0]) * dy - (y - points[i, 1]) * dx) / hypot(dx, dy)
    return off_


def polygon_gaps(const double[::1] knots, const double[:, :, ::1] coefficients):
    """:meth:`camberline.outline.Curve.polygon_gap` on a curve's knots and coefficients."""
    cdef Py_ssize_t k, n = knots.shape[0] - 1
    gaps_ = np.empty(n)
    cdef double[::1] gaps = gaps_
    cdef double length, ends
    for k in range(n):
        length = knots[k + 1] - knots[k]
        ends = max(hypot(coefficients[1, k, 0] + coefficients[0, k, 0] * length,
                         coefficients[1, k, 1] + coefficients[0, k, 1] * length),
                   hypot(coefficients[1, k, 0] + 2.0 * coefficients[0, k, 0] * length,
                         coefficients[1, k, 1] + 2.0 * coefficients[0, k, 1] * length))
        gaps[k] = length * length / 4.0 * ends
    return gaps_


cdef inline (double, double) moved_point(double x, double y, double x_axis, double y_axis,
                                         double scale) noexcept:
    """An offset from a frame's origin in the frame's coordinates (as
    :meth:`camberline.frame.Frame.to_local`)."""
    return (x * x_axis + y * y_axis) / scale, (y * x_axis - x * y_axis) / scale


cpdef moved_pieces(const double[:, :, ::1] coefficients, double origin_x, double origin_y,
                   double x_axis, double y_axis, double scale):
    """A curve's coefficients (by power first) in the frame whose origin, unit x axis and
    scale are given (its y axis the x axis turned a quarter counter-clockwise, as
    :class:`camberline.frame.Frame`'s): each power's rotated and scaled, the constant terms
    moved as points."""
    moved_ = np.empty_like(coefficients)
    cdef double[:, :, ::1] moved = moved_
    cdef Py_ssize_t power, k
    cdef double shift_x, shift_y
    for power in range(4):
        shift_x, shift_y = (origin_x, origin_y) if power == 3 else (0.0, 0.0)
        for k in range(coefficients.shape[1]):
            moved[power, k, 0], moved[power, k, 1] = moved_point(
                coefficients[power, k, 0] - shift_x, coefficients[power, k, 1] - shift_y,
                x_axis, y_axis, scale)
    return moved_


def pieces(const double[:, ::1] ring, const double[::1] knots, const double[::1] lengths,
           const unsigned char[::1] is_corner, bint smooth):
    """:func:`camberline.outline.read_outline`'s coefficients: the straight edges, or
    (``smooth``) a not-a-knot spline through each run of vertices from a corner to the next
    (one periodic spline when there is none), a run of one edge staying straight."""
    cdef Py_ssize_t n = ring.shape[0], k, axis, found = 0, j, first, last, count, i, power
    coefficients_ = np.empty((4, n, 2))
    cdef double[:, :, ::1] coefficients = coefficients_
    for k in range(n):
        for axis in range(2):
            coefficients[0, k, axis] = 0.0
            coefficients[1, k, axis] = 0.0
            coefficients[2, k, axis] = (ring[(k + 1) % n, axis] - ring[k, axis]) / lengths[k]
            coefficients[3, k, axis] = ring[k, axis]
    if not smooth:
        return coefficients_
    starts_ = np.empty(n, dtype=np.int64)
    cdef int64_t[::1] starts = starts_
    for k in range(n):
        if is_corner[k]:
            starts[found] = k
            found += 1
    cdef double[:, ::1] closed, points
    cdef double[::1] at
    if found == 0:  # one periodic spline
        closed = np.empty((n + 1, 2))
        for k in range(n + 1):
            for axis in range(2):
                closed[k, axis] = ring[k % n, axis]
        return cubic_spline(knots, closed, True)
    cdef const double[:, :, ::1] run
    cdef double along
    for j in range(found):
        first, last = starts[j], starts[(j + 1) % found]
        count = wrap(last - first - 1, n) + 1
        if count < 2:
            continue  # one straight edge between two corners
        # The run's knots from its first: its edges' lengths summed in turn, put after the
        # first knot and taken back (the round-off of the knots runs have always had).
        at, points = np.empty(count + 1), np.empty((count + 1, 2))
        along = 0.0
        for i in range(count + 1):
            if i:
                along += lengths[(first + i - 1) % n]
            at[i] = (knots[first] + along) - knots[first]
            for axis in range(2):
                points[i, axis] = ring[(first + i) % n, axis]
        run = cubic_spline(at, points, False)
        for i in range(count):
            for power in range(4):
                for axis in range(2):
                    coefficients[power, (first + i) % n, axis] = run[power, i, axis]
    return coefficients_


cpdef cubic_spline(const double[::1] x, const double[:, ::1] y, bint periodic):
    """The coefficients, shape (4, n - 1, 2) by power first, of the cubic spline through the
    points ``y`` (n, 2) at the increasing knots ``x``: periodic (``y[-1]`` repeats ``y[0]``;
    three points or more) or not-a-knot (two points or more). The equations of
    :class:`scipy.interpolate.CubicSpline`, without its per-call checks.

    The slopes at the knots solve a tridiagonal system, row ``i`` making the second
    derivative continuous at knot ``i``. Not-a-knot, a continuous third derivative at the
    second knot, folded with that knot's row, is the first row (the same at the other end);
    the elimination takes it without pivoting, as it leaves the second row dominant. Two
    points are a straight line, three the parabola through them. Periodic, the system is
    cyclic, a row for each distinct knot: the rows but the last are solved twice, for the
    data and for the last slope's column moved to the right-hand side (the leading slopes
    are the first answer plus the last slope times the second), and the last row then gives
    the last slope.
    """
    cdef Py_ssize_t n = x.shape[0], i, axis, column, last
    cdef Py_ssize_t rows = n - 1 if periodic else n
    cdef Py_ssize_t size = rows - 1 if periodic else rows
    cdef double[::1] dx = np.empty(n - 1)
    cdef double[:, ::1] slope = np.empty((n - 1, 2))
    cdef double[::1] lower = np.empty(rows), diagonal = np.empty(rows), upper = np.empty(rows)
    # Right-hand sides, then the solutions.
    cdef double[:, ::1] solved = np.empty((rows, 3 if periodic else 2))
    cdef double share, span, factor, above, pivot, start, end, bend
    for i in range(n - 1):
        dx[i] = x[i + 1] - x[i]
        for axis in range(2):
            slope[i, axis] = (y[i + 1, axis] - y[i, axis]) / dx[i]
    for i in range(0 if periodic else 1, n - 1):  # dx[-1] closes a periodic ring
        lower[i], diagonal[i], upper[i] = dx[i], 2.0 * (dx[wrap(i - 1, n - 1)] + dx[i]), dx[
            wrap(i - 1, n - 1)]
        for axis in range(2):
            solved[i, axis] = 3.0 * (dx[i] * slope[wrap(i - 1, n - 1), axis]
                                     + dx[wrap(i - 1, n - 1)] * slope[i, axis])
        if periodic:
            solved[i, 2] = 0.0
    if periodic:  # the last slope's column: in row 0 (cyclically) and the last-but-one row,
        solved[0, 2] = -lower[0]  # which are one row when the ring has two vertices
        solved[size - 1, 2] = solved[size - 1, 2] - upper[size - 1]
    elif n < 4:
        # Two points: both slopes the chord's. Three, the parabola's: each chord's slope is
        # the mean of its ends' (s0 + s1 = 2 slope0, s1 + s2 = 2 slope1).
        share = n - 2.0  # of the neighbour in an end row
        diagonal[0], upper[0], lower[n - 1], diagonal[n - 1] = 1.0, share, share, 1.0
        for axis in range(2):
            solved[0, axis] = (1.0 + share) * slope[0, axis]
            solved[n - 1, axis] = (1.0 + share) * slope[n - 2, axis]
    else:
        span = x[2] - x[0]
        diagonal[0], upper[0] = dx[1], span
        for axis in range(2):
            solved[0, axis] = ((dx[0] + 2.0 * span) * dx[1] * slope[0, axis]
                               + dx[0] * dx[0] * slope[1, axis]) / span
        span = x[n - 1] - x[n - 3]
        lower[n - 1], diagonal[n - 1] = span, dx[n - 3]
        for axis in range(2):
            solved[n - 1, axis] = (dx[n - 2] * dx[n - 2] * slope[n - 3, axis] + (
                2.0 * span + dx[n - 2]) * dx[n - 3] * slope[n - 2, axis]) / span
    # Thomas's algorithm over the first `size` rows: elimination, then back substitution.
    for i in range(1, size):
        factor = lower[i] / diagonal[i - 1]
        diagonal[i] = diagonal[i] - factor * upper[i - 1]
        for column in range(solved.shape[1]):
            solved[i, column] = solved[i, column] - factor * solved[i - 1, column]
    for i in range(size - 1, -1, -1):
        for column in range(solved.shape[1]):
            above = upper[i] * solved[i + 1, column] if i + 1 < size else 0.0
            solved[i, column] = (solved[i, column] - above) / diagonal[i]
    if periodic:
        last = rows - 1
        pivot = diagonal[last] + upper[last] * solved[0, 2] + lower[last] * solved[last - 1, 2]
        for axis in range(2):
            solved[last, axis] = (solved[last, axis] - upper[last] * solved[0, axis]
                                  - lower[last] * solved[last - 1, axis]) / pivot
            for i in range(last):
                solved[i, axis] = solved[i, axis] + solved[last, axis] * solved[i, 2]
    coefficients_ = np.empty((4, n - 1, 2))
    cdef double[:, :, ::1] coefficients = coefficients_
    for i in range(n - 1):
        for axis in range(2):
            start, end = solved[i, axis], solved[(i + 1) % rows, axis]  # a ring's end: its start
            bend = (start + end - 2.0 * slope[i, axis]) / dx[i]
            coefficients[0, i, axis] = bend / dx[i]
            coefficients[1, i, axis] = (slope[i, axis] - start) / dx[i] - bend
            coefficients[2, i, axis] = start
            coefficients[3, i, axis] = y[i, axis]
    return coefficients_


@cython.final
cdef class SideArrays:
    """What the nearest-point searches read of a side (:class:`camberline.outline.Side`):
    its pieces' coefficients, highest power first, and its samples (:func:`_samples`)."""

    cdef readonly object coefficients
    """The pieces' coefficients, shape (4, p, 2): ``by_power`` as an array."""
    cdef const double[:, :, ::1] by_power
    cdef const int64_t[::1] piece
    cdef const double[::1] t, t_end, chord, stray, radii
    cdef const double[:, ::1] points, centres


cpdef side_arrays(const double[::1] knots, const double[:, :, ::1] coefficients, double lo,
                  double hi):
    """A :class:`camberline.outline.Side`'s ``t_lo``, ``t_hi`` and arrays, from its curve's
    knots and coefficients and its stretch."""
    by_power, t_lo, t_hi = _side_pieces(knots, coefficients, lo, hi)
    cdef SideArrays side = SideArrays.__new__(SideArrays)
    side.coefficients = by_power
    side.by_power = by_power
    _samples(side, t_lo, t_hi)
    return t_lo, t_hi, side


cdef _side_pieces(const double[::1] knots, const double[:, :, ::1] coefficients, double lo,
                  double hi):
    """The pieces of a curve (its knots and coefficients) on the stretch ``[lo, hi]``: their
    coefficients by power first, each power's rows contiguous (what the searches evaluate),
    and the stretch of each piece as offsets from its start."""
    cdef Py_ssize_t n = knots.shape[0], count = 1, j, power, k
    cdef double period = knots[n - 1]
    cdef double snap = 1e-12 * period  # a knot that round-off puts a hair inside an end is that end
    cdef double first_lap = floor(lo / period), last_lap = floor(hi / period), lap, laid
    cdef double middle, start
    cdef double[::1] edges = np.empty(<Py_ssize_t>(last_lap - first_lap + 1) * (n - 1) + 2)
    edges[0] = lo
    lap = first_lap
    while lap <= last_lap:
        for j in range(n - 1):
            laid = knots[j] + period * lap
            if lo + snap < laid < hi - snap:
                edges[count] = laid
                count += 1
        lap += 1.0
    edges[count] = hi
    by_power_ = np.empty((4, count, 2))
    t_lo_, t_hi_ = np.empty(count), np.empty(count)
    cdef double[:, :, ::1] by_power = by_power_
    cdef double[::1] t_lo = t_lo_, t_hi = t_hi_
    for j in range(count):
        middle = 0.5 * (edges[j] + edges[j + 1])
        k = piece_at(knots, middle)[0]
        start = knots[k] + period * floor(middle / period)
        for power in range(4):
            by_power[power, j, 0] = coefficients[power, k, 0]
            by_power[power, j, 1] = coefficients[power, k, 1]
        t_lo[j], t_hi[j] = edges[j] - start, edges[j + 1] - start
    return by_power_, t_lo_, t_hi_


cdef void _samples(SideArrays side, const double[::1] t_lo, const double[::1] t_hi):
    """A side's samples for the nearest-point searches: at least :data:`_SAMPLES_PER_PIECE`
    a piece, at most :data:`_MAX_SAMPLE_SPACING` apart in the parameter, and the side's end.
    For each, its piece, its offset, the end of its interval (the next sample of its piece,
    or the piece's end), the interval's chord length and how far at most the curve strays
    from that chord (zero for the side's end); then the circles round the curve of each
    :data:`_BLOCK` consecutive intervals (which the searches skip when too far)."""
    cdef Py_ssize_t pieces = t_lo.shape[0], k, j, i, total = 1, b, blocks, first, last, axis
    cdef int64_t[::1] counts = np.empty(pieces, dtype=np.int64)
    for k in range(pieces):
        counts[k] = <int64_t>max(<double>_SAMPLES_PER_PIECE,
                                 ceil((t_hi[k] - t_lo[k]) / _MAX_SAMPLE_SPACING))
        total += counts[k]
    cdef int64_t[::1] piece = np.empty(total, dtype=np.int64)
    cdef double[::1] t = np.empty(total), t_end = np.empty(total)
    cdef double[:, ::1] points = np.empty((total, 2))
    cdef double[::1] chord = np.zeros(total), stray = np.zeros(total)
    cdef double step, x, y, ddx, ddy, x_end, y_end, ddx_end, ddy_end, bend_x, bend_y
    cdef double low, high, reach, most, unused
    i = 0
    for k in range(pieces):
        step = (t_hi[k] - t_lo[k]) / counts[k]
        for j in range(counts[k]):
            piece[i], t[i] = k, t_lo[k] + j * step
            t_end[i] = t_lo[k] + (j + 1) * step if j + 1 < counts[k] else t_hi[k]
            i += 1
    piece[i], t[i], t_end[i] = pieces - 1, t_hi[pieces - 1], t_hi[pieces - 1]
    for i in range(total):
        x, y, unused, unused, ddx, ddy = cubic_at(side.by_power, piece[i], t[i])
        points[i, 0], points[i, 1] = x, y
        if i + 1 == total:
            break
        x_end, y_end, unused, unused, ddx_end, ddy_end = cubic_at(side.by_power, piece[i],
                                                                  t_end[i])
        chord[i] = sqrt((x_end - x) * (x_end - x) + (y_end - y) * (y_end - y))
        # Each coordinate of a cubic strays from the chord by at most h^2 / 8 times its
        # largest second derivative, which is linear in t: the larger end's.
        bend_x, bend_y = max(fabs(ddx), fabs(ddx_end)), max(fabs(ddy), fabs(ddy_end))
        stray[i] = (t_end[i] - t[i]) * (t_end[i] - t[i]) / 8.0 * sqrt(
            bend_x * bend_x + bend_y * bend_y)
    blocks = max((total - 1 + _BLOCK - 1) // _BLOCK, 1)
    cdef double[:, ::1] centres = np.empty((blocks, 2))
    cdef double[::1] radii = np.empty(blocks)
    for b in range(blocks):
        # The block's intervals, so its samples and the next block's first.
        first, last = b * _BLOCK, min((b + 1) * _BLOCK, total - 1)
        for axis in range(2):
            low, high = INFINITY, -INFINITY
            for i in range(first, last + 1):
                low, high = min(low, points[i, axis]), max(high, points[i, axis])
            centres[b, axis] = 0.5 * (low + high)
        reach, most = 0.0, 0.0
        for i in range(first, last + 1):
            reach = max(reach, (points[i, 0] - centres[b, 0]) * (points[i, 0] - centres[b, 0])
                        + (points[i, 1] - centres[b, 1]) * (points[i, 1] - centres[b, 1]))
            most = max(most, stray[i])
        radii[b] = sqrt(reach) + most
    side.piece, side.t, side.t_end, side.points = piece, t, t_end, points
    side.chord, side.stray, side.centres, side.radii = chord, stray, centres, radii


def nearest_many(SideArrays side, const double[:, ::1] points):
    """:func:`camberline.outline.nearest_points` of one side: a loop of :func:`nearest`."""
    cdef Py_ssize_t m = points.shape[0], i
    distance_, foot_ = np.empty(m), np.empty((m, 2))
    piece_, t_ = np.empty(m, dtype=np.int64), np.empty(m)
    cdef double[::1] distance = distance_, t = t_
    cdef double[:, ::1] foot = foot_
    cdef int64_t[::1] piece = piece_
    for i in range(m):
        distance[i], foot[i, 0], foot[i, 1], piece[i], t[i] = nearest(
            side, points[i, 0], points[i, 1])
    return distance_, foot_, piece_, t_


cdef Foot nearest(SideArrays side, double px, double py) noexcept:
    """Nearest point of a side to ``(px, py)``: distance, foot, piece and offset.

    Each sample interval's curve lies within its stray of its chord, so no point of it is
    nearer than the chord's distance less the stray: the three intervals of least bound
    are polished (:func:`_polish`) in that order while it is below the nearest point so
    far, and every interval if another's bound is below the nearest point found. (Near a
    centre of curvature the distance is flat along the curve, and the nearest point need
    not lie next to the nearest sample.) The bound of each interval follows from its ends'
    distances and chord length (the triangle's height); blocks of intervals whose circle is
    farther than the nearest sample are skipped."""
    cdef const double[:, ::1] samples = side.points, centres = side.centres
    cdef const double[::1] chord = side.chord, stray = side.stray, radii = side.radii
    cdef Py_ssize_t count = samples.shape[0], blocks = radii.shape[0]
    cdef Py_ssize_t nearest_block = 0, block, turn, i, first, last, nearest_at = count - 1
    cdef Py_ssize_t at_1 = -1, at_2 = -1, at_3 = -1, at
    cdef double gap, nearest_gap = INFINITY, upper2 = INFINITY, upper, reach, d2, d2_next
    cdef double least2, bound, bound_1 = INFINITY, bound_2 = INFINITY, bound_3 = INFINITY
    cdef double dropped = INFINITY
    cdef Foot result, found
    for block in range(blocks):
        gap = sqrt((px - centres[block, 0]) * (px - centres[block, 0])
                   + (py - centres[block, 1]) * (py - centres[block, 1])) - radii[block]
        if gap < nearest_gap:
            nearest_block, nearest_gap = block, gap
    # First the nearest sample, whose distance bounds the nearest point's.
    for turn in range(blocks):
        block = nearest_block if turn == 0 else turn - (turn <= nearest_block)
        reach = radii[block] + sqrt(upper2)
        if turn and ((px - centres[block, 0]) * (px - centres[block, 0])
                     + (py - centres[block, 1]) * (py - centres[block, 1]) >= reach * reach):
            continue
        for i in range(block * _BLOCK, min((block + 1) * _BLOCK, count - 1) + 1):
            d2 = (px - samples[i, 0]) * (px - samples[i, 0]) + (py - samples[i, 1]) * (
                py - samples[i, 1])
            if d2 < upper2:
                upper2, nearest_at = d2, i
    upper = sqrt(upper2)
    # Then the three intervals of least bound below it, and the least bound of any other
    # (polished only if it beats the three's nearest point: a rescan).
    for block in range(blocks):
        # (A hair wider: the nearest sample's own block is never skipped for round-off.)
        reach = (radii[block] + upper) * (1.0 + 1e-9)
        if (px - centres[block, 0]) * (px - centres[block, 0]) + (py - centres[block, 1]) * (
                py - centres[block, 1]) > reach * reach:
            continue
        first, last = block * _BLOCK, min((block + 1) * _BLOCK, count - 1)
        d2 = (px - samples[first, 0]) * (px - samples[first, 0]) + (py - samples[first, 1]) * (
            py - samples[first, 1])
        for i in range(first, last):
            d2_next = (px - samples[i + 1, 0]) * (px - samples[i + 1, 0]) + (
                py - samples[i + 1, 1]) * (py - samples[i + 1, 1])
            # The chord's nearest point is within half its length of an end, so its squared
            # distance is at least the nearer end's less a quarter of the length squared:
            # a first bound, which skips the intervals no nearer than the nearest sample
            # and counts those no nearer than the third's bound among the dropped.
            least2 = min(d2, d2_next) - 0.25 * chord[i] * chord[i]
            if least2 >= (upper + stray[i]) * (upper + stray[i]):
                d2 = d2_next
                continue
            reach = bound_3 + stray[i]
            if reach >= 0.0 and least2 >= reach * reach:
                dropped = min(dropped, sqrt(least2) - stray[i])
            else:
                bound = _chord_distance(d2, d2_next, chord[i]) - stray[i]
                if bound < bound_3:
                    dropped = min(dropped, bound_3)
                    if bound < bound_2:
                        bound_3, at_3 = bound_2, at_2
                        if bound < bound_1:
                            bound_2, at_2, bound_1, at_1 = bound_1, at_1, bound, i
                        else:
                            bound_2, at_2 = bound, i
                    else:
                        bound_3, at_3 = bound, i
                else:
                    dropped = min(dropped, bound)
            d2 = d2_next
    if at_1 < 0:  # a side of one point, or every bound lost to round-off
        at_1 = min(nearest_at, count - 2) if count > 1 else 0
    result = _polish(side, at_1, px, py)
    for i in range(2):
        bound, at = (bound_2, at_2) if i == 0 else (bound_3, at_3)
        if at >= 0 and bound < result[0]:
            found = _polish(side, at, px, py)
            if found[0] < result[0]:
                result = found
    if dropped < result[0]:  # more intervals may hold a nearer point than the three did
        for i in range(count - 1):
            if i == at_1 or i == at_2 or i == at_3:
                continue
            d2 = (px - samples[i, 0]) * (px - samples[i, 0]) + (py - samples[i, 1]) * (
                py - samples[i, 1])
            d2_next = (px - samples[i + 1, 0]) * (px - samples[i + 1, 0]) + (
                py - samples[i + 1, 1]) * (py - samples[i + 1, 1])
            if _chord_distance(d2, d2_next, chord[i]) - stray[i] < result[0]:
                found = _polish(side, i, px, py)
                if found[0] < result[0]:
                    result = found
    return result


cdef inline double _chord_distance(double d2_start, double d2_end, double length) noexcept:
    """Distance from a point to a segment, from its squared distances to the ends and the
    segment's length."""
    if length == 0.0:
        return sqrt(min(d2_start, d2_end))
    cdef double along = (d2_start - d2_end + length * length) / (2.0 * length)
    if along <= 0.0:
        return sqrt(d2_start)
    if along >= length:
        return sqrt(d2_end)
    return sqrt(max(d2_start - along * along, 0.0))


cdef Foot _polish(SideArrays side, Py_ssize_t start, double px, double py) noexcept:
    """The nearest point to ``(px, py)`` on sample interval ``start`` (from sample ``start``
    to the next): the projection onto its chord on a straight piece; else :func:`_newton`
    from that projection, and, should the distance not be convex on the way or an end be
    nearer than where it settles (a sharply bent interval may hold two minima), from the
    ends and from starts spread between them too. Distance, foot, piece and offset."""
    cdef const double[:, :, ::1] by_power = side.by_power
    cdef Py_ssize_t k = side.piece[start], j
    cdef double lo = side.t[start], hi = side.t_end[start]
    cdef double sx = side.points[start, 0], sy = side.points[start, 1]
    if not hi > lo:  # the side's end
        return sqrt((sx - px) * (sx - px) + (sy - py) * (sy - py)), sx, sy, k, lo
    cdef double ex = side.points[start + 1, 0], ey = side.points[start + 1, 1]
    cdef double ax = ex - sx, ay = ey - sy, length2 = ax * ax + ay * ay
    cdef double share = min(max(((px - sx) * ax + (py - sy) * ay) / length2
                                if length2 > 0.0 else 0.0, 0.0), 1.0)
    cdef double x, y, d, t, d_lo, d_hi
    cdef bint convex
    if (by_power[0, k, 0] == 0.0 and by_power[0, k, 1] == 0.0 and by_power[1, k, 0] == 0.0
            and by_power[1, k, 1] == 0.0):  # a straight piece (a polygon's): the projection
        x, y = sx + share * ax, sy + share * ay
        return sqrt((x - px) * (x - px) + (y - py) * (y - py)), x, y, k, lo + share * (hi - lo)
    d, x, y, t, convex = _newton(by_power, k, lo, hi, lo + share * (hi - lo), px, py)
    d_lo = sqrt((sx - px) * (sx - px) + (sy - py) * (sy - py))
    d_hi = sqrt((ex - px) * (ex - px) + (ey - py) * (ey - py))
    if convex and d <= min(d_lo, d_hi):
        return d, x, y, k, t
    # The distance is not convex on the interval (the point lies past a centre of
    # curvature of it), which may hold another minimum.
    cdef (double, double, double, double, bint) found
    for j in range(_SPREAD_STARTS + 2):  # the ends, and the middles of equal parts
        share = min(max((j - 0.5) / _SPREAD_STARTS, 0.0), 1.0)
        found = _newton(by_power, k, lo, hi, lo + share * (hi - lo), px, py)
        if found[0] < d:
            d, x, y, t = found[0], found[1], found[2], found[3]
    return d, x, y, k, t


cdef (double, double, double, double, bint) _newton(
        const double[:, :, ::1] by_power, Py_ssize_t k, double lo, double hi, double t,
        double px, double py) noexcept:
    """Newton's method on piece ``k`` for the point nearest ``(px, py)``, kept in
    ``[lo, hi]``, from ``t`` until the steps settle (they shrink quadratically; where the
    distance is flat along the curve, near a centre of curvature, linearly): distance, foot
    and offset, and whether the distance was convex at every step (where it is not, the
    step goes to the end the slope falls to)."""
    cdef bint convex = True, settled = False
    cdef double x, y, dx, dy, ddx, ddy, slope, bend, step
    cdef int steps
    for steps in range(_MAX_NEWTON_STEPS):
        x, y, dx, dy, ddx, ddy = cubic_at(by_power, k, t)
        slope = (x - px) * dx + (y - py) * dy
        bend = dx * dx + dy * dy + (x - px) * ddx + (y - py) * ddy
        if bend > 0.0:
            step = t - slope / bend
        else:
            step = lo if copysign(1.0, slope) > 0 else hi
        step = min(max(step, lo), hi)
        convex = convex and bend > 0.0
        if fabs(step - t) <= _SETTLED * (hi - lo):
            settled = True  # t is as near as the settled step: the distance is off by its square
            break
        t = step
    if not settled:
        x, y, dx, dy, ddx, ddy = cubic_at(by_power, k, t)
    return sqrt((x - px) * (x - px) + (y - py) * (y - py)), x, y, t, convex
