"""``POST /v1/camber/compare``: both sections as JSON or as two files; answers as declared."""

from __future__ import annotations

import json
from typing import Any

import httpx
import numpy as np
import pytest

import camberline
from camberline.service.api.compare_schemas import CompareRequest, CompareResponse
from camberline.service.compute.compare import compare
from camberline.service.compute.task import NO_LIMITS
from support.scans import changed_naca

from ..helpers import problem

NOMINAL = camberline.naca("4412", 200)
MEASURED = changed_naca("4412", 2000)


def dat(points: np.ndarray, name: str) -> str:
    return name + "\n" + "".join(f"{x:.8f} {y:.8f}\n" for x, y in points)


def test_an_answer_is_what_the_contract_declares() -> None:
    # Strict models: a key served but not declared fails here, and so does one declared but
    # never served; both sections' answers are /v1/camber's with their contours.
    request = CompareRequest.model_validate({
        "nominal": {"dat": dat(NOMINAL, "NACA 4412")},
        "measured": {"points": MEASURED.tolist()}, "options": {"stations": 21}})
    answer = compare(request.to_task(), NO_LIMITS)
    assert CompareResponse.model_validate(answer).model_dump(mode="json") == answer
    assert answer.keys() == CompareResponse.model_fields.keys()
    assert len(answer["chord_fraction"]) == 21
    assert answer["measured"]["noise"] > 0 and answer["nominal"]["noise"] == 0
    assert answer["measured"]["contour"] and answer["nominal"]["contour"]


@pytest.mark.anyio
async def test_json_sections(client: httpx.AsyncClient) -> None:
    response = await client.post("/v1/camber/compare", json={
        "nominal": {"points": NOMINAL.tolist()}, "measured": {"points": MEASURED.tolist()}})
    assert response.status_code == 200
    answer = response.json()
    assert answer["twist_deg"] == pytest.approx(0.3, abs=0.02)
    assert answer["max_camber_delta"] == pytest.approx(0.002, abs=2e-4)
    assert len(answer["chord_fraction"]) == camberline.COMPARISON_STATIONS
    assert [w["code"] for w in answer["warnings"]] == ["noisy_outline"]
    assert answer["warnings"][0]["detail"].startswith("measured: ")
    assert sorted(answer["timings_ms"]) == ["compare", "measured", "nominal"]


@pytest.mark.anyio
async def test_two_files(client: httpx.AsyncClient) -> None:
    files = {"nominal": ("nominal.dat", dat(NOMINAL, "NACA 4412").encode()),
             "measured": ("scan.dat", dat(MEASURED, "scan").encode())}
    response = await client.post("/v1/camber/compare", files=files,
                                 data={"options": json.dumps({"stations": 11})})
    assert response.status_code == 200
    answer = response.json()
    assert len(answer["camber_deviation"]) == 11
    assert answer["twist_deg"] == pytest.approx(0.3, abs=0.02)


@pytest.mark.anyio
async def test_request_errors(client: httpx.AsyncClient) -> None:
    async def errors(**request: Any) -> list[tuple[str, list]]:
        body = problem(await client.post("/v1/camber/compare", **request), 422,
                       "invalid_request")
        return [(error["type"], error["loc"]) for error in body["errors"]]

    points = NOMINAL.tolist()
    assert await errors(json={"nominal": {"points": points}}) == [
        ("missing", ["body", "measured"])]
    both = await errors(json={"nominal": {"points": points, "dat": "x"},
                              "measured": {"points": points}})
    assert both[0][1][:2] == ["body", "nominal"]
    assert await errors(json={"nominal": {"points": points}, "measured": {"points": points},
                              "options": {"stations": 1}}) == [
        ("greater_than_equal", ["body", "options", "stations"])]
    assert await errors(files={"nominal": ("a.dat", b"x")}) == [
        ("missing", ["body", "measured"])]


@pytest.mark.anyio
async def test_an_unreadable_section_is_refused_by_name(client: httpx.AsyncClient) -> None:
    body = problem(await client.post("/v1/camber/compare", json={
        "nominal": {"points": NOMINAL.tolist()},
        "measured": {"points": [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]}}), 422, "too_few_points")
    assert "measured" in body["detail"]
