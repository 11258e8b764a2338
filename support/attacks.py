"""Requests an attacker would send, each under the service's body limit: raw HTTP/1.1 over
sockets to a server on loopback, bounded in count and time.

``tests/service/api/test_limits.py`` runs them against small limits and asserts on what
came back; ``bench/reliability.py`` runs them at the default limits and prints it.
"""

from __future__ import annotations

import asyncio
import contextlib
import errno
import socket
import threading
import time
from collections import Counter
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from urllib.parse import urlsplit

import orjson
import psutil

__all__ = [
    "EMPTY_POINTS",
    "STRING_POINTS",
    "Reply",
    "RssPeak",
    "bad_batch",
    "exchange",
    "flood",
    "head_request",
    "open_connections",
    "post",
    "server_connections",
    "slow_bodies",
    "still_open",
    "tally",
    "wait_closed",
]

EMPTY_POINTS = b'{"points": [' + b",".join([b"[]"] * 300_000) + b"]}"
"""0.9 MB: 300,000 empty points, two missing coordinates each."""
STRING_POINTS = b'{"points": [' + b",".join([b'["a", "b"]'] * 190_000) + b"]}"
"""1.9 MB: 190,000 points of two strings."""
_CHUNK = 1 << 16


def bad_batch(items: int = 100, points: int = 1800) -> bytes:
    """A batch of ``items`` sections of ``points`` empty points each."""
    item = b'{"points": [' + b",".join([b"[]"] * points) + b"]}"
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
    """None: the connection ended without an answer."""
    code: str | None
    """The problem's code, for a problem document."""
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
            code = (orjson.loads(body).get("code")
                    if "problem+json" in headers.get("content-type", "") else None)
            return Reply(status, code, len(body), time.perf_counter() - started)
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


async def flood(url: str, requests: Sequence[Iterable[bytes]], timeout_s: float = 60.0
                ) -> list[Reply]:
    """Every request at once, each on a connection of its own."""
    return list(await asyncio.gather(*(exchange(url, r, timeout_s) for r in requests)))


def tally(replies: Iterable[Reply]) -> Counter[str]:
    """Replies by outcome."""
    return Counter(reply.outcome for reply in replies)


def slow_bodies(url: str, count: int, announced: int = 1_000_000) -> list[socket.socket]:
    """``count`` connections each announcing a JSON body of ``announced`` bytes and sending
    ten of them."""
    head = (f"POST /v1/camber HTTP/1.1\r\nHost: camber\r\nContent-Type: application/json\r\n"
            f"Content-Length: {announced}\r\n\r\n").encode("ascii")
    return open_connections(url, count, head + b'{"points":')


def open_connections(url: str, count: int, first_bytes: bytes = b"") -> list[socket.socket]:
    """``count`` connections that sent ``first_bytes`` and then nothing."""
    connections = []
    for _ in range(count):
        connection = socket.create_connection(_address(url), timeout=5)
        if first_bytes:
            connection.sendall(first_bytes)
        connection.setblocking(False)
        connections.append(connection)
    return connections


def still_open(connections: Iterable[socket.socket]) -> int:
    """Connections the server has not closed yet (answered or not): no end of stream read."""
    count = 0
    for connection in connections:
        try:
            while connection.recv(_CHUNK):
                pass  # an answer: the end may follow it
        except BlockingIOError:
            count += 1
        except OSError as error:  # reset by the server, or closed here already
            if error.errno not in (errno.ECONNRESET, errno.EBADF):
                raise
    return count


def wait_closed(connections: Sequence[socket.socket], within_s: float) -> float | None:
    """Seconds until the server has closed every connection; None if not within
    ``within_s`` (polled every 0.2 s)."""
    started = time.monotonic()
    while time.monotonic() - started < within_s:
        if still_open(connections) == 0:
            return time.monotonic() - started
        time.sleep(0.2)
    return None


@dataclass
class RssPeak:
    """The largest resident memory of one process, sampled every ``interval_s`` from a
    thread while the context is open."""

    pid: int
    interval_s: float = 0.02
    peak: int = 0
    _stop: threading.Event = field(default_factory=threading.Event)
    _thread: threading.Thread | None = None

    def __enter__(self) -> RssPeak:
        process = psutil.Process(self.pid)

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
