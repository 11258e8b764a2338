"""``camber batch --url``: the files of a batch sent to a running service, a few at a time.

Each file is one ``POST /v1/camber`` with its text. A 503 (overloaded, worker lost) is tried
again after its ``Retry-After``, a failed connection after a second, a bounded number of
times; any other answer, result or problem, is recorded as the service gave it.
"""

from __future__ import annotations

import asyncio
import dataclasses
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import httpx
import orjson

import camberline

from ..compute.task import Options
from ..problems import PROBLEM_JSON, problem_document
from .batch import Outcome, error_line, result_line

__all__ = ["UNEXPECTED_RESPONSE", "fan_out", "retry_after", "sent_options"]

RECONNECT_S = 1.0
"""Wait before trying again after a failed connection (a pod restarting, say)."""
UNEXPECTED_RESPONSE = "unexpected_response"
"""The code of an answer that is neither a result nor a problem document."""


def retry_after(response: httpx.Response) -> float:
    """Seconds to wait before retrying ``response``: its ``Retry-After``, 1 s if it has none
    in seconds."""
    try:
        return max(0.0, float(response.headers.get("retry-after", "1")))
    except ValueError:  # an HTTP date: this service never sends one
        return 1.0


def sent_options(options: Options) -> dict[str, Any]:
    """The ``options`` object of a request for ``options``: the fields that differ from their
    defaults, the extraction's among them.

    Examples
    --------
    >>> from camberline import ImageKind
    >>> sent_options(Options(camberline.Options(resolution=200), images={ImageKind.RIDGE}))
    {'resolution': 200, 'images': {<ImageKind.RIDGE: 'ridge'>}}
    """
    return dict((*_changed(options.extraction), *_changed(options)))


def _changed(options: Any) -> list[tuple[str, Any]]:
    # (The extraction itself has a default factory, no default: it is never listed.)
    return [(field.name, getattr(options, field.name)) for field in dataclasses.fields(options)
            if field.default is not dataclasses.MISSING
            and getattr(options, field.name) != field.default]


async def fan_out(files: Sequence[Path], options: Options, url: str, *,
                  concurrency: int, retries: int, record: Callable[[Outcome], None]) -> None:
    """Send ``files`` to the service at ``url``, ``concurrency`` requests at a time, and
    ``record`` each outcome as it comes.

    Raises
    ------
    httpx.TransportError
        The service could not be reached ``retries + 1`` times for one file. The outcomes
        recorded until then stand: a resumed run goes on from there.
    """
    sent = sent_options(options)
    limits = httpx.Limits(max_connections=concurrency)
    async with httpx.AsyncClient(base_url=url, timeout=60, limits=limits) as client:
        queue = iter(files)  # shared: each lane takes the next file

        async def lane() -> None:
            for path in queue:
                record(await _send(client, path, sent, retries))

        await asyncio.gather(*(lane() for _ in range(concurrency)))


async def _send(client: httpx.AsyncClient, path: Path, options: dict[str, Any],
                retries: int) -> Outcome:
    body: dict[str, Any] = {"dat": camberline.decode_text(path.read_bytes())}
    if options:
        body["options"] = options
    # orjson writes the enums as their values; sets (the images) as lists.
    content = orjson.dumps(body, default=sorted)
    attempt = 0
    while True:
        try:
            response = await client.post("/v1/camber", content=content,
                                         headers={"content-type": "application/json"})
        except httpx.TransportError:
            if attempt == retries:
                raise
            wait = RECONNECT_S
        else:
            if response.status_code != 503 or attempt == retries:
                return _outcome(path.name, response)
            wait = retry_after(response)
        attempt += 1
        await asyncio.sleep(wait)


def _outcome(name: str, response: httpx.Response) -> Outcome:
    if response.status_code == 200:
        # Encoded again rather than spliced: one line whatever the spacing it came with.
        return result_line(name, orjson.dumps(response.json()))
    if response.headers.get("content-type", "").startswith(PROBLEM_JSON):
        return error_line(name, response.json())
    # A proxy's error page, say: a problem of this client's own.
    return error_line(name, problem_document(
        UNEXPECTED_RESPONSE, response.status_code, "Unexpected response",
        f"HTTP {response.status_code} {response.reason_phrase}"))
