"""Thread-pool sizes of the numeric libraries, pinned to one thread per process.

Kept free of numeric imports so that a process can pin them before numpy loads: OpenBLAS
sizes its thread pool when it is loaded, and processes forked later inherit that pool's size.
"""

from __future__ import annotations

import os

__all__ = ["THREAD_VARIABLES", "pin_threads"]

THREAD_VARIABLES = (
    "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "BLIS_NUM_THREADS",
    "VECLIB_MAXIMUM_THREADS", "NUMEXPR_NUM_THREADS",
)
"""Thread-pool sizes of the numeric libraries; each worker is one core's worth of work."""


def pin_threads() -> None:
    """Limit BLAS/OpenMP to one thread, so that N workers use N cores and not N x N."""
    for name in THREAD_VARIABLES:
        os.environ[name] = "1"
