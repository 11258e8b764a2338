"""``camber batch --url``: the files of a batch sent to a running service, a few at a time.

Each file is one ``POST /v1/camber`` with its text. A 503 (overloaded, worker lost) is tried
again after its ``Retry-After``, a failed connection after a second, a bounded number of
times; any other answer, result or problem, is recorded as the service gave it.
"""

from __future__ import annotations

import asyncio
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import httpx
import orjson

from ..api.errors import PROBLEM_JSON
from ..api.schemas import CamberOptions
from .batch import Outcome

__all__ = ["fan_out", "retry_after"]

RECONNECT_S = 1.0
"""Wait before trying again after a failed connection (a pod restarting, say)."""


def retry_after(response: httpx.Response) -> float:
    """Seconds to wait before retrying ``response``: its ``Retry-After``, 1 s if it has none
    in seconds."""
    try:
        return max(0.0, float(response.headers.get("retry-after", "1")))
    except ValueError:  # an HTTP date: this service never sends one
        return 1.0


async def fan_out(files: Sequence[Path], options: CamberOptions, url: str, *,
                  concurrency: int, retries: int, record: Callable[[Outcome], None]) -> None:
    """Send ``files`` to the service at ``url``, ``concurrency`` requests at a time, and
    ``record`` each outcome as it comes.

    Raises
    ------
    httpx.TransportError
        The service could not be reached ``retries + 1`` times for one file. The outcomes
        recorded until then stand: a resumed run goes on from there.
    """
    sent_options = options.model_dump(mode="json", exclude_defaults=True)
    limits = httpx.Limits(max_connections=concurrency)
    async with httpx.AsyncClient(base_url=url, timeout=60, limits=limits) as client:
        queue = iter(files)  # shared: each lane takes the next file

        async def lane() -> None:
            for path in queue:
                record(await _send(client, path, sent_options, retries))

        await asyncio.gather(*(lane() for _ in range(concurrency)))


async def _send(client: httpx.AsyncClient, path: Path, options: dict[str, Any],
                retries: int) -> Outcome:
    body: dict[str, Any] = {"dat": path.read_bytes().decode("utf-8", errors="replace")}
    if options:
        body["options"] = options
    attempt = 0
    while True:
        try:
            response = await client.post("/v1/camber", json=body)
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
        return Outcome(True, orjson.dumps({"file": name, "result": response.json()}).decode())
    if response.headers.get("content-type", "").startswith(PROBLEM_JSON):
        problem = response.json()
    else:  # a proxy's error page, say
        problem = {"code": "unexpected_response",
                   "detail": f"HTTP {response.status_code} {response.reason_phrase}"}
    return Outcome(False, orjson.dumps({"file": name, "error": problem}).decode())
