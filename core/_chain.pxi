# The kernels of camberline.chain: the ridge cells' neighbours, components and longest path
# (compiled floods, not scipy.sparse.csgraph: a mask holds a few hundred cells, on which
# building and slicing sparse graphs cost ten times the search).


cdef Py_ssize_t[8] _ROW_SHIFTS = [-1, -1, -1, 0, 0, 1, 1, 1]
cdef Py_ssize_t[8] _COL_SHIFTS = [-1, 0, 1, -1, 1, -1, 0, 1]
# The 8-neighbourhood, as (row, column) shifts.


def neighbours(Py_ssize_t ny, Py_ssize_t nx, const int64_t[:] rows,
               const int64_t[:] cols):
    """Each cell's 8-neighbours among the cells, as cell numbers (-1: none), shape (n, 8)."""
    cdef Py_ssize_t n = rows.shape[0], cell, k, row, col
    index_ = np.full((ny, nx), -1, dtype=np.int64)
    neighbours_ = np.full((n, 8), -1, dtype=np.int64)
    cdef int64_t[:, ::1] index = index_, found = neighbours_
    with nogil:
        for cell in range(n):
            index[rows[cell], cols[cell]] = cell
        for cell in range(n):
            for k in range(8):
                row, col = rows[cell] + _ROW_SHIFTS[k], cols[cell] + _COL_SHIFTS[k]
                if 0 <= row < ny and 0 <= col < nx:
                    found[cell, k] = index[row, col]
    return neighbours_


cdef Py_ssize_t _flood(const int64_t[:, ::1] neighbours, Py_ssize_t source,
                       int64_t[::1] steps, int64_t[::1] queue) noexcept nogil:
    """Breadth-first from the source through the cells not reached yet (step -1): writes
    their steps from it and puts them at the queue's front, in the order reached; returns
    how many it reached."""
    cdef Py_ssize_t head = 0, tail = 1, cell, k
    cdef int64_t other
    queue[0], steps[source] = source, 0
    while head < tail:
        cell = queue[head]
        head += 1
        for k in range(8):
            other = neighbours[cell, k]
            if other >= 0 and steps[other] < 0:
                steps[other] = steps[cell] + 1
                queue[tail] = other
                tail += 1
    return tail


cdef _steps(const int64_t[:, ::1] neighbours, Py_ssize_t source):
    """Breadth-first steps from the source to every cell (-1 where it does not reach)."""
    steps = np.full(neighbours.shape[0], -1, dtype=np.int64)
    _flood(neighbours, source, steps, np.empty(neighbours.shape[0], dtype=np.int64))
    return steps


cdef Py_ssize_t _farthest(const int64_t[::1] steps) noexcept nogil:
    """The first cell of the most steps (``np.argmax``)."""
    cdef Py_ssize_t best = 0, cell
    for cell in range(steps.shape[0]):
        if steps[cell] > steps[best]:
            best = cell
    return best


cdef _largest_component(const int64_t[:, ::1] neighbours):
    """Whether each cell is in the largest 8-connected component. Of equally large ones, the
    one holding the lowest-numbered cell wins (components found in order of their first
    cell)."""
    cdef Py_ssize_t n = neighbours.shape[0], seed, j, cell, reached
    cdef Py_ssize_t largest = -1, size = 0, found = 0
    steps_ = np.full(n, -1, dtype=np.int64)
    queue_, component_ = np.empty(n, dtype=np.int64), np.empty(n, dtype=np.int64)
    member_ = np.zeros(n, dtype=np.bool_)
    cdef int64_t[::1] steps = steps_, queue = queue_, component = component_
    cdef unsigned char[::1] member = member_
    with nogil:
        for seed in range(n):
            if steps[seed] < 0:
                reached = _flood(neighbours, seed, steps, queue)
                for j in range(reached):
                    component[queue[j]] = found
                if reached > size:
                    largest, size = found, reached
                found += 1
        for cell in range(n):
            member[cell] = component[cell] == largest
    return member_


def longest_path(const int64_t[:, ::1] neighbours, const int64_t[:] cols):
    """The cells (by number) of a longest path through the largest component, from one end,
    and their steps along it (cells of a two-cell-wide ridge in the order of their
    numbers)."""
    cdef Py_ssize_t n = neighbours.shape[0], cell, left = -1, right = -1, first, last, step
    cdef Py_ssize_t at
    cdef const unsigned char[::1] member = _largest_component(neighbours)
    # Double sweep: the cell farthest from any cell ends a longest path. Start from the
    # leftmost and rightmost cells of the component (the first such by number), usually
    # the two ends already, and sweep again if not. Steps are -1 off the component, so the
    # farthest cell and the path test pick only its cells.
    for cell in range(n):
        if member[cell]:
            if left < 0 or cols[cell] < cols[left]:
                left = cell
            if right < 0 or cols[cell] > cols[right]:
                right = cell
    cdef const int64_t[::1] from_left = _steps(neighbours, left)
    cdef const int64_t[::1] from_right = _steps(neighbours, right)
    cdef const int64_t[::1] from_first, from_last
    first = _farthest(from_right)
    if first == left:
        from_first = from_left
        last = _farthest(from_first)
        from_last = from_right if last == right else _steps(neighbours, last)
    else:
        from_first = _steps(neighbours, first)
        last = _farthest(from_first)
        from_last = _steps(neighbours, last)
    # The path's cells by step, a counting sort.
    cdef Py_ssize_t length = from_first[last]
    count_ = np.zeros(length + 2, dtype=np.int64)
    cdef int64_t[::1] count = count_
    for cell in range(n):
        if from_first[cell] + from_last[cell] == length:
            count[from_first[cell] + 1] += 1
    for step in range(1, length + 2):
        count[step] += count[step - 1]
    order_ = np.empty(count[length + 1], dtype=np.int64)
    steps_ = np.empty(count[length + 1], dtype=np.int64)
    cdef int64_t[::1] order = order_, steps = steps_
    for cell in range(n):
        if from_first[cell] + from_last[cell] == length:
            at = count[from_first[cell]]
            order[at], steps[at] = cell, from_first[cell]
            count[from_first[cell]] += 1
    return order_, steps_
