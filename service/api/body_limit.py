"""A request body's limits, in size and in time, enforced while the app reads it.

A body over the size limit is answered 413 ``body_too_large``, one that takes longer than
the time limit to arrive 408 ``body_timeout``; a client that leaves before its body is whole
is answered 499 ``client_closed``, which nobody reads but the metrics count (the app's own
answer to a body cut short is a 400, as if the request were malformed).
"""

from __future__ import annotations

import asyncio
import contextlib
from collections.abc import Mapping

from starlette.datastructures import Headers
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from ..problems import BodyTimeoutError, BodyTooLargeError, ClientClosedError, ServiceError
from .errors import error_response

__all__ = ["BodyLimitMiddleware"]


class _StoppedError(Exception):
    """Raised into the app's body read to stop it."""


def _too_large(max_bytes: int) -> BodyTooLargeError:
    return BodyTooLargeError(f"the request body exceeds the limit of {max_bytes} bytes")


class BodyLimitMiddleware:
    """Answer 413 for a body over ``max_bytes`` (or over the limit of its path in
    ``path_limits``), 408 for one not whole ``timeout_s`` after the request's headers, 499
    for one its client left.

    A declared ``Content-Length`` is checked before the app runs; a chunked body is counted
    while it streams and the read is aborted as soon as it passes the limit. The deadline
    holds from the app's start (the headers' arrival) to the body's last byte, however the
    bytes trickle in.
    """

    def __init__(self, app: ASGIApp, max_bytes: int, timeout_s: float,
                 path_limits: Mapping[str, int] | None = None) -> None:
        self.app = app
        self.max_bytes = max_bytes
        self.timeout_s = timeout_s
        self.path_limits = dict(path_limits or {})

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        max_bytes = self.path_limits.get(scope["path"], self.max_bytes)
        declared = Headers(scope=scope).get("content-length", "")
        if declared.isdigit() and int(declared) > max_bytes:
            await self._answer(_too_large(max_bytes), scope, receive, send)
            return

        loop, task = asyncio.get_running_loop(), asyncio.current_task()
        deadline = loop.time() + self.timeout_s
        received = 0
        whole = started = reading = False
        stopped: ServiceError | None = None
        timer: asyncio.TimerHandle | None = None

        def timed_out() -> BodyTimeoutError:
            return BodyTimeoutError(f"the request body did not arrive within {self.timeout_s:g} s")

        def expire() -> None:
            nonlocal stopped
            if reading and stopped is None and task is not None:  # waiting for the client
                stopped = timed_out()
                task.cancel()

        async def limited_receive() -> Message:
            nonlocal received, whole, stopped, timer, reading
            if whole:  # past the body: the disconnect that a handler may wait for
                return await receive()
            if loop.time() >= deadline:
                stopped = timed_out()
                raise _StoppedError
            # One timer for the whole body, armed at its first read (a request whose body is
            # never read costs none): cheaper than a timeout around each read.
            timer = timer or loop.call_at(deadline, expire)
            reading = True
            try:
                message = await receive()
            except asyncio.CancelledError:
                if isinstance(stopped, BodyTimeoutError) and task is not None \
                        and task.uncancel() == 0:
                    raise _StoppedError from None
                raise
            finally:
                reading = False
            if message["type"] == "http.disconnect":
                stopped = ClientClosedError("the client left before its body was whole")
                raise _StoppedError
            received += len(message.get("body", b""))
            if received > max_bytes:
                stopped = _too_large(max_bytes)
                raise _StoppedError
            whole = not message.get("more_body", False)
            if whole:
                timer.cancel()
            return message

        async def guarded_send(message: Message) -> None:
            nonlocal started
            if stopped is not None:  # the app's own answer to the stopped read is replaced
                return
            started = started or message["type"] == "http.response.start"
            await send(message)

        # An app that lets the stopped read propagate is answered below all the same.
        try:
            with contextlib.suppress(_StoppedError):
                await self.app(scope, limited_receive, guarded_send)
        finally:
            if timer is not None:
                timer.cancel()
        if stopped is not None and not started:
            await self._answer(stopped, scope, receive, send)

    @staticmethod
    async def _answer(error: ServiceError, scope: Scope, receive: Receive, send: Send) -> None:
        # No "Connection: close": closing with the body still arriving makes the kernel reset
        # the connection, and a client still sending (most do) loses the answer. The server's
        # connection drops what is left of the body, up to the body's deadline, then closes
        # gracefully (camberline.service.api.protocol); the app never holds it.
        await error_response(error)(scope, receive, send)
