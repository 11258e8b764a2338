# The kernels of camberline.polyline: exact distances from grid cells to a ring, the
# crossings of vertical lines with segments, and the index and float helpers every kernel
# shares.


cdef inline Py_ssize_t wrap(Py_ssize_t index, Py_ssize_t n) noexcept nogil:
    """``index % n`` as Python takes it (never negative): an index round a ring (most are
    on it already: no division for those)."""
    if 0 <= index < n:
        return index
    cdef Py_ssize_t r = index % n
    return r + n if r < 0 else r


cdef inline double py_mod(double a, double b) noexcept nogil:
    """``a % b`` as Python and numpy take it for floats (of the sign of ``b``)."""
    cdef double r = fmod(a, b)
    if r != 0.0:
        if (b < 0.0) != (r < 0.0):
            r += b
    else:
        r = copysign(0.0, b)
    return r


cdef inline double ipow(double base, int exponent) noexcept nogil:
    """``base ** exponent`` for a small non-negative integer, by squaring: the products that
    numba's and CPython's integer powers take, so the roundings match."""
    cdef double result = 1.0
    while exponent:
        if exponent & 1:
            result *= base
        exponent >>= 1
        base *= base
    return result


cdef inline Py_ssize_t bisect_left(const double[::1] ordered, Py_ssize_t size,
                                   double value) noexcept nogil:
    """Where ``value`` goes in ``ordered[:size]`` (increasing, NaN last), before its equals:
    ``np.searchsorted``'s left side."""
    cdef Py_ssize_t lo = 0, hi = size, mid
    while lo < hi:
        mid = (lo + hi) // 2
        if ordered[mid] < value:
            lo = mid + 1
        else:
            hi = mid
    return lo


def distance_near_ring(const int64_t[::1] rows, const int64_t[::1] cols,
                       const double[::1] origin, double spacing, const double[:, ::1] ring):
    """:func:`camberline.polyline.distance_near_ring` on at least one cell: the stamps are
    looked up in an image of the cells' numbers over the box that holds the cells."""
    cdef Py_ssize_t m = rows.shape[0], n = ring.shape[0]
    cdef Py_ssize_t cell, edge, j, r, c, row, col, steps
    cdef int64_t top = rows[0], bottom = rows[0], left = cols[0], right = cols[0]
    for cell in range(m):
        top, bottom = min(top, rows[cell]), max(bottom, rows[cell])
        left, right = min(left, cols[cell]), max(right, cols[cell])
    number_ = np.full((bottom - top + 1, right - left + 1), -1, dtype=np.int64)
    best_ = np.full(m, np.inf)
    cdef int64_t[:, ::1] number = number_
    cdef double[::1] best = best_
    cdef double ax, ay, ex, ey, length2, safe, pieces, fraction, px, py, t
    with nogil:
        for cell in range(m):
            number[rows[cell] - top, cols[cell] - left] = cell
        for edge in range(n):
            ax, ay = ring[edge, 0], ring[edge, 1]
            ex, ey = ring[(edge + 1) % n, 0] - ax, ring[(edge + 1) % n, 1] - ay
            length2 = ex * ex + ey * ey
            safe = 1.0 if length2 == 0 else length2  # a zero-length edge is its start: t = 0
            pieces = max(ceil(hypot(ex, ey) / spacing), 1.0)
            steps = <Py_ssize_t>pieces
            for j in range(steps):
                fraction = j / pieces
                row = <Py_ssize_t>rint((ay + fraction * ey - origin[1]) / spacing) - top
                col = <Py_ssize_t>rint((ax + fraction * ex - origin[0]) / spacing) - left
                for r in range(max(row - 2, 0), min(row + 3, number.shape[0])):
                    for c in range(max(col - 2, 0), min(col + 3, number.shape[1])):
                        cell = number[r, c]
                        if cell < 0:
                            continue
                        px = origin[0] + spacing * cols[cell]
                        py = origin[1] + spacing * rows[cell]
                        t = min(max(((px - ax) * ex + (py - ay) * ey) / safe, 0.0), 1.0)
                        best[cell] = min(best[cell], (px - (ax + t * ex)) * (px - (ax + t * ex))
                                         + (py - (ay + t * ey)) * (py - (ay + t * ey)))
        for cell in range(m):
            best[cell] = sqrt(best[cell])
    return best_


cpdef argsort(const double[::1] values):
    """The indices that sort ``values`` (stably, NaN last), by merging runs of doubling
    width."""
    cdef Py_ssize_t n = values.shape[0], width = 1, lo, middle, hi, i, j, k
    order_, merged_ = np.arange(n, dtype=np.int64), np.empty(n, dtype=np.int64)
    cdef int64_t[::1] order = order_, merged = merged_
    cdef bint a_first
    while width < n:
        for lo in range(0, n, 2 * width):
            middle, hi = min(lo + width, n), min(lo + 2 * width, n)
            i, j = lo, middle
            for k in range(lo, hi):
                a_first = j >= hi or (i < middle and (values[order[i]] <= values[order[j]]
                                                       or isnan(values[order[j]])))
                if a_first:
                    merged[k] = order[i]
                    i += 1
                else:
                    merged[k] = order[j]
                    j += 1
        order_, merged_ = merged_, order_
        order, merged = order_, merged_
        width *= 2
    return order_


cpdef vertical_crossings(const double[:, ::1] starts, const double[:, ::1] ends,
                         const double[::1] xs):
    """:func:`camberline.polyline.vertical_crossings`: each segment's lines found among the
    sorted stations (not a lines x segments loop), each line's crossings inserted in
    order."""
    cdef Py_ssize_t segments = starts.shape[0], lines = xs.shape[0]
    cdef Py_ssize_t segment, line, j, k, most = 1
    order_ = argsort(xs)
    cdef const int64_t[::1] order = order_
    ranked_ = np.asarray(xs)[order_]
    first_, stop_ = np.empty(segments, dtype=np.int64), np.empty(segments, dtype=np.int64)
    count_ = np.zeros(lines, dtype=np.int64)
    cdef const double[::1] ranked = ranked_
    cdef int64_t[::1] first = first_, stop = stop_, count = count_
    cdef double x0, y0, x1, y1, y
    for segment in range(segments):
        x0, x1 = starts[segment, 0], ends[segment, 0]
        first[segment] = bisect_left(ranked, lines, min(x0, x1))
        stop[segment] = bisect_left(ranked, lines, max(x0, x1))
        for j in range(first[segment], stop[segment]):
            count[order[j]] += 1
    for line in range(lines):
        most = max(most, count[line])
    crossings_ = np.full((lines, most), np.inf)
    cdef double[:, ::1] crossings = crossings_
    count[:] = 0
    for segment in range(segments):
        x0, y0 = starts[segment, 0], starts[segment, 1]
        x1, y1 = ends[segment, 0], ends[segment, 1]
        for j in range(first[segment], stop[segment]):
            line = order[j]
            y = y0 + (xs[line] - x0) * (y1 - y0) / (x1 - x0)
            k = count[line]
            while k > 0 and crossings[line, k - 1] > y:
                crossings[line, k] = crossings[line, k - 1]
                k -= 1
            crossings[line, k] = y
            count[line] += 1
    return crossings_
