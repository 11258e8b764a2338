"""Load and fault scenarios against a real ``camber-service`` on loopback.

Each scenario starts its own server, drives bounded request loops at it, injects one fault
and returns the :class:`Figures` it measured. ``tests/service/test_faults.py`` asserts on
them; ``bench/reliability.py`` prints them (with a longer overload).
"""

from __future__ import annotations

import asyncio
import contextlib
import signal
import socket
import struct
import subprocess
import sys
import threading
import time
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import httpx
import psutil

from .processes import alive, descendants
from .sections import ADMIT_ALL, SLOW_OPTIONS, naca_points
from .server import camber_service, metric_counts

__all__ = [
    "Figures", "HealthProbe", "Tally", "client_vanishing", "hammer", "killed_worker",
    "overload", "probe_forever", "rss_bytes", "sigterm_under_load", "task_over_time_limit",
    "wait_for_workers", "workers",
]

QUICK = {"points": naca_points()}
"""A few milliseconds of compute."""
MEDIUM = {"points": naca_points(), "options": {"resolution": 512}}
"""About 20 ms of compute: load that keeps the workers, not the event loop, busy."""
SECOND = {"points": naca_points(), "options": {"method": "heat", "resolution": 768}}
"""About 0.7 s of compute: still running when the scenario acts."""
SLOW = {"points": naca_points(), "options": SLOW_OPTIONS}
"""Tens of seconds of compute."""
RECOVERY_LIMIT_S = 5.0
"""Longest wait for the service to be whole again after a fault."""


@dataclass
class Tally:
    """What the clients saw: answers by status and problem code, and failures to get one."""

    answers: Counter[tuple[int, str | None]] = field(default_factory=Counter)
    retry_after: Counter[int] = field(default_factory=Counter)
    """Answers carrying ``Retry-After``, by status."""
    transport_errors: int = 0

    @property
    def sent(self) -> int:
        return self.answers.total() + self.transport_errors

    def count(self, status: int) -> int:
        """Answers with ``status``, whatever their code."""
        return sum(n for (s, _), n in self.answers.items() if s == status)

    def record(self, response: httpx.Response) -> httpx.Response:
        """Count ``response`` under its status and code (None for a success); return it."""
        code = response.json().get("code") if response.status_code >= 400 else None
        self.answers[response.status_code, code] += 1
        if "retry-after" in response.headers:
            self.retry_after[response.status_code] += 1
        return response


@dataclass
class Figures:
    """What one scenario measured."""

    tally: Tally
    fault_failures: int
    """Answers that failed because of the injected fault."""
    recovery_s: float
    """From the fault to the service whole again (0 where nothing had to recover)."""
    peak_rss: int
    """Largest resident memory of the server and its processes seen, bytes."""
    healthz_max_s: float
    """Slowest ``/healthz`` answer while the scenario ran."""
    extra: dict[str, float] = field(default_factory=dict)
    """Figures of this scenario only."""


async def hammer(url: str, body: dict[str, Any], clients: int, duration_s: float,
                 max_requests: int, tally: Tally | None = None,
                 retry_pause_s: float = 0.05) -> Tally:
    """``clients`` connections posting ``body`` to ``/v1/camber`` back to back.

    Bounded twice: no request starts after ``duration_s``, and at most ``max_requests`` are
    sent in all. A 503 is retried after ``retry_pause_s`` rather than the advised
    ``Retry-After``: impatient clients keep the service over its capacity all along.
    """
    tally = tally or Tally()
    deadline = time.monotonic() + duration_s
    budget = iter(range(max_requests))
    limits = httpx.Limits(max_connections=clients, max_keepalive_connections=clients)
    async with httpx.AsyncClient(base_url=url, limits=limits, timeout=60) as client:

        async def one_client() -> None:
            while time.monotonic() < deadline and next(budget, None) is not None:
                try:
                    response = tally.record(await client.post("/v1/camber", json=body))
                except httpx.TransportError:
                    tally.transport_errors += 1
                    continue
                if response.status_code == 503:
                    await asyncio.sleep(retry_pause_s)

        await asyncio.gather(*(one_client() for _ in range(clients)))
    return tally


class HealthProbe:
    """``GET /healthz`` every ``interval_s`` on a connection of its own, from a process of its
    own (a thread would share this process's interpreter lock, and count this process's own
    pauses as the server's), noting each answer's latency and the server's peak memory. A
    context manager; at most ``max_probes`` probes."""

    def __init__(self, url: str, server_pid: int, interval_s: float = 0.05,
                 max_probes: int = 2000) -> None:
        self.url = url
        self.server_pid = server_pid
        self.interval_s = interval_s
        self.max_probes = max_probes
        self.latencies_s: list[float] = []
        self.failures = 0
        self.peak_rss = rss_bytes(server_pid)
        self._prober: subprocess.Popen[str] | None = None
        self._thread = threading.Thread(target=self._read, daemon=True)
        self._answered = threading.Event()

    def __enter__(self) -> HealthProbe:
        self._prober = subprocess.Popen(
            [sys.executable, "-c", "from support.stress import probe_forever; probe_forever()",
             self.url, str(self.interval_s), str(self.max_probes)],
            cwd=Path(__file__).resolve().parents[1], stdin=subprocess.PIPE,
            stdout=subprocess.PIPE, text=True)
        self._thread.start()
        return self

    def __exit__(self, *_: object) -> None:
        assert self._prober is not None and self._prober.stdin is not None
        self._prober.stdin.close()  # its signal to stop
        try:
            self._prober.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self._prober.kill()
            self._prober.wait()
        self._thread.join(timeout=10)

    @property
    def max_latency_s(self) -> float:
        return max(self.latencies_s, default=float("nan"))

    def wait_first(self, timeout_s: float) -> bool:
        """Wait for the first answered probe (its connection is then open); whether one came
        within ``timeout_s``."""
        return self._answered.wait(timeout_s)

    def _read(self) -> None:
        assert self._prober is not None and self._prober.stdout is not None
        for line in self._prober.stdout:
            if line.startswith("ok "):
                self.latencies_s.append(float(line.split()[1]))
                self._answered.set()
            else:
                self.failures += 1
            self.peak_rss = max(self.peak_rss, rss_bytes(self.server_pid))


def probe_forever() -> None:
    """A :class:`HealthProbe`'s process: ``url interval_s max_probes`` as arguments, one line
    per probe on stdout (``ok <seconds>`` or ``failed``), until stdin closes."""
    url, interval_s, max_probes = sys.argv[1], float(sys.argv[2]), int(sys.argv[3])
    stop = threading.Event()
    threading.Thread(target=lambda: (sys.stdin.read(), stop.set()), daemon=True).start()
    with httpx.Client(base_url=url, timeout=5) as client:
        for _ in range(max_probes):
            started = time.perf_counter()
            try:
                ok = client.get("/healthz").status_code == 200
            except httpx.TransportError:
                ok = False
            latency_s = time.perf_counter() - started
            print(f"ok {latency_s:.6f}" if ok else "failed", flush=True)
            if stop.wait(interval_s):
                return


def workers(server_pid: int) -> list[psutil.Process]:
    """The server's compute workers: the children of its fork server."""
    fork_servers = [child for child in psutil.Process(server_pid).children()
                    if "multiprocessing.forkserver" in " ".join(child.cmdline())]
    return [worker for fork_server in fork_servers for worker in fork_server.children()]


def busy_worker(server_pid: int, timeout_s: float = 10.0) -> psutil.Process:
    """The one worker on the CPU (a task running), waiting up to ``timeout_s`` for it."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        running = [w for w in workers(server_pid) if w.status() == psutil.STATUS_RUNNING]
        if len(running) == 1:
            return running[0]
        time.sleep(0.02)
    raise TimeoutError("no single worker became busy")


def wait_for_workers(server_pid: int, count: int, gone: int) -> float:
    """Seconds until the server has ``count`` live workers again, ``gone`` not among them.

    Raises
    ------
    TimeoutError
        Not so within :data:`RECOVERY_LIMIT_S`.
    """
    started = time.monotonic()
    while time.monotonic() - started < RECOVERY_LIMIT_S:
        pids = {w.pid for w in workers(server_pid) if w.status() != psutil.STATUS_ZOMBIE}
        if len(pids) == count and gone not in pids:
            return time.monotonic() - started
        time.sleep(0.01)
    raise TimeoutError(f"no {count} fresh workers within {RECOVERY_LIMIT_S} s")


def rss_bytes(server_pid: int) -> int:
    """Resident memory of the server and every process below it (shared pages counted in
    each process: an upper bound of what they hold together)."""
    try:
        server = psutil.Process(server_pid)
        processes = [server, *server.children(recursive=True)]
    except psutil.NoSuchProcess:
        return 0
    total = 0
    for process in processes:
        with contextlib.suppress(psutil.NoSuchProcess):  # a worker being replaced
            total += process.memory_info().rss
    return total


def restarts(url: str) -> Counter[str]:
    """``camber_worker_restarts_total`` by reason, from ``/metrics``."""
    counts = metric_counts(url, "camber_worker_restarts_total", "reason", timeout=10.0)
    return Counter({reason: count for (reason,), count in counts.items()})


async def killed_worker() -> Figures:
    """SIGKILL the worker computing a slow request while quick ones stream on the other.

    ``recovery_s`` runs until both workers are alive again, the killed one replaced; then
    two requests are sent at once, one per worker.
    """
    with camber_service("--workers", "2", env=ADMIT_ALL) as server:
        pid, tally = server.process.pid, Tally()
        with HealthProbe(server.url, pid) as probe:
            async with httpx.AsyncClient(base_url=server.url, timeout=60) as client:
                slow = asyncio.ensure_future(client.post("/v1/camber", json=SLOW))
                victim = await asyncio.to_thread(busy_worker, pid)
                quick = asyncio.ensure_future(hammer(server.url, QUICK, clients=2,
                                                     duration_s=3.0, max_requests=3000,
                                                     tally=tally))
                await asyncio.sleep(0.5)
                victim.send_signal(signal.SIGKILL)
                lost = tally.record(await slow)
                recovery_s = await asyncio.to_thread(wait_for_workers, pid, 2, victim.pid)
                await quick
                for answer in await asyncio.gather(
                        *(client.post("/v1/camber", json=SECOND) for _ in range(2))):
                    tally.record(answer)
        return Figures(tally, fault_failures=int(lost.status_code != 200),
                       recovery_s=recovery_s, peak_rss=probe.peak_rss,
                       healthz_max_s=probe.max_latency_s,
                       extra={"restarts_lost": restarts(server.url)["lost"]})


def task_over_time_limit() -> Figures:
    """A slow request on a server with a 1 s time limit; then a quick one."""
    with camber_service("--workers", "1",
                        env={"CAMBER_TASK_TIMEOUT_S": "1", **ADMIT_ALL}) as server:
        pid, tally = server.process.pid, Tally()
        with HealthProbe(server.url, pid) as probe:
            (before,) = workers(pid)
            started = time.monotonic()
            timed_out = tally.record(httpx.post(server.url + "/v1/camber", json=SLOW,
                                                timeout=30))
            elapsed_s = time.monotonic() - started
            recovery_s = wait_for_workers(pid, 1, before.pid)
            tally.record(httpx.post(server.url + "/v1/camber", json=QUICK, timeout=30))
        return Figures(tally, fault_failures=int(timed_out.status_code != 200),
                       recovery_s=recovery_s, peak_rss=probe.peak_rss,
                       healthz_max_s=probe.max_latency_s,
                       extra={"answered_after_s": elapsed_s,
                              "old_worker_alive": float(alive(before.pid)),
                              "restarts_timeout": restarts(server.url)["timeout"]})


async def overload(duration_s: float) -> Figures:
    """Twice the capacity for ``duration_s``: two workers and the default queue of four
    admit six requests at once; twelve impatient clients keep asking. Memory is compared
    after a one-second warm-up and at the end."""
    with camber_service("--workers", "2") as server:
        pid = server.process.pid
        await hammer(server.url, MEDIUM, clients=12, duration_s=1.0, max_requests=1000)
        start_rss = rss_bytes(pid)
        with HealthProbe(server.url, pid) as probe:
            tally = await hammer(server.url, MEDIUM, clients=12, duration_s=duration_s,
                                 max_requests=int(2000 * duration_s))
        end_rss = rss_bytes(pid)
        return Figures(tally, fault_failures=tally.sent - tally.count(200) - tally.count(503),
                       recovery_s=0.0, peak_rss=probe.peak_rss,
                       healthz_max_s=probe.max_latency_s,
                       extra={"start_rss": start_rss, "end_rss": end_rss,
                              "healthz_probes": len(probe.latencies_s),
                              "healthz_failures": probe.failures})


async def sigterm_under_load() -> Figures:
    """SIGTERM while two requests run and two wait in the queue.

    ``recovery_s`` is the shutdown: from the signal to the server's exit; ``orphans`` the
    processes below it still alive 5 s after that.
    """
    with camber_service("--workers", "2") as server:
        pid, tally = server.process.pid, Tally()
        below = descendants(pid)
        async with httpx.AsyncClient(base_url=server.url, timeout=60) as client:
            with HealthProbe(server.url, pid) as probe:
                in_flight = [asyncio.ensure_future(client.post("/v1/camber", json=SECOND))
                             for _ in range(4)]
                await asyncio.sleep(0.3)
            signalled = time.monotonic()
            server.process.send_signal(signal.SIGTERM)
            for answer in await asyncio.gather(*in_flight):
                tally.record(answer)
        exit_code = await asyncio.to_thread(server.process.wait, 15)
        shutdown_s = time.monotonic() - signalled
    deadline = time.monotonic() + 5
    while any(alive(p) for p in below) and time.monotonic() < deadline:
        await asyncio.sleep(0.05)
    return Figures(tally, fault_failures=tally.sent - tally.count(200), recovery_s=shutdown_s,
                   peak_rss=probe.peak_rss, healthz_max_s=probe.max_latency_s,
                   extra={"exit_code": exit_code, "processes_below": len(below),
                          "orphans": sum(alive(p) for p in below)})


def _raw_post(url: str, body: bytes, sent: int) -> socket.socket:
    """A connection that has sent the first ``sent`` bytes of a JSON POST of ``body``."""
    host, port = url.removeprefix("http://").split(":")
    sock = socket.create_connection((host, int(port)), timeout=5)
    head = (f"POST /v1/camber HTTP/1.1\r\nHost: {host}\r\nContent-Type: application/json\r\n"
            f"Content-Length: {len(body)}\r\n\r\n").encode()
    sock.sendall((head + body)[: len(head) + sent])
    return sock


def _reset(sock: socket.socket) -> None:
    """Close with a TCP reset, as a crashed client or a dropped network path does."""
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_LINGER, struct.pack("ii", 1, 0))
    sock.close()


def client_vanishing() -> Figures:
    """On one worker and no queue, a client resets its connection while its computation
    runs, then another halfway through sending its body; a quick request follows each.

    The first quick request waits until ``/metrics`` shows the computation cancelled (the
    reset and a request on another connection otherwise race to the event loop);
    ``recovery_s`` runs from the reset to that request's answer.
    """
    with camber_service("--workers", "1", env={"CAMBER_QUEUE": "0", **ADMIT_ALL}) as server:
        pid, tally = server.process.pid, Tally()
        body = httpx.Request("POST", server.url, json=SLOW).content
        with HealthProbe(server.url, pid) as probe, \
                httpx.Client(base_url=server.url, timeout=30) as client:
            sock = _raw_post(server.url, body, len(body))
            victim = busy_worker(pid)
            # Well into the computation: the pool has seen the task start, and counts the
            # worker it stops as a cancellation (a reset within milliseconds of the start
            # stops the worker all the same, but goes uncounted).
            time.sleep(0.5)
            _reset(sock)
            reset_at = time.monotonic()
            while not restarts(server.url)["cancelled"] \
                    and time.monotonic() - reset_at < RECOVERY_LIMIT_S:
                time.sleep(0.01)
            tally.record(client.post("/v1/camber", json=QUICK))
            recovery_s = time.monotonic() - reset_at
            victim_alive = alive(victim.pid)
            _reset(_raw_post(server.url, body, len(body) // 2))
            tally.record(client.post("/v1/camber", json=QUICK))
        return Figures(tally, fault_failures=tally.sent - tally.count(200),
                       recovery_s=recovery_s, peak_rss=probe.peak_rss,
                       healthz_max_s=probe.max_latency_s,
                       extra={"victim_alive": float(victim_alive),
                              "restarts_cancelled": restarts(server.url)["cancelled"]})
