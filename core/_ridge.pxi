# The kernels of camberline.ridge: the distance field's central differences and the cells of
# its ridge.


def central_gradient(const double[:, ::1] distance, double spacing):
    """:func:`camberline.ridge.central_gradient`, as numpy.gradient's formulas: its
    axis-by-axis slicing and a stack cost more than the differences on a grid of a few
    thousand cells."""
    cdef Py_ssize_t ny = distance.shape[0], nx = distance.shape[1], j, i
    gradient_ = np.empty((2, ny, nx))
    cdef double[:, :, ::1] gradient = gradient_
    with nogil:
        for j in range(ny):
            for i in range(nx):
                if 0 < i < nx - 1:
                    gradient[0, j, i] = (distance[j, i + 1] - distance[j, i - 1]) / (
                        2.0 * spacing)
                elif i == 0:
                    gradient[0, j, i] = (distance[j, 1] - distance[j, 0]) / spacing
                else:
                    gradient[0, j, i] = (distance[j, i] - distance[j, i - 1]) / spacing
                if 0 < j < ny - 1:
                    gradient[1, j, i] = (distance[j + 1, i] - distance[j - 1, i]) / (
                        2.0 * spacing)
                elif j == 0:
                    gradient[1, j, i] = (distance[1, i] - distance[0, i]) / spacing
                else:
                    gradient[1, j, i] = (distance[j, i] - distance[j - 1, i]) / spacing
    return gradient_


def ridge_cells(const double[:, :, ::1] gradient, const unsigned char[:, ::1] inside,
                bint subcell, double max_slope):
    """:func:`camberline.ridge.ridge_cells` (a dozen whole-grid numpy passes before)."""
    cdef Py_ssize_t ny = gradient.shape[1], nx = gradient.shape[2], j, i
    mask_ = np.zeros((ny, nx), dtype=np.bool_)
    offset_ = np.zeros((ny, nx))
    crests_ = np.full((ny, nx), np.nan)  # of the pair each cell is the lower row of
    cdef unsigned char[:, ::1] mask = mask_
    cdef double[:, ::1] offset = offset_, crests = crests_
    cdef double below, above
    with nogil:
        for j in range(ny - 1):
            for i in range(nx):
                below, above = gradient[1, j, i], gradient[1, j + 1, i]
                if below > 0 and above <= 0 and inside[j, i] and inside[j + 1, i]:
                    crests[j, i] = below / (below - above)  # in [0, 1)
        # A cell is marked as the lower row of a pair whose crest is nearer it, then as the
        # upper row of one whose crest is nearer that (which gives its offset).
        for j in range(ny - 1):
            for i in range(nx):
                if crests[j, i] <= 0.5:
                    mask[j, i] = True
                    offset[j, i] = crests[j, i] if subcell else 0.0
        for j in range(ny - 1):
            for i in range(nx):
                if crests[j, i] > 0.5:
                    mask[j + 1, i] = True
                    offset[j + 1, i] = crests[j, i] - 1.0 if subcell else 0.0
        for j in range(ny):
            for i in range(nx):
                if not hypot(gradient[0, j, i], gradient[1, j, i]) < max_slope:
                    mask[j, i] = False
                if not mask[j, i]:
                    offset[j, i] = 0.0
    return mask_, offset_
