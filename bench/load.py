"""Load benchmark of the camber service on loopback (not a test).

Starts ``camber-service`` on a free loopback port (or targets ``--url``, loopback only), POSTs
a 160-point NACA 4412 to ``/v1/camber`` from 1, 8 and 64 concurrent clients, and prints
requests/s, p50 and p99 latency, and the throughput as a fraction of the compute limit:
workers / median in-process ``camberline.extract_camber`` time (this process given the workers'
heap settings, so that the limit is as high as this process can make it).

The speed of a shared VM drifts by tens of per cent within seconds, so a limit measured once
before a level says little about the level. Each level alternates short load windows with
short samplings of the in-process compute time, and both the rate and the limit are taken
over the same windows.

    .venv/bin/python bench/load.py [--url http://127.0.0.1:8000] [--duration 12]
"""

from __future__ import annotations

import argparse
import asyncio
import ipaddress
import statistics
import sys
import time
from collections.abc import Iterator, Sequence
from contextlib import contextmanager, nullcontext
from dataclasses import dataclass, field
from pathlib import Path
from urllib.parse import urlsplit

import numpy as np
import orjson
import uvloop

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
import camberline
from camberline.service.compute.heap import keep_heap
from support.server import camber_service


@dataclass
class Level:
    """What the clients of one concurrency level saw, over all its windows."""

    concurrency: int
    elapsed_s: float = 0.0  # load windows only
    latencies_s: list[float] = field(default_factory=list)  # requests answered 200 in time
    compute_s: list[float] = field(default_factory=list)  # in-process samples between windows
    rejected: int = 0  # 503: overloaded or worker lost
    failed: int = 0  # any other status or transport error

    def percentile_ms(self, q: float) -> float:
        return 1e3 * float(np.percentile(self.latencies_s, q)) if self.latencies_s else np.nan

    @property
    def rate(self) -> float:
        return len(self.latencies_s) / self.elapsed_s

    @property
    def compute_median_s(self) -> float:
        return statistics.median(self.compute_s)

    def limit(self, workers: int) -> float:
        return workers / self.compute_median_s


def compute_times_s(points: np.ndarray, budget_s: float) -> list[float]:
    """Wall times of calls of ``camberline.extract_camber`` in this process, for ``budget_s``."""
    times: list[float] = []
    until = time.perf_counter() + budget_s
    while (started := time.perf_counter()) < until or not times:
        camberline.extract_camber(points)
        times.append(time.perf_counter() - started)
    return times


def loopback(url: str) -> str:
    """``url`` if its host is a loopback address; refuse anything else."""
    host = urlsplit(url).hostname or ""
    if host != "localhost":
        try:
            if ipaddress.ip_address(host).is_loopback:
                return url.rstrip("/")
        except ValueError:
            pass
        raise SystemExit(f"refusing {url}: this benchmark only targets loopback")
    return url.rstrip("/")


@contextmanager
def local_server(workers: int, queue: int) -> Iterator[str]:
    """A ``camber-service`` subprocess on a free loopback port; yields its URL."""
    with camber_service("--workers", str(workers), env={"CAMBER_QUEUE": str(queue)}) as server:
        yield server.url


def http_post(url: str, path: str, body: bytes) -> bytes:
    """One keep-alive HTTP/1.1 POST request, encoded once and sent as is by every client."""
    host = urlsplit(url).netloc
    head = (f"POST {path} HTTP/1.1\r\nHost: {host}\r\nContent-Type: application/json\r\n"
            f"Content-Length: {len(body)}\r\nConnection: keep-alive\r\n\r\n")
    return head.encode("ascii") + body


async def read_response(reader: asyncio.StreamReader) -> tuple[int, dict[str, str]]:
    """Status and headers of one response; its body is read and dropped."""
    head = await reader.readuntil(b"\r\n\r\n")
    status_line, *lines = head.decode("latin-1").split("\r\n")
    headers = dict(line.lower().split(": ", 1) for line in lines if ": " in line)
    await reader.readexactly(int(headers.get("content-length", "0")))
    return int(status_line.split()[1]), headers


async def run_window(url: str, request: bytes, level: Level, duration_s: float) -> None:
    """``level.concurrency`` clients, each on its own keep-alive connection, posting back to
    back for ``duration_s``; only the answers that arrive within it count, so the rate is
    the steady one, without the drain of the last requests.

    A minimal client on raw streams: the load generator shares the machine with the server,
    and a full HTTP client library would take a good part of a core from it.
    """
    parts = urlsplit(url)
    connections = await asyncio.gather(*(
        asyncio.open_connection(parts.hostname, parts.port) for _ in range(level.concurrency)))
    started = time.perf_counter()
    deadline = started + duration_s

    async def one_client(reader: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
        try:
            while (sent := time.perf_counter()) < deadline:
                writer.write(request)
                try:
                    status, headers = await read_response(reader)
                except (asyncio.IncompleteReadError, ConnectionError):
                    level.failed += 1
                    return
                answered = time.perf_counter()
                if status == 200:
                    if answered <= deadline:
                        level.latencies_s.append(answered - sent)
                elif status == 503:
                    level.rejected += 1
                    # Honour Retry-After, but never past the end of this window.
                    wait = float(headers.get("retry-after", "1"))
                    await asyncio.sleep(max(0.0, min(wait, deadline - time.perf_counter())))
                else:
                    level.failed += 1
        finally:
            writer.close()

    await asyncio.gather(*(one_client(*connection) for connection in connections))
    level.elapsed_s += duration_s


async def run_level(url: str, request: bytes, points: np.ndarray, concurrency: int,
                    duration_s: float, window_s: float, sample_s: float) -> Level:
    """Load windows of ``window_s`` until ``duration_s`` of load, each one between two
    ``sample_s`` of in-process compute timings (the server idle meanwhile)."""
    level = Level(concurrency)
    level.compute_s += compute_times_s(points, sample_s)
    while level.elapsed_s < duration_s - 1e-9:
        await run_window(url, request, level, min(window_s, duration_s - level.elapsed_s))
        level.compute_s += compute_times_s(points, sample_s)
    return level


def main(argv: Sequence[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--url", help="target this loopback server instead of starting one")
    parser.add_argument("--workers", type=int, default=2,
                        help="pool size of the started server, and the cores of the compute "
                        "limit (default 2)")
    parser.add_argument("--duration", type=float, default=12.0,
                        help="seconds of load per concurrency level (default 12)")
    parser.add_argument("--window", type=float, default=1.0,
                        help="seconds per load window (default 1)")
    parser.add_argument("--concurrency", type=int, nargs="+", default=[1, 8, 64])
    parser.add_argument("--sample", type=float, default=0.4,
                        help="seconds of in-process compute timings between windows "
                        "(default 0.4)")
    args = parser.parse_args(argv)
    if not 0 < args.duration <= 600 or not 0 < args.window <= args.duration:
        parser.error("need 0 < --window <= --duration <= 600 seconds")
    if not 0 < args.sample <= 60:
        parser.error("--sample must be in (0, 60] seconds")

    points = camberline.naca("4412", 160)
    body = orjson.dumps({"points": points.tolist()})
    # The in-process reference gets the workers' allocator settings: the limit is then the
    # fastest this process computes, never one inflated by page faults.
    keep_heap()
    camberline.extract_camber(points)  # warm-up: imports, caches
    server = (local_server(args.workers, max(args.concurrency)) if args.url is None
              else nullcontext(loopback(args.url)))
    with server as url:
        print(f"target {url}; per level {args.duration:g} s of load in {args.window:g} s "
              f"windows between {args.sample:g} s of in-process compute timings; limit = "
              f"{args.workers} cores / their median")
        print(f"{'clients':>7} {'req/s':>8} {'p50 ms':>8} {'p99 ms':>8} {'compute':>8} "
              f"{'limit':>7} {'of limit':>9} {'503s':>6} {'errors':>6}")
        request = http_post(url, "/v1/camber", body)
        for concurrency in args.concurrency:
            level = uvloop.run(run_level(url, request, points, concurrency, args.duration,
                                         args.window, args.sample))
            limit = level.limit(args.workers)
            print(f"{concurrency:>7} {level.rate:>8.1f} {level.percentile_ms(50):>8.1f} "
                  f"{level.percentile_ms(99):>8.1f} "
                  f"{1e3 * level.compute_median_s:>8.2f} {limit:>7.1f} "
                  f"{level.rate / limit:>9.0%} {level.rejected:>6} {level.failed:>6}")
        print("goal at 8 clients: 80 % of the limit or more, p99 within 1.5 times p50")


if __name__ == "__main__":
    main()
