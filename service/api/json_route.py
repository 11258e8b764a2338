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

A large body (64 KiB or more) is decoded and validated here, with the garbage collector
paused, one body at a time and with the event loop given a turn between the steps, and
FastAPI is handed the validated model (which it takes as it is). A hostile body under
the size limit holds up to a million lists: left to FastAPI, the collector's young
collections rescan them all along its decode and its validation, which then take 2 to 3
times as long, and four such bodies at once would hold the loop (and every ``/healthz``)
for their whole sum.
"""

from __future__ import annotations

import asyncio
import gc
import json
from collections.abc import Callable, Coroutine, Iterator
from contextlib import contextmanager
from typing import Any

import orjson
from fastapi import Request, Response, params
from fastapi.exceptions import RequestValidationError
from fastapi.routing import APIRoute
from pydantic import BaseModel, ValidationError

from ..problems import UnsupportedMediaTypeError
from .openapi import MULTIPART
from .settings import BATCH_LIMIT_MAX

__all__ = ["LARGE_BODY_BYTES", "JSONRoute", "accepts", "body_error", "large_bodies"]

LARGE_BODY_BYTES = 1 << 16
"""A body this long takes a millisecond or more to decode."""
_TURN_S = 0.001
"""How long a large body's steps let the loop run between them: a timer rather than
``sleep(0)``, so that what comes ready meanwhile (a probe's request) runs before the next
step instead of after it."""
_MAX_STRINGS = 50 * BATCH_LIMIT_MAX
"""More JSON strings than any request of the contract holds (a section's keys and choices:
under 50), whose decode alone would hold the loop: 2 MB of them take 35 ms, and 15 more to
free."""
_JSON = "application/json"


def large_bodies() -> asyncio.Lock:
    """The lock under which an app decodes its large bodies one at a time (``app.state``)."""
    return asyncio.Lock()


@contextmanager
def _collector_paused() -> Iterator[None]:
    paused = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if paused:
            gc.enable()


def _decoded(body: bytes) -> Any:
    """``body`` decoded by orjson, or by the standard library where orjson refuses it."""
    try:
        return orjson.loads(body)
    except orjson.JSONDecodeError:
        return json.loads(body)  # its result, or its error as FastAPI maps it


class _Request(Request):
    async def json(self) -> Any:
        if not hasattr(self, "_json"):
            self._json = _decoded(await self.body())
        return self._json


async def _validated(request: _Request, model: type[BaseModel]) -> None:
    """Decode and validate a large body, and hand FastAPI the model; a body that does not
    decode is left to FastAPI, which answers it as it does.

    One body at a time, with the collector paused throughout and the loop given a turn
    between the decode, the validation and the release of what was decoded (each some tens
    of milliseconds for the worst body): a probe waits for one of them at most.
    """
    body = await request.body()
    # Two quotes a string, but for escaped ones (counted among them even where the backslash
    # is itself escaped: the count errs towards fewer strings, never refuses a valid body).
    if (strings := (body.count(b'"') - body.count(b'\\"')) // 2) > _MAX_STRINGS:
        raise RequestValidationError([{
            "type": "too_long", "loc": ("body",), "input": None,
            "msg": f"The body holds {strings} strings; no request holds over {_MAX_STRINGS}"}])
    async with request.app.state.large_bodies:
        await asyncio.sleep(_TURN_S)
        with _collector_paused():
            try:
                data = _decoded(body)
            except (ValueError, RecursionError):
                return
            await asyncio.sleep(_TURN_S)
            try:
                request._json = model.model_validate(data)
            except ValidationError as error:
                raise body_error(error) from None
            finally:
                await asyncio.sleep(_TURN_S)
                del data  # the lists go while the collector still sleeps
    await asyncio.sleep(_TURN_S)


def body_error(error: ValidationError) -> RequestValidationError:
    """A body model's validation ``error`` as FastAPI reports a body's: each location under
    ``body``.

    Examples
    --------
    >>> class Point(BaseModel):
    ...     x: float
    >>> try:
    ...     Point.model_validate({})
    ... except ValidationError as error:
    ...     print(body_error(error).errors()[0]["loc"])
    ('body', 'x')
    """
    return RequestValidationError([{**e, "loc": ("body", *e["loc"])} for e in error.errors()])


def accepts(expected: str, content_type: str | None) -> bool:
    """Whether a ``content_type`` header names the ``expected`` media type (any of
    ``application/json`` and ``application/*+json`` for JSON, as FastAPI reads it).

    Examples
    --------
    >>> accepts(MULTIPART, "Multipart/Form-Data; boundary=x"), accepts(MULTIPART, "text/plain")
    (True, False)
    >>> accepts("application/json", "application/merge-patch+json")
    True
    """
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
            MULTIPART if isinstance(self.body_field.field_info, params.Form) else _JSON)
        model = self.body_field.field_info.annotation if expected == _JSON else None
        assert model is None or issubclass(model, BaseModel)

        async def route_handler(request: Request) -> Response:
            content_type = request.headers.get("content-type")
            if expected is not None and not accepts(expected, content_type):
                raise UnsupportedMediaTypeError(f"this endpoint takes a body of {expected}")
            ours = _Request(request.scope, request.receive)
            if model is not None and len(await ours.body()) >= LARGE_BODY_BYTES:
                await _validated(ours, model)
            return await handler(ours)

        return route_handler
