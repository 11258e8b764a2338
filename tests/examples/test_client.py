"""examples/client.py: run against a real server, its retry on a mock, and the README quote."""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from types import ModuleType
from typing import get_args, get_type_hints

import httpx
import pytest

import camberline
from support.server import Server, camber_service
from support.truth import DATA

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "client.py"


@pytest.fixture(scope="module")
def client_module() -> ModuleType:
    spec = importlib.util.spec_from_file_location("camber_client_example", EXAMPLE)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def server() -> Iterator[Server]:
    with camber_service("--workers", "1") as running:
        yield running


def run_example(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, str(EXAMPLE), *args], capture_output=True,
                          text=True, timeout=60, check=False)


def test_prints_the_parameters(server: Server) -> None:
    run = run_example(server.url, str(DATA / "e694.dat"))
    assert run.returncode == 0, run.stderr
    result = camberline.extract_camber(camberline.read_dat((DATA / "e694.dat").read_text()))
    assert f"max camber {result.max_camber:.4f} at {result.max_camber_at:.2f} chord" in run.stdout


def test_reports_the_problem_code(server: Server, tmp_path: Path) -> None:
    bad = tmp_path / "bad.dat"
    bad.write_text("no coordinates here\n")
    run = run_example(server.url, str(bad))
    assert run.returncode == 1
    assert f"{bad}: parse_error (422): " in run.stderr


def test_typed_answer_and_error(server: Server, client_module: ModuleType) -> None:
    with httpx.Client(base_url=server.url, timeout=30) as client:
        answer = client_module.extract_camber(client, (DATA / "e694.dat").read_text(),
                                              convention="chord-normal")
        assert answer["convention"] == "chord-normal"
        assert set(client_module.CamberAnswer.__annotations__) <= set(answer)
        with pytest.raises(client_module.CamberServiceError) as caught:
            client_module.extract_camber(client, (DATA / "e694.dat").read_text(),
                                         convention="xfoil")
    assert (caught.value.status, caught.value.code) == (422, "invalid_request")


def test_503_is_retried_after_retry_after(client_module: ModuleType) -> None:
    answers = iter([httpx.Response(503, headers={"Retry-After": "0"}),
                    httpx.Response(503, headers={"Retry-After": "0"}),
                    httpx.Response(200, json={"convention": "medial"})])
    transport = httpx.MockTransport(lambda request: next(answers))
    with httpx.Client(transport=transport, base_url="http://test") as client:
        assert client_module.extract_camber(client, "x")["convention"] == "medial"
    overloaded = httpx.MockTransport(lambda request: httpx.Response(
        503, headers={"Retry-After": "0", "content-type": "application/problem+json"},
        json={"code": "overloaded", "detail": "busy"}))
    with httpx.Client(transport=overloaded, base_url="http://test") as client, \
            pytest.raises(client_module.CamberServiceError) as caught:
        client_module.extract_camber(client, "x", retries=2)
    assert (caught.value.status, caught.value.code) == (503, "overloaded")


def test_typed_answer_is_the_contracts(client_module: ModuleType) -> None:
    # The keys the example reads by hand are the contract's, and so are its choices.
    schemas = json.loads((ROOT / "openapi" / "openapi.json").read_text())["components"][
        "schemas"]
    answer = client_module.CamberAnswer.__annotations__
    assert set(answer) <= set(schemas["CamberResponse"]["properties"])
    assert set(client_module.Extremum.__annotations__) == set(
        schemas["Extremum"]["properties"])
    hints = get_type_hints(client_module.CamberAnswer, globalns=vars(client_module))
    assert list(get_args(hints["convention"])) == list(camberline.Convention)


def test_readme_quotes_the_example() -> None:
    readme = (ROOT / "README.md").read_text()
    assert f"```python\n{EXAMPLE.read_text()}```" in readme
