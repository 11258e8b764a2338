"""A worker's C heap, kept between tasks instead of handed back to the kernel after each.

glibc returns memory to the kernel as soon as the free space at the top of its heap passes
128 KiB. A worker computes one section, frees its arrays and waits for the next, so every
task faulted its working set back in: ~400 page faults and ~0.8 ms of kernel time per
section on a two-core VM, a sixth of the compute itself. Raising the trim threshold keeps
that memory mapped. Arrays above the mmap threshold (fine grids) still go back at once;
below it a worker may keep what it once used (glibc only trims the top of the heap), at most
its peak use under that threshold.
"""

from __future__ import annotations

import ctypes
import sys

__all__ = ["keep_heap"]

_M_TRIM_THRESHOLD = -1  # glibc's <malloc.h> parameter numbers
_M_MMAP_THRESHOLD = -3


def keep_heap(trim_bytes: int = 32 << 20, mmap_bytes: int = 16 << 20) -> bool:
    """Keep up to ``trim_bytes`` of free heap; serve blocks under ``mmap_bytes`` from it.

    Setting either parameter turns off glibc's own adaptive thresholds, hence both.

    Returns
    -------
    bool
        Whether the C library took both settings (False where it has no ``mallopt``, as on
        macOS, or ignores it, as musl does).
    """
    if not sys.platform.startswith("linux"):
        return False
    mallopt = getattr(ctypes.CDLL(None), "mallopt", None)
    if mallopt is None:
        return False
    mallopt.argtypes, mallopt.restype = [ctypes.c_int, ctypes.c_int], ctypes.c_int
    return bool(mallopt(_M_TRIM_THRESHOLD, trim_bytes)) and bool(
        mallopt(_M_MMAP_THRESHOLD, mmap_bytes))
