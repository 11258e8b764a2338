"""Routes whose JSON request bodies are decoded by orjson.

The standard library's decoder takes ~0.1 ms for the few kilobytes of numbers of a typical
section, a good part of what the one server process spends on a request; orjson takes a
fraction of that. A body orjson refuses (a NaN, an exponent past the float range, nesting
beyond its depth limit, text that is not UTF-8) is decoded again by the standard library, so
that every answer stays what FastAPI gives: a NaN is a field error at its point, say, not a
syntax error. The one difference left: an integer past 64 bits arrives as the nearest float,
which no field of the contract can tell apart (coordinates are floats, the integers are
bounded far below).
"""

from __future__ import annotations

import json
from collections.abc import Callable, Coroutine
from typing import Any

import orjson
from fastapi import Request, Response
from fastapi.routing import APIRoute

__all__ = ["JSONRoute"]


class _Request(Request):
    async def json(self) -> Any:
        if not hasattr(self, "_json"):
            body = await self.body()
            try:
                self._json = orjson.loads(body)
            except orjson.JSONDecodeError:
                self._json = json.loads(body)  # its result, or its error as FastAPI maps it
        return self._json


class JSONRoute(APIRoute):
    """An :class:`~fastapi.routing.APIRoute` handing its endpoint a request that decodes
    JSON with orjson first."""

    def get_route_handler(self) -> Callable[[Request], Coroutine[Any, Any, Response]]:
        handler = super().get_route_handler()

        async def route_handler(request: Request) -> Response:
            return await handler(_Request(request.scope, request.receive))

        return route_handler
