"""Problem documents and their codes: one list, in the contract, the README and the answers."""

from __future__ import annotations

import pickle
import re
from http import HTTPStatus
from pathlib import Path

import pytest

from camberline import CamberError, ContourError, ErrorCode, OptionError
from camberline.service.api.schemas import Problem
from camberline.service.compute import (
    OverloadedError,
    TaskTimeoutError,
    TooCostlyError,
    TooManyPointsError,
    TooManyTrianglesError,
    WorkerLostError,
)
from camberline.service.problems import (
    CODES,
    BodyTimeoutError,
    BodyTooLargeError,
    ClientClosedError,
    InvalidRequestError,
    ServiceCode,
    ServiceError,
    TooManyItemsError,
    UnsupportedMediaTypeError,
    problem,
)

README = Path(__file__).resolve().parents[2] / "README.md"

FAILURES = [
    ContourError("multiple_loops", "two loops"), OptionError("resolution too small"),
    CamberError("unresolved", "no ridge"), ServiceError("a bug"),
    InvalidRequestError([{"loc": ["body", "points"], "msg": "Field required",
                          "type": "missing"}]),
    InvalidRequestError([{"loc": ["body", "points", 0], "msg": "Field required",
                          "type": "missing"}], count=300),
    TooManyPointsError("too many"), TooManyItemsError("too many"), BodyTooLargeError("big"),
    TooCostlyError("too slow"), UnsupportedMediaTypeError("text/plain"),
    BodyTimeoutError("too slow"), ClientClosedError("gone"), OverloadedError("busy"),
    TaskTimeoutError("slow"), WorkerLostError("died"), TooManyTrianglesError("a big mesh"),
]


def readme_codes() -> list[tuple[str, int]]:
    """Code and status of each row of the README's table of problem codes, in its order."""
    section = README.read_text().split("### Problem codes", 1)[1].split("\n#", 1)[0]
    return [(code, int(status)) for code, status in
            re.findall(r"^\| `(\w+)` \| (\d+) \|", section, flags=re.MULTILINE)]


def test_the_codes_are_the_cores_and_the_services() -> None:
    assert set(CODES) == set(ErrorCode) | set(ServiceCode) - {ServiceCode.CLIENT_CLOSED}
    assert len(CODES) == len(set(CODES))


def test_the_readme_lists_every_code() -> None:
    assert readme_codes() == [(code, 422 if code in ErrorCode else ServiceCode(code).status)
                              for code in CODES]


def test_the_contract_lists_every_code() -> None:
    description = Problem.model_fields["code"].description or ""
    assert description.endswith(": " + ", ".join(CODES) + ".")


@pytest.mark.parametrize("error", FAILURES, ids=lambda error: type(error).__name__)
def test_every_document_follows_the_contract(error: Exception) -> None:
    document = problem(error)  # type: ignore[arg-type]
    assert Problem.model_validate(document).model_dump(exclude_none=True) == document
    assert document["type"] == f"urn:camberline:problem:{document['code']}"
    assert document["detail"] == str(error)
    if isinstance(error, CamberError):  # a section refused: the core's code
        assert (document["status"], document["code"]) == (422, error.code)
    else:
        code = ServiceCode(document["code"])
        assert (document["status"], document["title"]) == (code.status, code.title)


def test_field_errors_are_listed() -> None:
    every, first = [e for e in FAILURES if isinstance(e, InvalidRequestError)]
    assert problem(every)["errors"] == every.errors and problem(every)["error_count"] == 1
    assert problem(every)["detail"] == "the request does not match the schema (1 error(s))"
    assert (problem(first)["errors"], problem(first)["error_count"]) == (first.errors, 300)
    assert problem(first)["detail"] == (
        "the request does not match the schema (300 error(s), the first 1 listed)")


def test_core_errors_keep_their_code_across_processes() -> None:
    document = problem(pickle.loads(pickle.dumps(ContourError("multiple_loops", "two loops"))))
    assert (document["code"], document["title"], document["detail"]) == (
        "multiple_loops", "Invalid airfoil outline", "two loops")


def test_service_errors_cross_processes() -> None:
    error = pickle.loads(pickle.dumps(TooManyPointsError("200 points")))
    assert problem(error) == problem(TooManyPointsError("200 points"))


@pytest.mark.parametrize("status", [400, 404, 405])
def test_framework_codes_are_their_status_phrases(status: int) -> None:
    # The HTTP layer names the framework's errors after the phrase (api/errors.py).
    phrase = HTTPStatus(status).phrase
    code = ServiceCode(phrase.lower().replace(" ", "_"))
    assert (code.status, code.title) == (status, phrase)
