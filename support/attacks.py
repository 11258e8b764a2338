"""Requests an attacker would send, each under the service's body limit: raw HTTP/1.1 over
sockets to a server on loopback, bounded in count and time.

``tests/service/api/test_limits.py`` runs them against small limits and asserts on what
came back; ``bench/reliability.py`` runs them at the default limits and prints it.
"""

from __future__ import annotations

import asyncio
import contextlib
import os
import socket
import struct
import threading
import time
from collections import Counter
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from urllib.parse import urlsplit

import orjson
import psutil

__all__ = [
    "ATTACKER_NICENESS",
    "EMPTY_POINTS",
    "STRING_POINTS",
    "Held",
    "Reply",
    "RssPeak",
    "bad_batch",
    "exchange",
    "flood",
    "head_request",
    "hold",
    "points_body",
    "post",
    "server_connections",
    "slow_bodies",
    "slow_heads",
    "tally",
]

_CHUNK = 1 << 16
ATTACKER_NICENESS = 10
"""Below the server and the probe: on the machine under test, the attacker's own work would
otherwise be counted as the server's delay."""


@contextlib.contextmanager
def niced(niceness: int = ATTACKER_NICENESS) -> Iterator[None]:
    """This thread at ``niceness`` meanwhile (a Linux thread's own priority), as if the
    attacker ran on another machine; back to its priority after (which takes root, or
    ``CAP_SYS_NICE``, where the priority was higher)."""
    thread = threading.get_native_id()
    before = os.getpriority(os.PRIO_PROCESS, thread)
    os.setpriority(os.PRIO_PROCESS, thread, niceness)
    try:
        yield
    finally:
        with contextlib.suppress(PermissionError):
            os.setpriority(os.PRIO_PROCESS, thread, before)


def points_body(point: bytes, count: int) -> bytes:
    """A section of ``count`` times ``point`` (JSON text)."""
    return b'{"points": [' + b",".join([point] * count) + b"]}"


EMPTY_POINTS = points_body(b"[]", 300_000)
"""0.9 MB: 300,000 empty points, two missing coordinates each."""
STRING_POINTS = points_body(b'["a", "b"]', 190_000)
"""1.9 MB: 190,000 points of two strings."""


def bad_batch(items: int = 100, points: int = 1800) -> bytes:
    """A batch of ``items`` sections of ``points`` empty points each."""
    item = points_body(b"[]", points)
    return b'{"items": [' + b",".join([item] * items) + b"]}"


def _address(url: str) -> tuple[str, int]:
    parts = urlsplit(url)
    assert parts.hostname is not None and parts.port is not None
    return parts.hostname, parts.port


def post(path: str, body: bytes, content_type: str = "application/json") -> list[bytes]:
    """A POST request of ``body``, as the chunks to send."""
    head = (f"POST {path} HTTP/1.1\r\nHost: camber\r\nContent-Type: {content_type}\r\n"
            f"Content-Length: {len(body)}\r\n\r\n").encode("ascii")
    return [head, *(body[i:i + _CHUNK] for i in range(0, len(body), _CHUNK))]


def head_request(path: str, header_bytes: int) -> Iterator[bytes]:
    """A GET request with one header of ``header_bytes`` bytes, generated as it is sent."""
    yield f"GET {path} HTTP/1.1\r\nHost: camber\r\nX-Padding: ".encode("ascii")
    for start in range(0, header_bytes, _CHUNK):
        yield b"a" * min(_CHUNK, header_bytes - start)
    yield b"\r\n\r\n"


@dataclass(frozen=True)
class Reply:
    """What one request got back."""

    status: int | None
    """None: no answer came (the connection ended without one, or is held open still)."""
    code: str | None
    """The problem's code, for a problem document; without an answer, how the connection
    ended (``closed``, ``reset``, ``timeout``) or ``open``."""
    body_bytes: int
    seconds: float
    """From the first byte sent to the end of the answer (or of the connection)."""

    @property
    def outcome(self) -> str:
        """``status code``, or how the connection ended without an answer."""
        if self.status is None:
            return self.code or "closed"
        return f"{self.status} {self.code}" if self.code else str(self.status)


async def exchange(url: str, request: Iterable[bytes], timeout_s: float = 60.0) -> Reply:
    """Send ``request`` on a connection of its own and read the answer, if one comes.

    The answer is read as soon as the server closes its side or stops reading, so that a
    refusal before the end of the request is seen too.
    """
    started = time.perf_counter()

    async def run() -> Reply:
        reader, writer = await asyncio.open_connection(*_address(url))
        try:
            try:
                for chunk in request:
                    writer.write(chunk)
                    await writer.drain()
            except ConnectionError:
                pass  # refused mid-request: the answer may be waiting all the same
            try:
                head = await reader.readuntil(b"\r\n\r\n")
            except (asyncio.IncompleteReadError, ConnectionError) as error:
                ended = "reset" if isinstance(error, ConnectionResetError) else "closed"
                return Reply(None, ended, 0, time.perf_counter() - started)
            status, headers = _parse_head(head)
            body = await reader.readexactly(int(headers.get("content-length", "0")))
            return _reply(status, headers, body, time.perf_counter() - started)
        finally:
            writer.close()
            with contextlib.suppress(ConnectionError):
                await writer.wait_closed()

    try:
        return await asyncio.wait_for(run(), timeout_s)
    except TimeoutError:
        return Reply(None, "timeout", 0, time.perf_counter() - started)
    except ConnectionError:
        return Reply(None, "reset", 0, time.perf_counter() - started)


def _parse_head(head: bytes) -> tuple[int, dict[str, str]]:
    status_line, *lines = head.decode("latin-1").split("\r\n")
    headers = dict(line.lower().split(": ", 1) for line in lines if ": " in line)
    return int(status_line.split()[1]), headers


def _reply(status: int, headers: dict[str, str], body: bytes, seconds: float) -> Reply:
    """An answer's reply, with the problem's code of a problem document."""
    problem = "problem+json" in headers.get("content-type", "")
    return Reply(status, orjson.loads(body).get("code") if problem else None, len(body), seconds)


async def flood(url: str, requests: Sequence[Iterable[bytes]], timeout_s: float = 60.0
                ) -> list[Reply]:
    """Every request at once, each on a connection of its own."""
    return list(await asyncio.gather(*(exchange(url, r, timeout_s) for r in requests)))


def tally(replies: Iterable[Reply]) -> Counter[str]:
    """Replies by outcome."""
    return Counter(reply.outcome for reply in replies)


def slow_bodies(url: str, count: int, announced: int = 1_000_000) -> Held:
    """``count`` connections each announcing a JSON body of ``announced`` bytes and sending
    ten of them."""
    head = (f"POST /v1/camber HTTP/1.1\r\nHost: camber\r\nContent-Type: application/json\r\n"
            f"Content-Length: {announced}\r\n\r\n").encode("ascii")
    return hold(url, count, head + b'{"points":')


def slow_heads(url: str, count: int) -> Held:
    """``count`` connections each sending the first line of a request, and then nothing."""
    return hold(url, count, b"GET /healthz HTTP/1.1\r\n")


def hold(url: str, count: int, first_bytes: bytes = b"") -> Held:
    """``count`` connections that sent ``first_bytes`` and then nothing."""
    connections = []
    for _ in range(count):
        connection = socket.create_connection(_address(url), timeout=5)
        if first_bytes:
            connection.sendall(first_bytes)
        connection.setblocking(False)
        connections.append(connection)
    return Held(connections)


class Held:
    """Connections an attacker holds open, and what the server sent on each until it closed
    it. A context manager: the connections are closed on the way out."""

    def __init__(self, connections: list[socket.socket]) -> None:
        self.connections = connections
        self.opened = time.monotonic()
        """When every connection was open (``time.monotonic()``)."""
        self.received = [bytearray() for _ in connections]
        self.ended = [False] * len(connections)

    def __enter__(self) -> Held:
        return self

    def __exit__(self, *_: object) -> None:
        for connection in self.connections:
            connection.close()

    def still_open(self) -> int:
        """Connections the server has not closed yet, reading what came meanwhile."""
        for index, connection in enumerate(self.connections):
            while not self.ended[index]:
                try:
                    data = connection.recv(_CHUNK)
                except BlockingIOError:
                    break
                except ConnectionResetError:
                    data = b""
                if data:
                    self.received[index] += data
                else:
                    self.ended[index] = True
        return self.ended.count(False)

    def wait_closed(self, within_s: float) -> float | None:
        """Seconds from :attr:`opened` until the server had closed every connection; None if
        it has not within ``within_s`` from now (polled every 0.1 s)."""
        started = time.monotonic()
        while time.monotonic() - started < within_s:
            if self.still_open() == 0:
                return time.monotonic() - self.opened
            time.sleep(0.1)
        return None

    def replies(self) -> list[Reply]:
        """What each connection got: its answer, or how it ended without one (``closed``,
        ``open``)."""
        return [self._reply(received, ended)
                for received, ended in zip(self.received, self.ended, strict=True)]

    def outcomes(self) -> Counter[str]:
        """:meth:`replies` by outcome: ``status code``, ``closed`` or ``open``."""
        return tally(self.replies())

    @staticmethod
    def _reply(received: bytearray, ended: bool) -> Reply:
        untimed = float("nan")  # a held connection's answer is read when polled, not timed
        if not received:
            return Reply(None, "closed" if ended else "open", 0, untimed)
        head, _, body = bytes(received).partition(b"\r\n\r\n")
        return _reply(*_parse_head(head), body, untimed)

    def reset(self) -> None:
        """Leave as a crashed client does: close every connection with a TCP reset."""
        for connection in self.connections:
            connection.setsockopt(socket.SOL_SOCKET, socket.SO_LINGER, struct.pack("ii", 1, 0))
            connection.close()


@dataclass
class RssPeak:
    """The largest resident memory of one process, sampled every ``interval_s`` from a
    thread while the context is open; ``peak - start`` is what the context added."""

    pid: int
    interval_s: float = 0.02
    start: int = 0
    """At the context's opening."""
    peak: int = 0
    _stop: threading.Event = field(default_factory=threading.Event)
    _thread: threading.Thread | None = None

    def __enter__(self) -> RssPeak:
        process = psutil.Process(self.pid)
        self.start = self.peak = process.memory_info().rss

        def sample() -> None:
            while True:
                with contextlib.suppress(psutil.NoSuchProcess):
                    self.peak = max(self.peak, process.memory_info().rss)
                if self._stop.wait(self.interval_s):
                    return

        self._thread = threading.Thread(target=sample, daemon=True)
        self._thread.start()
        return self

    def __exit__(self, *_: object) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=5)


def server_connections(pid: int, url: str) -> int:
    """TCP connections the server process holds open on ``url``'s port, the listening
    socket aside."""
    port = _address(url)[1]
    return sum(1 for connection in psutil.Process(pid).net_connections(kind="tcp")
               if connection.laddr and connection.laddr.port == port
               and connection.status != psutil.CONN_LISTEN)
