"""Routes that take a body only of their own media type, and decode JSON with orjson.

A body of another media type, or of none, is refused with 415 ``unsupported_media_type``
before it is read (FastAPI would read a ``text/plain`` body and answer that it is no object).

The standard library's decoder takes ~0.1 ms for the few kilobytes of numbers of a typical
section, a good part of what the one server process spends on a request; orjson takes a
fraction of that. A body orjson refuses (a NaN, an exponent past the float range, nesting
beyond its depth limit, text that is not UTF-8) is decoded again by the standard library, so
that every answer stays what FastAPI gives: a NaN is a field error at its point, say, not a
syntax error. The one difference left: an integer past 64 bits arrives as the nearest float,
which no field of the contract can tell apart (coordinates are floats, the integers are
bounded far below).

Decoding a hostile body under the size limit makes up to a million lists: with the garbage
collector on, its young collections rescan them all along and the decode takes 2 to 3 times
as long (80 ms instead of 25 for 2 MB of empty points), all of it on the event loop. The
collector is paused for the decode, and the loop is given a turn between a large body's
decode and its validation.
"""

from __future__ import annotations

import asyncio
import gc
import json
from collections.abc import Callable, Coroutine
from typing import Any

import orjson
from fastapi import Request, Response, params
from fastapi.routing import APIRoute

from ..problems import UnsupportedMediaTypeError

__all__ = ["JSONRoute"]

_LARGE_BODY_BYTES = 1 << 16
"""A body this long or longer takes a millisecond or more to decode."""
_JSON, _FORM = "application/json", "multipart/form-data"


def _decoded(body: bytes) -> Any:
    """``body`` decoded by orjson, or by the standard library where orjson refuses it; the
    garbage collector paused meanwhile."""
    paused = gc.isenabled()
    gc.disable()
    try:
        try:
            return orjson.loads(body)
        except orjson.JSONDecodeError:
            return json.loads(body)  # its result, or its error as FastAPI maps it
    finally:
        if paused:
            gc.enable()


class _Request(Request):
    async def json(self) -> Any:
        if not hasattr(self, "_json"):
            body = await self.body()
            self._json = _decoded(body)
            if len(body) >= _LARGE_BODY_BYTES:
                await asyncio.sleep(0)  # what waits (a probe) runs before the validation
        return self._json


def _accepts(expected: str, content_type: str | None) -> bool:
    media_type = (content_type or "").split(";", 1)[0].strip().lower()
    if expected == _JSON:  # as FastAPI reads JSON: application/json, application/*+json
        return media_type == _JSON or (media_type.startswith("application/")
                                       and media_type.endswith("+json"))
    return media_type == expected


class JSONRoute(APIRoute):
    """An :class:`~fastapi.routing.APIRoute` whose body must be of its media type (JSON, or
    ``multipart/form-data`` for a form), and whose JSON is decoded with orjson first."""

    def get_route_handler(self) -> Callable[[Request], Coroutine[Any, Any, Response]]:
        handler = super().get_route_handler()
        expected = None if self.body_field is None else (
            _FORM if isinstance(self.body_field.field_info, params.Form) else _JSON)

        async def route_handler(request: Request) -> Response:
            content_type = request.headers.get("content-type")
            if expected is not None and not _accepts(expected, content_type):
                raise UnsupportedMediaTypeError(f"this endpoint takes a body of {expected}")
            return await handler(_Request(request.scope, request.receive))

        return route_handler
