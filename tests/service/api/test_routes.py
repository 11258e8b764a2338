"""The endpoints, in-process through the ASGI interface with the app's lifespan."""

from __future__ import annotations

import asyncio
import json
import os
import random
import signal
import time

import httpx
import numpy as np
import pytest

from camberline.service.api.schemas import CamberRequest
from support.configurations import SLAT_MAIN_FLAP, as_dat, slat_main_flap
from support.processes import process_state
from support.sections import SLOW_OPTIONS, naca_points
from support.truth import DATA

from ..helpers import problem, serve, worker_pids

pytestmark = pytest.mark.anyio

NACA4412 = naca_points("4412")


def assert_naca4412(answer: dict) -> None:
    assert answer["max_camber"]["value"] == pytest.approx(0.04, abs=5e-4)
    assert answer["max_camber"]["at"] == pytest.approx(0.4, abs=0.02)
    assert answer["max_thickness"]["value"] == pytest.approx(0.12, abs=5e-4)
    assert answer["chord"] == pytest.approx(1.0, abs=1e-4)


async def test_points(client: httpx.AsyncClient) -> None:
    response = await client.post("/v1/camber", json={"points": NACA4412,
                                                     "options": {"stations": [0.4]}})
    assert response.status_code == 200
    assert response.headers["content-type"] == "application/json"
    answer = response.json()
    assert_naca4412(answer)
    assert answer["stations"]["camber"] == pytest.approx([0.04], abs=5e-4)
    assert answer["images"] is None
    assert answer["input_kind"] == "ordered"


async def test_point_cloud(client: httpx.AsyncClient) -> None:
    shuffled = random.Random(4).sample(NACA4412[1:], len(NACA4412) - 1)
    answer = (await client.post("/v1/camber", json={"points": shuffled})).json()
    assert answer["input_kind"] == "point_cloud"
    assert answer["max_camber"]["value"] == pytest.approx(0.04, abs=2e-3)


async def test_dat_text(client: httpx.AsyncClient) -> None:
    text = (DATA / "e694.dat").read_text()
    response = await client.post("/v1/camber", json={"dat": text, "options": {"images": ["ridge"]}})
    assert response.status_code == 200
    answer = response.json()
    assert answer["images"]["ridge"].startswith("data:image/png;base64,")
    assert answer["max_thickness"]["value"] > 0.05


async def test_file_upload(client: httpx.AsyncClient) -> None:
    content = (DATA / "e694.dat").read_bytes()
    files = {"file": ("e694.dat", content, "application/octet-stream")}
    plain = (await client.post("/v1/camber/file", files=files)).json()
    assert plain["stations"] is None
    response = await client.post(
        "/v1/camber/file", files=files,
        data={"options": json.dumps({"method": "heat", "stations": [0.5]})},
    )
    assert response.status_code == 200
    answer = response.json()
    assert answer["method"] == "heat"
    assert answer["max_camber"]["value"] == pytest.approx(plain["max_camber"]["value"], abs=2e-3)
    assert len(answer["stations"]["thickness"]) == 1


async def test_file_upload_options_as_a_json_part(client: httpx.AsyncClient) -> None:
    # What the contract describes (encoding application/json) and generated clients send.
    files = {"file": ("e694.dat", (DATA / "e694.dat").read_bytes()),
             "options": (None, json.dumps({"method": "heat"}), "application/json")}
    response = await client.post("/v1/camber/file", files=files)
    assert response.status_code == 200, response.text
    assert response.json()["method"] == "heat"


async def test_file_upload_with_bad_options(client: httpx.AsyncClient) -> None:
    files = {"file": ("e694.dat", (DATA / "e694.dat").read_bytes())}
    for options, loc in (('{"method": "bem"}', ["body", "options", "method"]),
                         ("{not json", ["body", "options"])):
        response = await client.post("/v1/camber/file", files=files, data={"options": options})
        assert problem(response, 422, "invalid_request")["errors"][0]["loc"] == loc


async def test_file_upload_needs_a_file(client: httpx.AsyncClient) -> None:
    response = await client.post("/v1/camber/file", files={"options": (None, "{}")})
    assert problem(response, 422, "invalid_request")["errors"][0]["loc"] == ["body", "file"]


async def test_undecodable_bytes_in_the_name_line(client: httpx.AsyncClient) -> None:
    content = b"Profil \xe4\xfc\xdf\n" + (DATA / "e694.dat").read_bytes().split(b"\n", 1)[1]
    response = await client.post("/v1/camber/file", files={"file": ("x.dat", content)})
    assert response.status_code == 200


async def test_batch_keeps_order_and_reports_each_item() -> None:
    async with serve(workers=2) as (_, client):
        items = [
            {"points": NACA4412},
            {"points": [[float("nan"), 0.0]]},  # serialised by httpx as NaN: schema error
            {"points": NACA4412[:2]},
            {"dat": "nothing to read here\n"},
            {"points": NACA4412, "options": {"resolution": 2}},
            {"points": naca_points("0012"), "options": {"plain": True}},
        ]
        content = json.dumps({"items": items})  # allow_nan: the NaN literal goes on the wire
        response = await client.post("/v1/camber/batch", content=content,
                                     headers={"content-type": "application/json"})
    assert response.status_code == 200
    outcomes = response.json()["items"]
    assert len(outcomes) == len(items)
    assert_naca4412(outcomes[0]["result"])
    assert outcomes[0]["error"] is None
    codes = [None if o["error"] is None else o["error"]["code"] for o in outcomes]
    assert codes == [None, "invalid_request", "too_few_points", "parse_error", "invalid_option",
                     None]
    assert outcomes[1]["error"]["errors"] == [
        {"loc": ["points", 0, 0], "msg": "Input should be a finite number",
         "type": "finite_number"}]
    assert all(o["error"]["status"] == 422 for o in outcomes[1:5])
    assert outcomes[5]["result"]["plain"] is True
    assert outcomes[5]["result"]["max_camber"]["value"] == pytest.approx(0.0, abs=1e-3)


async def test_batch_limit() -> None:
    async with serve(batch_limit=2) as (_, client):
        response = await client.post("/v1/camber/batch",
                                     json={"items": [{"points": NACA4412}] * 3})
    problem(response, 422, "too_many_items")


async def test_batch_of_one_slow_item_times_out_alone() -> None:
    async with serve(workers=2, task_timeout_s=0.5, cost_scale=0) as (_, client):
        response = await client.post("/v1/camber/batch", json={"items": [
            {"points": NACA4412, "options": SLOW_OPTIONS}, {"points": NACA4412}]})
    first, second = response.json()["items"]
    assert first["error"]["code"] == "timeout" and first["error"]["status"] == 504
    assert_naca4412(second["result"])


async def test_documented_examples_work(client: httpx.AsyncClient) -> None:
    for example in CamberRequest.model_config["json_schema_extra"]["examples"]:  # type: ignore[index]
        response = await client.post("/v1/camber", json=example)
        assert response.status_code == 200, response.text
        assert response.json()["max_thickness"]["value"] == pytest.approx(0.12, abs=0.01)


@pytest.mark.parametrize(
    "content, loc",
    [('{"points": [[NaN, 0.0]]}', ["body", "points", 0, 0]),
     ('{"points": [[Infinity, 0.0]]}', ["body", "points", 0, 0]),
     ('{"points": [[1e400, 0.0]]}', ["body", "points", 0, 0]),
     ('{"points": [["1.0", 0.0]]}', ["body", "points", 0, 0]),
     ('{"points": [[1.0, 0.0]], "dat": "1 0"}', ["body"]),
     ('{"points": [[1.0, 0.0]', ["body", 22]),
     ('[1, 2]', ["body"]),
     ("", ["body"])],
)
async def test_malformed_requests(client: httpx.AsyncClient, content: str, loc: list) -> None:
    response = await client.post("/v1/camber", content=content,
                                 headers={"content-type": "application/json"})
    body = problem(response, 422, "invalid_request")
    assert body["errors"][0]["loc"] == loc
    assert "input" not in body["errors"][0]
    assert "1e400" not in response.text and "1.0" not in response.text  # nothing echoed


@pytest.mark.parametrize(
    "points, options, code",
    [(NACA4412[:2], {}, "too_few_points"),
     ([[0.0, 0.0]] * 20, {}, "zero_area"),
     ([[0, 0], [1, 1], [1, 0], [0, 1], [0.5, 0.2], [0.2, 0.1], [0.3, 0.9], [0.9, 0.4],
       [0.6, 0.7], [0.1, 0.3]], {}, "self_intersecting"),
     (NACA4412, {"resolution": 10**12}, "invalid_option"),
     (NACA4412, {"resolution": 4097}, "invalid_option"),
     (NACA4412, {"resolution": -5}, "invalid_option"),
     (NACA4412, {"resolution": 3}, "invalid_option"),
     (NACA4412, {"plain": True, "convention": "chord-normal"}, "invalid_option")],
)
async def test_unusable_sections_are_422(client: httpx.AsyncClient, points: list, options: dict,
                                          code: str) -> None:
    response = await client.post("/v1/camber", json={"points": points, "options": options})
    problem(response, 422, code)


async def test_a_million_points() -> None:
    points = [[0.5 + 0.5 * (i % 7) / 7, 0.01 * (i % 5)] for i in range(10**6)]
    content = json.dumps({"points": points})
    async with serve() as (_, client):  # default 2 MiB limit
        response = await client.post("/v1/camber", content=content,
                                     headers={"content-type": "application/json"})
        problem(response, 413, "body_too_large")
    async with serve(max_body_bytes=64 * 2**20, max_points=20_000) as (_, client):
        response = await client.post("/v1/camber", content=content,
                                     headers={"content-type": "application/json"})
        # Past the contract's bound: refused before a point is looked at.
        assert problem(response, 422, "invalid_request")["errors"] == [
            {"loc": ["body", "points"], "type": "too_long",
             "msg": "List should have at most 100000 items after validation, not 1000000"}]
        response = await client.post("/v1/camber", json={"points": points[:30_000]})
        problem(response, 422, "too_many_points")  # past the service's own limit


async def test_time_limit_is_504_and_the_pool_recovers() -> None:
    async with serve(workers=1, task_timeout_s=0.5, cost_scale=0) as (_, client):
        started = time.perf_counter()
        response = await client.post("/v1/camber", json={"points": NACA4412,
                                                         "options": SLOW_OPTIONS})
        problem(response, 504, "timeout")
        assert "retry-after" not in response.headers
        assert time.perf_counter() - started < 3  # killed at once, not after a 3 s grace period
        assert (await client.post("/v1/camber", json={"points": NACA4412})).status_code == 200


async def test_overload_is_503_with_retry_after() -> None:
    async with serve(workers=1, queue=0, task_timeout_s=1.5, cost_scale=0) as (_, client):
        slow = asyncio.ensure_future(
            client.post("/v1/camber", json={"points": NACA4412, "options": SLOW_OPTIONS}))
        await asyncio.sleep(0.3)
        started = time.perf_counter()
        response = await client.post("/v1/camber", json={"points": NACA4412})
        assert time.perf_counter() - started < 0.5  # no wait for the slow one
        problem(response, 503, "overloaded")
        assert response.headers["retry-after"] == "1"
        problem(await client.get("/readyz"), 503, "overloaded")
        problem(await slow, 504, "timeout")
        assert (await client.get("/readyz")).json() == {"status": "ready"}


async def test_killed_worker_fails_only_its_request() -> None:
    async with serve(workers=2, cost_scale=0) as (app, client):
        pids = await worker_pids(app.state.pool)
        slow = asyncio.ensure_future(
            client.post("/v1/camber", json={"points": NACA4412, "options": SLOW_OPTIONS}))
        await asyncio.sleep(0.5)
        (busy,) = [pid for pid in pids if process_state(pid) == "R"]
        os.kill(busy, signal.SIGKILL)
        quick = await client.post("/v1/camber", json={"points": NACA4412})
        assert quick.status_code == 200
        response = await slow
        problem(response, 503, "worker_lost")
        assert response.headers["retry-after"] == "1"
        for _ in range(3):  # healed: both workers serve again
            assert (await client.post("/v1/camber", json={"points": NACA4412})).status_code == 200
        assert busy not in await worker_pids(app.state.pool)
        metrics = (await client.get("/metrics")).text
        assert 'camber_worker_restarts_total{reason="lost"} 1.0' in metrics


async def test_client_going_away_frees_the_slot() -> None:
    async with serve(workers=1, queue=0, cost_scale=0) as (_, client):
        slow = asyncio.ensure_future(
            client.post("/v1/camber", json={"points": NACA4412, "options": SLOW_OPTIONS}))
        await asyncio.sleep(0.5)
        slow.cancel()  # in-process, cancelling the client cancels the request handler
        with pytest.raises(asyncio.CancelledError):
            await slow
        started = time.perf_counter()
        assert (await client.post("/v1/camber", json={"points": NACA4412})).status_code == 200
        assert time.perf_counter() - started < 2


async def test_health_and_readiness(client: httpx.AsyncClient) -> None:
    assert (await client.get("/healthz")).json() == {"status": "ok"}
    assert (await client.get("/readyz")).json() == {"status": "ready"}


async def test_routing_errors_are_problems(client: httpx.AsyncClient) -> None:
    problem(await client.get("/v2/camber"), 404, "not_found")
    response = await client.get("/v1/camber")
    problem(response, 405, "method_not_allowed")
    assert response.headers["allow"] == "POST"


async def test_a_multi_element_section(client: httpx.AsyncClient) -> None:
    """The same slat, main element and flap as arrays, a .dat file and a cloud: the same
    elements front to back, each as /v1/camber answers it, and the configuration."""
    outlines = slat_main_flap(160)
    bodies = [{"elements": [outline.tolist() for outline in outlines[::-1]]},
              {"dat": as_dat(outlines, ["slat", "main", "flap"], separator="mses"),
               "options": {"stations": [0.5]}},
              {"points": np.random.default_rng(7).permutation(np.vstack(outlines)).tolist()}]
    answers = []
    for body in bodies:
        response = await client.post("/v1/camber/elements", json=body)
        assert response.status_code == 200, response.text
        assert response.headers["content-type"] == "application/json"
        answers.append(response.json())
    for answer in answers:
        assert answer["main"] == 1
        assert [element["chord"] for element in answer["elements"]] == pytest.approx(
            [element.chord for element in SLAT_MAIN_FLAP], rel=2e-3)
        assert answer["angle_deg"] == pytest.approx([30.0, 0.0, -30.0], abs=0.1)
        assert answer["gap"] == pytest.approx(answers[0]["gap"], abs=1e-6)
    assert answers[1]["elements"][2]["stations"]["chord_fraction"] == [0.5]
    assert [e["input_kind"] for e in answers[2]["elements"]] == ["point_cloud"] * 3


async def test_several_bodies_at_v1_camber_point_to_the_elements(client: httpx.AsyncClient
                                                                 ) -> None:
    cloud = np.random.default_rng(8).permutation(np.vstack(slat_main_flap(160))).tolist()
    body = problem(await client.post("/v1/camber", json={"points": cloud}), 422,
                   "multiple_loops")
    assert "/v1/camber/elements" in body["detail"]


async def test_a_refused_element_is_named(client: httpx.AsyncClient) -> None:
    outlines = slat_main_flap(160)
    body = problem(await client.post("/v1/camber/elements", json={
        "elements": [outlines[0].tolist(), outlines[1][:5].tolist()]}), 422, "too_few_points")
    assert body["detail"].startswith("element 2 of 2: ")


async def test_elements_count_their_points_together() -> None:
    outlines = slat_main_flap(160)
    async with serve(max_points=300) as (_, client):
        body = problem(await client.post("/v1/camber/elements", json={
            "elements": [outline.tolist() for outline in outlines]}), 422, "too_many_points")
    assert "480 points in all" in body["detail"]
