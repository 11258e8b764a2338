"""What runs inside a pool process: one request in, one JSON-able answer out.

Pipeline refusals propagate as the core's :class:`~core.errors.CamberError`, which pickles
with its ``code`` across the process boundary; anything else is a bug and surfaces as 500.
"""

from __future__ import annotations

import base64
import math
import os
import signal
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import orjson

import core
from core.errors import CamberError, OptionError

from ..api.schemas import CamberRequest
from .heap import keep_heap
from .threads import pin_threads

__all__ = [
    "NICENESS", "Limits", "compute", "compute_json", "initialize", "ping",
]

NICENESS = 5
"""Scheduling niceness of a worker: below the HTTP server, which then gets a core the moment
it has work (an answer to send, the next task to hand over, a probe to answer) instead of
waiting for a worker's time slice to end. With 2 workers on 2 cores this took the idle CPU
under load from ~5 % to ~2 % and the throughput up ~5 % (bench/load.py, concurrency 8)."""


@dataclass(frozen=True)
class Limits:
    """The service's limits that can only be checked once the input is parsed."""

    max_points: int
    max_resolution: int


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


def ping() -> int:
    """The smallest task: proves a worker answers. Returns its process id."""
    return os.getpid()


def compute(request: CamberRequest, limits: Limits) -> dict[str, Any]:
    """Extract the camber line for ``request``; the answer follows ``CamberResponse``.

    Raises
    ------
    CamberError
        The core's refusals, ``invalid_option`` for a resolution above the service's limit,
        and ``too_many_points``.
    """
    options = request.options
    if options.resolution is not None and options.resolution > limits.max_resolution:
        raise OptionError(f"resolution must be at most {limits.max_resolution} on this service")
    timings: dict[str, float] = {}
    started = time.perf_counter()
    if request.dat is not None:
        points = core.read_dat(request.dat)
        timings["parse"] = _ms_since(started)
    else:
        points = np.asarray(request.points, dtype=float).reshape(-1, 2)
    if len(points) > limits.max_points:
        raise CamberError("too_many_points",
                          f"{len(points)} points; this service accepts at most {limits.max_points}")

    result = core.extract_camber(points, method=options.method, resolution=options.resolution,
                                 plain=options.plain, convention=options.convention)
    answer: dict[str, Any] = {
        "camber": result.camber.tolist(),
        "leading_edge": result.leading_edge.tolist(),
        "trailing_edge": result.trailing_edge.tolist(),
        "chord": result.chord,
        "angle_deg": result.angle_deg,
        "max_camber": {"value": result.max_camber, "at": result.max_camber_at},
        "max_thickness": {"value": result.max_thickness, "at": result.max_thickness_at},
        "thickness": {"chord_fraction": result.chord_fraction.tolist(),
                      "thickness": result.thickness.tolist()},
        "le_radius": result.le_radius,
        "te_thickness": result.te_thickness,
        "input_kind": result.input_kind,
        "points_used": result.points_used,
        "method": result.method,
        "resolution": result.resolution,
        "plain": result.plain,
        "convention": result.convention,
    }
    answer["stations"] = None if options.stations is None else _stations(result, options.stations)
    answer["images"] = None
    if options.images:
        started = time.perf_counter()
        pngs = core.render_images(result, sorted(options.images))
        answer["images"] = {kind.value: "data:image/png;base64,"
                            + base64.b64encode(png).decode("ascii")
                            for kind, png in pngs.items()}
        timings["images"] = _ms_since(started)
    answer["contour"] = result.contour.tolist() if options.contour else None
    answer["timings_ms"] = {**result.timings_ms, **timings}
    return answer


def compute_json(request: CamberRequest, limits: Limits) -> bytes:
    """:func:`compute`, serialised here: the answer crosses the process boundary as JSON
    bytes the server sends unchanged, so the one server process neither re-validates nor
    re-encodes it, and workers, not the event loop, pay for the encoding."""
    return orjson.dumps(compute(request, limits))


def _stations(result: core.CamberResult, fractions: Sequence[float]) -> dict[str, list[Any]]:
    found = core.sample_stations(result, fractions)
    return {
        "chord_fraction": found.chord_fraction.tolist(),
        "point": [None if math.isnan(px) else [px, py] for px, py in found.camber.tolist()],
        "camber": _nullable(found.height),
        "thickness": _nullable(found.thickness),
    }


def _nullable(values: np.ndarray) -> list[float | None]:
    return [None if math.isnan(v) else v for v in values.tolist()]


def _ms_since(started: float) -> float:
    return 1e3 * (time.perf_counter() - started)
