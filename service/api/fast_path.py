"""``POST /v1/camber`` answered without the framework's routing: the service's hot endpoint.

Each request of it costs the one server process as much again in the framework's routing,
dependency solving and exception layers as in its own work (decoding, validating, handing
the section to the pool). This middleware, the app's innermost, answers the common request
itself (a JSON body under 64 KiB that decodes) with the route's own pieces: the contract's
model validates it, the route's refusals and problem documents answer it, the same pool
task computes it. Anything else (another path, method or media type, a large body, a body
that does not decode) goes on to the app as it came, its body handed on unread by it, so the
route answers it as it always does; a test holds the two answers alike.
"""

from __future__ import annotations

from typing import Any

import orjson
from pydantic import ValidationError
from starlette.requests import Request
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from ..compute.task import compute_json
from ..problems import FAILURES
from .errors import error_response
from .json_route import LARGE_BODY_BYTES, accepts, body_error
from .routes import CAMBER_PATH, unless_disconnected
from .schemas import CamberRequest, invalid_request

__all__ = ["CamberFastPath"]

_JSON = "application/json"
_HEADERS = [(b"content-type", _JSON.encode())]


class CamberFastPath:
    """Answer ``POST`` :data:`~.routes.CAMBER_PATH` with a small JSON body; pass anything
    else on to ``app``."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if (scope["type"] != "http" or scope["path"] != CAMBER_PATH
                or scope["method"] != "POST" or not accepts(_JSON, _content_type(scope))):
            await self.app(scope, receive, send)
            return
        messages, body = await _body(receive)
        data = _decoded(body) if len(body) < LARGE_BODY_BYTES else None
        if data is None:  # the route's own decoding and its answers, for the rare body
            await self.app(scope, _replay(messages, receive), send)
            return
        await _answer(scope, receive, send, data)


async def _answer(scope: Scope, receive: Receive, send: Send, data: Any) -> None:
    """The route's answer to a decoded body."""
    app = scope["app"]
    try:
        try:
            request = CamberRequest.model_validate(data, from_attributes=True)  # as FastAPI does
        except ValidationError as error:
            raise invalid_request(body_error(error).errors()) from None
        answer = await unless_disconnected(Request(scope, receive), app.state.pool.run(
            compute_json, request.to_section(), app.state.limits))
    except FAILURES as error:
        await error_response(error)(scope, receive, send)
        return
    await send({"type": "http.response.start", "status": 200,
                "headers": [*_HEADERS, (b"content-length", str(len(answer)).encode())]})
    await send({"type": "http.response.body", "body": answer})


def _content_type(scope: Scope) -> str | None:
    for name, value in scope["headers"]:
        if name == b"content-type":
            return value.decode("latin-1")
    return None


async def _body(receive: Receive) -> tuple[list[Message], bytes]:
    """The request's messages up to its body's end, and the body."""
    messages = [await receive()]
    while messages[-1].get("more_body", False):
        messages.append(await receive())
    return messages, b"".join(message.get("body", b"") for message in messages)


def _decoded(body: bytes) -> Any:
    """The body decoded, or None where orjson refuses it (the route decodes it again, with the
    standard library's decoder and its errors)."""
    try:
        return orjson.loads(body)
    except orjson.JSONDecodeError:
        return None


def _replay(messages: list[Message], receive: Receive) -> Receive:
    """``receive``, after the messages already read."""
    queue = list(messages)

    async def replayed() -> Message:
        return queue.pop(0) if queue else await receive()

    return replayed
