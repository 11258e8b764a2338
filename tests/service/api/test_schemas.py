"""The request and response models: strict numbers and options, and answers that match."""

from __future__ import annotations

import dataclasses
import json
import time
from typing import Any

import orjson
import pytest
from pydantic import TypeAdapter, ValidationError

import camberline
from camberline.service.api.schemas import (
    BatchRequest,
    BatchResponse,
    CamberOptions,
    CamberRequest,
    CamberResponse,
    ElementsRequest,
    ElementsResponse,
    FieldError,
    Point,
    Status,
    field_errors,
    invalid_request,
)
from camberline.service.api.settings import BATCH_LIMIT_MAX, POINTS_LIMIT_MAX
from camberline.service.compute.task import (
    NO_LIMITS,
    Options,
    Section,
    compute,
    compute_elements_json,
)
from camberline.service.problems import MAX_LISTED_ERRORS, InvalidRequestError, problem
from support.configurations import as_dat, slat_main_flap
from support.sections import naca_points
from support.truth import DATA

POINTS = naca_points("0012", 20)


def errors_of(payload: Any) -> list[tuple[str, tuple]]:
    with pytest.raises(ValidationError) as caught:
        CamberRequest.model_validate(payload)
    return [(e["type"], e["loc"]) for e in caught.value.errors()]


def test_defaults() -> None:
    request = CamberRequest.model_validate({"points": POINTS})
    assert request.options == CamberOptions(method="fmm", resolution=None, plain=False,
                                            convention="medial", images=set(), stations=None)
    assert request.points is not None and request.points[0].tolist() == POINTS[0]
    assert request.points.shape == (len(POINTS), 2) and not request.points.flags.writeable


def test_options_are_the_cores_and_the_compute_tasks() -> None:
    # The core's extraction options, then the task's own, with their defaults (the contract's
    # outline says the core's default reading): a request's options reach both whole.
    core = [info.name for info in camberline.Options.info()]
    own = [f.name for f in dataclasses.fields(Options) if f.name != "extraction"]
    assert list(CamberOptions.model_fields) == core + own
    assert CamberOptions().to_options() == Options(camberline.Options())
    options = CamberOptions.model_validate({"method": "heat", "images": ["ridge"],
                                            "convention": "chord-normal"}).to_options()
    assert (options.extraction.method, options.extraction.convention, options.images) == (
        camberline.Method.HEAT, camberline.Convention.CHORD_NORMAL, {camberline.ImageKind.RIDGE})
    assert type(options.extraction.method) is camberline.Method  # the core's member


def test_choices_are_the_cores() -> None:
    properties = CamberOptions.model_json_schema()["properties"]
    assert properties["method"]["enum"] == list(camberline.Method)
    assert properties["convention"]["enum"] == list(camberline.Convention)
    assert properties["images"]["items"]["enum"] == list(camberline.ImageKind)
    assert CamberResponse.model_json_schema()["properties"]["input_kind"]["enum"] == list(
        camberline.InputKind)


@pytest.mark.parametrize("payload", [{}, {"points": POINTS, "dat": "x"}])
def test_exactly_one_source(payload: dict) -> None:
    assert errors_of(payload) == [("value_error", ())]


@pytest.mark.parametrize(
    "bad, kind",
    [(float("nan"), "finite_number"), (float("inf"), "finite_number"),
     (-float("inf"), "finite_number"), ("0.5", "float_type"), (True, "float_type"),
     (None, "float_type")],
)
def test_coordinates_are_finite_numbers(bad: Any, kind: str) -> None:
    points = [list(p) for p in POINTS]
    points[3][1] = bad
    assert errors_of({"points": points}) == [(kind, ("points", 3, 1))]


def test_json_nan_and_overflow_literals_are_rejected() -> None:
    # Python's json module turns these into floats; the schema must still refuse them.
    for literal in ("NaN", "Infinity", "-Infinity", "1e999"):
        text = json.dumps({"points": [[0.5, 0.1], *POINTS]}).replace("0.5", literal, 1)
        with pytest.raises(ValidationError) as caught:
            CamberRequest.model_validate(json.loads(text))
        assert [(e["type"], e["loc"]) for e in caught.value.errors()] == [
            ("finite_number", ("points", 0, 0))
        ]


def test_points_are_pairs() -> None:
    assert errors_of({"points": [[0.0, 1.0, 2.0]]})[0] == ("too_long", ("points", 0))
    assert errors_of({"points": [[0.5], "x"]}) == [
        ("missing", ("points", 0, 1)), ("tuple_type", ("points", 1))]
    assert errors_of({"points": {"0": [1, 2]}}) == [("list_type", ("points",))]
    assert CamberRequest.model_validate({"points": []}).points.shape == (0, 2)


def test_integer_coordinates_are_numbers_within_the_float_range() -> None:
    request = CamberRequest.model_validate({"points": [[0, 1], [2, 3]]})
    assert request.points.dtype == float and request.points.tolist() == [[0, 1], [2, 3]]
    assert errors_of({"points": [[0, 10**400]]}) == [("float_type", ("points", 0, 1))]


def hostile(points: list, count: int) -> None:
    """``points`` are refused within a few tens of milliseconds, listing the first errors
    and counting all ``count`` of them."""
    started = time.perf_counter()
    with pytest.raises(ValidationError) as caught:
        CamberRequest.model_validate({"points": points})
    elapsed_s = time.perf_counter() - started
    refusal = invalid_request(caught.value.errors())
    assert (len(refusal.errors), refusal.count) == (MAX_LISTED_ERRORS, count)
    assert len(json.dumps(problem(refusal))) < 3000
    assert elapsed_s < 0.5  # pydantic's own took 0.2 s and 2 s to list its errors


def test_an_array_of_the_largest_size_is_checked_at_once() -> None:
    hostile([[]] * POINTS_LIMIT_MAX, 2 * POINTS_LIMIT_MAX)
    hostile([["a", "b"]] * POINTS_LIMIT_MAX, 2 * POINTS_LIMIT_MAX)
    hostile([[float("nan"), 0.5]] * POINTS_LIMIT_MAX, POINTS_LIMIT_MAX)
    assert errors_of({"points": [[0.5, 0.5]] * (POINTS_LIMIT_MAX + 1)}) == [
        ("too_long", ("points",))]


def test_the_errors_are_pydantics_own() -> None:
    # As pydantic itself reports a list of pairs of strict numbers: types, places, messages.
    points = [[0.5, 0.5], [], ["a", 0.5], [0.5, True], [1, 2, 3], None, [0.5], [10**400, 1]]
    with pytest.raises(ValidationError) as reference:
        TypeAdapter(list[Point]).validate_python(points)  # what the service used to do
    expected = [(e["type"], ("points", *e["loc"]), e["msg"]) for e in reference.value.errors()]
    with pytest.raises(ValidationError) as ours:
        CamberRequest.model_validate({"points": points})
    assert [(e["type"], e["loc"], e["msg"]) for e in ours.value.errors()] == expected


def test_lists_are_measured_before_their_items_are_validated() -> None:
    for options, loc in (({"images": ["x"] * 100_000}, ("options", "images")),
                         ({"stations": ["x"] * 100_000}, ("options", "stations"))):
        started = time.perf_counter()
        assert errors_of({"points": POINTS, "options": options}) == [("too_long", loc)]
        assert time.perf_counter() - started < 0.1
    with pytest.raises(ValidationError) as caught:
        BatchRequest.model_validate({"items": [{}] * (BATCH_LIMIT_MAX + 1)})
    assert [(e["type"], e["loc"]) for e in caught.value.errors()] == [("too_long", ("items",))]


def test_unknown_fields_are_one_error() -> None:
    payload = {"points": POINTS, **{f"k{i}": 0 for i in range(100_000)}}
    assert errors_of(payload) == [("extra_forbidden", ())]


@pytest.mark.parametrize(
    "options, kind, loc",
    [({"method": "bem"}, "literal_error", ("options", "method")),
     ({"resolution": "512"}, "int_type", ("options", "resolution")),
     ({"resolution": 512.5}, "int_type", ("options", "resolution")),
     ({"plain": "yes"}, "bool_type", ("options", "plain")),
     ({"convention": "xfoil"}, "literal_error", ("options", "convention")),
     ({"images": ["contour"]}, "literal_error", ("options", "images", 0)),
     ({"stations": [0.5, 1.5]}, "less_than_equal", ("options", "stations", 1)),
     ({"stations": [-0.1]}, "greater_than_equal", ("options", "stations", 0)),
     ({"colour": "red"}, "extra_forbidden", ("options",))],
)
def test_options_are_strict(options: dict, kind: str, loc: tuple) -> None:
    assert errors_of({"points": POINTS, "options": options}) == [(kind, loc)]


def test_images_are_a_set() -> None:
    options = CamberOptions.model_validate({"images": ["ridge", "ridge", "distance"]})
    assert options.images == {"ridge", "distance"}


def test_field_errors_never_echo_the_input() -> None:
    secret = "s3cr3t-value"
    with pytest.raises(ValidationError) as caught:
        CamberRequest.model_validate({"points": [[secret, 1.0]], "dat": secret})
    cleaned = field_errors(caught.value.errors())
    assert [FieldError.model_validate(e).model_dump() for e in cleaned] == cleaned
    assert secret not in json.dumps(cleaned)


def test_field_errors_place_an_unknown_key_at_its_object() -> None:
    # Its name is the client's text, whatever that is: not echoed either.
    with pytest.raises(ValidationError) as caught:
        CamberRequest.model_validate({"points": POINTS, "options": {"<b>s3cr3t</b>": 1}})
    cleaned = field_errors(caught.value.errors())
    assert [(e["type"], e["loc"]) for e in cleaned] == [("extra_forbidden", ["options"])]


def test_batch_items_are_validated_one_by_one() -> None:
    batch = BatchRequest.model_validate(
        {"items": [{"points": POINTS}, {"points": [[float("nan"), 0.0]]}, {"dat": "x"}]}
    )
    first, second, third = batch.items
    assert isinstance(first, CamberRequest) and isinstance(third, CamberRequest)
    assert isinstance(second, InvalidRequestError)
    assert [(e["type"], e["loc"]) for e in second.errors] == [("finite_number", ["points", 0, 0])]


def test_batch_needs_items() -> None:
    with pytest.raises(ValidationError):
        BatchRequest.model_validate({"items": []})


ANSWERED = [
    {},
    {"stations": [0.0, 0.5, 1.0], "contour": True},
    {"plain": True, "stations": [0.0, 0.5]},  # a station beyond the plain line: null
    {"convention": "chord-normal", "images": ["distance", "gradient", "ridge"]},
    {"method": "heat", "resolution": 200, "images": ["ridge"]},
]


@pytest.mark.parametrize("options", ANSWERED, ids=json.dumps)
def test_answers_are_what_the_contract_declares(options: dict[str, Any]) -> None:
    # Strict models: a key served but not declared fails here, and so does one declared but
    # never served.
    request = CamberRequest.model_validate({"dat": (DATA / "e694.dat").read_text(),
                                            "options": options})
    answer = compute(request.to_section(), NO_LIMITS)
    assert CamberResponse.model_validate(answer).model_dump(mode="json") == answer
    assert answer.keys() == CamberResponse.model_fields.keys()


@pytest.mark.parametrize("options", [{}, {"stations": [0.5], "contour": True,
                                      "blade": {"pitch": 0.8}}], ids=json.dumps)
def test_an_elements_answer_is_what_the_contract_declares(options: dict[str, Any]) -> None:
    outlines = slat_main_flap(100)
    request = ElementsRequest.model_validate({"dat": as_dat(outlines, ["slat", "main", "flap"]),
                                              "options": options})
    answer = orjson.loads(compute_elements_json(request.to_elements(), NO_LIMITS))
    assert ElementsResponse.model_validate(answer).model_dump(mode="json") == answer
    assert answer.keys() == ElementsResponse.model_fields.keys()
    assert [element.keys() for element in answer["elements"]] == [
        CamberResponse.model_fields.keys()] * 3


@pytest.mark.parametrize("body", [{}, {"dat": "x", "points": [[0.0, 0.0]]},
                                  {"elements": []}, {"elements": [[[0.0, "1"]]]}])
def test_an_elements_request_takes_one_source(body: dict[str, Any]) -> None:
    with pytest.raises(ValidationError):
        ElementsRequest.model_validate(body)


def test_a_batch_answer_is_what_the_contract_declares() -> None:
    answer = compute(Section(points=naca_points()), NO_LIMITS)
    refused = problem(camberline.ContourError("parse_error", "no outline"))
    # What the batch route writes: a result beside a null error, or the reverse.
    BatchResponse.model_validate({"items": [{"result": answer, "error": None},
                                            {"result": None, "error": refused}]})
    for strays in ({"result": answer, "error": None, "warning": "x"},
                   {"result": {**answer, "max_camber": {"value": 0.0, "at": 0.0, "sign": 1}}}):
        with pytest.raises(ValidationError, match="Extra inputs are not permitted"):
            BatchResponse.model_validate({"items": [strays]})
    with pytest.raises(ValidationError):
        Status.model_validate({"status": "ok", "uptime": 1})
