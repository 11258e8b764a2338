# The kernels of camberline.contour: the tightest concave hull of a cloud, eroded from its
# Delaunay triangulation.


cdef inline void _heap_push(double[::1] keys, int64_t[::1] items, Py_ssize_t *size,
                            double key, int64_t item) noexcept nogil:
    """Push onto a binary max-heap held in ``keys``/``items``, ``size`` entries long."""
    cdef Py_ssize_t at = size[0], parent
    size[0] += 1
    while at > 0:
        parent = (at - 1) // 2
        if keys[parent] >= key:
            break
        keys[at], items[at] = keys[parent], items[parent]
        at = parent
    keys[at], items[at] = key, item


cdef inline (double, int64_t) _heap_pop(double[::1] keys, int64_t[::1] items,
                                        Py_ssize_t *size) noexcept nogil:
    """Pop the largest key of the heap (``size`` at least 1)."""
    cdef double top_key = keys[0], key
    cdef int64_t top_item = items[0], item
    cdef Py_ssize_t at = 0, child
    size[0] -= 1
    key, item = keys[size[0]], items[size[0]]
    while True:
        child = 2 * at + 1
        if child >= size[0]:
            break
        if child + 1 < size[0] and keys[child + 1] > keys[child]:
            child += 1
        if keys[child] <= key:
            break
        keys[at], items[at] = keys[child], items[child]
        at = child
    keys[at], items[at] = key, item
    return top_key, top_item


cdef inline double _edge_length(const double[:, ::1] points, const int[:, ::1] simplices,
                                Py_ssize_t triangle, Py_ssize_t corner) noexcept nogil:
    """Length of the triangle's edge opposite its ``corner``."""
    cdef Py_ssize_t a = simplices[triangle, (corner + 1) % 3]
    cdef Py_ssize_t b = simplices[triangle, (corner + 2) % 3]
    return hypot(points[a, 0] - points[b, 0], points[a, 1] - points[b, 1])


def eroded_hull(const double[:, ::1] points, const int[:, ::1] simplices,
                const int[:, ::1] neighbours):
    """:func:`camberline.contour._concave_order`'s erosion of a Delaunay triangulation
    (``simplices`` and their ``neighbours``, -1 across the hull, as scipy's ``Delaunay``
    gives them): the indices of the boundary's vertices, counter-clockwise."""
    cdef Py_ssize_t n = points.shape[0], m = simplices.shape[0]
    cdef Py_ssize_t i, j, k, s, t, v, a, b, size = 0, count = 0, start = -1
    adjacent_ = np.array(neighbours, dtype=np.intc)
    cdef int[:, ::1] adjacent = adjacent_
    alive_, on_border_ = np.ones(m, dtype=np.uint8), np.zeros(n, dtype=np.uint8)
    cdef uint8_t[::1] alive = alive_, on_border = on_border_
    # Each removal adds two border edges at most to the hull's.
    keys_, items_ = np.empty(3 * m + 3), np.empty(3 * m + 3, dtype=np.int64)
    cdef double[::1] keys = keys_
    cdef int64_t[::1] items = items_
    cdef double length
    cdef int64_t item
    cdef int borders
    with nogil:
        for i in range(m):
            for j in range(3):
                if adjacent[i, j] < 0:
                    on_border[simplices[i, (j + 1) % 3]] = 1
                    on_border[simplices[i, (j + 2) % 3]] = 1
                    _heap_push(keys, items, &size, _edge_length(points, simplices, i, j),
                               3 * i + j)
        while size > 0:
            length, item = _heap_pop(keys, items, &size)
            i, j = item // 3, item % 3
            if not alive[i]:
                continue
            borders = (adjacent[i, 0] < 0) + (adjacent[i, 1] < 0) + (adjacent[i, 2] < 0)
            v = simplices[i, j]
            # Removing a triangle of two border edges would leave out a point; one whose
            # third vertex is on the border already would pinch the outline there.
            if borders != 1 or on_border[v]:
                continue
            alive[i], on_border[v] = 0, 1
            for k in range(1, 3):
                t = adjacent[i, (j + k) % 3]
                for s in range(3):
                    if adjacent[t, s] == i:
                        adjacent[t, s] = -1
                        _heap_push(keys, items, &size, _edge_length(points, simplices, t, s),
                                   3 * t + s)
    following_ = np.full(n, -1, dtype=np.int64)
    cdef int64_t[::1] following = following_
    for i in range(m):
        if not alive[i]:
            continue
        for j in range(3):
            if adjacent[i, j] >= 0:
                continue
            a, b = simplices[i, (j + 1) % 3], simplices[i, (j + 2) % 3]
            # The edge runs counter-clockwise round the triangle, the region on its left.
            if ((points[b, 0] - points[a, 0]) * (points[simplices[i, j], 1] - points[a, 1])
                    - (points[b, 1] - points[a, 1]) * (points[simplices[i, j], 0] - points[a, 0])
                    < 0.0):
                a, b = b, a
            following[a] = b
            count += 1
            start = a
    ring_ = np.empty(count, dtype=np.int64)
    cdef int64_t[::1] ring = ring_
    v = start
    for i in range(count):
        ring[i] = v
        v = following[v]
        if v < 0:
            return ring_[: i + 1]
    return ring_
