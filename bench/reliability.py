"""Reliability report of the camber service on loopback (a script, not a test).

Runs the fault scenarios of ``support/stress.py`` against fresh ``camber-service``
processes on 127.0.0.1 and prints, for each, the requests sent, the answers by status and
code, the failures the fault caused, the time to recover, the peak resident memory of the
server and its workers, and the slowest ``/healthz`` answer meanwhile. The overload runs
at twice the capacity for ``--duration`` seconds (20 by default).

Then the attacks of ``support/attacks.py``, each against a fresh server at the default
limits: hostile bodies, huge heads, thousands of slow connections, clients that leave,
costly work, a batch beside single requests, and the smaller cases. For each: the requests
sent, the answers by status, the largest error body, the peak resident memory of the server
process, the slowest ``/healthz`` and the connections still open at the end. Every attack
is bounded in count and time; the slow connections last the body deadline (30 s).

    .venv/bin/python bench/reliability.py [--duration 20] [--only faults|attacks]
"""

from __future__ import annotations

import argparse
import asyncio
import re
import sys
import time
from collections import Counter
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import httpx

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from support import attacks, stress
from support.sections import naca_points
from support.server import Server, camber_service, requests_total

MIB = 2**20
SETTLE_S = 1.5
"""Wait before counting the connections still open: what the server closes lingers 1 s."""
PROBE_WAIT_S = 30.0
"""Longest wait for the probe's first answer, before each attack."""


def answers(tally: stress.Tally) -> str:
    """``status code: count`` for every kind of answer, most frequent first."""
    kinds = [f"{status} {code or 'ok'}: {n}" for (status, code), n in tally.answers.most_common()]
    if tally.transport_errors:
        kinds.append(f"transport errors: {tally.transport_errors}")
    return ", ".join(kinds)


def report(name: str, figures: stress.Figures, recovery: str) -> None:
    """Print one scenario's figures; ``recovery`` says what its recovery time measures."""
    print(f"\n{name}")
    print(f"  requests sent        {figures.tally.sent}")
    print(f"  answered             {answers(figures.tally)}")
    print(f"  with Retry-After     {dict(figures.tally.retry_after) or 'none'}")
    print(f"  failed by the fault  {figures.fault_failures}")
    print(f"  recovery             {figures.recovery_s:.3f} s ({recovery})")
    print(f"  peak RSS             {figures.peak_rss / MIB:.0f} MiB (server + workers)")
    print(f"  slowest /healthz     {1e3 * figures.healthz_max_s:.1f} ms")
    for key, value in figures.extra.items():
        shown = f"{value / MIB:.0f} MiB" if key.endswith("rss") else f"{value:g}"
        print(f"  {key:<20} {shown}")


@dataclass
class Attack:
    """What one attack saw."""

    sent: int = 0
    answers: Counter[str] = field(default_factory=Counter)
    largest_error_bytes: int = 0
    elapsed_s: float = 0.0
    extra: dict[str, str] = field(default_factory=dict)

    def add(self, replies: Iterable[attacks.Reply], errors_inside: bool = False) -> None:
        """Count ``replies``; ``errors_inside``: their 200s are errors too (a batch's)."""
        for reply in replies:
            self.sent += 1
            self.answers[reply.outcome] += 1
            if reply.status is None or reply.status >= 400 or errors_inside:
                self.largest_error_bytes = max(self.largest_error_bytes, reply.body_bytes)


def attack_report(name: str, attack: Attack, probe: stress.HealthProbe, memory: attacks.RssPeak,
                  open_at_end: int) -> None:
    print(f"\n{name}")
    print(f"  requests sent        {attack.sent}")
    print(f"  answered             "
          f"{', '.join(f'{kind}: {n}' for kind, n in attack.answers.most_common())}")
    print(f"  largest error body   {attack.largest_error_bytes} bytes")
    print(f"  server RSS           {memory.start / MIB:.0f} -> peak {memory.peak / MIB:.0f} MiB")
    print(f"  slowest /healthz     {1e3 * probe.max_latency_s:.1f} ms "
          f"({len(probe.latencies_s)} probes, {probe.failures} failed)")
    print(f"  still open at end    {open_at_end} connections")
    print(f"  took                 {attack.elapsed_s:.2f} s")
    for key, value in attack.extra.items():
        print(f"  {key:<20} {value}")


def json_post(path: str, body: object) -> list[bytes]:
    """A POST request of ``body`` encoded as httpx encodes JSON, as the chunks to send."""
    return attacks.post(path, httpx.Request("POST", path, json=body).content)


def post_json(server: Server, path: str, body: object) -> attacks.Reply:
    return asyncio.run(attacks.exchange(server.url, json_post(path, body)))


def hostile_bodies(server: Server, attack: Attack, body: bytes, path: str = "/v1/camber",
                   at_once: int = 4) -> None:
    requests = [attacks.post(path, body) for _ in range(at_once)]
    attack.add(asyncio.run(attacks.flood(server.url, requests)),
               errors_inside=path.endswith("batch"))


def huge_heads(server: Server, attack: Attack) -> None:
    attack.add(asyncio.run(attacks.flood(
        server.url, [attacks.head_request("/healthz", 100 * MIB) for _ in range(4)])))


def slow_connections(server: Server, attack: Attack) -> None:
    with attacks.slow_bodies(server.url, 3000) as held:
        attack.sent += 3000
        time.sleep(1.0)
        attack.extra["open after 1 s"] = str(held.still_open())
        # As a kubelet probes: a new connection each time.
        statuses = Counter(httpx.get(server.url + "/healthz", timeout=5).status_code
                           for _ in range(10))
        attack.extra["/healthz on new connections"] = ", ".join(
            f"{status} x {count}" for status, count in sorted(statuses.items()))
        closed_by_server(held, attack, 60)


def slow_heads(server: Server, attack: Attack) -> None:
    with attacks.slow_heads(server.url, 900) as held:
        attack.sent += 900
        closed_by_server(held, attack, 30)


def closed_by_server(held: attacks.Held, attack: Attack, within_s: float) -> None:
    """Wait up to ``within_s`` for the server to close every held connection; note when
    (from their opening), what each got and the largest answer."""
    closed_s = held.wait_closed(within_s)
    attack.extra["all closed after"] = (f"not within {within_s:g} s" if closed_s is None
                                        else f"{closed_s:.1f} s")
    replies = held.replies()
    attack.answers.update(attacks.tally(replies))
    attack.largest_error_bytes = max((reply.body_bytes for reply in replies), default=0)


def leaving_clients(server: Server, attack: Attack) -> None:
    held = attacks.slow_bodies(server.url, 200)
    attack.sent += 200
    time.sleep(0.5)
    held.reset()
    time.sleep(1.0)
    counted = requests_total(server.url)
    attack.answers["reset by the client"] += 200
    attack.extra["/metrics"] = (f"{counted['POST', '/v1/camber', '499']} counted 499, "
                                f"{counted['POST', '/v1/camber', '400']} counted 400")


def costly(server: Server, attack: Attack) -> None:
    slow = {"points": naca_points(), "options": {"method": "heat", "resolution": 2048}}
    reply = post_json(server, "/v1/camber", slow)
    attack.add([reply])
    attack.extra["heat 2048 answered in"] = f"{1e3 * reply.seconds:.0f} ms"
    batch = post_json(server, "/v1/camber/batch", {"items": [slow] * 8})
    attack.add([batch], errors_inside=True)
    attack.extra["batch of 8 answered in"] = f"{1e3 * batch.seconds:.0f} ms"


def batch_beside_singles(server: Server, attack: Attack) -> None:
    """A batch of items each near the admission limit while one client streams quick
    requests: their slowest answer."""
    refusal = httpx.post(server.url + "/v1/camber", json={
        "points": naca_points(), "options": {"method": "heat", "resolution": 2048}}).json()
    largest = int(re.search(r"at most (\d+)", refusal["detail"])[1])
    item = {"points": naca_points(), "options": {"method": "heat", "resolution": largest}}

    async def run() -> tuple[attacks.Reply, list[float]]:
        batch = asyncio.ensure_future(attacks.exchange(
            server.url, json_post("/v1/camber/batch", {"items": [item] * 3})))
        quick = json_post("/v1/camber", {"points": naca_points()})
        latencies = []
        while not batch.done():
            reply = await attacks.exchange(server.url, quick)
            latencies.append(reply.seconds)
            attack.add([reply])
        return await batch, latencies

    batch, latencies = asyncio.run(run())
    attack.add([batch])
    attack.extra["batch"] = f"3 items of heat at {largest}, answered in {batch.seconds:.1f} s"
    attack.extra["single requests"] = (f"{len(latencies)} meanwhile, slowest "
                                       f"{1e3 * max(latencies):.0f} ms")


def small_cases(server: Server, attack: Attack) -> None:
    url = server.url
    probes = [httpx.head(url + path) for path in ("/healthz", "/readyz")]
    attack.extra["HEAD /healthz, /readyz"] = ", ".join(str(r.status_code) for r in probes)
    cases = {
        "text/plain JSON": httpx.post(url + "/v1/camber", content=b'{"dat": "x"}',
                                      headers={"content-type": "text/plain"}),
        "no content type": httpx.post(url + "/v1/camber", content=b'{"dat": "x"}'),
        "file as a text field": httpx.post(url + "/v1/camber/file",
                                           files={"file": (None, "0 0")}),
        "two file parts": httpx.post(url + "/v1/camber/file", files=[
            ("file", ("a.dat", b"0 0")), ("file", ("b.dat", b"1 0"))]),
    }
    for name, response in cases.items():
        document = response.json()
        attack.sent += 1
        attack.answers[f"{response.status_code} {document['code']}"] += 1
        attack.largest_error_bytes = max(attack.largest_error_bytes, len(response.content))
        told = document["errors"][0]["msg"] if document.get("errors") else document["detail"]
        attack.extra[name] = f"{response.status_code} {document['code']}: {told}"


ATTACKS: list[tuple[str, Callable[[Server, Attack], None]]] = [
    ("validation: 4 x 0.9 MB of 300,000 empty points at once",
     lambda server, attack: hostile_bodies(server, attack, attacks.EMPTY_POINTS)),
    ("validation: 4 x 2.1 MB of 190,000 points of two strings at once",
     lambda server, attack: hostile_bodies(server, attack, attacks.STRING_POINTS)),
    ("validation: 4 x 0.3 MB of 100,000 empty points at once (the contract's most)",
     lambda server, attack: hostile_bodies(server, attack,
                                           attacks.points_body(b"[]", 100_000))),
    ("validation: 4 batches of 100 items x 1,800 empty points at once",
     lambda server, attack: hostile_bodies(server, attack, attacks.bad_batch(),
                                           "/v1/camber/batch")),
    ("headers: 4 x 100 MB header on GET /healthz at once", huge_heads),
    ("slow clients: 3,000 connections announcing 1 MB of body and sending 10 bytes",
     slow_connections),
    ("slow clients: 900 connections sending a request line and then nothing", slow_heads),
    ("clients leaving: 200 slow bodies reset by their clients", leaving_clients),
    ("costly work: heat at resolution 2048 alone, then a batch of 8 such items", costly),
    ("a batch of items at the admission limit beside a client of quick requests",
     batch_beside_singles),
    ("smaller cases: HEAD probes, other media types, malformed multipart parts", small_cases),
]


def run_attacks() -> None:
    print("\nattacks at the default limits (2 workers), each on a fresh server; the attacker "
          f"runs at niceness {attacks.ATTACKER_NICENESS}")
    for name, run in ATTACKS:
        with camber_service("--workers", "2") as server:
            pid, attack = server.process.pid, Attack()
            with stress.HealthProbe(server.url, pid) as probe:
                if not probe.wait_first(PROBE_WAIT_S):  # its connection opened before the attack
                    raise RuntimeError(f"no /healthz answer within {PROBE_WAIT_S:g} s")
                with attacks.niced(), attacks.RssPeak(pid) as memory:
                    started = time.monotonic()
                    run(server, attack)
                    attack.elapsed_s = time.monotonic() - started
                time.sleep(SETTLE_S)
            attack_report(name, attack, probe, memory,
                          attacks.server_connections(pid, server.url))


def main(argv: Sequence[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=20.0,
                        help="seconds of overload at twice the capacity (default 20)")
    parser.add_argument("--only", choices=["faults", "attacks"],
                        help="run only the fault scenarios, or only the attacks")
    args = parser.parse_args(argv)
    if not 0 < args.duration <= 600:
        parser.error("--duration must be in (0, 600] seconds")

    scenarios: list[tuple[str, Callable[[], stress.Figures], str]] = [
        (f"overload: 12 clients on capacity 6 (2 workers + queue 4) for {args.duration:g} s",
         lambda: asyncio.run(stress.overload(args.duration)), "nothing to recover"),
        ("SIGKILL of the worker computing a slow request, quick requests streaming",
         lambda: asyncio.run(stress.killed_worker()), "kill -> both workers alive"),
        ("task over a 1 s time limit, one worker",
         stress.task_over_time_limit, "answer -> fresh worker"),
        ("SIGTERM with 2 requests running and 2 queued",
         lambda: asyncio.run(stress.sigterm_under_load()), "signal -> process exit"),
        ("client resets its connection mid-computation, then mid-body; 1 worker, no queue",
         stress.client_vanishing, "reset -> next 200"),
    ]
    if args.only != "attacks":
        for name, run, recovery in scenarios:
            report(name, run(), recovery)
    if args.only != "faults":
        run_attacks()


if __name__ == "__main__":
    main()
