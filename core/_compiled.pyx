"""The core's compiled kernels, in one extension module built with the package.

Each stage's loops live beside it, ``_<stage>.pxi`` beside ``<stage>.py``, which imports them
through :mod:`camberline._kernels` (that checks this module against its sources). One module, so that the kernels call each other directly, the small ones inlined
across stages (a nose's search runs the medial solve, which runs the nearest-point search,
which evaluates the pieces), and are built as one unit.
"""

cimport cython

import numpy as np

from libc.float cimport DBL_MAX
from libc.math cimport (
    INFINITY,
    NAN,
    atan,
    ceil,
    copysign,
    fabs,
    floor,
    fmod,
    hypot,
    isfinite,
    isinf,
    isnan,
    pow,
    rint,
    sqrt,
)
from libc.stdint cimport int64_t, uint8_t


cdef extern from *:
    const char *KERNELS_DIGEST  # setup.py's: the sources' SHA-256 when this module was built

DIGEST = KERNELS_DIGEST.decode()
"""The SHA-256 of the sources (``_*.pxi`` in name order, then this file) it was built from."""

include "_polyline.pxi"
include "_contour.pxi"
include "_measured.pxi"
include "_grid.pxi"
include "_ridge.pxi"
include "_chain.pxi"
include "_outline.pxi"
include "_refine.pxi"
include "_edges.pxi"
