# The kernels of camberline.measured: a penalised spline's banded solve, its fitted values'
# trace by the selected inverse within the band, the leave-one-out cubics that tell a ring's
# scatter, the turns between the lines through each vertex's sides that tell its corners,
# and the feet of points on a polyline.

from libc.math cimport atan2


def penalised_solve(const double[:, ::1] gram, const double[:, ::1] penalty,
                    const double[:, ::1] rhs, double lam, double squares):
    """Coefficients ``c`` of ``(gram + lam * penalty) c = rhs``, the trace of
    ``(gram + lam * penalty)^-1 gram`` and the residual sum of squares ``squares - 2 c.rhs +
    c.gram.c`` (``squares`` the data's), both matrices symmetric and banded in lower storage
    (``band[k, i]`` holds entry ``(i + k, i)``): a banded LDL^T factorisation, its two
    triangular solves, and the inverse's entries within the band by Hutchinson and de Hoog's
    recursion (all the trace needs), in O(K b^2) for K coefficients and bandwidth b."""
    cdef Py_ssize_t b = gram.shape[0] - 1, size = gram.shape[1], d = rhs.shape[1]
    cdef Py_ssize_t i, j, k, col
    cdef double total, trace = 0.0
    lower_ = np.zeros((b + 1, size))
    inverse_ = np.zeros((b + 1, size))
    coef_ = np.array(rhs, dtype=float, copy=True)
    cdef double[:, ::1] lower = lower_, inverse = inverse_, coef = coef_
    cdef double[::1] diagonal = np.empty(size)
    # LDL^T: lower[k, j] holds L[j + k, j] (unit diagonal), diagonal[j] holds D[j].
    for j in range(size):
        total = gram[0, j] + lam * penalty[0, j]
        for k in range(max(0, j - b), j):
            total -= lower[j - k, k] * lower[j - k, k] * diagonal[k]
        diagonal[j] = total
        for i in range(j + 1, min(j + b + 1, size)):
            total = gram[i - j, j] + lam * penalty[i - j, j]
            for k in range(max(0, i - b), j):
                total -= lower[i - k, k] * lower[j - k, k] * diagonal[k]
            lower[i - j, j] = total / diagonal[j]
    for col in range(d):
        for i in range(size):
            for k in range(max(0, i - b), i):
                coef[i, col] -= lower[i - k, k] * coef[k, col]
        for i in range(size):
            coef[i, col] /= diagonal[i]
        for i in range(size - 1, -1, -1):
            for k in range(i + 1, min(i + b + 1, size)):
                coef[i, col] -= lower[k - i, i] * coef[k, col]
    # The inverse's band from the last row up: S[j, i] = -sum_k L[k, i] S[k, j] for j > i,
    # S[i, i] = 1 / D[i] - sum_k L[k, i] S[k, i], k over i + 1 .. i + b.
    for i in range(size - 1, -1, -1):
        for j in range(min(i + b, size - 1), i, -1):
            total = 0.0
            for k in range(i + 1, min(i + b + 1, size)):
                total -= lower[k - i, i] * (inverse[k - j, j] if k >= j else inverse[j - k, k])
            inverse[j - i, i] = total
        total = 1.0 / diagonal[i]
        for k in range(i + 1, min(i + b + 1, size)):
            total -= lower[k - i, i] * inverse[k - i, i]
        inverse[0, i] = total
    for i in range(size):
        trace += inverse[0, i] * gram[0, i]
        for k in range(1, min(b + 1, size - i)):
            trace += 2.0 * inverse[k, i] * gram[k, i]
    cdef double rss = squares
    for col in range(d):
        for i in range(size):
            rss -= 2.0 * coef[i, col] * rhs[i, col]
            rss += gram[0, i] * coef[i, col] * coef[i, col]
            for k in range(1, min(b + 1, size - i)):
                rss += 2.0 * gram[k, i] * coef[i + k, col] * coef[i, col]
    return coef_, trace, rss


def spline_normal_equations(const double[::1] s, const double[::1] knots,
                            const double[:, ::1] points):
    """The normal equations of a least-squares cubic B-spline on ``knots`` through
    ``points`` at parameters ``s`` (clipped to the knots' span): ``B^T B`` in lower band
    storage (``band[k, i]`` holds entry ``(i + k, i)``) and ``B^T points``, each point adding
    the products of its four nonzero basis values (Cox-de Boor), in O(m)."""
    cdef Py_ssize_t m = s.shape[0], d = points.shape[1], size = knots.shape[0] - 4
    cdef Py_ssize_t q, j, r, a, b, lo, hi, mid, mu, dim
    cdef double x, saved, temp
    cdef double[4] basis, left, right
    band_ = np.zeros((4, size))
    rhs_ = np.zeros((size, d))
    cdef double[:, ::1] band = band_, rhs = rhs_
    cdef double first = knots[3], last = knots[size]
    for q in range(m):
        x = min(max(s[q], first), last)
        # The knot interval [knots[mu], knots[mu + 1]) holding x, the last one closed.
        lo, hi = 3, size - 1
        while lo < hi:
            mid = (lo + hi + 1) // 2
            if knots[mid] <= x:
                lo = mid
            else:
                hi = mid - 1
        mu = lo
        basis[0] = 1.0
        for j in range(1, 4):
            left[j] = x - knots[mu + 1 - j]
            right[j] = knots[mu + j] - x
            saved = 0.0
            for r in range(j):
                temp = basis[r] / (right[r + 1] + left[j - r])
                basis[r] = saved + right[r + 1] * temp
                saved = left[j - r] * temp
            basis[j] = saved
        for a in range(4):
            for b in range(a + 1):
                band[a - b, mu - 3 + b] += basis[a] * basis[b]
            for dim in range(d):
                rhs[mu - 3 + a, dim] += basis[a] * points[q, dim]
    return band_, rhs_


def leave_one_out(const double[:, ::1] ring, Py_ssize_t step):
    """For each vertex ``i`` of a closed ring, its distance across the cubic through the
    vertices ``i - 2 step``, ``i - step``, ``i + step``, ``i + 2 step`` (Lagrange's, in the
    axes of their chord), signed: the leave-one-out residuals whose median tells the ring's
    scatter. NaN where the four project onto fewer than four places. And each vertex's
    distance to vertex ``i + step``."""
    cdef Py_ssize_t n = ring.shape[0], i, j, m, at, first
    out_, apart_ = np.empty(n), np.empty(n)
    cdef double[::1] out = out_, apart = apart_
    cdef double ax, ay, length, dx, dy, x, pred, above, below
    cdef double[5] u, v
    cdef Py_ssize_t[5] offsets = [-2, -1, 0, 1, 2]
    for i in range(n):
        dx = ring[wrap(i + step, n), 0] - ring[i, 0]
        dy = ring[wrap(i + step, n), 1] - ring[i, 1]
        apart[i] = sqrt(dx * dx + dy * dy)
        first = wrap(i - 2 * step, n)
        ax = ring[wrap(i + 2 * step, n), 0] - ring[first, 0]
        ay = ring[wrap(i + 2 * step, n), 1] - ring[first, 1]
        length = hypot(ax, ay)
        if not length > 0.0:
            out[i] = NAN
            continue
        ax, ay = ax / length, ay / length
        for j in range(5):
            at = wrap(i + offsets[j] * step, n)
            dx = ring[at, 0] - ring[first, 0]
            dy = ring[at, 1] - ring[first, 1]
            u[j], v[j] = dx * ax + dy * ay, dy * ax - dx * ay
        # Lagrange's weights, one division each (a tie in u makes the cubic undefined: NaN).
        x, pred = u[2], 0.0
        for j in range(5):
            if j == 2:
                continue
            above, below = 1.0, 1.0
            for m in range(5):
                if m != 2 and m != j:
                    above *= x - u[m]
                    below *= u[j] - u[m]
            pred += (above / below if below != 0.0 else NAN) * v[j]
        out[i] = v[2] - pred
    return out_, apart_


def spatial_groups(const double[:, ::1] points, double length):
    """Start indices of the runs of consecutive points that each stay within ``length`` of
    the run's first point (the first run starts at 0)."""
    cdef Py_ssize_t n = points.shape[0], i, count = 1, first = 0
    starts_ = np.empty(n, dtype=np.int64)
    cdef int64_t[::1] starts = starts_
    starts[0] = 0
    for i in range(1, n):
        if hypot(points[i, 0] - points[first, 0], points[i, 1] - points[first, 1]) > length:
            starts[count] = i
            count += 1
            first = i
    return starts_[:count]


cdef inline void _major_axis(double cxx, double cxy, double cyy, double* ux,
                             double* uy) noexcept:
    """The unit major axis of a 2 x 2 covariance, at half the angle ``atan2(2 cxy, cxx -
    cyy)`` (so within a right angle of +x), by the half-angle formulas: no trigonometry."""
    cdef double across = 2.0 * cxy, along = cxx - cyy, r = hypot(across, along), c
    if not r > 0.0:
        ux[0], uy[0] = 1.0, 0.0
        return
    c = along / r
    ux[0] = sqrt(max(0.5 * (1.0 + c), 0.0))
    uy[0] = copysign(sqrt(max(0.5 * (1.0 - c), 0.0)), across)


cdef Py_ssize_t _side_direction(const double[:, ::1] ring, Py_ssize_t i, int way,
                                double reach, Py_ssize_t fewest, bint sides, double* dx,
                                double* dy, double* lever, double* rough) noexcept:
    """The unit direction of the points within ``reach`` of vertex ``i`` on one side (``way``
    -1 behind, +1 ahead), walked outwards, at least ``fewest`` and at most a quarter of the
    ring: the principal axis of their scatter with the vertex, pointing along the walk
    towards ``i`` (behind) or away from it (ahead); the standard deviation of its angle per
    unit scatter of the points (``sqrt(12 / count)`` over their extent, as for points evenly
    spread along it); and, ``sides``, the root-mean-square residual of the quadratic
    least-squares fitted to the side's points (the vertex left out) across that axis (how far
    they are from a gently bent side). Returns how many points the side has."""
    cdef Py_ssize_t n = ring.shape[0], j = i, k, count = 0, last = 0, a, b
    cdef double x0 = ring[i, 0], y0 = ring[i, 1], x, y, u, v, far
    cdef double sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0, syy = 0.0
    cdef double mx, my, cxx, cxy, cyy, ux, uy, scale = 0.0, total
    cdef double[3][3] normal
    cdef double[3] rhs, c
    for k in range(1, n // 4 + 1):
        j += way
        if j < 0:
            j += n
        elif j >= n:
            j -= n
        x, y = ring[j, 0] - x0, ring[j, 1] - y0
        far = x * x + y * y
        if k > fewest and far > reach * reach:
            break
        sx += x
        sy += y
        sxx += x * x
        sxy += x * y
        syy += y * y
        scale = max(scale, far)
        count += 1
        last = k
    # The axis through the side's points and the vertex itself (its own offset is 0).
    count += 1
    mx, my = sx / count, sy / count
    cxx, cxy, cyy = sxx / count - mx * mx, sxy / count - mx * my, syy / count - my * my
    _major_axis(cxx, cxy, cyy, &ux, &uy)
    if (ux * mx + uy * my) * way < 0.0:
        ux, uy = -ux, -uy
    dx[0], dy[0] = ux, uy
    scale = sqrt(scale)
    lever[0] = sqrt(12.0 / count) / scale if scale > 0.0 else INFINITY
    rough[0] = 0.0
    # The quadratic v(u) across the axis, u scaled by the farthest point's distance, from the
    # sums of its normal equations (its residual too: the sum of squares less the fitted part).
    if not sides or count < 6 or not scale > 0.0:
        return last
    cdef double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0, s4 = 0.0, t0 = 0.0, t1 = 0.0
    cdef double t2 = 0.0, vv = 0.0, u2
    # The side's own points only: across a gap (a base without points) the vertex lies off
    # the far side's surface, whose points a quadratic still follows.
    for k in range(1, last + 1):
        j = wrap(i + way * k, n)
        x, y = ring[j, 0] - x0, ring[j, 1] - y0
        u, v = (x * ux + y * uy) / scale, y * ux - x * uy
        u2 = u * u
        s0 += 1.0
        s1 += u
        s2 += u2
        s3 += u2 * u
        s4 += u2 * u2
        t0 += v
        t1 += u * v
        t2 += u2 * v
        vv += v * v
    normal[0][0], normal[0][1], normal[0][2] = s0, s1, s2
    normal[1][0], normal[1][1], normal[1][2] = s1, s2, s3
    normal[2][0], normal[2][1], normal[2][2] = s2, s3, s4
    rhs[0], rhs[1], rhs[2] = t0, t1, t2
    _solve3(normal, rhs, c)
    total = vv - (c[0] * t0 + c[1] * t1 + c[2] * t2)
    rough[0] = sqrt(max(total, 0.0) / (count - 4))
    return last


cdef void _solve3(double[3][3] matrix, double[3] rhs, double[3] x) noexcept:
    """``matrix @ x = rhs`` for a 3 x 3 system, by Cramer's rule (0 when singular)."""
    cdef double det = (matrix[0][0] * (matrix[1][1] * matrix[2][2] - matrix[1][2] * matrix[2][1])
                       - matrix[0][1] * (matrix[1][0] * matrix[2][2] - matrix[1][2] * matrix[2][0])
                       + matrix[0][2] * (matrix[1][0] * matrix[2][1] - matrix[1][1] * matrix[2][0]))
    cdef int col, r
    cdef double[3][3] m
    if det == 0.0:
        x[0] = x[1] = x[2] = 0.0
        return
    for col in range(3):
        for r in range(3):
            m[r][0], m[r][1], m[r][2] = matrix[r][0], matrix[r][1], matrix[r][2]
            m[r][col] = rhs[r]
        x[col] = (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
                  - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
                  + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])) / det


def side_turns(const double[:, ::1] ring, double reach, Py_ssize_t fewest,
               const int64_t[::1] at, bint sides):
    """The turn of a ring at vertices ``at`` between the lines through the points within
    ``reach`` behind and ahead of each, ``fewest`` at least (see :func:`_side_direction`),
    signed (positive where a counter-clockwise ring is convex); its standard deviation per
    unit scatter of the points; and, ``sides``, the larger of the two sides' residuals about
    a quadratic. A corner turns the lines by its angle between sides that a quadratic
    follows to their scatter, a bend by its curvature times the reach, scattered points by
    their scatter over the reach."""
    cdef Py_ssize_t m = at.shape[0], q
    turns_, spread_, rough_ = np.empty(m), np.empty(m), np.empty(m)
    cdef double[::1] turns = turns_, spread = spread_, rough = rough_
    for q in range(m):
        _vertex_turn(ring, at[q], reach, fewest, sides, &turns[q], &spread[q], &rough[q])
    return turns_, spread_, rough_


cdef Py_ssize_t _vertex_turn(const double[:, ::1] ring, Py_ssize_t i, double reach,
                             Py_ssize_t fewest, bint sides, double* turn, double* spread,
                             double* rough) noexcept:
    """:func:`side_turns` at vertex ``i``; returns the smaller side's count of points."""
    cdef double bx, by, ax, ay, behind, ahead, lever_b, lever_a
    cdef Py_ssize_t before = _side_direction(ring, i, -1, reach, fewest, sides, &bx, &by,
                                             &lever_b, &behind)
    cdef Py_ssize_t after = _side_direction(ring, i, 1, reach, fewest, sides, &ax, &ay,
                                            &lever_a, &ahead)
    turn[0] = atan2(bx * ay - by * ax, bx * ax + by * ay)
    spread[0] = hypot(lever_b, lever_a)
    rough[0] = max(behind, ahead)
    return min(before, after)


def nearest_feet(const double[:, ::1] points, const double[:, ::1] vertices,
                 const double[::1] params, const int64_t[:, ::1] starts):
    """Where points fall on a polyline (``vertices`` at parameters ``params``): the
    parameter at each point's foot on the nearest of the edges that start at the vertices of
    its row of ``starts`` (the first of those equally near)."""
    cdef Py_ssize_t m = points.shape[0], i, c, a
    found_ = np.empty(m)
    cdef double[::1] found = found_
    cdef double ax, ay, ex, ey, px, py, share, best, distance
    for i in range(m):
        best = INFINITY
        found[i] = params[starts[i, 0]]
        for c in range(starts.shape[1]):
            a = starts[i, c]
            ax, ay = vertices[a, 0], vertices[a, 1]
            ex, ey = vertices[a + 1, 0] - ax, vertices[a + 1, 1] - ay
            px, py = points[i, 0] - ax, points[i, 1] - ay
            share = min(max((px * ex + py * ey) / max(ex * ex + ey * ey, 1e-300), 0.0), 1.0)
            px, py = px - share * ex, py - share * ey
            distance = hypot(px, py)
            if distance < best:
                best = distance
                found[i] = params[a] + share * (params[a + 1] - params[a])
    return found_


def sampled_turns(const double[:, ::1] ring, double reach, Py_ssize_t fewest,
                  Py_ssize_t per_side):
    """:func:`side_turns` (without the sides' residuals) at vertices from the first on, each
    the next but the smaller side's points over ``per_side`` on (one at least): sampled as
    finely along the ring as the sides are long, in O(n per_side). Returns the vertices, their
    turns and spreads."""
    cdef Py_ssize_t n = ring.shape[0], i = 0, m = 0, fewer
    at_ = np.empty(n, dtype=np.int64)
    turns_, spread_ = np.empty(n), np.empty(n)
    cdef int64_t[::1] at = at_
    cdef double[::1] turns = turns_, spread = spread_
    cdef double unused
    while i < n:
        fewer = _vertex_turn(ring, i, reach, fewest, False, &turns[m], &spread[m], &unused)
        at[m] = i
        m += 1
        i += max(1, fewer // per_side)
    return at_[:m], turns_[:m], spread_[:m]
