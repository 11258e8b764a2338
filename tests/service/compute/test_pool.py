"""The pool with stdlib tasks: admission, time limit, deaths, healing, cancellation."""

from __future__ import annotations

import asyncio
import functools
import os
import signal
import time
from collections import Counter
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from typing import Any

import pytest

from camberline.service.compute import (
    ComputePool,
    OverloadedError,
    Restart,
    TaskTimeoutError,
    WorkerLostError,
    worker,
)
from support.processes import alive, process_state

from ..helpers import worker_pids

pytestmark = pytest.mark.anyio

# About a second and a half of pure-Python CPU: a busy worker in state R, not S.
BUSY = functools.partial(sum, range(10**8))


def new_pool(size: int, restarts: Counter[Restart], **options: Any) -> ComputePool:
    """A pool of camber workers, as the service has, its restarts counted in ``restarts``."""
    return ComputePool(size, initializer=worker.initialize, preload=worker.PRELOAD,
                       on_restart=lambda reason: restarts.update([reason]), **options)


@asynccontextmanager
async def running(size: int, **options: Any
                  ) -> AsyncIterator[tuple[ComputePool, Counter[Restart]]]:
    restarts: Counter[Restart] = Counter()
    async with new_pool(size, restarts, **options) as pool:
        yield pool, restarts


async def test_runs_tasks_in_separate_processes() -> None:
    async with running(2) as (pool, _):
        pids = await worker_pids(pool)
        assert len(set(pids)) == 2 and os.getpid() not in pids
        assert await pool.run(sum, [1, 2, 3]) == 6


async def test_workers_have_one_thread_per_library() -> None:
    async with running(1) as (pool, _):
        assert await pool.run(os.getenv, "OMP_NUM_THREADS") == "1"
        assert await pool.run(os.getenv, "OPENBLAS_NUM_THREADS") == "1"


async def test_overload_is_refused_at_once() -> None:
    async with running(1, capacity=2) as (pool, _):
        running_ = asyncio.ensure_future(pool.run(time.sleep, 0.5))
        queued = asyncio.ensure_future(pool.run(time.sleep, 0.01))
        await asyncio.sleep(0.1)
        assert pool.queue_depth == 1
        started = time.perf_counter()
        with pytest.raises(OverloadedError):
            await pool.run(os.getpid)
        assert time.perf_counter() - started < 0.25  # waiting: >= 0.4 s
        await asyncio.gather(running_, queued)
        assert pool.queue_depth == 0
        assert await pool.run(sum, [2, 2]) == 4  # slots released


async def test_reserve_takes_what_is_free() -> None:
    async with running(2, capacity=3) as (pool, _):
        async with pool.reserve(5) as taken:
            assert taken == 3
            with pytest.raises(OverloadedError):
                async with pool.reserve():
                    pass
        async with pool.reserve(2) as taken:
            assert taken == 2


async def test_timeout_kills_and_replaces_the_worker() -> None:
    async with running(1, timeout=0.3) as (pool, restarts):
        (before,) = await worker_pids(pool)
        started = time.perf_counter()
        with pytest.raises(TaskTimeoutError):
            await pool.run(time.sleep, 30)
        assert time.perf_counter() - started < 2.5  # not the 3 s SIGTERM grace period
        assert not alive(before)
        assert await pool.run(os.getpid) != before
        assert restarts[Restart.TIMEOUT] == 1


async def test_a_dead_worker_fails_only_its_task() -> None:
    async with running(2) as (pool, restarts):
        pids = await worker_pids(pool)
        victim = asyncio.ensure_future(pool.run(BUSY))
        await asyncio.sleep(0.3)
        (busy,) = [pid for pid in pids if process_state(pid) == "R"]
        os.kill(busy, signal.SIGKILL)
        # The other worker keeps serving while the victim's request fails.
        assert await pool.run(sum, [1, 1]) == 2
        with pytest.raises(WorkerLostError):
            await victim
        assert restarts[Restart.LOST] == 1
        healed = await worker_pids(pool)
        assert len(set(healed)) == 2 and busy not in healed


async def test_an_idle_worker_killed_is_replaced() -> None:
    # A worker that dies while it runs nothing is replaced before its next task.
    async with running(1) as (pool, restarts):
        (idle,) = await worker_pids(pool)
        os.kill(idle, signal.SIGKILL)
        await asyncio.sleep(0.5)  # dead for good before the next task
        assert await pool.run(os.getpid) not in (idle, os.getpid())
        assert restarts[Restart.REBUILT] == 1


async def test_an_idle_worker_killed_beside_a_busy_one() -> None:
    # Only the dead worker is replaced: the busy task runs on undisturbed.
    async with running(2) as (pool, _):
        pids = await worker_pids(pool)
        busy = asyncio.ensure_future(pool.run(BUSY))
        await asyncio.sleep(0.3)
        (idle,) = [pid for pid in pids if process_state(pid) != "R"]
        os.kill(idle, signal.SIGKILL)
        await asyncio.sleep(0.3)
        assert await asyncio.wait_for(pool.run(sum, [3, 3]), 5) == 6
        assert await busy == sum(range(10**8))


async def test_cancelling_frees_the_slot_and_the_worker() -> None:
    async with running(1) as (pool, restarts):
        (before,) = await worker_pids(pool)
        task = asyncio.ensure_future(pool.run(time.sleep, 30))
        await asyncio.sleep(0.3)
        task.cancel()
        with pytest.raises(asyncio.CancelledError):
            await task
        started = time.perf_counter()
        after = await pool.run(os.getpid)
        assert time.perf_counter() - started < 2
        assert after != before and not alive(before)
        assert restarts[Restart.CANCELLED] == 1


async def test_close_stops_every_worker() -> None:
    async with running(2) as (pool, _):
        pids = await worker_pids(pool)
    await asyncio.sleep(0.2)
    assert not any(alive(pid) for pid in pids)


async def test_workers_run_niced_below_the_server() -> None:
    async with running(1) as (pool, _):
        assert await pool.run(os.nice, 0) == min(os.nice(0) + worker.NICENESS, 19)


async def test_the_initializer_is_the_callers() -> None:
    async with ComputePool(1, preload=worker.PRELOAD) as pool:
        assert await pool.run(os.nice, 0) == os.nice(0)  # none given: not niced
        await pool.ping()


async def test_queued_tasks_run_in_arrival_order() -> None:
    async with running(1, capacity=5) as (pool, _):
        finished: list[int] = []

        async def one(index: int) -> None:
            await pool.run(time.sleep, 0.05)
            finished.append(index)

        await asyncio.gather(*(one(index) for index in range(5)))
        assert finished == [0, 1, 2, 3, 4]


async def test_background_tasks_wait_behind_the_others() -> None:
    async with running(1, capacity=6) as (pool, _):
        finished: list[str] = []

        async def one(name: str, background: bool) -> None:
            async with pool.reserve():
                await pool.call(time.sleep, 0.05, background=background)
            finished.append(name)

        busy = asyncio.ensure_future(one("busy", False))
        await asyncio.sleep(0.01)  # the worker has it: the others queue
        later = [asyncio.ensure_future(one(name, name.startswith("batch")))
                 for name in ("batch 1", "batch 2", "single 1", "single 2")]
        await asyncio.gather(busy, *later)
        assert finished == ["busy", "single 1", "single 2", "batch 1", "batch 2"]
        assert pool.queue_depth == 0


async def test_background_work_leaves_a_worker_to_single_requests() -> None:
    # Two callers' background tasks (two batches, say) on a pool of three: they run on two
    # workers at most, and a single request arriving meanwhile runs at once on the third.
    async with running(3, capacity=8) as (pool, _):
        async def background(lanes: int) -> None:
            async with pool.reserve_background(lanes) as count:
                await asyncio.gather(*(pool.call(time.sleep, 0.3, background=True)
                                       for _ in range(count)))

        batches = [asyncio.ensure_future(background(2)) for _ in range(2)]
        await asyncio.sleep(0.05)  # both batches hold their slots and their tasks queue
        started = time.perf_counter()
        await pool.run(time.sleep, 0.0)
        assert time.perf_counter() - started < 0.2  # not behind a background task
        await asyncio.gather(*batches)


async def test_cancelling_a_queued_background_task_drops_it() -> None:
    async with running(1, capacity=2) as (pool, _):
        busy = asyncio.ensure_future(pool.run(time.sleep, 0.2))
        await asyncio.sleep(0.05)
        async with pool.reserve():
            queued = asyncio.ensure_future(pool.call(time.sleep, 30, background=True))
            await asyncio.sleep(0.05)
            assert pool.queue_depth == 1
            queued.cancel()
            await asyncio.sleep(0)
            assert pool.queue_depth == 0
        await busy


async def test_the_time_limit_runs_from_the_start_of_a_task_not_its_queueing() -> None:
    async with running(1, capacity=2, timeout=0.6) as (pool, restarts):
        first = asyncio.ensure_future(pool.run(time.sleep, 0.4))
        second = asyncio.ensure_future(pool.run(time.sleep, 0.4))  # done 0.8 s from now
        await asyncio.gather(first, second)
        assert restarts[Restart.TIMEOUT] == 0


async def test_cancelling_a_queued_task_costs_no_worker() -> None:
    async with running(1, capacity=2) as (pool, restarts):
        (before,) = await worker_pids(pool)
        busy = asyncio.ensure_future(pool.run(time.sleep, 0.3))
        queued = asyncio.ensure_future(pool.run(time.sleep, 30))
        await asyncio.sleep(0.1)
        queued.cancel()
        await busy
        started = time.perf_counter()
        assert await pool.run(os.getpid) == before  # the queued sleep never ran
        assert time.perf_counter() - started < 1
        assert restarts[Restart.CANCELLED] == 0


async def test_close_fails_what_is_still_queued() -> None:
    pool = new_pool(1, Counter(), capacity=2)
    await pool.start()
    busy = asyncio.ensure_future(pool.run(time.sleep, 30))
    queued = asyncio.ensure_future(pool.run(os.getpid))
    await asyncio.sleep(0.2)
    await pool.close()
    for task in (busy, queued):
        with pytest.raises(WorkerLostError):
            await task
    with pytest.raises(WorkerLostError):
        await pool.run(os.getpid)


async def test_without_any_worker_tasks_fail_instead_of_waiting(
        monkeypatch: pytest.MonkeyPatch) -> None:
    async with running(1) as (pool, _):
        (only,) = await worker_pids(pool)

        async def cannot_start(index: int) -> None:
            raise OSError("no fork server")

        starts = pool._start
        monkeypatch.setattr(pool, "_start", cannot_start)
        os.kill(only, signal.SIGKILL)
        await asyncio.sleep(0.2)
        started = time.perf_counter()
        with pytest.raises(WorkerLostError):
            await pool.run(os.getpid)
        assert time.perf_counter() - started < 2.5  # within a restart attempt or two
        monkeypatch.setattr(pool, "_start", starts)  # the next attempt heals the pool
        assert await asyncio.wait_for(pool.run(os.getpid), 5) != only


class _PickyError(Exception):
    def __init__(self, first: int, second: int) -> None:  # unpickles as _PickyError(first): fails
        super().__init__(first)


def _raise_picky() -> None:
    raise _PickyError(1, 2)


async def test_an_error_that_cannot_cross_back_still_gets_an_answer() -> None:
    async with running(1) as (pool, restarts):
        with pytest.raises(RuntimeError, match="does not pickle"):
            await pool.run(_raise_picky)
        assert await pool.run(sum, [4, 4]) == 8  # same worker, still serving
        assert restarts.total() == 0
