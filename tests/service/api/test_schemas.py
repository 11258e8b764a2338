from __future__ import annotations

import json
from typing import Any, get_args

import pytest
from pydantic import ValidationError

import core
from service.api.schemas import (
    BatchRequest,
    CamberOptions,
    CamberRequest,
    Convention,
    FieldError,
    ImageKind,
    Method,
    field_errors,
)
from support.sections import naca_points

POINTS = naca_points("0012", 20)


def errors_of(payload: Any) -> list[tuple[str, tuple]]:
    with pytest.raises(ValidationError) as caught:
        CamberRequest.model_validate(payload)
    return [(e["type"], e["loc"]) for e in caught.value.errors()]


def test_literals_match_the_core() -> None:
    assert get_args(Method) == tuple(core.Method)
    assert get_args(Convention) == tuple(core.Convention)
    assert get_args(ImageKind) == tuple(core.ImageKind)


def test_defaults() -> None:
    request = CamberRequest.model_validate({"points": POINTS})
    assert request.options == CamberOptions(method="fmm", resolution=None, plain=False,
                                            convention="medial", images=set(), stations=None)
    assert request.points is not None and request.points[0] == tuple(POINTS[0])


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
     ({"colour": "red"}, "extra_forbidden", ("options", "colour"))],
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
    assert all(isinstance(e, FieldError) for e in cleaned)
    assert secret not in json.dumps([e.model_dump() for e in cleaned])


def test_field_errors_place_an_unknown_key_at_its_object() -> None:
    # Its name is the client's text, whatever that is: not echoed either.
    with pytest.raises(ValidationError) as caught:
        CamberRequest.model_validate({"points": POINTS, "options": {"<b>s3cr3t</b>": 1}})
    cleaned = field_errors(caught.value.errors())
    assert [(e.type, e.loc) for e in cleaned] == [("extra_forbidden", ["options"])]


def test_batch_items_are_validated_one_by_one() -> None:
    batch = BatchRequest.model_validate(
        {"items": [{"points": POINTS}, {"points": [[float("nan"), 0.0]]}, {"dat": "x"}]}
    )
    first, second, third = batch.items
    assert isinstance(first, CamberRequest) and isinstance(third, CamberRequest)
    assert [(e.type, e.loc) for e in second] == [("finite_number", ["points", 0, 0])]


def test_batch_needs_items() -> None:
    with pytest.raises(ValidationError):
        BatchRequest.model_validate({"items": []})
