"""Small requests beside large ones (a script, not a test): the latency of single sections
while wing surfaces are computed on the same service.

Starts ``camber-service`` on a free loopback port with ``--workers`` workers, and keeps
``--clients`` keep-alive clients posting a 160-point NACA 4412 to ``/v1/camber`` back to
back. For ``--window`` seconds nothing else runs (idle), then ``--large`` clients each upload,
again and again, the generated wing as a binary STL of about 200,000 triangles to
``/v1/camber/surface`` at ``--stations`` stations (during). Prints the small requests' rate,
p50 and p99 in both windows and their ratio (the goal: p99 during within 3 times idle), and
what the large requests got (answers, refusals, seconds each).

    python bench/isolation.py [--workers 2] [--clients 2] [--large 3] [--stations 50]
"""

from __future__ import annotations

import argparse
import asyncio
import sys
import time
from collections import Counter
from pathlib import Path
from urllib.parse import urlsplit

import httpx
import numpy as np
import orjson
import uvloop

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
import camberline
from bench.load import http_post, read_response
from support.server import camber_service
from support.wings import Wing


async def small_clients(url: str, clients: int, until: float) -> list[float]:
    """Latencies of back-to-back single sections from ``clients`` connections until
    ``until`` (:func:`time.perf_counter`)."""
    parts = urlsplit(url)
    request = http_post(url, "/v1/camber",
                        orjson.dumps({"points": camberline.naca("4412", 160).tolist()}))
    latencies: list[float] = []

    async def one() -> None:
        reader, writer = await asyncio.open_connection(parts.hostname, parts.port)
        try:
            while (sent := time.perf_counter()) < until:
                writer.write(request)
                status, _ = await read_response(reader)
                if status == 200:
                    latencies.append(time.perf_counter() - sent)
        finally:
            writer.close()

    await asyncio.gather(*(one() for _ in range(clients)))
    return latencies


async def large_clients(url: str, clients: int, until: float, mesh: bytes, stations: int
                        ) -> tuple[Counter[str], list[float]]:
    """What the surface uploads got, and how long each took, from ``clients`` clients
    uploading again and again until ``until``."""
    outcomes: Counter[str] = Counter()
    seconds: list[float] = []
    options = orjson.dumps({"stations": stations, "span_axis": [0, 0, 1]}).decode()

    async def one(client: httpx.AsyncClient) -> None:
        while time.perf_counter() < until:
            started = time.perf_counter()
            response = await client.post("/v1/camber/surface",
                                         files={"file": ("wing.stl", mesh)},
                                         data={"options": options})
            seconds.append(time.perf_counter() - started)
            outcomes[str(response.status_code) if response.is_success
                     else f"{response.status_code} {response.json()['code']}"] += 1

    async with httpx.AsyncClient(base_url=url, timeout=300) as client:
        await asyncio.gather(*(one(client) for _ in range(clients)))
    return outcomes, seconds


def percentiles_ms(latencies: list[float]) -> tuple[float, float]:
    return (1e3 * float(np.percentile(latencies, 50)),
            1e3 * float(np.percentile(latencies, 99)))


async def measure(url: str, args: argparse.Namespace, mesh: bytes) -> None:
    start = time.perf_counter()
    idle = await small_clients(url, args.clients, start + args.window)
    during_until = time.perf_counter() + args.window
    during, (outcomes, seconds) = await asyncio.gather(
        small_clients(url, args.clients, during_until),
        large_clients(url, args.large, during_until, mesh, args.stations))
    print(f"{'small requests':<24}{'req/s':>8}{'p50 ms':>9}{'p99 ms':>9}")
    for name, latencies in (("idle", idle), (f"beside {args.large} surfaces", during)):
        p50, p99 = percentiles_ms(latencies)
        print(f"{name:<24}{len(latencies) / args.window:>8.1f}{p50:>9.1f}{p99:>9.1f}")
    ratio = percentiles_ms(during)[1] / percentiles_ms(idle)[1]
    print(f"p99 during / p99 idle: {ratio:.2f} (goal: 3 or less)")
    print(f"surfaces: {dict(outcomes)}; {np.median(seconds):.2f} s each at the median "
          f"(the last ones finish after the window)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--clients", type=int, default=2, help="small clients (default 2)")
    parser.add_argument("--large", type=int, default=3, help="surface clients (default 3)")
    parser.add_argument("--stations", type=int, default=50)
    parser.add_argument("--window", type=float, default=10.0, help="seconds (default 10)")
    args = parser.parse_args()
    mesh = Wing(n_chord=500, n_sections=100).mesh().export(file_type="stl")  # as surface_bench
    print(f"wing: {len(mesh) / 1e6:.1f} MB of binary STL, {args.stations} stations; "
          f"{args.workers} workers")
    with camber_service("--workers", str(args.workers)) as server:
        uvloop.run(measure(server.url, args, mesh))


if __name__ == "__main__":
    main()
