"""``camber batch --url``: a folder sent to a real server, which refuses some with 503."""

from __future__ import annotations

import shutil
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest

import camberline
from camberline.service.cli.fanout import retry_after, sent_options
from camberline.service.compute.task import Options
from support.server import Server, camber_service, free_port, requests_total
from support.truth import DATA

from ..helpers import camber, result_lines


@pytest.fixture(scope="module")
def server() -> Iterator[Server]:
    """One worker and no queue: with four requests in flight most are refused with 503."""
    with camber_service("--workers", "1", env={"CAMBER_QUEUE": "0"}) as running:
        yield running


@pytest.fixture
def folder(tmp_path: Path) -> Path:
    folder = tmp_path / "in"
    folder.mkdir()
    for path in sorted(DATA.glob("*.dat"))[:5]:
        shutil.copy(path, folder)
    (folder / "zz-bad.dat").write_text("not an airfoil\n")
    return folder


def test_answers_match_a_local_run_despite_503s(server: Server, folder: Path,
                                                tmp_path: Path) -> None:
    remote, local = tmp_path / "remote.jsonl", tmp_path / "local.jsonl"
    run = camber("batch", folder, "--out", remote, "--url", server.url, "--concurrency", "4",
                 "--retries", "30", "--convention", "chord-normal")
    assert run.returncode == 0, run.stderr
    assert run.stdout.startswith("6 files: 5 results, 1 errors")
    assert camber("batch", folder, "--out", local, "--convention", "chord-normal"
                  ).returncode == 0
    got, expected = result_lines(remote), result_lines(local)
    assert got.keys() == expected.keys()
    for name, line in expected.items():
        if "result" in line:
            assert got[name]["result"]["convention"] == "chord-normal"
            assert got[name]["result"]["camber"] == line["result"]["camber"]
    # The service's problem document, as it gave it: the one a local run writes.
    problem = got["zz-bad.dat"]["error"]
    assert (problem["status"], problem["code"]) == (422, "parse_error")
    assert problem["type"] == "urn:camberline:problem:parse_error"
    assert problem == expected["zz-bad.dat"]["error"]
    assert requests_total(server.url)["POST", "/v1/camber", "503"] > 0  # retries were needed


def test_unreachable_service_fails_and_records_nothing(folder: Path, tmp_path: Path) -> None:
    out = tmp_path / "results.jsonl"
    run = camber("batch", folder, "--out", out, "--url", f"http://127.0.0.1:{free_port()}",
                 "--retries", "0")
    assert run.returncode == 1
    assert "cannot reach" in run.stderr
    assert not out.exists()  # no empty file left behind; a later run does every file


def test_only_the_options_that_differ_from_the_defaults_are_sent() -> None:
    assert sent_options(Options()) == {}
    chord_normal = camberline.Options(convention=camberline.Convention.CHORD_NORMAL)
    assert sent_options(Options(chord_normal, stations=[0.5])) == {
        "convention": "chord-normal", "stations": [0.5]}


@pytest.mark.parametrize("headers, seconds", [({"retry-after": "3"}, 3.0), ({}, 1.0),
                                              ({"retry-after": "-2"}, 0.0),
                                              ({"retry-after": "Wed, 21 Oct 2015 07:28:00 GMT"},
                                               1.0)])
def test_retry_after(headers: dict[str, str], seconds: float) -> None:
    assert retry_after(httpx.Response(503, headers=headers)) == seconds
