# The kernels of camberline.grid: the scanline fill of the inside mask.


cdef void _mark(unsigned char[:, ::1] state, Py_ssize_t row, const double[::1] xs, double lo,
                double hi, unsigned char value) noexcept nogil:
    """Set the cells of ``row`` whose abscissa ``xs`` (ascending) lies in ``[lo, hi]``."""
    cdef Py_ssize_t col
    for col in range(bisect_left(xs, xs.shape[0], lo), xs.shape[0]):
        if xs[col] > hi:
            break
        state[row, col] = value


def scan_rows(const double[:, ::1] starts, const double[:, ::1] ends, const double[::1] xs,
              const double[::1] ys, double tolerance, unsigned char outside,
              unsigned char inside, unsigned char unsure):
    """:func:`camberline.grid.inside_mask`'s cell states, from the edges of the mirrored ring
    (x and y swapped): inside between pairs of a row's crossings, unsure within
    ``tolerance`` of a crossing, of a vertex on the row or of an edge along it."""
    cdef const double[:, ::1] crossings = vertical_crossings(starts, ends, ys)
    state_ = np.full((ys.shape[0], xs.shape[0]), outside, dtype=np.uint8)
    cdef unsigned char[:, ::1] state = state_
    cdef Py_ssize_t row, k, edge, width = crossings.shape[1]
    cdef double y, x, lo, hi
    with nogil:
        for row in range(ys.shape[0]):
            # Sorted, padded with inf; a closed ring crosses a row an even number of times.
            for k in range(0, width - 1, 2):
                if crossings[row, k + 1] == INFINITY:
                    break
                _mark(state, row, xs, crossings[row, k], crossings[row, k + 1], inside)
            for k in range(width):
                if crossings[row, k] == INFINITY:
                    break
                _mark(state, row, xs, crossings[row, k] - tolerance,
                      crossings[row, k] + tolerance, unsure)
        # A vertex on a row may be a peak, which the row does not cross; an edge along the
        # row is boundary all along.
        for edge in range(starts.shape[0]):
            y, x = starts[edge, 0], starts[edge, 1]
            row = bisect_left(ys, ys.shape[0], y)
            if row < ys.shape[0] and ys[row] == y:
                if ends[edge, 0] == y:
                    lo, hi = min(x, ends[edge, 1]), max(x, ends[edge, 1])
                else:
                    lo, hi = x, x
                _mark(state, row, xs, lo - tolerance, hi + tolerance, unsure)
    return state_
