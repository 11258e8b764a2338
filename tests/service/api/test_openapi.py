"""The exported OpenAPI document: committed copy up to date, clean operation ids, problems."""

from __future__ import annotations

import json
from pathlib import Path

import httpx
import pytest

from camberline.service.api.app import create_app
from camberline.service.problems import PROBLEM_JSON

COMMITTED = Path(__file__).resolve().parents[3] / "openapi" / "openapi.json"


@pytest.fixture(scope="module")
def spec() -> dict:
    return create_app().openapi()


def test_committed_copy_matches_the_app(spec: dict) -> None:
    assert json.loads(COMMITTED.read_text()) == spec, (
        "openapi/openapi.json is stale: run "
        "`python -m camberline.service.api.openapi > openapi/openapi.json`"
    )


def test_operation_ids(spec: dict) -> None:
    ids = {path: {method: op["operationId"] for method, op in ops.items()}
           for path, ops in spec["paths"].items()}
    assert ids == {
        "/v1/camber": {"post": "extract_camber"},
        "/v1/camber/file": {"post": "extract_camber_file"},
        "/v1/camber/batch": {"post": "extract_camber_batch"},
        "/v1/camber/elements": {"post": "extract_elements"},
        "/v1/camber/surface": {"post": "camber_surface"},
        "/v1/camber/compare": {"post": "compare_sections"},
        "/healthz": {"get": "healthz"},
        "/readyz": {"get": "readyz"},
        "/metrics": {"get": "metrics"},
    }


def test_errors_are_declared_as_problems(spec: dict) -> None:
    problem_ref = {"$ref": "#/components/schemas/Problem"}
    for path, statuses in {"/v1/camber": {"400", "408", "413", "415", "422", "503", "504"},
                           "/v1/camber/file": {"400", "408", "413", "415", "422", "503", "504"},
                           "/v1/camber/batch": {"400", "408", "413", "415", "422", "503"},
                           "/v1/camber/elements": {"400", "408", "413", "415", "422", "503",
                                                   "504"},
                           "/v1/camber/surface": {"400", "408", "413", "415", "422", "503",
                                                  "504"},
                           "/v1/camber/compare": {"400", "408", "413", "415", "422", "503",
                                                  "504"},
                           "/readyz": {"503", "504"}}.items():
        responses = next(iter(spec["paths"][path].values()))["responses"]
        assert {s for s in responses if s >= "400"} == statuses
        for status in statuses:
            assert responses[status]["content"] == {PROBLEM_JSON: {"schema": problem_ref}}
    assert "HTTPValidationError" not in spec["components"]["schemas"]


def test_request_schema_is_documented(spec: dict) -> None:
    schemas = spec["components"]["schemas"]
    request = schemas["CamberRequest"]
    assert request["examples"] and request["additionalProperties"] is False
    assert all("description" in field for name, field in request["properties"].items()
               if name != "options")
    batch = schemas["BatchRequest"]["properties"]["items"]
    assert batch["items"] == {"$ref": "#/components/schemas/CamberRequest"}


def test_exactly_one_source_is_in_the_contract(spec: dict) -> None:
    assert spec["components"]["schemas"]["CamberRequest"]["oneOf"] == [
        {"required": ["points"], "properties": {"points": {"type": "array"}}},
        {"required": ["dat"], "properties": {"dat": {"type": "string"}}},
    ]


def test_elements_take_exactly_one_source(spec: dict) -> None:
    request = spec["components"]["schemas"]["ElementsRequest"]
    assert [list(one["properties"]) for one in request["oneOf"]] == [["elements"], ["dat"],
                                                                     ["points"]]
    assert request["properties"]["options"]["$ref"] == "#/components/schemas/CamberOptions"
    answer = spec["paths"]["/v1/camber/elements"]["post"]["responses"]["200"]["content"]
    assert answer["application/json"]["schema"] == {
        "$ref": "#/components/schemas/ElementsResponse"}


def test_upload_options_are_a_json_part(spec: dict) -> None:
    form = spec["paths"]["/v1/camber/file"]["post"]["requestBody"]["content"][
        "multipart/form-data"]
    assert form["encoding"] == {"options": {"contentType": "application/json"}}
    body = spec["components"]["schemas"][form["schema"]["$ref"].rsplit("/", 1)[1]]
    assert body["required"] == ["file"]
    assert body["properties"]["options"]["$ref"] == "#/components/schemas/CamberOptions"


@pytest.mark.anyio
async def test_served_at_openapi_json_and_docs() -> None:
    app = create_app()
    transport = httpx.ASGITransport(app=app)
    async with httpx.AsyncClient(transport=transport, base_url="http://test") as client:
        assert (await client.get("/openapi.json")).json() == app.openapi()
        docs = await client.get("/docs")
    assert docs.status_code == 200 and "swagger" in docs.text.lower()


def test_a_surface_takes_sections_as_json_or_a_mesh_file(spec: dict) -> None:
    content = spec["paths"]["/v1/camber/surface"]["post"]["requestBody"]["content"]
    assert content["application/json"] == {
        "schema": {"$ref": "#/components/schemas/SurfaceRequest"}}
    form = content["multipart/form-data"]
    assert form["encoding"] == {"options": {"contentType": "application/json"}}
    assert form["schema"]["required"] == ["file"]
    assert form["schema"]["properties"]["file"]["format"] == "binary"
    assert form["schema"]["properties"]["options"]["$ref"] == (
        "#/components/schemas/SurfaceOptions")
    answer = spec["paths"]["/v1/camber/surface"]["post"]["responses"]["200"]["content"]
    assert answer["application/json"]["schema"] == {
        "$ref": "#/components/schemas/SurfaceResponse"}
