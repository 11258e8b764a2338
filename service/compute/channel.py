"""The wire between the pool and a worker: length-prefixed pickled frames, and the worker's loop.

A task goes over as one frame ``(function, args)``, its answer comes back as one frame
``(ok, value)``: the return value, or the exception raised, which the caller re-raises.
"""

from __future__ import annotations

import pickle
import socket
import struct
from collections.abc import Callable
from typing import Any

__all__ = ["FrameReader", "answer_frame", "frame", "serve"]

_HEADER = struct.Struct("!Q")  # frame length, then the pickled frame


def frame(message: object) -> bytes:
    """``message`` pickled, behind its length.

    Examples
    --------
    >>> reader = FrameReader()
    >>> pickle.loads(reader.feed(frame(("sum", [1, 2]))))
    ('sum', [1, 2])
    """
    payload = pickle.dumps(message, protocol=pickle.HIGHEST_PROTOCOL)
    return _HEADER.pack(len(payload)) + payload


def answer_frame(ok: bool, value: Any) -> bytes:
    """The frame of an answer: the value returned (``ok``) or the exception raised.

    An answer that cannot cross back (an unpicklable value, an exception whose ``__init__``
    refuses its own pickled arguments) becomes a ``RuntimeError`` saying so: still an answer,
    so that the bug surfaces as one.

    Examples
    --------
    >>> ok, error = pickle.loads(FrameReader().feed(answer_frame(True, lambda: 0)))
    >>> ok, type(error).__name__
    (False, 'RuntimeError')
    """
    try:
        data = frame((ok, value))
        if not ok:  # an exception must unpickle on the other side too (its __init__)
            pickle.loads(memoryview(data)[_HEADER.size:])
    except Exception as error:
        data = frame((False, RuntimeError(f"an answer that does not pickle: {error!r}")))
    return data


class FrameReader:
    """Bytes as they arrive from a stream, back into frames' payloads.

    Examples
    --------
    >>> reader, data = FrameReader(), frame(42)
    >>> reader.feed(data[:5]) is None, pickle.loads(reader.feed(data[5:]))
    (True, 42)
    """

    def __init__(self) -> None:
        self._buffer = bytearray()

    def feed(self, data: bytes) -> bytes | None:
        """Take ``data``; the payload of the frame it completes, if it completes one."""
        self._buffer += data
        if len(self._buffer) < _HEADER.size:
            return None
        (size,) = _HEADER.unpack_from(self._buffer)
        end = _HEADER.size + size
        if len(self._buffer) < end:
            return None
        payload = bytes(self._buffer[_HEADER.size:end])
        del self._buffer[:end]
        return payload


def serve(connection: socket.socket, initializer: Callable[[], None] | None) -> None:
    """A worker's life: ``initializer()``, then the tasks that come over ``connection``, one
    at a time, until the pool closes it."""
    if initializer is not None:
        initializer()
    with connection:
        while (request := _receive(connection)) is not None:
            function, args = pickle.loads(request)
            try:
                answer = answer_frame(True, function(*args))
            except Exception as error:  # the caller re-raises it: a refusal, or a bug
                answer = answer_frame(False, error)
            connection.sendall(answer)


def _receive(connection: socket.socket) -> bytes | None:
    """One frame's payload, or None when the pool has gone away."""
    header = _exactly(connection, _HEADER.size)
    return None if header is None else _exactly(connection, _HEADER.unpack(header)[0])


def _exactly(connection: socket.socket, size: int) -> bytes | None:
    buffer = bytearray(size)
    view, got = memoryview(buffer), 0
    while got < size:
        try:
            count = connection.recv_into(view[got:])
        except ConnectionError:  # the pool went away mid-frame
            return None
        if count == 0:
            return None
        got += count
    return bytes(buffer)
