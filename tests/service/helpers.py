"""Shared test helpers: an in-process app with its lifespan, a real server on a free port,
and reference sections."""

from __future__ import annotations

import asyncio
import json
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time
from collections.abc import AsyncIterator, Iterator
from contextlib import asynccontextmanager, contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any

import httpx
from fastapi import FastAPI

import core
from service.app import create_app
from service.errors import PROBLEM_JSON
from service.pool import ComputePool
from service.settings import Settings

# Heat-method distance field on a fine grid: tens of seconds of one C call, for tests that
# need a computation still running when they act (kill, time out, disconnect).
SLOW_OPTIONS: dict[str, Any] = {"method": "heat", "resolution": 2048}


def naca_points(code: str = "4412", n: int = 160) -> list[list[float]]:
    """A NACA section, Selig order, as JSON-able coordinates."""
    return core.naca(code, n).tolist()


@asynccontextmanager
async def serve(**settings: Any) -> AsyncIterator[tuple[FastAPI, httpx.AsyncClient]]:
    """The app with ``settings`` overrides, started (pool up) and a client talking to it."""
    app = create_app(Settings(**settings))
    transport = httpx.ASGITransport(app=app)
    async with (
        app.router.lifespan_context(app),
        httpx.AsyncClient(transport=transport, base_url="http://test", timeout=60) as client,
    ):
        yield app, client


def problem(response: httpx.Response, status: int, code: str) -> dict[str, Any]:
    """Assert ``response`` is an RFC 9457 problem with ``status`` and ``code``; return it."""
    assert response.status_code == status, response.text
    assert response.headers["content-type"] == PROBLEM_JSON
    body = response.json()
    assert body["status"] == status
    assert body["code"] == code
    assert body["type"] == f"urn:camberline:problem:{code}"
    assert body["title"] and body["detail"]
    return body


def _stat_fields(pid: int) -> list[str]:
    # /proc/PID/stat after the command name, which may itself hold spaces and parentheses.
    return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()


def process_state(pid: int) -> str:
    """One-letter scheduler state of ``pid`` (R running, S sleeping, ...)."""
    return _stat_fields(pid)[0]


def page_faults(pid: int) -> int:
    """Minor page faults of process ``pid`` so far."""
    return int(_stat_fields(pid)[7])


def alive(pid: int) -> bool:
    """Whether ``pid`` exists and is not a zombie."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return process_state(pid) != "Z"


def _pid_after(seconds: float) -> int:
    time.sleep(seconds)
    return os.getpid()


async def worker_pids(pool: ComputePool, within_s: float = 10.0) -> list[int]:
    """Process ids of every worker: one task on each at once, each holding its worker long
    enough for the others to be handed theirs; asked again while a worker is being replaced
    (one worker then answers twice)."""
    deadline = time.monotonic() + within_s
    async with pool.reserve(pool.workers):
        while True:
            pids = await asyncio.gather(
                *(pool.call(_pid_after, 0.05) for _ in range(pool.workers)))
            if len(set(pids)) == pool.workers or time.monotonic() > deadline:
                return list(pids)


def descendants(pid: int) -> set[int]:
    """Every live process below ``pid``."""
    found: set[int] = set()
    todo = [pid]
    while todo:
        parent = todo.pop()
        for task in Path(f"/proc/{parent}/task").iterdir():
            children = {int(c) for c in (task / "children").read_text().split()}
            todo.extend(children - found)
            found |= children
    return found


COMMAND = str(Path(sys.executable).with_name("camber-service"))
"""The installed ``camber-service`` script, beside this interpreter (an unactivated venv)."""


def free_port() -> int:
    """A TCP port free on loopback right now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@dataclass
class Server:
    """A running ``camber-service`` subprocess."""

    url: str
    process: subprocess.Popen[str]
    log: IO[str]

    def output(self) -> str:
        """What the server wrote to stderr so far."""
        self.log.seek(0)
        return self.log.read()


@contextmanager
def camber_service(*args: str, env: dict[str, str] | None = None) -> Iterator[Server]:
    """Start ``camber-service`` on a free loopback port, wait until ready, stop it after."""
    port = free_port()
    with tempfile.TemporaryFile(mode="w+") as log:  # a pipe nobody reads could fill up
        process = subprocess.Popen(
            [COMMAND, "--port", str(port), *args], env={**os.environ, **(env or {})},
            stdout=subprocess.DEVNULL, stderr=log, text=True,
        )
        server = Server(f"http://127.0.0.1:{port}", process, log)
        try:
            _wait_ready(server)
            yield server
        finally:
            if process.poll() is None:
                process.send_signal(signal.SIGTERM)
                try:
                    process.wait(timeout=15)
                except subprocess.TimeoutExpired:
                    process.kill()
                    process.wait()


def _wait_ready(server: Server) -> None:
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline:
        assert server.process.poll() is None, server.output()
        try:
            if httpx.get(server.url + "/readyz", timeout=1).status_code == 200:
                return
        except httpx.TransportError:
            pass
        time.sleep(0.1)
    raise AssertionError("camber-service did not become ready in 30 s")


CAMBER = str(Path(sys.executable).with_name("camber"))


def camber(*args: str | Path) -> subprocess.CompletedProcess[str]:
    """Run the installed ``camber`` command."""
    return subprocess.run([CAMBER, *map(str, args)], capture_output=True, text=True,
                          timeout=120, check=False)


def result_lines(path: Path) -> dict[str, dict]:
    """The output's lines by file name (asserting each name appears once)."""
    parsed = [json.loads(line) for line in path.read_text().splitlines()]
    by_name = {line["file"]: line for line in parsed}
    assert len(by_name) == len(parsed)
    return by_name
