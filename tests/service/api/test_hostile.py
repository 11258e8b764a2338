"""Hostile input: every request is answered with a documented status and code, and nothing of
what was sent, nor of the server's insides, comes back in the answer.

In process (one app, pool started, for the module); the same limits over a real socket are
in test_main.py.
"""

from __future__ import annotations

import json
import math
from collections.abc import AsyncIterator, Iterator
from typing import Any

import httpx
import numpy as np
import pytest

from support.sections import naca_points
from support.truth import DATA

from ..helpers import problem, serve

pytestmark = pytest.mark.anyio

NACA0012 = np.array(naca_points("0012"))
NACA4412 = naca_points("4412")
SECRET = "s3cr3t-payload"
"""A marker sent in hostile fields; it must never come back."""
LIMIT = 2 * 1024 * 1024  # the default body limit
LEAKS = ("Traceback", 'File "', "site-packages", "pydantic", "starlette", "Error(")


@pytest.fixture(scope="module")
def anyio_backend() -> str:
    return "asyncio"


@pytest.fixture(scope="module")
async def client() -> AsyncIterator[httpx.AsyncClient]:
    """One app with default settings for the whole module: hostile requests must not hurt it."""
    async with serve() as (_, client):
        yield client


def raw(text: str | bytes, content_type: str | None = "application/json") -> dict[str, Any]:
    """Request arguments sending ``text`` as it is."""
    return {"content": text, "headers": {} if content_type is None else
            {"content-type": content_type}}


def section(points: Any, **options: Any) -> dict[str, Any]:
    """Request arguments for a JSON section (``points`` as JSON-able values)."""
    return {"json": {"points": points, "options": options}}


def upload(content: bytes, options: str | None = None) -> dict[str, Any]:
    """Request arguments for a multipart ``.dat`` upload with optional options text."""
    return {"files": {"file": ("x.dat", content)},
            "data": {} if options is None else {"options": options}}


def dat_text(points: np.ndarray | list[list[float]]) -> str:
    """``points`` as the lines of a Selig ``.dat`` file, with its name line."""
    return "hostile\n" + "".join(f"{x:.6f} {y:.6f}\n" for x, y in points)


def rest(head: str) -> str:
    """``head`` followed by the rest of a valid outline, as JSON text of a request."""
    return '{"points": [' + head + ", " + json.dumps(NACA4412[1:])[1:] + "}"


def assert_clean(response: httpx.Response, *sent: str) -> None:
    """Neither the submitted ``sent`` strings nor server internals are in the answer."""
    for fragment in (*sent, SECRET, *LEAKS):
        assert fragment not in response.text, fragment


def bow_tie() -> list[list[float]]:
    """A NACA 0012 whose aft upper and lower surfaces are swapped: they cross at mid-chord."""
    points = NACA0012.copy()
    points[points[:, 0] > 0.5, 1] *= -1
    return points.tolist()


def self_touching() -> list[list[float]]:
    """A NACA 0012 whose lower surface point at mid-chord is moved onto the upper surface."""
    points = NACA0012.copy()
    half = len(points) // 2
    upper = int(np.argmin(abs(points[:half, 0] - 0.5)))
    lower = half + int(np.argmin(abs(points[half:, 0] - 0.5)))
    points[lower] = points[upper]
    return points.tolist()


def flattened() -> list[list[float]]:
    """A NACA 0012 squashed to a billionth of its thickness: a valid ring of no area."""
    return (NACA0012 * [1.0, 1e-9]).tolist()


def two_loops() -> list[list[float]]:
    """A main element and a flap, each closed, one after the other (a two-element section)."""
    ring = NACA0012[:-1]
    flap = ring * 0.3 + [1.05, -0.05]
    return np.vstack([ring, ring[:1], flap, flap[:1]]).tolist()


CASES = [
    # Coordinates that are not finite numbers.
    pytest.param("/v1/camber", raw(rest("[NaN, 0.0]")), 422, "invalid_request",
                 ["body", "points", 0, 0], ("NaN",), id="nan"),
    pytest.param("/v1/camber", raw(rest("[Infinity, 0.0]")), 422, "invalid_request",
                 ["body", "points", 0, 0], ("Infinity",), id="infinity"),
    pytest.param("/v1/camber", raw(rest("[1.0, -Infinity]")), 422, "invalid_request",
                 ["body", "points", 0, 1], ("Infinity",), id="minus-infinity"),
    pytest.param("/v1/camber", raw(rest("[1e400, 0.0]")), 422, "invalid_request",
                 ["body", "points", 0, 0], ("1e400", "inf"), id="overflowing-exponent"),
    pytest.param("/v1/camber", raw(rest(f'["{SECRET}", 0.0]')), 422, "invalid_request",
                 ["body", "points", 0, 0], (), id="string"),
    pytest.param("/v1/camber", raw(rest('["1.0", 0.0]')), 422, "invalid_request",
                 ["body", "points", 0, 0], ("1.0",), id="numeric-string"),
    pytest.param("/v1/camber", raw(rest("[true, 0.0]")), 422, "invalid_request",
                 ["body", "points", 0, 0], ("true",), id="boolean"),
    pytest.param("/v1/camber", raw(rest("[null, 0.0]")), 422, "invalid_request",
                 ["body", "points", 0, 0], ("null",), id="null"),
    pytest.param("/v1/camber", raw(rest("[1.0, 0.0, 7.25]")), 422, "invalid_request",
                 ["body", "points", 0], ("7.25",), id="three-values"),
    pytest.param("/v1/camber", raw(rest("[0.5]")), 422, "invalid_request",
                 ["body", "points", 0, 1], (), id="one-value"),
    pytest.param("/v1/camber", raw(rest("9" * 5000)), 400, "bad_request", None, ("9999",),
                 id="5000-digit-integer"),
    # Too few points.
    pytest.param("/v1/camber", section([]), 422, "too_few_points", None, (), id="no-points"),
    pytest.param("/v1/camber", section(NACA4412[:1]), 422, "too_few_points", None, (),
                 id="one-point"),
    pytest.param("/v1/camber", section(NACA4412[:2]), 422, "too_few_points", None, (),
                 id="two-points"),
    # Bodies that cannot be parsed or are not JSON at all.
    pytest.param("/v1/camber", raw("[" * 100_000 + "]" * 100_000), 400, "bad_request", None,
                 ("[[[",), id="array-100k-deep"),
    pytest.param("/v1/camber",
                 raw('{"points": [], "options": ' + '{"a": ' * 40_000 + "1" + "}" * 40_001),
                 400, "bad_request", None, ('{"a"',), id="object-40k-deep"),
    pytest.param("/v1/camber",
                 raw('{"points": [], "options": ' + '{"a": ' * 100_000 + "1" + "}" * 100_001),
                 422, "invalid_request", ["body"], ('{"a"',), id="object-100k-deep"),
    pytest.param("/v1/camber", raw('{"points": [[1.0, 0.0]'), 422, "invalid_request",
                 ["body", 22], ("1.0",), id="truncated-json"),
    pytest.param("/v1/camber", raw(f'{{"dat": "x"}} {SECRET}'), 422, "invalid_request",
                 ["body", 13], (), id="trailing-garbage"),
    pytest.param("/v1/camber", raw(b'{"dat": "\xff\xfe\xfa"}'), 400, "bad_request", None, (),
                 id="not-utf8"),
    pytest.param("/v1/camber", raw(""), 422, "invalid_request", ["body"], (), id="empty-body"),
    pytest.param("/v1/camber", raw(f'["{SECRET}"]'), 422, "invalid_request", ["body"], (),
                 id="top-level-array"),
    # Bodies of another media type than the endpoint's, refused before they are read.
    pytest.param("/v1/camber", raw(json.dumps({"points": NACA4412}), "text/plain"), 415,
                 "unsupported_media_type", None, (), id="text-plain"),
    pytest.param("/v1/camber", raw(f"<points>{SECRET}</points>", "application/xml"), 415,
                 "unsupported_media_type", None, (), id="xml"),
    pytest.param("/v1/camber", raw(json.dumps({"points": NACA4412}), None), 415,
                 "unsupported_media_type", None, (), id="no-content-type"),
    pytest.param("/v1/camber/file", raw(json.dumps({"dat": SECRET})), 415,
                 "unsupported_media_type", None, (), id="json-to-upload"),
    pytest.param("/v1/camber", {"files": {"file": ("x.dat", SECRET.encode())}}, 415,
                 "unsupported_media_type", None, (), id="upload-to-json"),
    pytest.param("/v1/camber/batch", raw(json.dumps({"items": [{"dat": SECRET}]}), "text/csv"),
                 415, "unsupported_media_type", None, (), id="csv-to-batch"),
    # Malformed multipart parts: clear messages, no Python type names.
    pytest.param("/v1/camber/file", {"files": {"file": (None, SECRET)}}, 422,
                 "invalid_request", ["body", "file"], ("class", "str"), id="file-as-text"),
    pytest.param("/v1/camber/file",
                 {"files": {"file": ("x.dat", b"1 0"), "options": ("o.json", b"{}")}}, 422,
                 "invalid_request", ["body", "options"], ("bytes",), id="options-as-file"),
    pytest.param("/v1/camber/file",
                 {"files": [("file", ("a.dat", SECRET.encode())), ("file", ("b.dat", b"x"))]},
                 422, "invalid_request", ["body", "file"], (), id="two-files"),
    # Uploads and .dat text that hold no outline.
    pytest.param("/v1/camber/file", upload(bytes(range(256)) * 64), 422, "parse_error", None,
                 (), id="binary-upload"),
    pytest.param("/v1/camber/file", upload(b""), 422, "parse_error", None, (),
                 id="empty-upload"),
    pytest.param("/v1/camber/file",
                 upload((dat_text(NACA0012[:80]) + f"{SECRET} here\n"
                         + dat_text(NACA0012[80:]).split("\n", 1)[1]).encode()),
                 422, "parse_error", None, (), id="text-in-the-middle-upload"),
    pytest.param("/v1/camber",
                 {"json": {"dat": dat_text(NACA0012[:80]) + f"{SECRET}\n"
                           + dat_text(NACA0012[80:]).split("\n", 1)[1]}},
                 422, "parse_error", None, (), id="text-in-the-middle-dat"),
    pytest.param("/v1/camber", {"json": {"dat": "\x00" * 1000}}, 422, "parse_error", None, (),
                 id="nul-bytes-dat"),
    pytest.param("/v1/camber", {"json": {"dat": f"{SECRET} " * 100_000}}, 422, "parse_error",
                 None, (), id="1mb-of-words-dat"),
    pytest.param("/v1/camber",
                 {"json": {"dat": dat_text(NACA0012).replace("1.000000", "nan", 1)}}, 422,
                 "non_finite", None, (), id="nan-in-dat"),
    pytest.param("/v1/camber/file", upload((DATA / "e694.dat").read_bytes(), SECRET), 422,
                 "invalid_request", ["body", "options"], (), id="upload-options-not-json"),
    pytest.param("/v1/camber/file",
                 upload((DATA / "e694.dat").read_bytes(), json.dumps({SECRET: 1})),
                 422, "invalid_request", ["body", "options"], (), id="upload-unknown-option"),
    # Outlines that are not one simple closed curve.
    pytest.param("/v1/camber", section(bow_tie()), 422, "self_intersecting", None, (),
                 id="bow-tie"),
    pytest.param("/v1/camber", section(self_touching()), 422, "self_intersecting", None, (),
                 id="self-touching"),
    pytest.param("/v1/camber", section(flattened()), 422, "zero_area", None, (),
                 id="zero-area"),
    pytest.param("/v1/camber", section([[i / 20, 2 * i / 20] for i in range(21)]), 422,
                 "zero_area", None, (), id="collinear"),
    pytest.param("/v1/camber", section([[0.3, 0.3]] * 30), 422, "zero_area", None, (),
                 id="coincident"),
    pytest.param("/v1/camber", section(two_loops()), 422, "multiple_loops", None, (),
                 id="two-loops"),
    # Options out of range, of the wrong type, or unknown.
    pytest.param("/v1/camber", section(NACA4412, resolution=0), 422, "invalid_option", None,
                 (), id="resolution-0"),
    pytest.param("/v1/camber", section(NACA4412, resolution=-1), 422, "invalid_option", None,
                 (), id="resolution-minus-1"),
    pytest.param("/v1/camber", section(NACA4412, resolution=10**9), 422, "invalid_option",
                 None, ("1000000000",), id="resolution-1e9"),
    pytest.param("/v1/camber", section(NACA4412, resolution="abc"), 422, "invalid_request",
                 ["body", "options", "resolution"], ("abc",), id="resolution-abc"),
    pytest.param("/v1/camber", section(NACA4412, resolution=512.5), 422, "invalid_request",
                 ["body", "options", "resolution"], ("512.5",), id="resolution-fraction"),
    pytest.param("/v1/camber", section(NACA4412, method=SECRET), 422, "invalid_request",
                 ["body", "options", "method"], (), id="unknown-method"),
    pytest.param("/v1/camber", section(NACA4412, stations=[0.5, 1.25]), 422,
                 "invalid_request", ["body", "options", "stations", 1], ("1.25",),
                 id="station-beyond-chord"),
    pytest.param("/v1/camber", section(NACA4412, colour=SECRET), 422, "invalid_request",
                 ["body", "options"], ("colour",), id="unknown-option"),
    pytest.param("/v1/camber", {"json": {"points": NACA4412, "<script>alert(1)</script>": 1}},
                 422, "invalid_request", ["body"], ("script",), id="unknown-field"),
    pytest.param("/v1/camber", {"json": {"points": NACA4412, "dat": SECRET}}, 422,
                 "invalid_request", ["body"], (), id="points-and-dat"),
    pytest.param("/v1/camber", {"json": {"options": {}}}, 422, "invalid_request", ["body"],
                 (), id="neither-points-nor-dat"),
    # Batches.
    pytest.param("/v1/camber/batch", {"json": {"items": [{"dat": SECRET}] * 101}}, 422,
                 "too_many_items", None, (), id="batch-over-limit"),
    pytest.param("/v1/camber/batch", {"json": {"items": []}}, 422, "invalid_request",
                 ["body", "items"], (), id="batch-empty"),
    pytest.param("/v1/camber/batch", {"json": {"items": {"0": SECRET}}}, 422,
                 "invalid_request", ["body", "items"], (), id="batch-not-a-list"),
    # Size.
    pytest.param("/v1/camber",
                 raw(b'{"points": [' + b"[0.5, 0.1], " * (10**6 - 1) + b"[0.5, 0.1]]}"),
                 413, "body_too_large", None, ("0.5",), id="a-million-points"),
]


@pytest.mark.parametrize("path, request_args, status, code, loc, sent", CASES)
async def test_hostile_request(client: httpx.AsyncClient, path: str,
                               request_args: dict[str, Any], status: int, code: str,
                               loc: list[str | int] | None, sent: tuple[str, ...]) -> None:
    response = await client.post(path, **request_args)
    body = problem(response, status, code)
    if loc is not None:
        assert body["errors"][0]["loc"] == loc
    assert_clean(response, *sent)


def over_the_limit() -> bytes:
    """A syntactically fine body one byte over the limit."""
    head = b'{"dat": "'
    return head + b"x" * (LIMIT + 1 - len(head) - 2) + b'"}'


async def test_body_over_the_limit_with_content_length(client: httpx.AsyncClient) -> None:
    response = await client.post("/v1/camber", **raw(over_the_limit()))
    assert problem(response, 413, "body_too_large")["detail"] == (
        f"the request body exceeds the limit of {LIMIT} bytes")
    assert_clean(response, "xxxx")


async def test_body_over_the_limit_chunked(client: httpx.AsyncClient) -> None:
    body = over_the_limit()

    async def chunks() -> AsyncIterator[bytes]:  # no Content-Length: counted as it streams
        for start in range(0, len(body), 65536):
            yield body[start : start + 65536]

    response = await client.post("/v1/camber", content=chunks(),
                                 headers={"content-type": "application/json"})
    assert "content-length" not in response.request.headers
    problem(response, 413, "body_too_large")
    assert_clean(response, "xxxx")


def numbers(value: Any) -> Iterator[float]:
    """Every number in a JSON document."""
    if isinstance(value, dict):
        for item in value.values():
            yield from numbers(item)
    elif isinstance(value, list):
        for item in value:
            yield from numbers(item)
    elif isinstance(value, int | float) and not isinstance(value, bool):
        yield float(value)


@pytest.mark.parametrize("scale", [1e300, 1e-300], ids=["1e300", "1e-300"])
async def test_extreme_scales_are_normalised(client: httpx.AsyncClient, scale: float) -> None:
    # The core works in a frame normalised by the section's extent: the answer is the same
    # section's in the input's units, so no overflow and no underflow on either side.
    response = await client.post("/v1/camber",
                                 json={"points": (np.array(NACA4412) * scale).tolist()})
    assert response.status_code == 200, response.text
    answer = response.json()
    assert all(math.isfinite(v) for v in numbers(answer))
    assert answer["chord"] == pytest.approx(scale, rel=1e-4)
    assert answer["max_camber"]["value"] == pytest.approx(0.04, abs=5e-4)
    assert answer["max_camber"]["at"] == pytest.approx(0.4, abs=0.02)
    assert answer["max_thickness"]["value"] == pytest.approx(0.12, abs=5e-4)
    assert answer["trailing_edge"] == pytest.approx([scale, 0.0], rel=1e-4, abs=1e-3 * scale)


async def test_batch_with_half_the_items_bad(client: httpx.AsyncClient) -> None:
    good = {"points": NACA4412}
    bad = [
        {"points": [[SECRET, 0.0]]},
        {"points": NACA4412[:2]},
        {"dat": f"{SECRET}\n"},
        {"points": bow_tie()},
        {"points": NACA4412, "options": {"resolution": 10**9}},
        SECRET,
    ]
    items = [one for pair in zip([good] * len(bad), bad, strict=True) for one in pair]
    response = await client.post("/v1/camber/batch", json={"items": items})
    assert response.status_code == 200, response.text
    outcomes = response.json()["items"]
    assert len(outcomes) == len(items) == 12
    assert all(o["error"] is None and o["result"]["max_camber"]["value"] == pytest.approx(
        0.04, abs=5e-4) for o in outcomes[0::2])
    assert all(o["result"] is None and o["error"]["status"] == 422 for o in outcomes[1::2])
    assert [o["error"]["code"] for o in outcomes[1::2]] == [
        "invalid_request", "too_few_points", "parse_error", "self_intersecting",
        "invalid_option", "invalid_request"]
    assert outcomes[1]["error"]["errors"][0]["loc"] == ["points", 0, 0]
    assert_clean(response)


async def test_still_healthy_after_all_that(client: httpx.AsyncClient) -> None:
    assert (await client.get("/readyz")).json() == {"status": "ready"}
    response = await client.post("/v1/camber", json={"points": NACA4412})
    assert response.status_code == 200
    assert response.json()["max_camber"]["value"] == pytest.approx(0.04, abs=5e-4)
