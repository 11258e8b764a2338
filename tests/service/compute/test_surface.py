"""The surface on the pool: the cut, the stations in lanes, the assembly; what crosses the
process boundary, and the first failure of a lane as the surface's."""

from __future__ import annotations

import asyncio
import pickle
from collections.abc import Callable
from typing import Any, TypeVar

import numpy as np
import orjson
import pytest

import camberline
from camberline.service.answer import SurfaceExtraction, surface_answer
from camberline.service.compute import TooCostlyError
from camberline.service.compute.cost import Budget
from camberline.service.compute.surface import (
    NO_SURFACE_LIMITS,
    Surface,
    SurfaceLimits,
    SurfaceOptions,
    compute_surface,
)
from camberline.service.compute.task import Blade
from camberline.service.problems import problem
from support.wings import Wing

pytestmark = pytest.mark.anyio

T = TypeVar("T")
WING = Wing()


class RecordingPool:
    """A stand-in for :class:`~camberline.service.compute.ComputePool`: each call's arguments
    and answer pickled both ways as for a worker, its function's name recorded, and how many
    ran at once."""

    def __init__(self) -> None:
        self.calls: list[str] = []
        self.running = self.most = 0

    async def call(self, function: Callable[..., T], *args: Any, background: bool = False
                   ) -> T:
        self.calls.append(function.__name__)
        self.running += 1
        self.most = max(self.most, self.running)
        try:
            await asyncio.sleep(0.01)  # the others start meanwhile
            sent = pickle.loads(pickle.dumps(args))
            return pickle.loads(pickle.dumps(function(*sent)))
        finally:
            self.running -= 1


async def test_the_stations_run_in_lanes() -> None:
    sections = [section.tolist() for section in WING.sections()[::3]]
    sections[4] = [[x, y, z + 0.3 * x] for x, y, z in sections[4]]  # off its plane
    pool, done = RecordingPool(), []
    options = SurfaceOptions(span_axis=(0.0, 0.0, 1.0))
    answer = orjson.loads(await compute_surface(
        pool, Surface(sections=sections, options=options), NO_SURFACE_LIMITS, 3,
        lambda: done.append(1)))
    assert pool.calls == ["cut", *["compute_station"] * (len(sections) - 1), "assemble"]
    assert pool.most == 3 and len(done) == len(sections)
    expected = surface_answer(SurfaceExtraction(camberline.camber_surface(
        [np.array(section) for section in sections], span_axis=options.span_axis),
        answer["timings_ms"]))
    assert answer == orjson.loads(orjson.dumps(expected))
    assert answer["errors"][4]["code"] == "not_planar"
    assert set(answer["timings_ms"]) == {"cut", "plan", "stations", "assemble"}


async def test_a_surface_past_the_time_limit_is_refused_before_any_station() -> None:
    pool = RecordingPool()
    sections = [section.tolist() for section in WING.sections()]
    limits = SurfaceLimits(max_points=10_000, max_resolution=4096,
                           budget=Budget(time_limit_s=1.0, cells=10**7))
    costly = SurfaceOptions(camberline.Options(method="heat", resolution=1024))
    with pytest.raises(TooCostlyError, match=r"26 stations would take about .* ask for a resol"):
        await compute_surface(pool, Surface(sections=sections, options=costly), limits, 1)
    assert pool.calls == ["cut"]


async def test_the_first_failure_is_the_surfaces() -> None:
    pool = RecordingPool()
    refused = SurfaceOptions(blade=Blade(pitch=1e-3))  # every station overlaps its neighbours
    sections = [section.tolist() for section in WING.sections()[::5]]
    with pytest.raises(camberline.OptionError, match="pitch"):
        await compute_surface(pool, Surface(sections=sections, options=refused),
                              NO_SURFACE_LIMITS, 2)
    assert pool.calls == ["cut", "compute_station", "compute_station"]  # the lanes stopped


async def test_limits_are_checked_before_any_task() -> None:
    pool = RecordingPool()
    limits = SurfaceLimits(max_points=10, max_resolution=100, max_stations=3, max_triangles=10)
    for surface, code in [
        (Surface(mesh=b"", options=SurfaceOptions(stations=4)), "too_many_stations"),
        (Surface(mesh=b"", options=SurfaceOptions(camberline.Options(resolution=200))),
         "invalid_option"),
        (Surface(sections=[[[0.0, 0.0, 0.0]] * 11]), "too_many_points"),
    ]:
        with pytest.raises(Exception) as caught:
            await compute_surface(pool, surface, limits, 1)
        assert problem(caught.value)["code"] == code
    assert pool.calls == []
