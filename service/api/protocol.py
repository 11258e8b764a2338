"""The HTTP/1.1 connection, bounded: uvicorn's httptools protocol with the limits it lacks.

As it comes, uvicorn reads a request's head (request line and headers) whole, however long,
and waits for it, or for a body, forever; a connection that sends nothing, or a few bytes
now and then, holds its file descriptor for good. Its ``limit_concurrency`` counts those
connections and, once they are enough, answers 503 to every new request, ``/healthz``
included, without ever closing one of them (3,000 connections announcing a body and
sending 10 bytes were all still open after 21 s, and every new request was a 503). The
protocol here adds, below the app:

- a budget for the head of each request: past ``head_bytes``, 431 ``headers_too_large``
  and the connection closed, nothing more of it read;
- a deadline for the head, from the connection's opening (or the first byte of the next
  request on a kept-alive one) to its last header: 408 ``header_timeout`` and closed, or
  closed silently where no byte came;
- a cap on open connections: past ``max_connections`` a new one is answered 503
  ``too_many_connections`` (with ``Retry-After``) and closed, but for a small reserve kept
  for the probes: a connection taken into it may ask for one of ``probe_paths`` once and
  nothing else, so that a kubelet, which opens a connection for every probe, still finds the
  process alive while a flood holds every connection (the oldest in the reserve that has not
  yet sent its request line makes room for a new one);
- a deadline for a body that still arrives after its answer (a 413, or the 408 of the
  app's own deadline for reading it, :class:`~.body_limit.BodyLimitMiddleware`, which answers
  through the app and its metrics): what comes is dropped until then, and the connection
  closed;
- a problem document for a request the parser cannot read (400 ``bad_request``, naming
  llhttp's reason), where uvicorn answers plain text.

A connection is closed after its answer has gone out whole: the server's side is shut down
first and what the client still sends is read and dropped for up to a second, so that the
kernel does not reset the connection (and the client lose the answer) over unread bytes.
Memory per connection is bounded by ``head_bytes`` plus one read, for at most
``header_timeout_s``; idle kept-alive connections are closed after uvicorn's own
``timeout_keep_alive``.
"""

from __future__ import annotations

import asyncio
import sys
from collections.abc import Callable
from dataclasses import dataclass
from http import HTTPStatus
from typing import ClassVar

import orjson
from uvicorn.protocols.http.httptools_impl import HttpToolsProtocol

from ..problems import PROBLEM_JSON, RETRY_AFTER_S, ServiceCode, problem_document

__all__ = ["ConnectionLimits", "guarded_protocol", "refusal_bytes"]

_LINGER_S = 1.0
"""How long a closing connection still drops what the client sends."""


@dataclass(frozen=True)
class ConnectionLimits:
    """What one connection may hold, and for how long."""

    head_bytes: int
    """Request line and headers of one request, bytes."""
    header_timeout_s: float
    """From a request's first byte (a connection's opening) to its last header."""
    body_timeout_s: float
    """From a request's last header to the last byte of its body."""
    max_connections: int
    """Open connections at most; past it a new one is refused."""
    probe_paths: frozenset[str] = frozenset()
    """The paths that connections past the cap may still ask for, once each."""
    probe_reserve: int = 8
    """Connections past the cap kept for those paths."""


_PARSER_REASONS = {
    "Pause on PRI/Upgrade": "an HTTP/2 connection preface: the service speaks HTTP/1.1",
    "User callback error": "a request line or header the service cannot read",
}
"""llhttp's reasons that say nothing to a client, in its terms."""


def _request_path(head: bytes) -> str | None:
    """The path of the request line that ``head`` begins with; None until the line is whole.

    Examples
    --------
    >>> _request_path(b"GET /healthz?full=1 HTTP/1.1\\r\\nHost: x"), _request_path(b"GET /hea")
    ('/healthz', None)
    """
    line, newline, _ = head.partition(b"\n")
    if not newline:
        return None
    target = line.split(b" ")[1:2] or [b""]
    return target[0].partition(b"?")[0].decode("latin-1")


def refusal_bytes(code: ServiceCode, detail: str) -> bytes:
    """A whole HTTP/1.1 response, ``code``'s problem document, closing the connection.

    Examples
    --------
    >>> refusal_bytes(ServiceCode.HEADERS_TOO_LARGE, "over 64 KiB").split(b"\\r\\n")[0]
    b'HTTP/1.1 431 Request Header Fields Too Large'
    """
    body = orjson.dumps(problem_document(code, code.status, code.title, detail))
    retry = f"retry-after: {RETRY_AFTER_S}\r\n" if code.retryable else ""
    head = (f"HTTP/1.1 {code.status} {HTTPStatus(code.status).phrase}\r\n"
            f"content-type: {PROBLEM_JSON}\r\ncontent-length: {len(body)}\r\n{retry}"
            "connection: close\r\n\r\n")
    return head.encode("ascii") + body


class _GuardedProtocol(HttpToolsProtocol):
    """See the module's description; a subclass made by :func:`guarded_protocol` sets the
    class variables."""

    limits: ClassVar[ConnectionLimits]
    refusals: ClassVar[dict[ServiceCode, bytes]]
    on_refusal: ClassVar[Callable[[ServiceCode], None]]
    reserved: ClassVar[dict[_GuardedProtocol, None]]  # the probes' reserve, oldest first

    _head_budget: int | None  # bytes the head may still take; None once it is complete
    _head_started: bool  # a byte of the current head has come
    _closing: bool  # answered for good: whatever comes is dropped
    _deadline: asyncio.TimerHandle | None
    _body_from: float  # loop time at which the current body began
    _request_line: bytes | None  # in the reserve: what came before its path is checked

    def connection_made(self, transport: asyncio.BaseTransport) -> None:  # type: ignore[override]
        self._head_budget, self._head_started, self._closing = self.limits.head_bytes, False, False
        self._deadline, self._body_from, self._request_line = None, 0.0, None
        if (len(self.connections) - len(self.reserved) >= self.limits.max_connections
                and not self._enter_reserve()):
            self.transport = transport  # type: ignore[assignment]  # closed by connection_lost
            self._refuse(ServiceCode.TOO_MANY_CONNECTIONS)
            return
        super().connection_made(transport)  # type: ignore[arg-type]
        self._arm(self.limits.header_timeout_s, self._head_timed_out)

    def connection_lost(self, exc: Exception | None) -> None:
        self._disarm()
        self.reserved.pop(self, None)
        super().connection_lost(exc)

    def _enter_reserve(self) -> bool:
        limits = self.limits
        if not limits.probe_paths or limits.probe_reserve < 1:
            return False
        if len(self.reserved) >= limits.probe_reserve:
            # A probe sends its request line at once: the oldest still silent makes room.
            silent = next((held for held in self.reserved if held._request_line == b""), None)
            if silent is None:
                return False
            silent._refuse(ServiceCode.TOO_MANY_CONNECTIONS)
        self._request_line = b""
        self.reserved[self] = None
        return True

    def data_received(self, data: bytes) -> None:
        if self._closing:
            return
        if self._request_line is not None:  # in the reserve: a probe, or refused
            data = self._request_line + data
            path = _request_path(data)
            if path is None and len(data) < self.limits.head_bytes:
                self._request_line = data
                return
            self._request_line = None
            if path not in self.limits.probe_paths:
                self._refuse(ServiceCode.TOO_MANY_CONNECTIONS)
                return
        budget = self._head_budget
        if budget is not None and not self._head_started:
            self._head_started = True
            if self._deadline is None:  # the next request on a kept-alive connection
                self._arm(self.limits.header_timeout_s, self._head_timed_out)
        if budget is None or len(data) <= budget:
            if budget is not None:
                self._head_budget = budget - len(data)
            super().data_received(data)
            return
        # More than the head may take: the head must end within what is left of the budget.
        self._head_budget = 0
        super().data_received(data[:budget])
        if self._head_budget is not None:
            if not self.transport.is_closing():  # (a parse error has answered already)
                self._refuse(ServiceCode.HEADERS_TOO_LARGE)
            return
        self.data_received(data[budget:])

    def on_headers_complete(self) -> None:
        self._head_budget = None
        self._disarm()
        self._body_from = self.loop.time()
        super().on_headers_complete()

    def on_message_complete(self) -> None:
        self._head_budget, self._head_started = self.limits.head_bytes, False
        self._disarm()
        super().on_message_complete()

    def on_response_complete(self) -> None:
        super().on_response_complete()
        if self in self.reserved:  # one probe each
            self._close()
        elif self._head_budget is None and not self.transport.is_closing():
            # Answered before its body was read: the parser drops what is left of the body
            # as it comes, until the body's deadline.
            remaining = self._body_from + self.limits.body_timeout_s - self.loop.time()
            self._arm(max(remaining, 0.0), self._close)

    def send_400_response(self, msg: str) -> None:
        """What uvicorn answers a request its parser cannot read (a bad header byte, a
        Content-Length beside chunked encoding, a request line that is no HTTP/1.1): a 400
        ``bad_request`` problem document naming the defect, not uvicorn's plain text. It is
        called in the ``except`` clause of the parser's error, whose reason (llhttp's, never
        the request's bytes) is the detail."""
        reason = sys.exc_info()[1]
        said = str(reason).strip().rstrip(".") if reason is not None else ""
        first = said.split(" ", 1)[0]
        if said in _PARSER_REASONS:
            said = _PARSER_REASONS[said]
        elif first.istitle() and "-" not in first:  # a sentence's capital, not a header's
            said = said[:1].lower() + said[1:]
        detail = "the request is not valid HTTP/1.1" + (f" ({said})" if said else "")
        self.on_refusal(ServiceCode.BAD_REQUEST)
        self.transport.write(refusal_bytes(ServiceCode.BAD_REQUEST, detail))
        self._close()

    def _arm(self, delay: float, callback: Callable[[], None]) -> None:
        self._disarm()
        self._deadline = self.loop.call_later(delay, callback)

    def _disarm(self) -> None:
        if self._deadline is not None:
            self._deadline.cancel()
            self._deadline = None

    def _head_timed_out(self) -> None:
        if self._head_started:
            self._refuse(ServiceCode.HEADER_TIMEOUT)
        else:
            self._close()  # nothing came: no request to answer

    def _refuse(self, code: ServiceCode) -> None:
        self.on_refusal(code)
        self.transport.write(self.refusals[code])
        self._close()

    def _close(self) -> None:
        """Close once what was written has gone: shut down our side, drop what comes."""
        if self.transport.is_closing() or self._closing:
            return
        self._closing = True
        self.connections.discard(self)  # no longer served: not held against the cap
        self.reserved.pop(self, None)
        self._unset_keepalive_if_required()
        if self.transport.can_write_eof():
            self.transport.write_eof()
        self._arm(_LINGER_S, self.transport.close)


def guarded_protocol(limits: ConnectionLimits,
                     on_refusal: Callable[[ServiceCode], None] = lambda _: None,
                     ) -> type[asyncio.Protocol]:
    """The protocol class to give uvicorn (``http=``), enforcing ``limits``;
    ``on_refusal(code)`` is called for each connection refused by them."""
    refusals = {
        ServiceCode.HEADERS_TOO_LARGE: refusal_bytes(
            ServiceCode.HEADERS_TOO_LARGE,
            f"the request line and headers exceed {limits.head_bytes} bytes"),
        ServiceCode.HEADER_TIMEOUT: refusal_bytes(
            ServiceCode.HEADER_TIMEOUT,
            f"the request line and headers took over {limits.header_timeout_s:g} s"),
        ServiceCode.TOO_MANY_CONNECTIONS: refusal_bytes(
            ServiceCode.TOO_MANY_CONNECTIONS,
            f"all {limits.max_connections} connections are open; retry shortly"),
    }
    return type("GuardedHttpToolsProtocol", (_GuardedProtocol,),
                {"limits": limits, "refusals": refusals,
                 "on_refusal": staticmethod(on_refusal), "reserved": {}})
