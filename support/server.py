"""A real ``camber-service`` on a free loopback port, for the tests and the benchmarks."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import tempfile
import time
from collections import Counter
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import IO

import httpx
from prometheus_client.parser import text_string_to_metric_families

__all__ = ["COMMAND", "Server", "camber_service", "free_port", "metric_counts",
           "refused_total", "requests_total"]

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


def metric_counts(url: str, name: str, *labels: str, timeout: float = 5.0
                  ) -> Counter[tuple[str, ...]]:
    """The server's counter ``name`` (its ``_total`` samples) from ``/metrics``, by the
    values of ``labels``."""
    found: Counter[tuple[str, ...]] = Counter()
    text = httpx.get(url + "/metrics", timeout=timeout).text
    for family in text_string_to_metric_families(text):
        for sample in family.samples:
            if sample.name == name:
                found[tuple(sample.labels[label] for label in labels)] += int(sample.value)
    return found


def requests_total(url: str) -> Counter[tuple[str, ...]]:
    """The server's ``camber_http_requests_total`` by method, route and status."""
    return metric_counts(url, "camber_http_requests_total", "method", "route", "status")


def refused_total(url: str) -> Counter[str]:
    """The server's ``camber_http_refused_total`` by code."""
    counts = metric_counts(url, "camber_http_refused_total", "code")
    return Counter({code: count for (code,), count in counts.items()})
