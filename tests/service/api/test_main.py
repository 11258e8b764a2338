"""The ``camber-service`` command: a real server on loopback, driven over HTTP."""

from __future__ import annotations

import asyncio
import gc
import http.client
import json
import os
import signal
import socket
import subprocess
import time
from collections.abc import AsyncIterator, Iterator

import httpx
import pytest
import uvicorn

from camberline.service.api.server import main
from support.processes import alive, descendants
from support.sections import ADMIT_ALL, SLOW_OPTIONS, naca_points
from support.server import COMMAND, Server, camber_service, refused_total
from support.truth import SAMPLE

from ..helpers import problem


@pytest.fixture(scope="module")
def server() -> Iterator[Server]:
    """One worker and no queue, so that a held slot shows as 503 at once; every computation
    admitted, so that a slow one runs."""
    with camber_service("--workers", "1", env={"CAMBER_QUEUE": "0", **ADMIT_ALL,
                                               "CAMBER_MAX_BODY_BYTES": "100000"}) as running:
        yield running


@pytest.fixture
def anyio_backend() -> str:
    return "asyncio"


@pytest.fixture
async def client(server: Server) -> AsyncIterator[httpx.AsyncClient]:
    async with httpx.AsyncClient(base_url=server.url, timeout=30) as client:
        yield client


def test_help_lists_the_options() -> None:
    result = subprocess.run([COMMAND, "--help"], capture_output=True, text=True, check=True)
    assert all(flag in result.stdout for flag in ("--host", "--port", "--workers"))


def test_rejects_a_nonsense_pool_size() -> None:
    result = subprocess.run([COMMAND, "--workers", "0"], capture_output=True, text=True)
    assert result.returncode == 2
    assert "workers" in result.stderr


def test_settings_refused_in_the_terms_they_were_given() -> None:
    """By flag or variable and what is wrong, not pydantic's report (its error count, its
    input types and its documentation link)."""
    flag = subprocess.run([COMMAND, "--workers", "0"], capture_output=True, text=True)
    assert flag.stderr.strip().endswith(
        "error: --workers: Input should be greater than or equal to 1")
    variable = subprocess.run([COMMAND], capture_output=True, text=True,
                              env={**os.environ, "CAMBER_MAX_POINTS": "many"})
    assert variable.returncode == 2
    assert "error: CAMBER_MAX_POINTS: Input should be a valid integer" in variable.stderr
    for leak in (flag.stderr, variable.stderr):
        assert "validation error" not in leak and "pydantic" not in leak


def test_startup_objects_are_frozen_before_serving(monkeypatch: pytest.MonkeyPatch) -> None:
    # Full collections skip them then: no 50-100 ms pause of the event loop under load.
    frozen: list[int] = []
    monkeypatch.setattr(uvicorn, "run", lambda *_, **__: frozen.append(gc.get_freeze_count()))
    try:
        main(["--port", "0"])
    finally:
        gc.unfreeze()
    assert len(frozen) == 1 and frozen[0] > 10_000


@pytest.mark.skipif(not (SAMPLE / "n2415.dat").is_file(), reason=f"{SAMPLE} is absent")
def test_upload_a_real_file(server: Server) -> None:
    with (SAMPLE / "n2415.dat").open("rb") as file:  # what `curl -F file=@n2415.dat` sends
        response = httpx.post(server.url + "/v1/camber/file", files={"file": file}, timeout=30)
    assert response.status_code == 200
    answer = response.json()
    assert answer["max_camber"]["value"] == pytest.approx(0.02, abs=5e-4)
    assert answer["max_camber"]["at"] == pytest.approx(0.4, abs=0.03)
    assert answer["max_thickness"]["value"] == pytest.approx(0.15, abs=1e-3)
    assert answer["max_thickness"]["at"] == pytest.approx(0.3, abs=0.02)
    assert answer["chord"] == pytest.approx(1.0, abs=2e-3)
    assert answer["input_kind"] == "ordered"


@pytest.mark.skipif(not SAMPLE.is_dir(), reason=f"{SAMPLE} is absent")
def test_every_sample_file_is_answered(server: Server) -> None:
    # The core answers all 250 (tests/core/test_uiuc.py); so must the service, over HTTP.
    files = sorted(SAMPLE.glob("*.dat"))
    failures = {}
    with httpx.Client(base_url=server.url, timeout=30) as client:
        for path in files:
            response = client.post("/v1/camber/file", files={"file": path.read_bytes()})
            if response.status_code != 200:
                failures[path.name] = (response.status_code, response.json().get("code"))
    assert len(files) == 250
    assert failures == {}


@pytest.mark.anyio
async def test_body_limit_over_http(client: httpx.AsyncClient) -> None:
    big = b'{"dat": "' + b"0.5 0.1\\n" * 20_000 + b'"}'

    async def chunks() -> AsyncIterator[bytes]:
        for start in range(0, len(big), 4096):
            yield big[start : start + 4096]

    headers = {"content-type": "application/json"}
    problem(await client.post("/v1/camber", content=big, headers=headers), 413,
            "body_too_large")
    problem(await client.post("/v1/camber", content=chunks(), headers=headers), 413,
            "body_too_large")
    assert (await client.get("/healthz")).status_code == 200


def test_declared_length_is_refused_before_any_body_is_sent(server: Server) -> None:
    host, port = server.url.removeprefix("http://").split(":")
    with socket.create_connection((host, int(port)), timeout=5) as sock:
        sock.sendall(b"POST /v1/camber HTTP/1.1\r\nHost: test\r\n"
                     b"Content-Type: application/json\r\nContent-Length: 1000000000\r\n\r\n")
        response = http.client.HTTPResponse(sock)
        response.begin()
        assert response.status == 413
        assert response.getheader("content-type") == "application/problem+json"
        assert json.loads(response.read())["code"] == "body_too_large"


UNREADABLE = {
    "content-length with chunked": (b"POST /v1/camber HTTP/1.1\r\nHost: t\r\nContent-Length: 5"
                                    b"\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n",
                                    "Transfer-Encoding can't be present with Content-Length"),
    "a bad header byte": (b"GET /healthz HTTP/1.1\r\nHost: t\r\nX-Secret: s3cr3t\x01\r\n\r\n",
                          "invalid header value char"),
    "a space in a header name": (b"GET /healthz HTTP/1.1\r\nHost: t\r\nS3cr3t Name: x\r\n\r\n",
                                 "invalid header token"),
    "no request line": (b"s3cr3t\r\n\r\n", "invalid method encountered"),
    "http/2": (b"PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n",
               "an HTTP/2 connection preface: the service speaks HTTP/1.1"),
    "a byte past ascii in the path": (b"GET /\xffs3cr3t HTTP/1.1\r\nHost: t\r\n\r\n",
                                      "invalid char in url path"),
    "a bad chunk size": (b"POST /v1/camber HTTP/1.1\r\nHost: t\r\nTransfer-Encoding: chunked"
                         b"\r\nContent-Type: application/json\r\n\r\nzz\r\ns3cr3t\r\n0\r\n\r\n",
                         "invalid character in chunk size"),
    "two lengths": (b"POST /v1/camber HTTP/1.1\r\nHost: t\r\nContent-Length: 2\r\n"
                    b"Content-Length: 3\r\n\r\n{}", "duplicate Content-Length"),
    "HTTP/1.2": (b"GET /healthz HTTP/1.2\r\nHost: t\r\n\r\n", "invalid HTTP version"),
    "a folded header": (b"GET /healthz HTTP/1.1\r\nHost: t\r\nX-A: a\r\n b\r\n\r\n",
                        "unexpected whitespace after header value"),
}


@pytest.mark.parametrize("name", list(UNREADABLE))
def test_requests_the_parser_cannot_read_are_problems(server: Server, name: str) -> None:
    """uvicorn answered these with a plain-text "Invalid HTTP request received."; now with a
    400 bad_request problem document naming the defect, nothing of the request echoed, the
    connection closed, and the refusal counted."""
    sent, reason = UNREADABLE[name]
    before = refused_total(server.url)["bad_request"]
    host, port = server.url.removeprefix("http://").split(":")
    with socket.create_connection((host, int(port)), timeout=5) as sock:
        sock.sendall(sent)
        response = http.client.HTTPResponse(sock)
        response.begin()
        body = response.read()
        assert sock.recv(1) == b""  # closed
    assert response.status == 400
    assert response.getheader("content-type") == "application/problem+json"
    assert response.getheader("connection") == "close"
    document = json.loads(body)
    assert document["code"] == "bad_request" and document["status"] == 400
    assert document["detail"] == f"the request is not valid HTTP/1.1 ({reason})"
    assert b"s3cr3t" not in body
    assert refused_total(server.url)["bad_request"] == before + 1


@pytest.mark.anyio
async def test_disconnect_frees_the_slot(client: httpx.AsyncClient) -> None:
    with pytest.raises(httpx.ReadTimeout):
        await client.post("/v1/camber", timeout=0.5,
                          json={"points": naca_points(), "options": SLOW_OPTIONS})
    # One worker, no queue: had the slot stayed taken this would be 503 overloaded.
    started = time.monotonic()
    while (response := await client.post("/v1/camber", json={"points": naca_points()})
           ).status_code == 503 and time.monotonic() - started < 3:
        await asyncio.sleep(0.05)
    assert response.status_code == 200
    metrics = (await client.get("/metrics")).text
    assert 'camber_worker_restarts_total{reason="cancelled"} 1.0' in metrics


def test_sigterm_stops_server_and_workers() -> None:
    with camber_service("--workers", "2") as running:
        workers = descendants(running.process.pid)
        assert len(workers) >= 3  # two workers and the fork server they come from
        running.process.send_signal(signal.SIGTERM)
        # uvicorn shuts down gracefully (lifespan: pool closed), then re-raises the signal.
        assert running.process.wait(timeout=15) == -signal.SIGTERM
        assert "Application shutdown complete" in running.output()
    # The fork server goes when the server's end of its pipe closes, after tearing down its
    # interpreter (numba's compiler with it: about 0.4 s).
    deadline = time.monotonic() + 5
    while any(alive(pid) for pid in workers) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not any(alive(pid) for pid in workers)
