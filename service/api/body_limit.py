"""Reject request bodies over the size limit before they are read whole (413)."""

from __future__ import annotations

import contextlib
from collections.abc import Mapping

from starlette.datastructures import Headers
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from ..problems import BodyTooLargeError
from .errors import error_response

__all__ = ["BodyLimitMiddleware"]


class _ExceededError(Exception):
    """Raised into the app's body read to stop it."""


class BodyLimitMiddleware:
    """Answer 413 ``body_too_large`` for a body over ``max_bytes``, or over the limit of its
    path in ``path_limits``.

    A declared ``Content-Length`` is checked before the app runs; a chunked body is counted
    while it streams and the read is aborted as soon as it passes the limit.
    """

    def __init__(self, app: ASGIApp, max_bytes: int,
                 path_limits: Mapping[str, int] | None = None) -> None:
        self.app = app
        self.max_bytes = max_bytes
        self.path_limits = dict(path_limits or {})

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        max_bytes = self.path_limits.get(scope["path"], self.max_bytes)
        declared = Headers(scope=scope).get("content-length", "")
        if declared.isdigit() and int(declared) > max_bytes:
            await self._reject(max_bytes, scope, receive, send)
            return

        received = 0
        exceeded = started = False

        async def counting_receive() -> Message:
            nonlocal received, exceeded
            message = await receive()
            if message["type"] == "http.request":
                received += len(message.get("body", b""))
                if received > max_bytes:
                    exceeded = True
                    raise _ExceededError
            return message

        async def guarded_send(message: Message) -> None:
            nonlocal started
            if exceeded:  # the app's own answer to the aborted read (FastAPI: 400) is replaced
                return
            started = started or message["type"] == "http.response.start"
            await send(message)

        # An app that lets the aborted read propagate is answered below all the same.
        with contextlib.suppress(_ExceededError):
            await self.app(scope, counting_receive, guarded_send)
        if exceeded and not started:
            await self._reject(max_bytes, scope, receive, send)

    async def _reject(self, max_bytes: int, scope: Scope, receive: Receive, send: Send) -> None:
        # No "Connection: close": closing with the body still arriving makes the kernel reset
        # the connection, and a client still sending (most do) loses the 413. The server
        # discards what is left of the body instead; the app never holds it.
        response = error_response(
            BodyTooLargeError(f"the request body exceeds the limit of {max_bytes} bytes")
        )
        await response(scope, receive, send)
