"""The compute pool: bounded admission, a time limit per task, worker failures as errors.

Each worker is a process forked from a fork server that has imported the core once, joined
to the server by a socket pair: a task goes over as one pickled frame, its answer comes back
as one. The server's end of each pair is a protocol of the event loop, so the moment an
answer is read (in the loop's I/O phase, before any other callback runs) the next task in
line is written to the worker just freed: a worker never idles while a task waits and the
server is busy with HTTP. A task over its time limit, a cancelled one (its client left) and
a worker that died (crash, OOM kill) each cost only that worker, which is killed if need be
and replaced at once. The queue of tasks waiting for a free worker is ours: its depth is
exact and its order first come, first served.
"""

from __future__ import annotations

import asyncio
import logging
import multiprocessing
import pickle
import socket
import struct
from collections import deque
from collections.abc import AsyncIterator, Callable
from contextlib import asynccontextmanager, suppress
from multiprocessing.process import BaseProcess
from typing import Any, TypeVar, cast

from ..api.errors import OverloadedError, TaskTimeoutError, WorkerLostError
from ..api.metrics import Metrics
from ..api.settings import Settings
from . import task as worker
from .threads import pin_threads

__all__ = ["ComputePool"]

T = TypeVar("T")

_HEADER = struct.Struct("!Q")  # frame length, then the pickled frame
_FORKSERVER = multiprocessing.get_context("forkserver")
_RESTART_DELAY_S = 1.0  # between attempts when a replacement worker cannot be started
_log = logging.getLogger(__name__)


class ComputePool:
    """``settings.workers`` processes behind an admission bound of ``settings.capacity``.

    Admission never waits: with every slot taken the caller gets :class:`OverloadedError` at once,
    so latency stays bounded and clients back off instead of piling up. Admitted tasks wait
    for a free worker in arrival order.
    """

    def __init__(self, settings: Settings, metrics: Metrics) -> None:
        self.workers = settings.workers
        self._capacity = settings.capacity
        self._timeout = settings.task_timeout_s
        self._metrics = metrics
        self._slots = asyncio.Semaphore(settings.capacity)
        # Pinned before the first worker (and the fork server) starts: BLAS sizes its thread
        # pool when numpy is imported, which the fork server does once for all workers.
        pin_threads()
        # Workers fork from a server process that imports numpy, scipy and the core once: a
        # replacement is ready in milliseconds. Forking this process instead (event loop,
        # threads) is unsafe, and spawning would re-import everything for every replacement.
        _FORKSERVER.set_forkserver_preload(["service.compute.task", "service.compute.pool"])
        self._workers: list[_Worker | None] = [None] * self.workers
        self._free: deque[_Worker] = deque()
        self._queue: deque[_Task] = deque()
        self._replacing: set[asyncio.Task[None]] = set()
        self._closed = False
        metrics.queue_depth.set_function(lambda: len(self._queue))

    async def start(self) -> None:
        """Start every worker and wait until each has answered once."""
        results = await asyncio.gather(
            *(self._start(index) for index in range(self.workers)), return_exceptions=True)
        started = [one for one in results if isinstance(one, _Worker)]
        for one in started:
            self._workers[one.index] = one
            self._free.append(one)
        for failure in results:
            if isinstance(failure, BaseException):
                raise failure  # close() stops the workers that did start
        for one in started:
            if one.lost:  # died while the others were starting
                self._retire(one, "rebuilt")
        async with self.reserve(self.workers):
            await asyncio.gather(*(self.call(worker.ping) for _ in range(self.workers)))

    async def close(self) -> None:
        """Stop the workers; tasks still running or queued fail (the server is going away)."""
        self._closed = True  # nothing started from here on: no worker outlives the server
        while self._replacing:  # including any retired while we wait
            await asyncio.gather(*self._replacing)
        gone = WorkerLostError("the service is shutting down; retry")
        self._fail_queued(gone)
        self._free.clear()
        running = [one for one in self._workers if one is not None]
        self._workers = [None] * self.workers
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
            raise OverloadedError(f"all {self._capacity} request slots are busy; retry shortly")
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

    async def run(self, function: Callable[..., T], *args: Any) -> T:
        """``function(*args)`` in a worker, under a slot of its own (see :meth:`call`)."""
        async with self.reserve():
            return await self.call(function, *args)

    async def call(self, function: Callable[..., T], *args: Any) -> T:
        """``function(*args)`` in a worker; the caller holds a slot (see :meth:`reserve`).

        Cancelling the caller cancels the task: a queued one is dropped, a running one's
        worker is killed and replaced.

        Raises
        ------
        TaskTimeoutError
            The task ran past the time limit; its worker was killed and replaced.
        WorkerLostError
            The worker died during the task (crash, OOM kill); it was replaced.
        """
        if self._closed:
            raise WorkerLostError("the service is shutting down; retry")
        # Pickled now, so that a worker coming free is handed this task by a plain write.
        task = _Task(_frame((function, args)))
        self._queue.append(task)
        self._dispatch()
        try:
            payload = await task.answer
        except asyncio.CancelledError:
            if task.worker is None:
                with suppress(ValueError):
                    self._queue.remove(task)
            elif task.worker.task is task:
                self._retire(task.worker, "cancelled")
            raise
        ok, value = pickle.loads(payload)
        if ok:
            return value
        raise value

    def _dispatch(self) -> None:
        """Hand queued tasks to free workers, in order."""
        while self._free and self._queue:
            one, task = self._free.popleft(), self._queue[0]
            try:
                one.run(task, self._timeout)
            except Exception:  # its connection just went (uvloop raises on a closed handle)
                self._retire(one, "rebuilt")
                continue  # the task stays first in line
            self._queue.popleft()

    def _fail_queued(self, error: Exception) -> None:
        while self._queue:
            self._queue.popleft().fail(error)

    def _finished(self, one: _Worker, task: _Task, payload: bytes) -> None:
        if not task.answer.done():
            task.answer.set_result(payload)  # only schedules its caller
        # The next task goes out before any other callback runs: the worker computes while
        # this answer travels on.
        self._free.append(one)
        self._dispatch()

    def _timed_out(self, one: _Worker) -> None:
        self._retire(one, "timeout", lambda _: TaskTimeoutError(
            f"the computation ran past {self._timeout:g} s"))

    def _lost(self, one: _Worker) -> None:
        if one.task is None:  # died while idle: replaced before anyone is handed it
            self._retire(one, "rebuilt")
        else:
            self._retire(one, "lost", lambda code: WorkerLostError(
                f"the worker computing this request died (exit code {code}); retry"))

    def _retire(self, one: _Worker, reason: str,
                error: Callable[[int | None], Exception] | None = None) -> None:
        """Take ``one`` out of service; in the background, kill it, fail its task with
        ``error(exit code)`` and start its replacement."""
        if self._workers[one.index] is not one:  # retired already, or the pool is closing
            return
        self._workers[one.index] = None
        with suppress(ValueError):
            self._free.remove(one)
        self._metrics.worker_restarts.labels(reason=reason).inc()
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
        process = _FORKSERVER.Process(target=_serve, args=(theirs,), daemon=True)
        try:
            try:
                await asyncio.to_thread(process.start)  # talks to the fork server
            finally:
                theirs.close()
            _, one = await asyncio.get_running_loop().create_unix_connection(
                lambda: _Worker(self, index, process), sock=ours)
            if one.lost:
                raise OSError(f"worker died as it started (exit code {process.exitcode})")
        except BaseException:
            ours.close()
            if process.pid is not None:
                process.kill()
            raise
        return one


class _Task:
    """One call: its frame, the future of its answer's payload, the worker running it."""

    __slots__ = ("answer", "frame", "worker")

    def __init__(self, frame: bytes) -> None:
        self.frame = frame
        self.answer: asyncio.Future[bytes] = asyncio.get_running_loop().create_future()
        self.worker: _Worker | None = None

    def fail(self, error: Exception) -> None:
        if not self.answer.done():
            self.answer.set_exception(error)


class _Worker(asyncio.Protocol):
    """One compute process and the server's end of the socket pair joining them."""

    def __init__(self, pool: ComputePool, index: int, process: BaseProcess) -> None:
        self.index, self.process = index, process
        self.task: _Task | None = None
        self.lost = False  # its connection closed: the process died or was stopped
        self._pool = pool
        self._transport: asyncio.Transport | None = None
        self._buffer = bytearray()
        self._timer: asyncio.TimerHandle | None = None

    def connection_made(self, transport: asyncio.BaseTransport) -> None:
        # A socket stream's transport (uvloop's does not subclass asyncio.Transport).
        self._transport = cast(asyncio.Transport, transport)

    def run(self, task: _Task, timeout: float) -> None:
        """Send ``task``; its time limit runs from now."""
        assert self._transport is not None
        self._transport.write(task.frame)
        self.task, task.worker = task, self
        self._timer = asyncio.get_running_loop().call_later(
            timeout, self._pool._timed_out, self)

    def data_received(self, data: bytes) -> None:
        if self.task is None:  # detached: whatever it still sends is nobody's
            return
        self._buffer += data
        if len(self._buffer) < _HEADER.size:
            return
        (size,) = _HEADER.unpack_from(self._buffer)
        end = _HEADER.size + size
        if len(self._buffer) < end:
            return
        payload = bytes(self._buffer[_HEADER.size:end])
        del self._buffer[:end]
        task, self.task = self.task, None
        self._cancel_timer()
        self._pool._finished(self, task, payload)

    def connection_lost(self, exc: Exception | None) -> None:
        self.lost = True
        self._cancel_timer()
        self._pool._lost(self)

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


def _frame(message: object) -> bytes:
    """``message`` pickled, behind its length."""
    payload = pickle.dumps(message, protocol=pickle.HIGHEST_PROTOCOL)
    return _HEADER.pack(len(payload)) + payload


def _answer_frame(answer: tuple[bool, Any]) -> bytes:
    try:
        frame = _frame(answer)
        if not answer[0]:  # an exception must unpickle on the other side too (its __init__)
            pickle.loads(memoryview(frame)[_HEADER.size:])
    except Exception as error:  # still an answer, for a bug to surface as one
        frame = _frame((False, RuntimeError(f"an answer that does not pickle: {error!r}")))
    return frame


def _serve(connection: socket.socket) -> None:
    """A worker's life: run the tasks that come over ``connection`` until it closes."""
    worker.initialize()
    with connection:
        while (request := _receive(connection)) is not None:
            function, args = pickle.loads(request)
            try:
                answer = (True, function(*args))
            except Exception as error:  # the caller re-raises it: CamberError, or a bug
                answer = (False, error)
            connection.sendall(_answer_frame(answer))


def _receive(connection: socket.socket) -> bytes | None:
    """One frame, or None when the server has gone away."""
    header = _exactly(connection, _HEADER.size)
    return None if header is None else _exactly(connection, _HEADER.unpack(header)[0])


def _exactly(connection: socket.socket, size: int) -> bytes | None:
    buffer = bytearray(size)
    view, got = memoryview(buffer), 0
    while got < size:
        try:
            count = connection.recv_into(view[got:])
        except ConnectionError:  # the server went away mid-frame
            return None
        if count == 0:
            return None
        got += count
    return bytes(buffer)
