"""JSON bodies decoded by orjson, and by the standard library wherever orjson refuses."""

from __future__ import annotations

import json
import math
from typing import Any

import pytest
from hypothesis import given
from hypothesis import strategies as st

from camberline.service.api.json_route import _Request

pytestmark = pytest.mark.anyio

JSON_VALUES = st.recursive(
    st.none() | st.booleans() | st.integers(-(2**63), 2**64 - 1)
    | st.floats(allow_nan=False, allow_infinity=False)
    | st.text(),
    lambda inner: st.lists(inner) | st.dictionaries(st.text(), inner),
    max_leaves=30,
)


async def decode(body: bytes) -> Any:
    sent = False

    async def receive() -> dict[str, Any]:
        nonlocal sent
        assert not sent, "the body is read once"
        sent = True
        return {"type": "http.request", "body": body, "more_body": False}

    request = _Request({"type": "http", "method": "POST", "headers": []}, receive)
    value = await request.json()
    assert await request.json() is value  # decoded once
    return value


@given(JSON_VALUES)
async def test_any_json_decodes_as_the_standard_library_does(value: Any) -> None:
    body = json.dumps(value).encode()
    assert await decode(body) == json.loads(body)


@pytest.mark.parametrize("body", [b"[NaN, 1.0]", b"[1e400]", b"[-Infinity]",
                                  b"\xef\xbb\xbf[1.0]", b'"\\ud800"'])
async def test_what_orjson_refuses_the_standard_library_decodes(body: bytes) -> None:
    value, expected = await decode(body), json.loads(body)
    assert repr(value) == repr(expected) or (math.isnan(value[0]) and math.isnan(expected[0]))


@pytest.mark.parametrize("body, error", [(b"[" * 5000 + b"]" * 5000, RecursionError),
                                         (b'{"a": 1', json.JSONDecodeError),
                                         (b'"\xff"', UnicodeDecodeError)])
async def test_errors_are_the_standard_librarys(body: bytes, error: type[Exception]) -> None:
    with pytest.raises(error):
        await decode(body)


async def test_integers_past_64_bits_arrive_as_floats() -> None:
    # orjson's one difference; every number of the contract is a float or a bounded int.
    assert await decode(b"[123456789012345678901234567890]") == [1.2345678901234568e29]
