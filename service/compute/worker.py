"""A camber worker process: its setup, and the modules its fork server imports once.

Both are handed to :class:`~camberline.service.compute.ComputePool` by whoever runs one (the HTTP
service, ``camber batch``), so that every worker is set up alike.
"""

from __future__ import annotations

import os
import signal

from .heap import keep_heap
from .threads import pin_threads

__all__ = ["NICENESS", "PRELOAD", "initialize"]

NICENESS = 5
"""Scheduling niceness of a worker: below the HTTP server, which then gets a core the moment
it has work (an answer to send, the next task to hand over, a probe to answer) instead of
waiting for a worker's time slice to end. With 2 workers on 2 cores this took the idle CPU
under load from ~5 % to ~2 % and the throughput up ~5 % (bench/load.py, concurrency 8)."""

PRELOAD = ("camberline.service.compute.task", "camberline.service.compute.surface", "trimesh")
"""What the tasks need (numpy, scipy, the core and its compiled kernels; trimesh, which the
core imports only to read a mesh or write one, where the ``mesh`` extra is installed),
imported once for every worker."""


def initialize() -> None:
    """Pool initializer, run once in each new worker."""
    # Libraries that read these lazily (OpenMP at its first parallel region) see them even
    # if the process was started before the parent pinned them.
    pin_threads()
    keep_heap()
    os.nice(NICENESS)
    # Nothing in a worker needs cleaning up: a SIGTERM (a container stopping, say) ends it at
    # once, even inside a long C loop (fast marching, the heat solve) where a Python-level
    # handler inherited from the fork server could not run.
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
