"""Hostile JSON at the contract layer: every one a coded ContractError, never a bare Python
error (ValueError, RecursionError, OverflowError), and nothing non-finite ever written."""

from __future__ import annotations

import json
import math
import time
from typing import Any

import pytest

import orient_msgs_json as c
from orient_msgs_json.schema import dump_json, parse_json

TRIANGLE = '{"part":{"vertices":[[0,0],[40,0],[0,30]]}}'


def with_first_x(literal: str) -> str:
    return TRIANGLE.replace("[40,0]", f"[{literal},0]")


HOSTILE_TEXT: list[tuple[str, str | bytes, str]] = [
    ("an integer of 5,000 digits", with_first_x("4" * 5000), "number_too_large"),
    ("an integer of 400 digits", with_first_x("9" * 400), "number_too_large"),
    ("a real of 5,000 digits", with_first_x("4" * 5000 + ".5"), "non_finite"),
    ("an exponent of 5,000 digits", with_first_x("4e" + "9" * 5000), "non_finite"),
    ("1e309", with_first_x("1e309"), "non_finite"),
    ("a repeated top-level key", TRIANGLE[:-1] + ',"part":{"vertices":[]}}', "duplicate_key"),
    (
        "a repeated nested key",
        TRIANGLE.replace('{"vertices"', '{"units":"m","units":"mm","vertices"'),
        "duplicate_key",
    ),
    ("10^5-deep arrays", "[" * 100_000 + "]" * 100_000, "nested_too_deeply"),
    ("10^5-deep objects", '{"a":' * 100_000 + "1" + "}" * 100_000, "nested_too_deeply"),
    (
        "10^5-deep inside a field",
        '{"part":' + "[" * 100_000 + "]" * 100_000 + "}",
        "nested_too_deeply",
    ),
    ("invalid UTF-8", b'{"part":\xff\xfe}', "invalid_json"),
    ("a lone continuation byte", b"\x80", "invalid_json"),
    ("random bytes", bytes(range(256)), "invalid_json"),
    ("NUL", "\x00", "invalid_json"),
]


@pytest.mark.parametrize(
    ("text", "code"), [h[1:] for h in HOSTILE_TEXT], ids=[h[0] for h in HOSTILE_TEXT]
)
def test_hostile_text_gets_its_contract_code(text: str | bytes, code: str) -> None:
    with pytest.raises(c.ContractError) as info:
        c.PlanRequest.from_json(text)
    assert info.value.code == code
    assert len(str(info.value)) < 400  # the input is never echoed whole


def test_a_repeated_key_is_refused_even_with_equal_values() -> None:
    with pytest.raises(c.DuplicateKeyError) as info:
        parse_json('{"a": 1, "a": 1}')
    assert "'a'" in info.value.message


def test_an_oversize_text_is_refused_before_it_is_decoded_or_parsed() -> None:
    # 9 MiB that is not JSON at all: refused for its size, not for its content, and at once
    huge = "x" * (9 * 1024 * 1024)
    t0 = time.perf_counter()
    with pytest.raises(c.DocumentTooLargeError):
        c.PlanRequest.from_json(huge, max_bytes=8 * 1024 * 1024)
    assert time.perf_counter() - t0 < 0.05  # a length check, no pass over the text
    with pytest.raises(c.DocumentTooLargeError):
        c.PlanRequest.from_json(huge.encode(), max_bytes=8 * 1024 * 1024)


def test_a_text_whose_utf8_is_longer_than_the_limit_is_refused() -> None:
    text = TRIANGLE.replace('"part"', '"part"', 1)[:-1] + ',"request_id":"' + "é" * 40 + '"}'
    assert len(text) <= 130 < len(text.encode())
    with pytest.raises(c.DocumentTooLargeError):
        c.PlanRequest.from_json(text, max_bytes=130)


def test_an_8_mib_string_field_is_refused_by_its_schema_with_a_short_message() -> None:
    doc = json.loads(TRIANGLE)
    doc["part"]["name"] = "x" * (8 * 1024 * 1024)
    with pytest.raises(c.InvalidDocumentError) as info:
        c.PlanRequest.from_json(json.dumps(doc))
    assert info.value.pointer == "/part/name"


@pytest.mark.parametrize(
    "value", [10**5000, -(10**400), 2**1024], ids=["5000 digits", "-400 digits", "2^1024"]
)
def test_a_python_int_no_double_holds_in_a_built_document_is_number_too_large(value: int) -> None:
    # the issue: str() of such an int raised a bare ValueError inside the contract layer
    with pytest.raises(c.NumberTooLargeError) as info:
        c.Part.from_dict({"vertices": [[0, 0], [value, 0], [0, 1]]})
    assert info.value.pointer == "/vertices/1/0"


@pytest.mark.parametrize("value", [-0.0, 5e-324, 2.2250738585072014e-308, 1.7976931348623157e308])
def test_extreme_finite_numbers_are_valid_json_numbers(value: float) -> None:
    part = c.Part.from_json(json.dumps({"vertices": [[0, 0], [value, 0], [0, 1]]}))
    assert part.vertices[1][0] == value


def test_nothing_non_finite_is_ever_written() -> None:
    for bad in (math.nan, math.inf, -math.inf):
        with pytest.raises(c.NonFiniteNumberError):
            dump_json({"x": [1.0, bad]})
        with pytest.raises(c.NonFiniteNumberError):
            c.SimResetResult(0.0, (bad, 0.0), "p").to_json()


def test_every_contract_error_is_a_value_error_with_a_code() -> None:
    # callers that catch ValueError keep working, and every subclass names its own code
    codes = set()
    for cls in (
        c.InvalidJsonError,
        c.DuplicateKeyError,
        c.NestingTooDeepError,
        c.NumberTooLargeError,
        c.NonFiniteNumberError,
        c.DocumentTooLargeError,
    ):
        err: Any = cls("x")
        assert isinstance(err, ValueError) and isinstance(err, c.ContractError)
        codes.add(err.code)
    assert len(codes) == 6
