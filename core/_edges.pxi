# The kernels of camberline.edges: circle fits, a round nose's search for the leading edge,
# the local cubics that estimate an outline's scatter, and the runs round a ring.

cdef int _JACOBI_SWEEPS = 30
# Most sweeps of Jacobi rotations in taubin (three columns are orthogonal to round-off after
# four to six).
cdef int _NOSE_ROUNDS = 2
# Rounds of a round nose's search: the chord frame from the last leading edge, the camber
# line's tangent in it, the leading edge it puts on the outline. The second round moves the
# leading edge by 3e-6 chord on the median UIUC file, a third would by 1e-8; on drooped and
# flapped noses the rounds need not settle (a third moves some by 2e-3 to 2e-2), and two are
# what the analytic NACA sections and wings are matched with.
cdef Py_ssize_t _NOSE_STATIONS = 12
# Stations the camber line's forward tangent is fitted to.
cdef double _RIDGE = 1e-12
# Added to the diagonal of each run's normal matrix, whose entries are of order one.


cpdef (double, double, double) taubin(const double[:, ::1] points):
    """:func:`camberline.edges.circle_fit`: the centre's coordinates and the radius, from the
    right singular vector of Taubin's scaled design matrix with the smallest singular value,
    by one-sided Jacobi rotations (each is orthogonal, and the columns' norms end as the
    singular values to round-off)."""
    cdef Py_ssize_t n = points.shape[0], i, p, q, k, pair, smallest = 0
    cdef double mean_x = 0.0, mean_y = 0.0, z_mean = 0.0, x, y, root
    cdef double alpha, beta, gamma, zeta, tangent, cosine, sine, first, second, norm
    cdef double least = INFINITY, a, b, c, radius
    cdef double[:, ::1] design = np.empty((n, 3))
    cdef double[3][3] v
    cdef bint rotated
    cdef int sweep
    for i in range(n):
        mean_x += points[i, 0]
        mean_y += points[i, 1]
    mean_x, mean_y = mean_x / n, mean_y / n
    for i in range(n):
        x, y = points[i, 0] - mean_x, points[i, 1] - mean_y
        design[i, 0], design[i, 1], design[i, 2] = x * x + y * y, x, y
        z_mean += design[i, 0]
    z_mean /= n
    root = 2.0 * sqrt(z_mean)
    for i in range(n):
        design[i, 0] = (design[i, 0] - z_mean) / root
    # Rotate pairs of columns until all three are orthogonal; v gathers the rotations.
    for p in range(3):
        for q in range(3):
            v[p][q] = 1.0 if p == q else 0.0
    for sweep in range(_JACOBI_SWEEPS):
        rotated = False
        for pair in range(3):
            p, q = (0, 1) if pair == 0 else ((0, 2) if pair == 1 else (1, 2))
            alpha, beta, gamma = 0.0, 0.0, 0.0
            for i in range(n):
                alpha += design[i, p] * design[i, p]
                beta += design[i, q] * design[i, q]
                gamma += design[i, p] * design[i, q]
            if not fabs(gamma) > 1e-15 * sqrt(alpha * beta):
                continue  # orthogonal to round-off, or a zero column
            rotated = True
            zeta = (beta - alpha) / (2.0 * gamma)
            tangent = copysign(1.0 / (fabs(zeta) + hypot(1.0, zeta)), zeta)
            cosine = 1.0 / sqrt(1.0 + tangent * tangent)
            sine = cosine * tangent
            for i in range(n):
                first, second = design[i, p], design[i, q]
                design[i, p] = cosine * first - sine * second
                design[i, q] = sine * first + cosine * second
            for i in range(3):
                first, second = v[i][p], v[i][q]
                v[i][p] = cosine * first - sine * second
                v[i][q] = sine * first + cosine * second
        if not rotated:
            break
    for k in range(3):
        norm = 0.0
        for i in range(n):
            norm += design[i, k] * design[i, k]
        if norm < least:
            smallest, least = k, norm
    a, b, c = v[0][smallest] / root, v[1][smallest], v[2][smallest]
    # a = 0 (points on a line): an infinite radius, the centre at infinity or undefined.
    radius = sqrt(b * b + c * c + 4.0 * a * a * z_mean) / (2.0 * fabs(a))
    return mean_x - b / (2.0 * a), mean_y - c / (2.0 * a), radius


cpdef (double, double, double, double) stretches(double nose_back, double nose_forward,
                                                  double first, double last, double period):
    """The stretches ``(lo, hi)`` of :func:`camberline.edges.split_sides`' sides, forward
    then backward, from where they leave the nose and end at the trailing edge."""
    return (nose_forward, nose_forward + py_mod(first - nose_forward, period), last,
            last + py_mod(nose_back - last, period))


def round_nose(const double[::1] knots, const double[:, :, ::1] coefficients,
               const double[:, ::1] vertices, bint polygon, double anchor, double trailing_x,
               double trailing_y, double first, double last, const double[:, ::1] ridge,
               double nose_fit, double significance=0.0, double shift=INFINITY):
    """:func:`camberline.edges.leading_edge` on a round nose but its edge circle, both rounds
    in one kernel (each is a dozen small steps: a frame, the moved curve, its sides, the
    medial points, the fit, the extreme point), on the curve's knots, coefficients and
    vertices: the leading edge's parameter and the camber line's unit tangent there.
    ``anchor``: the point farthest from the trailing edge; ``first``, ``last``: where the
    sides end; ``ridge``: nose end first; ``nose_fit``: the chord the tangent is fitted
    over by a cubic (a quadratic where fewer than six stations hold a medial point; with
    ``significance`` > 0, also where its cubic term is within that many standard errors of
    nothing, see :func:`slope_at_zero`, or the stations start farther from the nose than
    ``nose_fit``); ``shift``: the farthest (chords) the leading edge is sought from
    ``anchor``."""
    cdef double period = knots[knots.shape[0] - 1], x, y, length, s, tangent_x, tangent_y
    cdef double origin_x, origin_y, scale, x_axis, y_axis, radius, start, slope, along_x
    cdef double along_y, allowed, forward_lo, forward_hi, backward_lo, backward_hi, unused
    cdef Py_ssize_t k, i, count, rounds, r = ridge.shape[0]
    cdef int degree
    cdef double t
    k, t = piece_at(knots, anchor)
    x, y, unused, unused, unused, unused = cubic_at(coefficients, k, t)
    length = hypot(trailing_x - x, trailing_y - y)
    s, tangent_x, tangent_y = anchor, (trailing_x - x) / length, (trailing_y - y) / length
    cdef double[::1] xs = np.empty(_NOSE_STATIONS), found_x = np.empty(_NOSE_STATIONS)
    cdef double[::1] found_y = np.empty(_NOSE_STATIONS), zeros = np.zeros(_NOSE_STATIONS)
    cdef double[:, ::1] ridge_c = np.empty((r, 2))
    cdef const double[:, :, ::1] moved
    cdef const double[::1] heights
    cdef SideArrays forward, backward
    for rounds in range(_NOSE_ROUNDS):
        # The chord frame from the leading edge so far (camberline.frame.chord_frame).
        k, t = piece_at(knots, s)
        origin_x, origin_y, unused, unused, unused, unused = cubic_at(coefficients, k, t)
        scale = hypot(trailing_x - origin_x, trailing_y - origin_y)
        x_axis, y_axis = (trailing_x - origin_x) / scale, (trailing_y - origin_y) / scale
        radius = radius_estimate(knots, coefficients, vertices, s, polygon) / scale
        start = min(max(2.0 * radius, 0.015), 0.5)
        _linspace(xs, start, min(start + nose_fit, 0.9))
        moved = moved_pieces(coefficients, origin_x, origin_y, x_axis, y_axis, scale)
        forward_lo, forward_hi, backward_lo, backward_hi = stretches(s, s, first, last, period)
        forward = side_arrays(knots, moved, forward_lo, forward_hi)[2]
        backward = side_arrays(knots, moved, backward_lo, backward_hi)[2]
        for i in range(r):
            ridge_c[i, 0], ridge_c[i, 1] = moved_point(
                ridge[i, 0] - origin_x, ridge[i, 1] - origin_y, x_axis, y_axis, scale)
        # The pieces' constant terms are the vertices.
        heights = medial(np.asarray(moved)[3], xs, ridge_guess(ridge_c, xs), zeros, forward,
                         backward)[0]
        count = 0
        for i in range(_NOSE_STATIONS):
            if isfinite(heights[i]):
                found_x[count], found_y[count] = xs[i], heights[i]
                count += 1
        if count < 4:
            break
        # A fit's cubic is tested, and only where the stations start within their own span
        # of the nose: extrapolated farther (a thick nose's), its bend hands the tangent the
        # medial points' scatter however it stands out.
        degree = 3 if count >= 6 and (significance == 0 or start <= nose_fit) else 2
        slope = slope_at_zero(found_x[:count], found_y[:count], degree,
                              significance if degree == 3 else 0.0)
        # (1, slope) in the chord frame, in the curve's coordinates.
        along_x, along_y = x_axis - y_axis * slope, y_axis + x_axis * slope
        length = hypot(along_x, along_y)
        tangent_x, tangent_y = along_x / length, along_y / length
        allowed = min(max(0.5, fabs(atan(slope))) * radius, shift) * scale
        s = extreme_point(knots, coefficients, polygon, tangent_x, tangent_y, anchor, allowed)
    return s, tangent_x, tangent_y


cdef void _linspace(double[::1] out, double start, double stop) noexcept:
    """``np.linspace(start, stop, len(out))`` into ``out``."""
    cdef Py_ssize_t num = out.shape[0], i
    cdef double step
    if num > 1:
        step = (stop - start) / (num - 1)
        for i in range(num):
            out[i] = start + i * step
        out[num - 1] = stop
    elif num == 1:
        out[0] = start


cpdef double slope_at_zero(const double[::1] x, const double[::1] y, int degree,
                           double significance=0.0):
    """The slope at ``x = 0`` of the polynomial of ``degree`` fitted to ``(x, y)`` by least
    squares (``np.polyfit``'s), as the sum of its components along the polynomials
    orthogonal over the points (Forsythe's three-term recurrence, in ``x`` mapped onto
    [-1, 1]): no system to solve, and nearer the exact fit than polyfit's. Needs more
    distinct ``x`` than ``degree`` (the nose fits at least four): with no more, the fit is
    not unique. ``significance`` > 0: the polynomial a degree lower unless the top
    component stands out of the fit's residual by that many standard errors (and more
    points than two past the degree tell the residual)."""
    cdef Py_ssize_t n = x.shape[0], j
    cdef double lo = INFINITY, hi = -INFINITY, middle, half, zero
    cdef double value = 1.0, slope = 0.0, last_value = 0.0, last_slope = 0.0
    cdef double fitted = 0.0, last_norm = 1.0, norm, moment, weight, alpha, beta
    cdef double new_value, new_slope, current_j, squares = 0.0
    cdef int k
    for j in range(n):
        lo, hi = min(lo, x[j]), max(hi, x[j])
        squares += y[j] * y[j]
    middle, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
    zero = -middle / half
    # p_k and p_(k-1) at the points; their values and slopes at zero.
    cdef double[::1] current = np.ones(n), previous = np.zeros(n)
    for k in range(degree + 1):
        norm, moment, weight = 0.0, 0.0, 0.0
        for j in range(n):
            norm += current[j] * current[j]
            moment += y[j] * current[j]
            weight += (x[j] - middle) / half * current[j] * current[j]
        squares -= moment * moment / norm  # the residual sum of squares so far
        if k == degree:
            # The top component's t statistic: its coefficient over its standard error.
            if significance > 0.0 and (n <= degree + 2 or moment * moment / norm
                                       < significance * significance
                                       * max(squares, 0.0) / (n - degree - 1)):
                break
            fitted += moment / norm * slope
            break
        fitted += moment / norm * slope  # the component's coefficient times its slope at zero
        # p_(k+1) = (u - alpha) p_k - beta p_(k-1), orthogonal to both over the points.
        alpha, beta = weight / norm, (norm / last_norm if k else 0.0)
        for j in range(n):
            current_j = current[j]
            current[j] = ((x[j] - middle) / half - alpha) * current_j - beta * previous[j]
            previous[j] = current_j
        new_value = (zero - alpha) * value - beta * last_value
        new_slope = value + (zero - alpha) * slope - beta * last_slope
        value, slope, last_value, last_slope = new_value, new_slope, value, slope
        last_norm = norm
    return fitted / half


def farthest_newton(const double[::1] knots, const double[:, :, ::1] coefficients, double s,
                    double px, double py):
    """Newton's method on ``(c - p) . c' = 0`` from ``s``, while it climbs to a maximum of
    the distance from ``p``."""
    cdef Py_ssize_t k
    cdef double t, x, y, dx, dy, ddx, ddy, slope, bend
    cdef int step
    for step in range(8):
        k, t = piece_at(knots, s)
        x, y, dx, dy, ddx, ddy = cubic_at(coefficients, k, t)
        slope = (x - px) * dx + (y - py) * dy
        bend = (dx * dx + dy * dy) + ((x - px) * ddx + (y - py) * ddy)
        if bend >= 0:
            break
        s -= slope / bend
    return s


cpdef offsets(const double[::1] knots, double s):
    """Each vertex's parameter (a curve's knots but the last) less ``s``, wrapped into half
    a period either side."""
    cdef Py_ssize_t i, n = knots.shape[0] - 1
    cdef double period = knots[n]
    found_ = np.empty(n)
    cdef double[::1] found = found_
    for i in range(n):
        found[i] = py_mod(knots[i] - s + period / 2, period) - period / 2
    return found_


cpdef samples_near(const double[::1] knots, double anchor, double reach, Py_ssize_t count):
    """Parameters within ``reach`` of ``anchor`` on a curve (by its knots): ``count`` evenly
    spaced, then the vertices' own (where a polygon, or a curve's corner, turns), unsorted
    (a vertex may repeat an even one)."""
    cdef const double[::1] offset = offsets(knots, anchor)
    cdef Py_ssize_t near = 0, i
    for i in range(offset.shape[0]):
        near += fabs(offset[i]) <= reach
    samples_ = np.empty(count + near)
    cdef double[::1] samples = samples_
    _linspace(samples[:count], -reach, reach)
    for i in range(count):
        samples[i] = anchor + samples[i]
    for i in range(offset.shape[0]):
        if fabs(offset[i]) <= reach:
            samples[count] = anchor + offset[i]
            count += 1
    return samples_


cpdef double radius_estimate(const double[::1] knots, const double[:, :, ::1] coefficients,
                             const double[:, ::1] vertices, double s, bint polygon):
    """First estimate of the radius of curvature at ``s`` of a curve (its knots, coefficients
    and vertices): the curve's own on a smooth curve, the circle through the nearest vertex
    and its neighbours on a polygon."""
    cdef Py_ssize_t k, i, j, nearest_vertex = 0, n = vertices.shape[0]
    cdef double t, dx, dy, ddx, ddy, curvature, unused
    cdef double[:, ::1] points
    cdef const double[::1] offset
    if not polygon:
        k, t = piece_at(knots, s)
        unused, unused, dx, dy, ddx, ddy = cubic_at(coefficients, k, t)
        curvature = (dx * ddy - dy * ddx) / pow(hypot(dx, dy), 3.0)
        return 1.0 / max(fabs(curvature), 1e-12)
    offset = offsets(knots, s)
    for i in range(offset.shape[0]):
        if fabs(offset[i]) < fabs(offset[nearest_vertex]):
            nearest_vertex = i
    points = np.empty((3, 2))
    for j in range(3):
        points[j, 0] = vertices[wrap(nearest_vertex - 1 + j, n), 0]
        points[j, 1] = vertices[wrap(nearest_vertex - 1 + j, n), 1]
    return taubin(points)[2]


cpdef double extreme_point(const double[::1] knots, const double[:, :, ::1] coefficients,
                           bint polygon, double tx, double ty, double anchor, double allowed):
    """The parameter within ``allowed`` (arc length) of ``anchor`` of the point of a curve
    (its knots and coefficients) least far along ``(tx, ty)``: a vertex of a polygon (the
    next vertex either side is always allowed: a sparse nose may place it farther), a point
    where the curve's tangent is normal to ``(tx, ty)`` on a smooth curve."""
    cdef const double[::1] offset, samples
    cdef double after = INFINITY, before = -INFINITY
    cdef double[::1] kept
    cdef Py_ssize_t i, count = 0
    if polygon:
        offset = offsets(knots, anchor)
        for i in range(offset.shape[0]):  # the nearest vertex ahead and behind
            if offset[i] > 0:
                after = min(after, offset[i])
            elif offset[i] < 0:
                before = max(before, offset[i])
        after = allowed if after == INFINITY else max(allowed, after)
        before = -allowed if before == -INFINITY else min(-allowed, before)
        kept = np.empty(offset.shape[0])
        for i in range(offset.shape[0]):
            if before <= offset[i] <= after:
                kept[count] = anchor + offset[i]
                count += 1
        samples = kept[:count]
    else:
        samples = samples_near(knots, anchor, allowed, 65)
    return _extreme_newton(knots, coefficients, samples, tx, ty, anchor - allowed,
                           anchor + allowed)


cdef double _extreme_newton(const double[::1] knots, const double[:, :, ::1] coefficients,
                            const double[::1] samples, double tx, double ty, double lo,
                            double hi) noexcept:
    """Newton's method on ``c' . t = 0``, kept within ``[lo, hi]``, while it descends to a
    minimum of ``c . t``, from the first of the parameters ``samples`` whose curve point lies
    least far along ``t = (tx, ty)`` (that sample itself on a polygon, whose pieces do not
    bend): the samples' search and Newton's method in one kernel."""
    cdef double s = samples[0], least = INFINITY, t, x, y, dx, dy, ddx, ddy, slope, bend
    cdef Py_ssize_t i, k
    cdef int step
    for i in range(samples.shape[0]):
        k, t = piece_at(knots, samples[i])
        x, y, dx, dy, ddx, ddy = cubic_at(coefficients, k, t)
        if x * tx + y * ty < least:
            s, least = samples[i], x * tx + y * ty
    for step in range(6):
        k, t = piece_at(knots, s)
        x, y, dx, dy, ddx, ddy = cubic_at(coefficients, k, t)
        slope, bend = dx * tx + dy * ty, ddx * tx + ddy * ty
        if bend <= 0:
            break
        s = min(max(s - slope / bend, lo), hi)
    return s


def run_cubics(const double[:, ::1] ring):
    """For each vertex, the cubic ``v(u)`` fitted by least squares to the seven vertices
    round it, in the axes of their chord (``u`` scaled by its largest value): its mean
    square residual, and its signed curvature at the middle vertex (a 4 x 4 least-squares
    fit a vertex, which numpy's batched solve and einsums spend ten times as long on)."""
    cdef Py_ssize_t n = ring.shape[0], i, j, k, a, b, first, last
    mean_square_, bend_ = np.empty(n), np.empty(n)
    cdef double[::1] mean_square = mean_square_, bend = bend_
    cdef double[7] u, v
    cdef double[4][4] normal
    cdef double[4] rhs, c
    cdef double ax, ay, norm, scale, dx, dy, x, total, slope, second
    for i in range(n):
        first, last = wrap(i - 3, n), (i + 3) % n
        ax, ay = ring[last, 0] - ring[first, 0], ring[last, 1] - ring[first, 1]
        norm = hypot(ax, ay)
        ax, ay = ax / norm, ay / norm
        scale = 0.0
        for j in range(7):
            k = wrap(i - 3 + j, n)
            dx, dy = ring[k, 0] - ring[first, 0], ring[k, 1] - ring[first, 1]
            u[j], v[j] = dx * ax + dy * ay, dy * ax - dx * ay
            scale = max(scale, fabs(u[j]))
        # A run whose seven points project onto fewer than four places (a corner folding
        # back on itself) makes its normal matrix singular: a tiny ridge keeps it solvable.
        for a in range(4):
            rhs[a] = 0.0
            for b in range(4):
                normal[a][b] = _RIDGE if a == b else 0.0
        for j in range(7):
            x = u[j] / scale
            for a in range(4):
                rhs[a] += ipow(x, a) * v[j]
                for b in range(4):
                    normal[a][b] += ipow(x, a + b)
        _solve4(normal, rhs, c)
        total = 0.0
        for j in range(7):
            x = u[j] / scale
            total += ipow(v[j] - (((c[3] * x + c[2]) * x + c[1]) * x + c[0]), 2)
        mean_square[i] = total / 7
        x = u[3] / scale
        slope = (c[1] + 2 * c[2] * x + 3 * c[3] * x * x) / scale
        second = (2 * c[2] + 6 * c[3] * x) / ipow(scale, 2)
        bend[i] = second / pow(1 + slope * slope, 1.5)
    return mean_square_, bend_


cdef void _solve4(double[4][4] matrix, double[4] rhs, double[4] x) noexcept:
    """``matrix @ x = rhs`` for a 4 x 4 system, by Gaussian elimination with partial
    pivoting (both arguments are overwritten)."""
    cdef int col, row, pivot, k
    cdef double factor, total, swap
    for col in range(4):
        pivot = col
        for row in range(col + 1, 4):
            if fabs(matrix[row][col]) > fabs(matrix[pivot][col]):
                pivot = row
        if pivot != col:
            for k in range(4):
                swap = matrix[col][k]
                matrix[col][k] = matrix[pivot][k]
                matrix[pivot][k] = swap
            swap = rhs[col]
            rhs[col] = rhs[pivot]
            rhs[pivot] = swap
        for row in range(col + 1, 4):
            factor = matrix[row][col] / matrix[col][col]
            for k in range(col, 4):
                matrix[row][k] -= factor * matrix[col][k]
            rhs[row] -= factor * rhs[col]
    for row in range(3, -1, -1):
        total = rhs[row]
        for k in range(row + 1, 4):
            total -= matrix[row][k] * x[k]
        x[row] = total / matrix[row][row]


def wrapped_median(const double[::1] values, Py_ssize_t size):
    """The median of each ``size`` (odd) consecutive values round a ring, centred on each
    (``scipy.ndimage.median_filter`` with ``mode="wrap"``, without its checks and set-up)."""
    cdef Py_ssize_t n = values.shape[0], half = size // 2, i, j, k
    median_ = np.empty(n)
    cdef double[::1] median = median_, window = np.empty(size)
    cdef double value
    for i in range(n):
        for j in range(size):  # insertion sort: a handful of values
            value, k = values[wrap(i - half + j, n)], j
            while k > 0 and window[k - 1] > value:
                window[k] = window[k - 1]
                k -= 1
            window[k] = value
        median[i] = window[half]
    return median_


def run_bounds(const unsigned char[::1] mask, Py_ssize_t index):
    """The first ring index and the length of the run of ``mask`` round ``index``
    (:func:`camberline.edges._run`)."""
    cdef Py_ssize_t n = mask.shape[0], ahead = 1, behind = 1
    if not mask[index]:
        return index, 0
    while ahead < n and mask[(index + ahead) % n]:
        ahead += 1
    while behind < n and mask[wrap(index - behind, n)]:
        behind += 1
    return wrap(index - behind + 1, n), ahead + behind - 1


def nose_fit(const double[::1] depth, const double[::1] along, const uint8_t[::1] upper,
             double radius, double size):
    """The weighted least-squares fit of ``along`` by the columns ``+-s`` (the sign
    ``upper``'s) and ``s^2, s^3, s^4`` on each side apart, ``s`` the square root of
    ``depth``, both over ``size`` (the columns stay of one order), each point's row and
    target times ``1 / sqrt(1 + radius / (2 depth))`` (0 at no depth: see
    :meth:`camberline.edges._NoseFrame.radius`) (Householder's QR: numpy's lstsq and inverse
    spend ten times as long in their set-up on the dozen points of a nose): the coefficient
    of ``+-s``, the residual's sum of squares and the ``[0, 0]`` entry of the normal
    matrix's inverse; None where the points do not fix the seven coefficients (fewer of
    them, or columns dependent to round-off)."""
    cdef Py_ssize_t n = depth.shape[0], i, j, k, side
    cdef double root, weight
    if n < 7:
        return None
    cdef double[:, ::1] a = np.empty((n, 7))
    cdef double[::1] b = np.empty(n)
    cdef double[7] c
    cdef double[7][7] inverse
    cdef double norm, alpha, dot, scale = 0.0, v0, residual = 0.0, total, entry = 0.0
    for i in range(n):
        root = sqrt(max(depth[i] / size, 0.0))
        weight = 1.0 / sqrt(1.0 + radius / (2.0 * depth[i])) if depth[i] > 0 else 0.0
        side = 1 if upper[i] else 2
        for k in range(7):
            a[i, k] = 0.0
        a[i, 0] = weight * (root if upper[i] else -root)
        a[i, side] = weight * root * root
        a[i, side + 2] = weight * root * root * root
        a[i, side + 4] = weight * root * root * root * root
        b[i] = weight * along[i] / size
    for j in range(7):
        norm = 0.0
        for i in range(j, n):
            norm += a[i, j] * a[i, j]
        norm = sqrt(norm)
        scale = max(scale, norm)
        if not norm > 1e-12 * scale:
            return None
        alpha = -norm if a[j, j] > 0 else norm  # the reflection away from a[j, j]
        v0 = a[j, j] - alpha
        a[j, j] = v0
        # The reflector is (v0, a[j + 1:, j]); its squared norm is -2 alpha v0.
        for k in range(j + 1, 7):
            dot = 0.0
            for i in range(j, n):
                dot += a[i, j] * a[i, k]
            dot /= alpha * v0
            for i in range(j, n):
                a[i, k] += dot * a[i, j]
        dot = 0.0
        for i in range(j, n):
            dot += a[i, j] * b[i]
        dot /= alpha * v0
        for i in range(j, n):
            b[i] += dot * a[i, j]
        a[j, j] = alpha  # R's diagonal; the rows below hold the reflector, no longer needed
    for j in range(6, -1, -1):  # R c = the first seven of Q^T b
        total = b[j]
        for k in range(j + 1, 7):
            total -= a[j, k] * c[k]
        c[j] = total / a[j, j]
    for i in range(7, n):
        residual += b[i] * b[i]
    # (A^T A)^-1 = R^-1 R^-T: its [0, 0] entry is row 0 of R^-1 squared.
    for j in range(7):
        for k in range(7):
            inverse[j][k] = 0.0
    for k in range(7):
        inverse[k][k] = 1.0 / a[k, k]
        for j in range(k - 1, -1, -1):
            total = 0.0
            for i in range(j + 1, k + 1):
                total += a[j, i] * inverse[i][k]
            inverse[j][k] = -total / a[j, j]
    for k in range(7):
        entry += inverse[0][k] * inverse[0][k]
    return c[0], residual, entry
