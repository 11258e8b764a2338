"""The service bounded at every layer, tried as an attacker would against a real server on
loopback: heads, slow and idle connections, the connection cap, clients that leave, hostile
bodies, costly work and batches, each within seconds thanks to small limits, and each with
``/healthz`` answering within 100 ms throughout. The attacks run at a lower priority than
the server and the probe (:func:`support.attacks.niced`): an attacker's own work is not
the server's delay."""

from __future__ import annotations

import asyncio
import re
import socket
import time
from collections.abc import Iterator

import httpx
import pytest

from camberline.service.api.protocol import ConnectionLimits
from support import attacks
from support.sections import naca_points
from support.server import Server, camber_service, refused_total, requests_total
from support.stress import HealthProbe

HEAD_BYTES = 8192
HEADER_TIMEOUT_S = 1.0
BODY_TIMEOUT_S = 1.5
KEEP_ALIVE_S = 1.0
MAX_CONNECTIONS = 150
RESERVE = ConnectionLimits.probe_reserve
TIME_LIMIT_S = 3.0  # admitted work is estimated at up to 1 s
ENV = {"CAMBER_MAX_HEADER_BYTES": str(HEAD_BYTES),
       "CAMBER_HEADER_TIMEOUT_S": str(HEADER_TIMEOUT_S),
       "CAMBER_BODY_TIMEOUT_S": str(BODY_TIMEOUT_S),
       "CAMBER_KEEP_ALIVE_TIMEOUT_S": str(KEEP_ALIVE_S),
       "CAMBER_MAX_CONNECTIONS": str(MAX_CONNECTIONS),
       "CAMBER_TASK_TIMEOUT_S": str(TIME_LIMIT_S)}
MIB = 2**20
CLOSING_S = 0.5
"""How much later than its deadline a connection may end: the timer, and the polling here."""
NACA4412 = naca_points()


@pytest.fixture(scope="module")
def server() -> Iterator[Server]:
    with camber_service("--workers", "2", env=ENV) as running:
        yield running


@pytest.fixture
def probe(server: Server) -> Iterator[HealthProbe]:
    """``/healthz`` every 50 ms on a connection of its own during the test, opened before it
    (the cap would refuse it later); asserted after it to have answered each time, within
    100 ms."""
    with HealthProbe(server.url, server.process.pid) as probing:
        probing.wait_first(5)
        yield probing
    assert probing.failures == 0
    assert probing.max_latency_s < 0.1, f"/healthz took {probing.max_latency_s:.3f} s"


def test_a_head_over_the_limit_is_refused_before_it_is_read(server: Server,
                                                            probe: HealthProbe) -> None:
    before = refused_total(server.url)
    with attacks.niced(), attacks.RssPeak(server.process.pid) as memory:
        replies = asyncio.run(attacks.flood(
            server.url, [attacks.head_request("/healthz", 20 * MIB) for _ in range(4)]))
    for reply in replies:  # answered, or cut off while it still sent: never read whole
        assert reply.outcome in ("431 headers_too_large", "reset", "closed"), reply
        assert reply.seconds < 2 and reply.body_bytes < 1000
    assert any(reply.status == 431 for reply in replies)
    assert refused_total(server.url)["headers_too_large"] - before["headers_too_large"] == 4
    assert memory.peak - memory.start < 30 * MIB  # four 20 MB heads were never held
    under = asyncio.run(attacks.exchange(server.url,
                                         attacks.head_request("/healthz", HEAD_BYTES - 200)))
    assert under.status == 200


def test_idle_and_slow_connections_end_at_their_deadlines(server: Server,
                                                          probe: HealthProbe) -> None:
    before, refused_before = requests_total(server.url), refused_total(server.url)
    with attacks.niced(), attacks.hold(server.url, 40) as idle, \
            attacks.slow_heads(server.url, 40) as heads, \
            attacks.slow_bodies(server.url, 40) as bodies:
        opened = time.monotonic()
        for held, deadline in ((idle, HEADER_TIMEOUT_S), (heads, HEADER_TIMEOUT_S),
                               (bodies, BODY_TIMEOUT_S)):
            assert held.wait_closed(deadline + CLOSING_S - (time.monotonic() - opened)) \
                is not None, held.outcomes()
        assert idle.outcomes() == {"closed": 40}  # nothing came: no answer
        assert heads.outcomes() == {"408 header_timeout": 40}
        assert bodies.outcomes() == {"408 body_timeout": 40}
    after = requests_total(server.url)
    assert after["POST", "/v1/camber", "408"] - before["POST", "/v1/camber", "408"] == 40
    assert after["POST", "/v1/camber", "400"] == before["POST", "/v1/camber", "400"]
    assert refused_total(server.url)["header_timeout"] - refused_before["header_timeout"] == 40


def test_connections_past_the_cap_are_refused_but_for_the_probes(server: Server,
                                                                  probe: HealthProbe) -> None:
    with attacks.niced(), attacks.hold(server.url, MAX_CONNECTIONS + 50) as held:
        time.sleep(0.3)
        held.still_open()
        # The probe's connection and the held ones share the cap; past it, eight wait in the
        # probes' reserve, each new one refusing the oldest that is still silent.
        refusals = held.outcomes()["503 too_many_connections"]
        assert 50 - RESERVE <= refusals <= 52 - RESERVE
        answer = next(bytes(r) for r in held.received if r)
        assert b"\r\nretry-after: 1\r\n" in answer
        # A new connection, as a kubelet opens for each probe, gets its probe and no more
        # (quickly: the held connections end at the head's deadline, a second in).
        other = httpx.post(server.url + "/v1/camber", json={"points": NACA4412}, timeout=2)
        assert other.status_code == 503 and other.json()["code"] == "too_many_connections"
        for _ in range(RESERVE):
            assert httpx.get(server.url + "/healthz", timeout=2).status_code == 200
        assert httpx.head(server.url + "/readyz", timeout=2).status_code == 200
        # The POST took the place of a silent one; the probes, one at a time, the place it left.
        held.still_open()
        assert held.outcomes()["503 too_many_connections"] == refusals + 1
        assert held.wait_closed(HEADER_TIMEOUT_S + CLOSING_S) is not None
    assert httpx.get(server.url + "/healthz").status_code == 200


def test_an_idle_kept_alive_connection_is_closed(server: Server) -> None:
    host, port = server.url.removeprefix("http://").split(":")
    with socket.create_connection((host, int(port)), timeout=5) as connection:
        connection.sendall(b"GET /healthz HTTP/1.1\r\nHost: camber\r\n\r\n")
        answer = b""
        while not answer.endswith(b'{"status":"ok"}'):
            answer += connection.recv(4096)
        answered = time.monotonic()
        assert connection.recv(4096) == b""  # the server's close
        assert KEEP_ALIVE_S - 0.1 < time.monotonic() - answered < KEEP_ALIVE_S + CLOSING_S


def test_a_client_that_leaves_mid_body_counts_as_499(server: Server,
                                                     probe: HealthProbe) -> None:
    before = requests_total(server.url)
    with attacks.niced():
        held = attacks.slow_bodies(server.url, 20)
        time.sleep(0.3)
        held.reset()
    deadline = time.monotonic() + 2
    while (left := requests_total(server.url)["POST", "/v1/camber", "499"]
           - before["POST", "/v1/camber", "499"]) < 20 and time.monotonic() < deadline:
        time.sleep(0.05)
    assert left == 20
    assert (requests_total(server.url)["POST", "/v1/camber", "400"]
            == before["POST", "/v1/camber", "400"])


@pytest.mark.parametrize(("path", "body", "errors"), [
    ("/v1/camber", attacks.EMPTY_POINTS, 1),  # past the contract's 100,000 points
    ("/v1/camber", attacks.STRING_POINTS, 1),  # more strings than any request: not decoded
    ("/v1/camber", attacks.points_body(b"[]", 100_000), 200_000),
    ("/v1/camber", attacks.points_body(b'["a", "b"]', 100_000), 1),
    ("/v1/camber", attacks.points_body(b'[0.5, "b"]', 40_000), 40_000),
], ids=["300k-empty", "190k-strings", "100k-empty", "100k-strings", "40k-half"])
def test_hostile_points_get_a_small_answer_at_once(server: Server, probe: HealthProbe,
                                                   path: str, body: bytes,
                                                   errors: int) -> None:
    chunks = [attacks.post(path, body) for _ in range(4)]
    with attacks.niced(), attacks.RssPeak(server.process.pid) as memory:
        replies = asyncio.run(attacks.flood(server.url, chunks))
    for reply in replies:
        assert reply.outcome == "422 invalid_request" and reply.body_bytes < 4000
        assert reply.seconds < 1
    assert memory.peak - memory.start < 150 * MIB
    answer = httpx.post(server.url + path, content=body,
                        headers={"content-type": "application/json"}).json()
    assert answer["error_count"] == errors and len(answer["errors"]) == min(errors, 20)


def test_a_batch_of_hostile_items_lists_twenty_errors(server: Server,
                                                      probe: HealthProbe) -> None:
    body = attacks.bad_batch()
    with attacks.niced():
        started = time.perf_counter()
        response = httpx.post(server.url + "/v1/camber/batch", content=body,
                              headers={"content-type": "application/json"}, timeout=10)
        assert time.perf_counter() - started < 1
    items = response.json()["items"]
    assert response.status_code == 200 and len(response.content) < 40_000
    assert [item["error"]["error_count"] for item in items] == [3600] * 100
    assert sum(len(item["error"]["errors"]) for item in items) == 20


def test_costly_work_is_refused_at_once_naming_what_fits(server: Server) -> None:
    def post(options: dict) -> httpx.Response:
        return httpx.post(server.url + "/v1/camber", json={"points": NACA4412,
                                                           "options": options}, timeout=30)

    started = time.perf_counter()
    refusal = post({"method": "heat", "resolution": 2048})
    assert time.perf_counter() - started < 0.5
    assert refusal.status_code == 422 and refusal.json()["code"] == "too_costly"
    detail = refusal.json()["detail"]
    assert "method fmm" in detail
    largest = int(re.search(r"a resolution of at most (\d+)", detail)[1])
    started = time.perf_counter()
    assert post({"method": "heat", "resolution": largest}).status_code == 200
    assert time.perf_counter() - started < TIME_LIMIT_S  # what is admitted finishes in time
    # (The estimate at the very edge varies with the time the outline took to read.)
    assert post({"method": "heat", "resolution": round(1.05 * largest)}).json()["code"] == (
        "too_costly")
    thick = [[x, 4 * y] for x, y in NACA4412]  # 48 % thick: its grid is too large at 4096
    assert post({"resolution": 4096}).status_code == 422
    assert "cells" in httpx.post(server.url + "/v1/camber", json={
        "points": thick, "options": {"resolution": 4096}}).json()["detail"]


def test_a_batch_leaves_a_worker_to_single_requests(server: Server) -> None:
    item = {"points": NACA4412, "options": {"method": "heat", "resolution": 900}}  # ~1 s

    async def run() -> tuple[httpx.Response, list[float]]:
        async with httpx.AsyncClient(base_url=server.url, timeout=30) as client:
            batch = asyncio.ensure_future(client.post("/v1/camber/batch",
                                                      json={"items": [item] * 4}))
            latencies = []
            while not batch.done():
                started = time.perf_counter()
                assert (await client.post("/v1/camber", json={"points": NACA4412})
                        ).status_code == 200
                latencies.append(time.perf_counter() - started)
            return await batch, latencies

    response, latencies = asyncio.run(run())
    assert [outcome["error"] for outcome in response.json()["items"]] == [None] * 4
    assert len(latencies) > 10
    assert max(latencies) < 0.5  # never behind a batch item (each ~1 s)


def test_probes_answer_head(server: Server) -> None:
    for path in ("/healthz", "/readyz"):
        response = httpx.head(server.url + path)
        assert response.status_code == 200 and response.content == b""


def test_a_json_endpoint_takes_json_only(server: Server) -> None:
    for headers in ({"content-type": "text/plain"}, {}):
        response = httpx.post(server.url + "/v1/camber", content=b'{"points": []}',
                              headers=headers)
        assert response.status_code == 415
        assert response.json()["code"] == "unsupported_media_type"


def test_malformed_parts_are_told_plainly(server: Server) -> None:
    url = server.url + "/v1/camber/file"
    as_text = httpx.post(url, files={"file": (None, "0 0\n1 0\n")}).json()
    assert as_text["errors"][0]["msg"] == "Expected a file part (with a filename), not a text field"
    two = httpx.post(url, files=[("file", ("a.dat", b"0 0")), ("file", ("b.dat", b"1 0"))])
    assert two.status_code == 422
    assert two.json()["errors"] == [{"loc": ["body", "file"], "type": "too_long",
                                     "msg": "Expected one file part, got 2"}]
