"""The compute pool: bounded admission, a time limit per task, worker failures as errors.

Each worker is a process forked from a fork server that has imported the ``preload`` modules
once, joined to the pool by a socket pair (:mod:`.channel`). The pool's end of each pair is
a protocol of the event loop, so the moment an answer is read (in the loop's I/O phase,
before any other callback runs) the next task in line is written to the worker just freed:
a worker never idles while a task waits and the loop is busy elsewhere. A task over its time
limit, a cancelled one (its caller left) and a worker that died (crash, OOM kill) each cost
only that worker, which is killed if need be and replaced at once. The queues of tasks
waiting for a free worker are the pool's own: their depth is exact and their order first
come, first served, a background task (an item of a batch, a surface's station) going out
only when no other waits, and to all workers but one at most: however much background work
is admitted, a single request waits for a worker no longer than a single task takes.

The pool knows nothing of its callers: they hand it the worker's initializer and the
modules to preload, and map its :class:`PoolError` subclasses to answers of their own.
"""

from __future__ import annotations

import asyncio
import logging
import multiprocessing
import multiprocessing.forkserver
import pickle
import socket
from collections import deque
from collections.abc import AsyncIterator, Awaitable, Callable, Sequence
from contextlib import AbstractAsyncContextManager, asynccontextmanager, suppress
from enum import StrEnum
from multiprocessing.process import BaseProcess
from typing import Any, Protocol, TypeVar, cast

from . import channel
from .errors import OverloadedError, TaskTimeoutError, WorkerLostError
from .threads import pin_threads

__all__ = ["ComputePool", "Restart", "in_lanes", "start_fork_server"]

T = TypeVar("T")

_FORKSERVER = multiprocessing.get_context("forkserver")
_RESTART_DELAY_S = 1.0  # between attempts when a replacement worker cannot be started
_log = logging.getLogger(__name__)


def start_fork_server(preload: Sequence[str]) -> None:
    """Start the process's fork server now, importing ``preload`` (see :class:`ComputePool`).

    A pool starts it anyway; started early, its imports run while the caller's own do.
    """
    # Pinned before the fork server starts: BLAS sizes its thread pool when numpy is
    # imported, which the fork server does once for all workers.
    pin_threads()
    _FORKSERVER.set_forkserver_preload([*preload, __name__])
    multiprocessing.forkserver.ensure_running()


class Restart(StrEnum):
    """Why a worker was replaced."""

    TIMEOUT = "timeout"
    """Its task ran past the time limit."""
    LOST = "lost"
    """It died during a task."""
    CANCELLED = "cancelled"
    """The caller of its task went away."""
    REBUILT = "rebuilt"
    """It died while idle, or as it started."""


class ComputePool:
    """``size`` worker processes behind an admission bound of ``capacity`` tasks in flight.

    Admission never waits: with every slot taken the caller gets :class:`OverloadedError` at
    once, so latency stays bounded and callers back off instead of piling up. Admitted tasks
    wait for a free worker in arrival order, background tasks behind all others: a caller
    running many of them (a batch) holds no worker longer than one task while others wait.

    Parameters
    ----------
    size : int
        Worker processes.
    capacity : int, optional
        Tasks in flight at most, running or queued; default ``size``.
    timeout : float, optional
        Seconds a task may run, from the moment a worker takes it; default no limit.
    initializer : callable, optional
        Run once in each new worker, before its first task (a module-level function: it is
        pickled to the fork server).
    preload : sequence of str
        Modules the fork server imports once for every worker: a replacement is then ready
        in milliseconds. The fork server is the process's own, started by its first pool:
        the pools of one process preload alike.
    on_restart : callable, optional
        Called with the :class:`Restart` reason each time a worker is replaced.
    """

    def __init__(self, size: int, *, capacity: int | None = None,
                 timeout: float | None = None,
                 initializer: Callable[[], None] | None = None, preload: Sequence[str] = (),
                 on_restart: Callable[[Restart], None] | None = None) -> None:
        self.size = size
        self.capacity = size if capacity is None else capacity
        self.timeout = timeout
        self._initializer = initializer
        self._on_restart = on_restart
        self._slots = asyncio.Semaphore(self.capacity)
        # Forking this process instead (event loop, threads) is unsafe, and spawning would
        # re-import everything for every replacement.
        start_fork_server(preload)
        self._workers: list[_Worker | None] = [None] * size
        self._free: deque[_Worker] = deque()
        self._queue: deque[_Task] = deque()
        self._background: deque[_Task] = deque()
        self._replacing: set[asyncio.Task[None]] = set()
        self._closed = False
        self._events = _Events(self)

    async def __aenter__(self) -> ComputePool:
        """:meth:`start`, then :meth:`close` on the way out (also if the start fails)."""
        try:
            await self.start()
        except BaseException:
            await self.close()
            raise
        return self

    async def __aexit__(self, *exc_info: object) -> None:
        await self.close()

    @property
    def queue_depth(self) -> int:
        """Admitted tasks waiting for a free worker."""
        return len(self._queue) + len(self._background)

    async def start(self) -> None:
        """Start every worker and wait until each has answered once."""
        results = await asyncio.gather(
            *(self._start(index) for index in range(self.size)), return_exceptions=True)
        started = [one for one in results if isinstance(one, _Worker)]
        for one in started:
            self._workers[one.index] = one
            self._free.append(one)
        for failure in results:
            if isinstance(failure, BaseException):
                raise failure  # close() stops the workers that did start
        for one in started:
            if one.lost:  # died while the others were starting
                self._retire(one, Restart.REBUILT)
        async with self.reserve(self.size):
            await asyncio.gather(*(self.call(_ping) for _ in range(self.size)))

    async def ping(self) -> None:
        """Have a worker answer the smallest task, under a slot of its own (see :meth:`run`)."""
        await self.run(_ping)

    async def close(self) -> None:
        """Stop the workers; tasks still running or queued fail with :class:`WorkerLostError`."""
        self._closed = True  # nothing started from here on: no worker outlives the pool
        while self._replacing:  # including any retired while we wait
            await asyncio.gather(*self._replacing)
        gone = WorkerLostError("the service is shutting down; retry")
        self._fail_queued(gone)
        self._free.clear()
        running = [one for one in self._workers if one is not None]
        self._workers = [None] * self.size
        abandoned = [one.detach() for one in running]
        await asyncio.gather(*(one.stop() for one in running))
        for task in abandoned:
            if task is not None:
                task.fail(gone)

    @asynccontextmanager
    async def reserve(self, wanted: int = 1) -> AsyncIterator[int]:
        """Hold up to ``wanted`` in-flight slots (at least one if ``wanted`` is), without
        waiting.

        Yields
        ------
        int
            Slots held, so tasks that may run concurrently under them.

        Raises
        ------
        OverloadedError
            No slot is free.
        """
        if self._slots.locked():
            raise OverloadedError(f"all {self.capacity} request slots are busy; retry shortly")
        taken = 0
        # acquire() on an unlocked semaphore returns without suspending, so nobody can slip
        # in between the check and the acquisition.
        while taken < wanted and not self._slots.locked():
            await self._slots.acquire()
            taken += 1
        try:
            yield taken
        finally:
            for _ in range(taken):
                self._slots.release()

    def reserve_background(self, wanted: int) -> AbstractAsyncContextManager[int]:
        """:meth:`reserve` for background tasks (a batch's items, a surface's stations): up to
        ``wanted`` slots, but one worker at least is left to single requests (unless the pool
        has only one), so that background work never holds them all."""
        return self.reserve(min(wanted, self._background_share))

    @property
    def _background_share(self) -> int:
        """Workers that may run background tasks at once: all but one (one of a one-worker
        pool), whatever number of callers hold background slots."""
        return max(1, self.size - 1)

    async def run(self, function: Callable[..., T], *args: Any) -> T:
        """``function(*args)`` in a worker, under a slot of its own (see :meth:`call`)."""
        async with self.reserve():
            return await self.call(function, *args)

    async def call(self, function: Callable[..., T], *args: Any, background: bool = False
                   ) -> T:
        """``function(*args)`` in a worker; the caller holds a slot (see :meth:`reserve`).

        ``function`` and ``args`` are pickled: a module-level function, and its module
        importable in the workers. A ``background`` task goes to a worker only when no other
        task waits. Cancelling the caller cancels the task: a queued one is dropped, a
        running one's worker is killed and replaced.

        Raises
        ------
        TaskTimeoutError
            The task ran past the time limit; its worker was killed and replaced.
        WorkerLostError
            The worker died during the task (crash, OOM kill); it was replaced.
        Exception
            Whatever ``function`` raised.
        """
        if self._closed:
            raise WorkerLostError("the service is shutting down; retry")
        # Pickled now, so that a worker coming free is handed this task by a plain write.
        task = _Task(channel.frame((function, args)), background)
        queue = self._background if background else self._queue
        queue.append(task)
        self._dispatch()
        try:
            payload = await task.answer
        except asyncio.CancelledError:
            if task.worker is None:
                with suppress(ValueError):
                    queue.remove(task)
            elif task.worker.task is task:
                self._retire(task.worker, Restart.CANCELLED)
            raise
        ok, value = pickle.loads(payload)
        if ok:
            return value
        raise value

    def _dispatch(self) -> None:
        """Hand queued tasks to free workers, in order, the background ones last and on
        :attr:`_background_share` workers at most."""
        while self._free:
            if self._queue:
                queue = self._queue
            elif self._background and self._background_running() < self._background_share:
                queue = self._background
            else:
                return
            one, task = self._free.popleft(), queue[0]
            try:
                one.run(task, self.timeout)
            except Exception:  # its connection just went (uvloop raises on a closed handle)
                self._retire(one, Restart.REBUILT)
                continue  # the task stays first in line
            queue.popleft()

    def _background_running(self) -> int:
        return sum(1 for one in self._workers
                   if one is not None and one.task is not None and one.task.background)

    def _fail_queued(self, error: Exception) -> None:
        for queue in (self._queue, self._background):
            while queue:
                queue.popleft().fail(error)

    def _answered(self, one: _Worker, task: _Task, payload: bytes) -> None:
        if not task.answer.done():
            task.answer.set_result(payload)  # only schedules its caller
        # The next task goes out before any other callback runs: the worker computes while
        # this answer travels on.
        self._free.append(one)
        self._dispatch()

    def _timed_out(self, one: _Worker) -> None:
        self._retire(one, Restart.TIMEOUT, lambda _: TaskTimeoutError(
            f"the computation ran past {self.timeout:g} s"))

    def _lost(self, one: _Worker) -> None:
        if one.task is None:  # died while idle: replaced before anyone is handed it
            self._retire(one, Restart.REBUILT)
        else:
            self._retire(one, Restart.LOST, lambda code: WorkerLostError(
                f"the worker computing this request died (exit code {code}); retry"))

    def _retire(self, one: _Worker, reason: Restart,
                error: Callable[[int | None], Exception] | None = None) -> None:
        """Take ``one`` out of service; in the background, kill it, fail its task with
        ``error(exit code)`` and start its replacement."""
        if self._workers[one.index] is not one:  # retired already, or the pool is closing
            return
        self._workers[one.index] = None
        with suppress(ValueError):
            self._free.remove(one)
        if self._on_restart is not None:
            self._on_restart(reason)
        # Detached now, not when the kill comes round: an answer read in between must not
        # hand the dying worker back to the free list.
        job = asyncio.create_task(self._replace(one, one.detach(), error))
        self._replacing.add(job)
        job.add_done_callback(self._replacing.discard)

    async def _replace(self, old: _Worker, task: _Task | None,
                       error: Callable[[int | None], Exception] | None) -> None:
        code = None
        try:
            code = await old.stop()
        except Exception:
            _log.exception("could not stop a worker")
        finally:
            if task is not None and error is not None:
                task.fail(error(code))  # once the old worker is gone for good
        while not self._closed:
            try:
                new = await self._start(old.index)
            except Exception:  # the fork server gone, no memory, no file descriptors...
                _log.exception("could not start a worker; trying again")
                if not any(self._workers):  # nobody left to run what waits: no hanging
                    self._fail_queued(WorkerLostError("no worker could be started; retry"))
                await asyncio.sleep(_RESTART_DELAY_S)
                continue
            if self._closed:
                await new.stop()
                return
            self._workers[old.index] = new
            self._free.append(new)
            self._dispatch()
            return

    async def _start(self, index: int) -> _Worker:
        ours, theirs = socket.socketpair()
        process = _FORKSERVER.Process(target=channel.serve, args=(theirs, self._initializer),
                                      daemon=True)
        try:
            try:
                await asyncio.to_thread(process.start)  # talks to the fork server
            finally:
                theirs.close()
            _, one = await asyncio.get_running_loop().create_unix_connection(
                lambda: _Worker(index, process, self._events), sock=ours)
            if one.lost:
                raise OSError(f"worker died as it started (exit code {process.exitcode})")
        except BaseException:
            ours.close()
            if process.pid is not None:
                process.kill()
            raise
        return one


async def in_lanes(items: Sequence[T], lanes: int,
                   work: Callable[[int, T], Awaitable[None]]) -> None:
    """Await ``work(index, item)`` for each of ``items``, ``lanes`` at once: each lane takes
    the next item as it comes free (the tasks of a caller holding ``lanes`` slots, see
    :meth:`ComputePool.reserve`).

    Raises
    ------
    ExceptionGroup
        What the lanes raised: they run in a task group, so should one fail, the others are
        stopped before this returns (and the caller lets its slots go).

    Examples
    --------
    >>> done = []
    >>> async def square(index: int, number: int) -> None:
    ...     await asyncio.sleep(0)
    ...     done.append((index, number * number))
    >>> asyncio.run(in_lanes([1, 2, 3], 2, square))
    >>> sorted(done)
    [(0, 1), (1, 4), (2, 9)]
    """
    queue = iter(enumerate(items))  # shared: each lane takes the next item

    async def lane() -> None:
        for index, item in queue:
            await work(index, item)

    async with asyncio.TaskGroup() as group:
        for _ in range(lanes):
            group.create_task(lane())


def _ping() -> None:
    """The smallest task: proves a worker answers."""


class _Task:
    """One call: its frame, whether it is background work, the future of its answer's
    payload, the worker running it."""

    __slots__ = ("answer", "background", "frame", "worker")

    def __init__(self, frame: bytes, background: bool) -> None:
        self.frame, self.background = frame, background
        self.answer: asyncio.Future[bytes] = asyncio.get_running_loop().create_future()
        self.worker: _Worker | None = None

    def fail(self, error: Exception) -> None:
        if not self.answer.done():
            self.answer.set_exception(error)


class _Listener(Protocol):
    """What a worker's connection tells its pool."""

    def answered(self, one: _Worker, task: _Task, payload: bytes) -> None:
        """``one`` answered ``task`` with ``payload`` and is free again."""

    def timed_out(self, one: _Worker) -> None:
        """``one``'s task ran past the time limit."""

    def lost(self, one: _Worker) -> None:
        """``one``'s connection closed: the process died or was stopped."""


class _Events:
    """A pool as its workers' :class:`_Listener`: its handlers, and nothing else of it."""

    __slots__ = ("answered", "lost", "timed_out")

    def __init__(self, pool: ComputePool) -> None:
        self.answered = pool._answered
        self.timed_out = pool._timed_out
        self.lost = pool._lost


class _Worker(asyncio.Protocol):
    """One compute process and the pool's end of the socket pair joining them."""

    def __init__(self, index: int, process: BaseProcess, listener: _Listener) -> None:
        self.index, self.process = index, process
        self.task: _Task | None = None
        self.lost = False  # its connection closed: the process died or was stopped
        self._listener = listener
        self._transport: asyncio.Transport | None = None
        self._reader = channel.FrameReader()
        self._timer: asyncio.TimerHandle | None = None

    def connection_made(self, transport: asyncio.BaseTransport) -> None:
        # A socket stream's transport (uvloop's does not subclass asyncio.Transport).
        self._transport = cast(asyncio.Transport, transport)

    def run(self, task: _Task, timeout: float | None) -> None:
        """Send ``task``; its time limit, if any, runs from now."""
        assert self._transport is not None
        self._transport.write(task.frame)
        self.task, task.worker = task, self
        if timeout is not None:
            self._timer = asyncio.get_running_loop().call_later(
                timeout, self._listener.timed_out, self)

    def data_received(self, data: bytes) -> None:
        if self.task is None:  # detached: whatever it still sends is nobody's
            return
        payload = self._reader.feed(data)
        if payload is None:
            return
        task, self.task = self.task, None
        self._cancel_timer()
        self._listener.answered(self, task, payload)

    def connection_lost(self, exc: Exception | None) -> None:
        self.lost = True
        self._cancel_timer()
        self._listener.lost(self)

    def detach(self) -> _Task | None:
        """Stop listening to the process at once; returns the task it was running."""
        task, self.task = self.task, None
        self._cancel_timer()
        if self._transport is not None:
            self._transport.close()
        return task

    async def stop(self) -> int | None:
        """Kill the process (a task it runs is abandoned) and return its exit code."""
        self.detach()
        if self.process.is_alive():
            self.process.kill()
        await asyncio.to_thread(self.process.join, 5)
        return self.process.exitcode

    def _cancel_timer(self) -> None:
        if self._timer is not None:
            self._timer.cancel()
            self._timer = None
