"""``POST /v1/camber/surface``: a mesh upload or JSON sections, the core's surface in the
answer as the contract declares it, the mesh exports, the limits and the per-station errors."""

from __future__ import annotations

import base64
import dataclasses
import io
import json
import time
from typing import Any

import httpx
import numpy as np
import pytest
import trimesh

import camberline
from camberline.service.api.surface_schemas import SurfaceOptions, SurfaceResponse
from camberline.service.compute import surface as task
from support.wings import RotorBlade, Wing

from ..helpers import problem, serve

pytestmark = pytest.mark.anyio

WING = Wing()
BLADE = RotorBlade()
Z_AXIS = [0.0, 0.0, 1.0]
WING_STL = WING.mesh().export(file_type="stl")
SPANWISE = ("stations", "chord", "twist_deg", "max_camber", "max_camber_at", "max_thickness",
            "max_thickness_at", "leading_edge", "trailing_edge", "camber")


def upload(data: bytes, options: dict[str, Any] | None = None, name: str = "wing.stl"
           ) -> dict[str, Any]:
    """The keyword arguments of a multipart request for a mesh file."""
    fields = {} if options is None else {"data": {"options": json.dumps(options)}}
    return {"files": {"file": (name, data, "application/octet-stream")}, **fields}


def answered(response: httpx.Response) -> dict[str, Any]:
    """The answer, checked against the contract: every key declared, and only those."""
    assert response.status_code == 200, response.text
    answer = response.json()
    assert SurfaceResponse.model_validate(answer).model_dump(mode="json") == answer
    return answer


def nulled(values: np.ndarray) -> list:
    """An array as the answer spells it: NaN (a failed station) as null."""
    return [None if np.isnan(row).any() else row for row in values.tolist()]


def assert_the_cores(answer: dict[str, Any], surface: camberline.CamberSurface) -> None:
    """The answer holds the core's surface, computed in this process."""
    assert answer["cut"] == surface.cut
    assert answer["span_axis"] == pytest.approx(surface.span_axis.tolist(), abs=1e-15)
    for name in SPANWISE:
        found = answer[name]
        if name == "camber":
            expected = [nulled(line) if ok else None
                        for line, ok in zip(surface.camber, surface.ok, strict=True)]
        else:
            expected = nulled(getattr(surface, name))
        assert [row is None for row in found] == [row is None for row in expected], name
        assert np.array([row for row in found if row is not None], dtype=float) == (
            pytest.approx(np.array([row for row in expected if row is not None]), abs=1e-12))
    assert answer["errors"] == [None if error is None else {"code": error.code,
                                                              "detail": error.message}
                                for error in surface.errors]
    assert answer["warnings"] == [[] if section is None else [
        {"code": warning.code, "detail": warning.detail} for warning in section.warnings]
        for section in surface.sections]


async def test_a_mesh_upload_is_the_cores_surface(client: httpx.AsyncClient) -> None:
    options = {"stations": 20, "span_axis": Z_AXIS, "blade": {"pitch": 1.0}}
    answer = answered(await client.post("/v1/camber/surface", **upload(WING_STL, options)))
    surface = camberline.camber_surface(camberline.read_mesh(WING_STL, "stl"), stations=20,
                                        span_axis=Z_AXIS, blade={"pitch": 1.0})
    assert_the_cores(answer, surface)
    # The tolerances against the generated wing, at stations between its sections.
    z = np.array(answer["stations"])
    assert np.array(answer["chord"]) / WING.chord(z) == pytest.approx(1.0, abs=2e-3)
    assert answer["twist_deg"] == pytest.approx(WING.chord_angle_deg(z), abs=0.1)
    assert answer["max_camber"] == pytest.approx(WING.max_camber(z), abs=1e-3)
    assert [blade["solidity"] for blade in answer["blades"]] == pytest.approx(
        [blade.solidity for blade in surface.blades], abs=1e-12)
    assert answer["mesh"] is None
    assert set(answer["timings_ms"]) == {"read", "cut", "plan", "stations", "assemble"}


async def test_stacked_sections_as_json(client: httpx.AsyncClient) -> None:
    sections = WING.sections()[::5]
    answer = answered(await client.post("/v1/camber/surface", json={
        "sections": [section.tolist() for section in sections[::-1]],  # any order
        "options": {"method": "heat", "resolution": 200, "outline": "polygon"}}))
    assert_the_cores(answer, camberline.camber_surface(sections, method="heat", resolution=200,
                                                       outline="polygon"))
    assert answer["stations"] == pytest.approx(WING.section_z[::5], abs=1e-12)
    assert answer["twist_deg"] == pytest.approx(WING.chord_angle_deg(WING.section_z[::5]),
                                                abs=0.1)
    assert answer["blades"] is None and "read" not in answer["timings_ms"]


async def test_each_station_has_its_warnings(client: httpx.AsyncClient) -> None:
    sections = [section.copy() for section in WING.sections()[::5]]
    sections[1][len(sections[1]) // 4, 1] += 0.2  # a point flung off the outline
    answer = answered(await client.post("/v1/camber/surface", json={
        "sections": [section.tolist() for section in sections]}))
    assert [[warning["code"] for warning in found] for found in answer["warnings"]] == [
        [], ["spike"], *[[]] * (len(sections) - 2)]
    assert answer["errors"] == [None] * len(sections)


@pytest.mark.parametrize("file_type", list(camberline.MeshFormat))
async def test_the_camber_surface_exports(client: httpx.AsyncClient, file_type: str) -> None:
    answer = answered(await client.post("/v1/camber/surface", **upload(WING_STL, {
        "stations": 8, "span_axis": Z_AXIS, "export": file_type})))
    mesh = answer["mesh"]
    expected = camberline.camber_surface(camberline.read_mesh(WING_STL, "stl"), stations=8,
                                         span_axis=Z_AXIS).to_mesh()
    assert (mesh["format"], mesh["faces"], mesh["vertices"]) == (file_type, 7 * 100 * 2, 808)
    back = trimesh.load_mesh(io.BytesIO(base64.b64decode(mesh["data"])), file_type=file_type)
    assert len(back.faces) == len(expected.faces)
    assert back.area == pytest.approx(expected.area, rel=1e-6)
    assert answer["timings_ms"]["export"] > 0


async def test_failed_stations_are_reported_and_the_others_answered(
        client: httpx.AsyncClient) -> None:
    holed = WING.mesh()
    centres = holed.triangles_center
    holed.update_faces(~((np.abs(centres[:, 2] - 2.5) < 0.1)
                         & (centres[:, 1] > WING.quarter_chord(2.5)[1])))
    answer = answered(await client.post("/v1/camber/surface", **upload(
        holed.export(file_type="stl"),
        {"stations": [1.0, 2.5, 4.0, 6.0], "span_axis": Z_AXIS, "export": "obj"})))
    assert [error and error["code"] for error in answer["errors"]] == [
        None, "open_section", None, "no_section"]
    assert all(error["detail"] for error in answer["errors"][1::2])
    for name in SPANWISE[1:]:
        assert answer[name][1] is None and answer[name][3] is None, name
        assert answer[name][0] is not None and answer[name][2] is not None, name
    assert answer["mesh"]["faces"] == 0  # no two neighbouring stations both answered


@pytest.mark.parametrize(
    "data, name, code",
    [(b"this is not a mesh", "part.stl", "not_a_mesh"),
     (b"\x00" * 200, "part.stl", "not_a_mesh"),
     (b"v 0 0 0\nv 1 0 0\n", "points.obj", "not_a_mesh"),
     (WING_STL, "wing.step", "unsupported_format"),
     (WING_STL, "wing", "unsupported_format")],
)
async def test_a_file_that_is_not_a_mesh(client: httpx.AsyncClient, data: bytes, name: str,
                                         code: str) -> None:
    response = await client.post("/v1/camber/surface", **upload(data, {}, name=name))
    problem(response, 422, code)


async def test_the_limits_are_settings() -> None:
    small = {"max_stations": 5, "max_triangles": 10_000, "max_points": 100,
             "max_resolution": 256, "max_body_bytes": 1000,
             "max_mesh_bytes": len(WING_STL) + 1000}
    coarse = Wing(n_chord=41, n_sections=6).mesh().export(file_type="stl")
    async with serve(**small) as (_, client):
        # Bodies past the service's usual limit, within the surface's own.
        answered(await client.post("/v1/camber/surface", **upload(coarse, {"stations": 5})))
        detail = problem(await client.post("/v1/camber/surface", **upload(
            coarse, {"stations": 6})), 422, "too_many_stations")["detail"]
        assert "at most 5" in detail
        assert "at most 10000" in problem(await client.post("/v1/camber/surface", **upload(
            WING_STL, {"stations": 5})), 422, "too_many_triangles")["detail"]
        problem(await client.post("/v1/camber/surface", **upload(WING_STL + b"\x00" * 2000)),
                413, "body_too_large")
        problem(await client.post("/v1/camber/surface", **upload(
            coarse, {"stations": 5, "resolution": 512})), 422, "invalid_option")
        sections = [section.tolist() for section in Wing(n_chord=61).sections()[:2]]
        problem(await client.post("/v1/camber/surface", json={"sections": sections}),
                422, "too_many_points")
        problem(await client.post("/v1/camber", json={"points": [[0.0, 0.0]] * 200}),
                413, "body_too_large")  # the other paths keep theirs


async def test_each_station_is_admitted_by_its_cost(client: httpx.AsyncClient) -> None:
    sections = [section.tolist() for section in Wing(n_chord=61).sections()[:3]]
    started = time.perf_counter()
    detail = problem(await client.post("/v1/camber/surface", json={
        "sections": sections, "options": {"method": "heat", "resolution": 2048}}),
        422, "too_costly")["detail"]
    assert time.perf_counter() - started < 2  # refused before any field is computed
    assert "method fmm" in detail


async def test_upload_field_errors(client: httpx.AsyncClient) -> None:
    async def errors(**request: Any) -> list[tuple[str, list]]:
        body = problem(await client.post("/v1/camber/surface", **request), 422,
                       "invalid_request")
        return [(error["type"], error["loc"]) for error in body["errors"]]

    assert await errors(files={"other": ("a.stl", WING_STL)}) == [("missing", ["body", "file"])]
    assert await errors(**upload(WING_STL), data={"options": "{not json"}) == [
        ("json_invalid", ["body", "options"])]
    assert await errors(**upload(WING_STL, {"stations": 2.5})) == [
        ("int_type", ["body", "options", "stations", "count"])]
    assert await errors(**upload(WING_STL, {"stations": [1.0, "2"]})) == [
        ("float_type", ["body", "options", "stations", "positions", 1])]
    # Unknown fields are one error, at their object, before the rest is looked at.
    assert await errors(**upload(WING_STL, {"cut": "cone", "<b>x</b>": 1})) == [
        ("extra_forbidden", ["body", "options"])]
    broken = await client.post("/v1/camber/surface", content=b"--x\r\nnot a form",
                               headers={"content-type": "multipart/form-data; boundary=x"})
    problem(broken, 400, "bad_request")


async def test_a_text_field_is_no_mesh_file(client: httpx.AsyncClient) -> None:
    # As /v1/camber/file refuses a text field for its file (test_limits).
    body = problem(await client.post("/v1/camber/surface", files={"file": (None, "solid x")}),
                   422, "invalid_request")
    assert [(error["type"], error["loc"], error["msg"]) for error in body["errors"]] == [
        ("file_type", ["body", "file"],
         "Expected a file part (with a filename), not a text field")]


async def test_a_repeated_part_is_refused(client: httpx.AsyncClient) -> None:
    # As /v1/camber/file refuses one (test_limits): the first would go unseen.
    two = await client.post("/v1/camber/surface", files=[
        ("file", ("a.stl", WING_STL)), ("file", ("b.stl", WING_STL))])
    assert problem(two, 422, "invalid_request")["errors"] == [
        {"loc": ["body", "file"], "type": "too_long", "msg": "Expected one file part, got 2"}]
    options = json.dumps({"stations": 3})
    twice = await client.post("/v1/camber/surface", files={"file": ("a.stl", WING_STL)},
                              data={"options": [options, options]})
    assert problem(twice, 422, "invalid_request")["errors"] == [
        {"loc": ["body", "options"], "type": "too_long",
         "msg": "Expected one options part, got 2"}]


async def test_json_request_errors(client: httpx.AsyncClient) -> None:
    flat = [[[0.0, 0.0], [1.0, 0.0], [0.5, 0.1]]]
    body = problem(await client.post("/v1/camber/surface", json={"sections": flat}), 422,
                   "invalid_request")
    assert (body["errors"][0]["type"], body["errors"][0]["loc"]) == (
        "missing", ["body", "sections", 0, 0, 2])
    sections = [section.tolist() for section in WING.sections()[:2]]
    problem(await client.post("/v1/camber/surface", json={
        "sections": sections, "options": {"stations": 3}}), 422, "invalid_option")
    # An option every station refuses is refused once, for the surface.
    problem(await client.post("/v1/camber/surface", json={
        "sections": sections, "options": {"plain": True, "convention": "chord-normal"}}),
        422, "invalid_option")
    problem(await client.post("/v1/camber/surface", json={
        "sections": sections, "options": {"cut": "cylinder"}}), 422, "invalid_option")


async def test_a_rotor_blade_on_cylinders_gives_its_metal_angles(
        client: httpx.AsyncClient) -> None:
    middle = (BLADE.section_r[1:] + BLADE.section_r[:-1]) / 2  # between its sections
    stl = BLADE.mesh().export(file_type="stl")
    answer = answered(await client.post("/v1/camber/surface", **upload(
        stl, {"stations": middle.tolist(), "cut": "cylinder", "span_axis": Z_AXIS, "blade": {}},
        name="blade.STL")))
    mesh = camberline.read_mesh(stl, "stl")
    assert_the_cores(answer, camberline.camber_surface(mesh, stations=middle, cut="cylinder",
                                                       span_axis=Z_AXIS))
    assert answer["errors"] == [None] * len(middle)
    outlet = [blade["outlet_angle_deg"] for blade in answer["blades"]]
    inlet = [blade["inlet_angle_deg"] for blade in answer["blades"]]
    assert outlet == pytest.approx(BLADE.outlet_deg(middle), abs=1.0)
    assert inlet == pytest.approx(BLADE.inlet_deg(middle), abs=1.25)  # as the core's test
    radius = [np.hypot(*np.array(line)[:, :2].T) for line in answer["camber"]]
    assert np.abs(np.array(radius) - middle[:, None]).max() < 1e-12


def test_options_are_the_cores_and_the_compute_tasks() -> None:
    # The core's extraction options, then the tasks' own, with their defaults: a request's
    # options reach both whole.
    core = [info.name for info in camberline.Options.info()]
    own = [f.name for f in dataclasses.fields(task.SurfaceOptions) if f.name != "extraction"]
    assert list(SurfaceOptions.model_fields) == core + own
    assert SurfaceOptions().to_options() == task.SurfaceOptions()
    options = SurfaceOptions.model_validate({
        "stations": [1.0, 2.0], "cut": "cylinder", "span_axis": [0, 0, 1],
        "blade": {"pitch": 2.0}, "export": "glb"}).to_options()
    assert (options.cut, options.export, options.blade.pitch) == (
        camberline.Cut.CYLINDER, camberline.MeshFormat.GLB, 2.0)
    assert type(options.cut) is camberline.Cut and type(options.export) is camberline.MeshFormat
