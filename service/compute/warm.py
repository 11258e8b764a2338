"""Imported once by the fork server (see :data:`~service.compute.worker.PRELOAD`): one small
extraction compiles the core's kernels, or loads them from numba's cache, so that every
worker forks with them ready instead of compiling them inside its first task's time limit
(seconds on a cold cache)."""

from __future__ import annotations

import core

core.extract_camber(core.naca("2412", 41))
