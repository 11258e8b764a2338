"""The workers' C heap settings: memory kept between sections instead of faulted back in."""

from __future__ import annotations

import subprocess
import sys

import httpx
import pytest

from support.processes import descendants, page_faults
from support.sections import naca_points
from support.server import camber_service

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc's mallopt")


def test_glibc_takes_the_settings() -> None:
    # In a process of its own: the settings last as long as the process.
    script = "from camberline.service.compute.heap import keep_heap; print(keep_heap())"
    run = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                         check=True)
    assert run.stdout.strip() == "True"


def test_a_worker_keeps_its_heap_between_sections() -> None:
    # With glibc's defaults each section cost the worker of a real server ~400-500 page
    # faults (its arrays handed back to the kernel after every task and faulted back in).
    body = {"points": naca_points("4412")}
    with camber_service("--workers", "1") as server, httpx.Client(base_url=server.url) as client:
        for _ in range(5):
            assert client.post("/v1/camber", json=body).status_code == 200
        workers = {pid: page_faults(pid) for pid in descendants(server.process.pid)}
        for _ in range(20):
            assert client.post("/v1/camber", json=body).status_code == 200
        worst = max((page_faults(pid) - before) / 20 for pid, before in workers.items())
    assert worst < 20
