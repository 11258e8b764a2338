# The kernels of camberline.refine: the interior interval of each chord-normal line, the
# equidistant point on it, and the bookkeeping of the rounds that add stations.

TOLERANCE = 1e-12
"""Converged when the two distances agree to this (chord-frame units, i.e. chords)."""
MAX_ITERATIONS = 64
cdef double _TOLERANCE = TOLERANCE
cdef int _MAX_ITERATIONS = MAX_ITERATIONS
cdef double _CLEAR_SLOPE = 0.5
# Where the distances' difference changes this fast along a line, its direction orients the
# search; elsewhere the bracket's bottom end is measured.
cdef double _NOSE_REACH = 0.4
# Chords: no nose's centre of curvature lies farther from its leading edge (NACA 0060's
# radius is 0.40 chord).
cdef double _SPLIT_MARGIN = 1.15
# A bent segment is split into this many times the pieces its gap asks for: the line's
# curvature varies along it.
cdef int _SPLIT_AGAIN = 4
# A piece still bent is split into this many (or at its kink and middle): another round
# costs more than the stations.
cdef double _SHORTEST = 1e-5
# Chords: a segment this short that is still bent holds a jump (the line meeting an end it
# does not reach), which no split straightens.
cdef double _KINK_APART = 0.05
# A kink station is kept this share of its segment away from the others.
cdef double _KINK_FIT = 0.25
# A first segment is read as kinked when its neighbours' lines foretell its middle this much
# better than the segment does.


cpdef interval(const double[:, ::1] ring, const double[::1] xs, const double[::1] guess):
    """The interior interval of each chord-normal line across a ring's edges: the one
    holding the guess, else the widest; NaN where the line crosses no interior."""
    cdef Py_ssize_t n = ring.shape[0], m = xs.shape[0], i, j
    cdef double[:, ::1] ends = np.empty((n, 2))  # each edge runs to the next vertex
    for i in range(n):
        ends[i, 0], ends[i, 1] = ring[(i + 1) % n, 0], ring[(i + 1) % n, 1]
    cdef const double[:, ::1] crossings = vertical_crossings(ring, ends, xs)
    lo_, hi_ = np.full(m, np.nan), np.full(m, np.nan)
    cdef double[::1] lo = lo_, hi = hi_
    cdef double widest, bottom, top
    for i in range(m):
        widest = -1.0
        # Crossings are sorted, padded with inf: pairs with a finite top are intervals.
        for j in range(0, crossings.shape[1] - 1, 2):
            bottom, top = crossings[i, j], crossings[i, j + 1]
            if not isfinite(top):
                break
            if bottom < guess[i] < top:
                lo[i], hi[i] = bottom, top
                break
            if top - bottom > widest:
                widest, lo[i], hi[i] = top - bottom, bottom, top
    return lo_, hi_


cpdef medial(const double[:, ::1] ring, const double[::1] xs, const double[::1] guess,
             const double[::1] enough, SideArrays side_a, SideArrays side_b):
    """:func:`camberline.refine.medial_points`, on the ring's vertices and the sides'
    arrays, stations one by one (a line's interval, its nose test and its iteration are a
    few dozen scalar steps): heights and radii, NaN where a line holds no equidistant point
    (the radius alone where the height is an estimate)."""
    cdef Py_ssize_t m = xs.shape[0], i
    lo_, hi_ = interval(ring, xs, guess)
    cdef const double[::1] lo = lo_, hi = hi_
    height_, reach_, nose_ = _on_leading_normal(xs, lo, side_a, side_b)
    cdef const double[::1] height = height_, reach = reach_
    cdef const unsigned char[::1] nose = nose_
    y_, radius_ = np.full(m, np.nan), np.full(m, np.nan)
    cdef double[::1] y = y_, radius = radius_
    cdef bint estimate
    for i in range(m):
        if nose[i]:
            y[i], radius[i] = height[i], reach[i]
        elif isfinite(lo[i]):
            y[i], radius[i], estimate = _equidistant(xs[i], guess[i], lo[i], hi[i],
                                                     enough[i], side_a, side_b)
            if isnan(radius[i]) and not estimate:
                y[i] = NAN
    return y_, radius_


cdef _on_leading_normal(const double[::1] xs, const double[::1] lo, SideArrays side_a,
                        SideArrays side_b):
    """Stations ahead of the nose's centre of curvature, on which the equidistant point lies
    on the outline's normal at the leading edge (both sides' nearest point is the leading
    edge itself: a double root of ``d_a - d_b`` that Newton's method would only creep up
    to), of those with an interval (``lo`` finite): the height and radius on that normal,
    and which they are."""
    cdef Py_ssize_t m = xs.shape[0], i, last = side_b.piece.shape[0] - 1
    nose_ = np.zeros(m, dtype=np.bool_)
    height_, reach_ = np.empty(m), np.empty(m)
    cdef unsigned char[::1] nose = nose_
    cdef double[::1] height = height_, reach = reach_
    # Where the sides leave the leading edge: side_a's first sample, side_b's last.
    cdef double px, py, lx, ly, bx, by, qx, qy, ax, ay, tx, ty, along_x, along_y
    cdef double curvature, limit
    px, py, lx, ly, bx, by = cubic_at(side_a.by_power, side_a.piece[0], side_a.t[0])
    qx, qy, ax, ay, tx, ty = cubic_at(side_b.by_power, side_b.piece[last], side_b.t[last])
    # The outline's tangent there; at a polygon's vertex, the middle of its two edges'.
    along_x = lx / hypot(lx, ly) + ax / hypot(ax, ay)
    along_y = ly / hypot(lx, ly) + ay / hypot(ax, ay)
    if fabs(along_y) <= 1e-12 * hypot(along_x, along_y) or hypot(qx - px, qy - py) > 1e-9:
        return height_, reach_, nose_  # no shared leading edge (a base at the nose)
    for i in range(m):
        height[i] = py - (xs[i] - px) * along_x / along_y
        reach[i] = hypot(xs[i] - px, height[i] - py)
    # Past the nose's centre of curvature the leading edge is no nearest point: only
    # stations within twice the larger radius of curvature there are tested (a polygon's
    # vertex, of radius zero, is bounded by the nose's reach alone).
    curvature = min(fabs(lx * by - ly * bx) / ipow(hypot(lx, ly), 3),
                    fabs(ax * ty - ay * tx) / ipow(hypot(ax, ay), 3))
    limit = _NOSE_REACH if curvature <= 2.0 / _NOSE_REACH else 2.0 / curvature
    for i in range(m):
        if isfinite(lo[i]) and reach[i] <= limit:
            nose[i] = (nearest(side_a, xs[i], height[i])[0] >= reach[i] - 1e3 * _TOLERANCE
                       and nearest(side_b, xs[i], height[i])[0] >= reach[i] - 1e3 * _TOLERANCE)
    return height_, reach_, nose_


cdef (double, double, bint) _equidistant(double x, double height, double below, double above,
                                         double enough, SideArrays side_a,
                                         SideArrays side_b) noexcept:
    """The equidistant point on the line at ``x`` inside ``(below, above)``, from ``height``,
    by safeguarded iteration on the height, both distances measured afresh each step: each
    step is the secant through the last two heights (Newton's at first, the distances'
    derivative along the line following from the feet), else bisection, keeping a bracket
    on the root. Its height, radius (NaN where the line holds no equidistant point) and
    whether the height is the first step's estimate (a step shorter than ``enough``,
    where the feet lie clearly above and below: radius NaN)."""
    cdef double f, slope, radius, sign, step, width, secant
    cdef double f_below = NAN, f_above = NAN  # f at the bracket's ends, measured when needed
    cdef double last_y = NAN, last_f = NAN
    cdef int iteration
    if not below < height < above:
        height = 0.5 * (below + above)
    f, slope, radius = _difference(x, height, side_a, side_b)
    # Orient f = d_a - d_b to fall along the line (positive at the bottom, where the
    # bottom side is at distance zero): the feet tell, where they lie clearly above
    # and below the point (the slope's terms are the sines of their directions).
    if fabs(slope) >= _CLEAR_SLOPE:
        sign = -_sign(slope)
        step = height - f / slope
        if fabs(step - height) < enough and below < step < above:
            return step, NAN, True
    else:
        f_below = _difference(x, below, side_a, side_b)[0]
        sign = 1.0 if f_below > 0 else -1.0
        f_below *= sign
    for iteration in range(_MAX_ITERATIONS):
        f, slope = sign * f, sign * slope
        if f > 0:
            below, f_below = height, f
        else:
            above, f_above = height, f
        # f is 2-Lipschitz (a difference of distances): once the bracket is too short
        # for f to fall from its ends to the acceptance level, no height in it is
        # accepted (f keeps its sign on the line, or jumps: near a nose's centre of
        # curvature the nearest point can leave f a step of 1e-7). A bracket closed to
        # round-off ends the search too.
        width = above - below
        if (fabs(f) <= _TOLERANCE or width <= _TOLERANCE
                or f_below - f_above - 2.0 * width > 2e3 * _TOLERANCE):
            break
        secant = (f - last_f) / (height - last_y)
        if isfinite(secant) and secant < 0:
            slope = secant
        step = height - f / slope
        last_y, last_f = height, f
        if slope < 0 and below < step < above:
            height = step
        else:
            # Bisection needs f's sign at both ends: a line on which f keeps its sign
            # holds no root (the smooth outline bulging past the polygon's interval,
            # at a thin trailing edge).
            if isnan(f_above):
                f_above = sign * _difference(x, above, side_a, side_b)[0]
            if isnan(f_below):
                f_below = sign * _difference(x, below, side_a, side_b)[0]
            if f_above > 1e3 * _TOLERANCE or f_below < -1e3 * _TOLERANCE:
                break
            height = 0.5 * (below + above)
        f, slope, radius = _difference(x, height, side_a, side_b)
    return height, (radius if fabs(f) <= 1e3 * _TOLERANCE else NAN), False


cdef inline double _sign(double value) noexcept:
    """``np.sign``: -1, 0 or 1 (NaN for NaN)."""
    if value > 0:
        return 1.0
    if value < 0:
        return -1.0
    return value  # zero (of its sign: numpy gives 0.0) or NaN


cdef (double, double, double) _difference(double x, double y, SideArrays side_a,
                                          SideArrays side_b) noexcept:
    """``d_a - d_b`` at ``(x, y)``, its derivative in y, and the smaller distance."""
    cdef Foot a = nearest(side_a, x, y), b = nearest(side_b, x, y)
    cdef double slope = (y - a[2]) / a[0] - (y - b[2]) / b[0]
    if isnan(slope):
        slope = 0.0
    elif isinf(slope):
        slope = copysign(DBL_MAX, slope)
    return a[0] - b[0], slope, min(a[0], b[0])


cpdef ridge_guess(const double[:, ::1] ridge_c, const double[::1] xs):
    """:func:`camberline.refine.ridge_guess`: the ridge points inside the chord that lie
    ahead of every point before them, between the chord's ends, read as np.interp does
    (the ends' heights beyond them, a knot's own on it)."""
    cdef Py_ssize_t k = ridge_c.shape[0], m = xs.shape[0], i, j, count = 1
    cdef double[::1] x = np.empty(k + 2), y = np.empty(k + 2)
    cdef double ahead = -INFINITY, slope
    x[0], y[0] = 0.0, 0.0
    for i in range(k):
        if 0.0 < ridge_c[i, 0] < 1.0 and ridge_c[i, 0] > ahead:
            x[count], y[count] = ridge_c[i, 0], ridge_c[i, 1]
            count += 1
        ahead = max(ahead, ridge_c[i, 0])
    x[count], y[count] = 1.0, 0.0
    guess_ = np.empty(m)
    cdef double[::1] guess = guess_
    for i in range(m):
        j = bisect_left(x, count + 1, xs[i])  # x[j - 1] < xs[i] <= x[j]
        if j == 0 or j > count or xs[i] == x[j]:
            guess[i] = y[min(j, count)]
        else:
            slope = (y[j] - y[j - 1]) / (x[j] - x[j - 1])
            guess[i] = slope * (xs[i] - x[j - 1]) + y[j - 1]
    return guess_


def guesses(const double[::1] line_x, const double[::1] line_y, const double[::1] xs):
    """Heights at stations ``xs`` of the parabola through the three points of the line
    (increasing ``line_x``, at least two) nearest each: the line's curvature guessed too
    (np.interp's linear guesses leave the middles a segment's gap off, so that one Newton
    step does not settle them)."""
    cdef Py_ssize_t m = xs.shape[0], last = line_x.shape[0] - 1, i, j
    guess_ = np.empty(m)
    cdef double[::1] guess = guess_
    cdef double share, x0, x1, x2, u
    for i in range(m):
        j = min(max(bisect_left(line_x, last + 1, xs[i]) - 1, 0), last - 1)
        if last < 2:
            share = (xs[i] - line_x[j]) / (line_x[j + 1] - line_x[j])
            guess[i] = line_y[j] + share * (line_y[j + 1] - line_y[j])
            continue
        # The segment holding the station, and the nearer of its two neighbours' points.
        if j + 2 > last or (j > 0 and xs[i] - line_x[j] < line_x[j + 1] - xs[i]):
            j -= 1
        x0, x1, x2 = line_x[j], line_x[j + 1], line_x[j + 2]
        u = xs[i]
        guess[i] = (line_y[j] * (u - x1) * (u - x2) / ((x0 - x1) * (x0 - x2))
                    + line_y[j + 1] * (u - x0) * (u - x2) / ((x1 - x0) * (x1 - x2))
                    + line_y[j + 2] * (u - x0) * (u - x1) / ((x2 - x0) * (x2 - x1)))
    return guess_


def plan_round(const double[::1] x, const double[::1] y, const double[::1] v,
               const double[::1] solved_x, const double[::1] solved_y,
               const double[::1] solved_v, double tolerance, Py_ssize_t budget,
               bint first_round):
    """One round of :func:`camberline.refine.until_straight` on the line's vertices and the
    middles solved so far (by station): the vertices with the bent segments' middles and
    splits added (height and value NaN where still to be solved), the stations to solve
    (those new vertices, then the middles of the segments next to them, then the middles
    never solved), how many of them are the segments' middles, and the line so far
    (vertices and solved middles) for their guesses. No station to solve: the line is
    straight. Every array stays in station order as it goes, with no sort."""
    cdef Py_ssize_t m = x.shape[0] - 1, i, count, total = 0, size, at, inner, points
    cdef Py_ssize_t pieces_middles
    cdef double[::1] middle = np.empty(m)
    for i in range(m):
        middle[i] = 0.5 * (x[i] + x[i + 1])
    known_, mid_y_, mid_v_ = _solved_at(solved_x, solved_y, solved_v, middle)
    cdef const unsigned char[::1] known = known_
    cdef const double[::1] mid_y = mid_y_, mid_v = mid_v_
    # Bent segments are split at once into as many pieces as their gaps ask for (the first
    # round), else into _SPLIT_AGAIN, while the budget lasts (a kink's vertex may join each
    # split's); a first segment bent by a kink is split there and at its middle instead.
    cdef int64_t[::1] pieces = np.zeros(m, dtype=np.int64)
    cdef double[::1] kinks = np.full(m, np.nan)
    cdef double gap, station, joined
    for i in range(m):
        # A NaN middle has no gap: straight.
        gap = fabs(mid_y[i] - 0.5 * (y[i] + y[i + 1]))
        if not (known[i] and gap > tolerance and x[i + 1] - x[i] > _SHORTEST):
            continue
        count = (max(2, <Py_ssize_t>ceil(_SPLIT_MARGIN * sqrt(gap / tolerance))) if first_round
                 else _SPLIT_AGAIN)
        total += count
        if total > budget:
            break
        pieces[i] = count
        kinks[i] = _kink(x, y, i, mid_y[i], first_round)
    # A segment split in an even count gains its splits, its middle among them; in an odd
    # count, whose splits miss the middle, the splits alone (rounding every count up to even
    # would add more stations than the middle saves); a kinked one gains its middle and
    # the kink.
    size = x.shape[0]
    for i in range(m):
        size += 2 if isfinite(kinks[i]) else max(pieces[i] - 1, 0)
    new_x_, new_y_, new_v_ = np.empty(size), np.empty(size), np.empty(size)
    cdef double[::1] new_x = new_x_, new_y = new_y_, new_v = new_v_
    cdef unsigned char[::1] added = np.zeros(size, dtype=np.bool_)
    cdef bint placed
    at = 0
    for i in range(m + 1):
        new_x[at], new_y[at], new_v[at] = x[i], y[i], v[i]
        at += 1
        if i == m or not pieces[i]:
            continue
        # The middle is solved already: it joins the line as it is, among the splits (or
        # beside the kink), in station order; not among an odd count's.
        # An estimated middle (value NaN) is solved again.
        placed = pieces[i] % 2 == 1 and not isfinite(kinks[i])
        joined = mid_y[i] if isfinite(mid_v[i]) else NAN
        for inner in range(1, 2 if isfinite(kinks[i]) else pieces[i]):
            if 2 * inner == pieces[i] and not isfinite(kinks[i]):
                continue
            station = (kinks[i] if isfinite(kinks[i])
                       else x[i] + (x[i + 1] - x[i]) * inner / pieces[i])
            if not placed and middle[i] < station:
                new_x[at], new_y[at], new_v[at], added[at] = middle[i], joined, mid_v[i], True
                at += 1
                placed = True
            new_x[at], new_y[at], new_v[at], added[at] = station, NAN, NAN, True
            at += 1
        if not placed:
            new_x[at], new_y[at], new_v[at], added[at] = middle[i], joined, mid_v[i], True
            at += 1
    # To solve: the new vertices, the pieces of the split segments (those next to a vertex
    # just added), the middles never solved.
    wanted_ = np.empty(2 * size + m)
    cdef double[::1] wanted = wanted_
    count = 0
    for i in range(size):
        if isnan(new_y[i]):
            wanted[count] = new_x[i]
            count += 1
    for i in range(size - 1):
        if added[i] or added[i + 1]:
            wanted[count] = 0.5 * (new_x[i] + new_x[i + 1])
            count += 1
    pieces_middles = count
    for i in range(m):
        if not known[i]:
            wanted[count] = middle[i]
            count += 1
    line_x_, line_y_ = np.empty(2 * m + 1), np.empty(2 * m + 1)
    cdef double[::1] line_x = line_x_, line_y = line_y_
    line_x[0], line_y[0] = x[0], y[0]
    points = 1
    for i in range(m):
        if known[i] and isfinite(mid_y[i]):
            line_x[points], line_y[points] = middle[i], mid_y[i]
            points += 1
        line_x[points], line_y[points] = x[i + 1], y[i + 1]
        points += 1
    return (new_x_, new_y_, new_v_, wanted_[:count], pieces_middles, line_x_[:points],
            line_y_[:points])


def merge_round(double[::1] x, double[::1] y, double[::1] v, const double[::1] wanted,
                Py_ssize_t pieces_middles, const double[::1] height, const double[::1] value,
                solved_x, solved_y, solved_v):
    """A round's solves put in place: the new vertices' heights and values (the first of
    the stations solved, in order), the vertices with no point dropped, and the middles
    solved (two runs in station order: the new pieces', the others') merged into those
    solved before."""
    cdef Py_ssize_t count = 0, i
    for i in range(y.shape[0]):
        if isnan(y[i]):
            y[i], v[i] = height[count], value[count]
            count += 1
    keep = np.isfinite(y)
    solved_x, solved_y, solved_v = _merged(solved_x, solved_y, solved_v,
                                           wanted[count:pieces_middles],
                                           height[count:pieces_middles],
                                           value[count:pieces_middles])
    solved_x, solved_y, solved_v = _merged(solved_x, solved_y, solved_v,
                                           wanted[pieces_middles:], height[pieces_middles:],
                                           value[pieces_middles:])
    return (np.asarray(x)[keep], np.asarray(y)[keep], np.asarray(v)[keep],
            (solved_x, solved_y, solved_v))


cdef _merged(const double[::1] a_x, const double[::1] a_y, const double[::1] a_v,
             const double[::1] b_x, const double[::1] b_y, const double[::1] b_v):
    """Two runs of stations in order (with their heights and values) merged in order,
    ``a``'s first where they tie."""
    cdef Py_ssize_t n = a_x.shape[0] + b_x.shape[0], i = 0, j = 0, k
    out_x_, out_y_, out_v_ = np.empty(n), np.empty(n), np.empty(n)
    cdef double[::1] out_x = out_x_, out_y = out_y_, out_v = out_v_
    for k in range(n):
        if j >= b_x.shape[0] or (i < a_x.shape[0] and a_x[i] <= b_x[j]):
            out_x[k], out_y[k], out_v[k] = a_x[i], a_y[i], a_v[i]
            i += 1
        else:
            out_x[k], out_y[k], out_v[k] = b_x[j], b_y[j], b_v[j]
            j += 1
    return out_x_, out_y_, out_v_


cdef _solved_at(const double[::1] solved_x, const double[::1] solved_y,
                const double[::1] solved_v, const double[::1] xs):
    """Whether each station (in order) was solved, and its height and value (NaN if not),
    from the stations solved (in order): middles are computed alike, so a station solved
    before is found exactly equal."""
    cdef Py_ssize_t m = xs.shape[0], i, j = 0
    known_ = np.zeros(m, dtype=np.bool_)
    height_, value_ = np.full(m, np.nan), np.full(m, np.nan)
    cdef unsigned char[::1] known = known_
    cdef double[::1] height = height_, value = value_
    for i in range(m):
        while j < solved_x.shape[0] and solved_x[j] < xs[i]:
            j += 1
        if j < solved_x.shape[0] and solved_x[j] == xs[i]:
            known[i] = True
            height[i], value[i] = solved_y[j], solved_v[j]
    return known_, height_, value_


cdef double _kink(const double[::1] x, const double[::1] y, Py_ssize_t k, double middle,
                  bint first_round) noexcept:
    """Where the lines through segment ``k``'s neighbours meet, if that is inside it (apart
    from its ends and middle): a kink there; NaN where not. In the first round, given the
    height solved at the segment's middle, only where those lines foretell it better than
    the segment does."""
    if k == 0 or k + 2 >= x.shape[0]:  # the line's end segments have no neighbour on one side
        return NAN
    cdef double left = (y[k] - y[k - 1]) / (x[k] - x[k - 1])
    cdef double right = (y[k + 2] - y[k + 1]) / (x[k + 2] - x[k + 1])
    if left == right:  # parallel lines meet nowhere
        return NAN
    cdef double meet = (y[k + 1] - y[k] + left * x[k] - right * x[k + 1]) / (left - right)
    cdef double halfway = 0.5 * (x[k] + x[k + 1]), foretold
    cdef double apart = min(fabs(x[k] - meet), fabs(x[k + 1] - meet), fabs(halfway - meet))
    if not (x[k] < meet < x[k + 1] and apart > _KINK_APART * (x[k + 1] - x[k])):
        return NAN
    if first_round:
        if halfway < meet:
            foretold = y[k] + left * (halfway - x[k])
        else:
            foretold = y[k + 1] + right * (halfway - x[k + 1])
        if not fabs(middle - foretold) <= _KINK_FIT * fabs(middle - 0.5 * (y[k] + y[k + 1])):
            return NAN
    return meet
