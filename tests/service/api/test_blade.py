"""The ``blade`` option of the three camber endpoints: accepted, answered with the fields of
``camberline.BladeParameters`` as the contract declares them, refused when out of range."""

from __future__ import annotations

import dataclasses
import json

import httpx
import numpy as np
import pytest

import camberline
from camberline.service.api.schemas import (
    BladeOptions,
    BladeParameters,
    CamberOptions,
    CamberRequest,
    CamberResponse,
)
from camberline.service.compute.task import NO_LIMITS, Blade, compute
from support.sections import PRITCHARD_SAMPLE, blade_dat, naca_points

from ..helpers import problem

pytestmark = pytest.mark.anyio

TEXT, TRUTH = blade_dat()
PITCH = PRITCHARD_SAMPLE.pitch
FIELDS = [field.name for field in dataclasses.fields(camberline.BladeParameters)]


def expected(axial=(1.0, 0.0), pitch: float | None = PITCH) -> camberline.BladeParameters:
    result = camberline.extract_camber(camberline.read_dat(TEXT))
    return camberline.blade_parameters(result, axial=axial, pitch=pitch)


def assert_same(answer: dict, parameters: camberline.BladeParameters) -> None:
    """The answer's blade object is ``parameters``, field for field."""
    assert list(answer) == FIELDS
    for name in FIELDS:
        value = getattr(parameters, name)
        if isinstance(value, camberline.EdgeCircle):
            assert answer[name]["centre"] == pytest.approx(value.centre.tolist(), abs=1e-12)
            assert answer[name]["radius"] == pytest.approx(value.radius, abs=1e-12)
            assert answer[name]["residual"] == pytest.approx(value.residual, abs=1e-12)
        elif value is None:
            assert answer[name] is None
        else:
            np.testing.assert_allclose(answer[name], value, rtol=0, atol=1e-12, err_msg=name)


async def test_camber_answers_the_blade_parameters(client: httpx.AsyncClient) -> None:
    response = await client.post("/v1/camber", json={
        "dat": TEXT, "options": {"blade": {"axial": [1, 0], "pitch": PITCH}}})
    assert response.status_code == 200, response.text
    answer = response.json()
    blade = answer["blade"]
    assert_same(blade, expected())
    # Pritchard's parameters come back (the core's tolerances: 0.5 deg, 3 %, 1 deg, 0.5 %).
    assert blade["inlet_angle_deg"] == pytest.approx(TRUTH.inlet_angle_deg, abs=0.5)
    assert blade["outlet_angle_deg"] == pytest.approx(TRUTH.outlet_angle_deg, abs=0.5)
    assert blade["camber_angle_deg"] == pytest.approx(92.0, abs=1.0)
    assert blade["le_circle"]["radius"] == pytest.approx(TRUTH.le_radius, rel=0.03)
    assert blade["te_circle"]["radius"] == pytest.approx(TRUTH.te_radius, rel=0.03)
    assert blade["le_circle"]["centre"] == pytest.approx(TRUTH.le_centre.tolist(), abs=1e-4)
    assert blade["te_wedge_deg"] == pytest.approx(TRUTH.te_wedge_deg, abs=1.0)
    assert blade["throat"] == pytest.approx(TRUTH.throat, rel=5e-3)
    assert blade["solidity"] == pytest.approx(blade["chord"] / PITCH, rel=1e-12)
    assert answer["timings_ms"]["blade"] > 0
    assert CamberResponse.model_validate(answer).model_dump(mode="json") == answer


async def test_angles_are_measured_from_axial(client: httpx.AsyncClient) -> None:
    # Axial along -y: every direction is 90 degrees further counter-clockwise from it.
    answer = (await client.post("/v1/camber", json={
        "dat": TEXT, "options": {"blade": {"axial": [0, -2]}}})).json()
    assert_same(answer["blade"], expected(axial=(0.0, -1.0), pitch=None))
    assert answer["blade"]["inlet_angle_deg"] == pytest.approx(35.0 + 90.0, abs=0.5)
    assert answer["blade"]["throat"] is None and answer["blade"]["throat_points"] is None


async def test_no_blade_unless_asked(client: httpx.AsyncClient) -> None:
    for options in ({}, {"blade": None}):
        answer = (await client.post("/v1/camber", json={"dat": TEXT, "options": options})).json()
        assert answer["blade"] is None and "blade" not in answer["timings_ms"]


async def test_file_upload_takes_the_blade_option(client: httpx.AsyncClient) -> None:
    response = await client.post(
        "/v1/camber/file", files={"file": ("pritchard.dat", TEXT.encode())},
        data={"options": json.dumps({"blade": {"pitch": PITCH}})})
    assert response.status_code == 200, response.text
    assert_same(response.json()["blade"], expected())


async def test_batch_answers_each_items_blade(client: httpx.AsyncClient) -> None:
    items = [{"dat": TEXT, "options": {"blade": {"pitch": PITCH}}},
             {"dat": TEXT, "options": {"blade": {"pitch": 0.05}}},  # overlaps its neighbours
             {"dat": TEXT}]
    response = await client.post("/v1/camber/batch", json={"items": items})
    assert response.status_code == 200, response.text
    first, second, third = response.json()["items"]
    assert_same(first["result"]["blade"], expected())
    assert second["result"] is None and second["error"]["code"] == "invalid_option"
    assert "overlaps" in second["error"]["detail"]
    assert third["result"]["blade"] is None


@pytest.mark.parametrize("blade, detail", [
    ({"axial": [0, 0]}, "axial must be a finite, non-zero direction"),
    ({"axial": [1e-320, 0]}, None),  # a direction however short: accepted
    ({"pitch": 0.05}, "pitch is too small: the section overlaps its neighbours"),
])
async def test_the_cores_refusals_are_invalid_option(client: httpx.AsyncClient, blade: dict,
                                                     detail: str | None) -> None:
    response = await client.post("/v1/camber", json={"dat": TEXT, "options": {"blade": blade}})
    if detail is None:
        assert response.status_code == 200, response.text
    else:
        assert problem(response, 422, "invalid_option")["detail"] == detail


@pytest.mark.parametrize("blade, kind, loc", [
    ({"pitch": 0}, "greater_than", ["pitch"]),
    ({"pitch": -0.5}, "greater_than", ["pitch"]),
    ({"pitch": "0.7"}, "float_type", ["pitch"]),
    ({"axial": [1.0]}, "missing", ["axial", 1]),
    ({"axial": [1.0, 0.0, 0.0]}, "too_long", ["axial"]),
    ({"axial": [True, 0.0]}, "float_type", ["axial", 0]),
    ({"axial": "x"}, "tuple_type", ["axial"]),
    ({"stagger": 30}, "extra_forbidden", []),
    (True, "model_attributes_type", []),
])
async def test_the_schema_refuses_what_it_can_say(client: httpx.AsyncClient, blade, kind: str,
                                                  loc: list) -> None:
    response = await client.post("/v1/camber", json={"dat": TEXT, "options": {"blade": blade}})
    errors = problem(response, 422, "invalid_request")["errors"]
    assert [(e["type"], e["loc"]) for e in errors] == [
        (kind, ["body", "options", "blade", *loc])]


def test_blade_options_are_the_compute_tasks() -> None:
    assert list(BladeOptions.model_fields) == [f.name for f in dataclasses.fields(Blade)]
    assert BladeOptions().to_blade() == Blade()
    assert CamberOptions().to_options().blade is None
    options = CamberOptions.model_validate({"blade": {"axial": [0, 1], "pitch": 2}})
    assert options.to_options().blade == Blade(axial=(0.0, 1.0), pitch=2.0)


@pytest.mark.parametrize("body", [
    {"points": naca_points("4412"), "options": {"blade": {"pitch": 0.8}}},  # te_circle null
    {"dat": TEXT, "options": {"blade": {}}},  # no pitch: throat and solidity null
], ids=["naca4412", "no pitch"])
def test_blade_answers_are_what_the_contract_declares(body: dict) -> None:
    answer = compute(CamberRequest.model_validate(body).to_section(), NO_LIMITS)
    assert CamberResponse.model_validate(answer).model_dump(mode="json") == answer
    assert list(BladeParameters.model_fields) == list(answer["blade"]) == FIELDS
