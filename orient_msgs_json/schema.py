"""Loading the packaged JSON Schemas and validating documents against them.

The schemas in ``orient_msgs_json/schemas/*.schema.json`` are the single source of truth; this
module only reads them. Everything here raises :class:`~orient_msgs_json.errors.ContractError`
subclasses, never ``jsonschema`` errors.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Iterator, Mapping
from functools import cache
from importlib import resources
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # jsonschema is imported when a document first fails the fast check
    import jsonschema.exceptions
    import jsonschema.protocols
    from referencing import Registry

from ._fast_check import Check, Compiler, Unsupported, is_json_number
from .errors import (
    ContractError,
    DocumentTooLargeError,
    DuplicateKeyError,
    InvalidDocumentError,
    InvalidJsonError,
    NestingTooDeepError,
    NonFiniteNumberError,
    NumberTooLargeError,
    UnknownActionError,
    quoted,
)

SCHEMA_VERSION = 1
SCHEMA_NAMES = (
    "part",
    "plan_request",
    "plan_response",
    "error_response",
    "execute_request",
    "execute_result",
    "execution_status",
    "gripper_command",
    "gripper_state",
    "sim_reset_request",
    "sim_reset_result",
    "node_settings",
)


def schema_text(name: str) -> str:
    """Return the text of the packaged schema ``name`` (e.g. ``"plan_request"``)."""
    if name not in SCHEMA_NAMES:
        raise KeyError(name)
    return resources.files(__package__).joinpath("schemas", f"{name}.schema.json").read_text()


@cache
def load_schema(name: str) -> dict[str, Any]:
    """Return the packaged schema ``name`` as a dict (cached; do not mutate)."""
    schema: dict[str, Any] = json.loads(schema_text(name))
    return schema


@cache
def _registry() -> Registry[Any]:
    from referencing import Registry, Resource
    from referencing.jsonschema import DRAFT202012

    resources_ = [
        (load_schema(n)["$id"], Resource.from_contents(load_schema(n), DRAFT202012))
        for n in SCHEMA_NAMES
    ]
    return Registry().with_resources(resources_)


def _is_array(_checker: object, instance: object) -> bool:
    return isinstance(instance, list | tuple)


@cache
def _validator_class() -> Any:
    """Draft 2020-12 with Python tuples accepted as JSON arrays (documents built in Python).

    Built on first use: jsonschema (and its dependencies) are imported only when a document
    fails the fast check and needs its error worded, so importing the contracts stays cheap.
    """
    import jsonschema.validators

    draft = jsonschema.validators.Draft202012Validator
    return jsonschema.validators.extend(  # type: ignore[no-untyped-call]
        draft, type_checker=draft.TYPE_CHECKER.redefine("array", _is_array)
    )


@cache
def _validator(name: str) -> jsonschema.protocols.Validator:
    validator: jsonschema.protocols.Validator = _validator_class()(
        load_schema(name), registry=_registry()
    )
    return validator


@cache
def _fast_check(name: str) -> Check | None:
    """The compiled yes/no check of schema ``name``, or None if it cannot be compiled."""
    compiler = Compiler({load_schema(n)["$id"]: load_schema(n) for n in SCHEMA_NAMES})
    try:
        return compiler.check_for(load_schema(name)["$id"])
    except Unsupported:
        return None


def _escape(token: object) -> str:
    return str(token).replace("~", "~0").replace("/", "~1")


def pointer_of(path: Iterator[object] | Any) -> str:
    """JSON pointer (RFC 6901) of a path of keys and indices; ``""`` is the whole document."""
    return "".join("/" + _escape(p) for p in path)


def _describe(error: jsonschema.exceptions.ValidationError) -> tuple[str, str]:
    """Pointer and message for one schema error, naming the field itself where possible."""
    base = pointer_of(error.absolute_path)
    instance = error.instance
    schema: Any = error.schema
    value: Any = error.validator_value
    if not isinstance(schema, Mapping):
        return base, "is not allowed here"
    if error.validator == "required" and isinstance(instance, Mapping):
        missing = [k for k in value if k not in instance]
        if missing:
            return f"{base}/{_escape(missing[0])}", "is required but missing"
    if error.validator == "additionalProperties" and isinstance(instance, Mapping):
        allowed = set(schema.get("properties", {}))
        extra = sorted(k for k in instance if k not in allowed)
        if extra:
            return f"{base}/{_escape(extra[0])}", "is not a known field"
    if error.validator == "not" and value == {}:
        return base, "is not allowed here"
    if (
        error.validator == "not"
        and isinstance(value, Mapping)
        and set(value) == {"required"}
        and len(value["required"]) == 2
    ):
        first, second = (str(k) for k in value["required"])
        return f"{base}/{_escape(second)}", f"give {first} or {second}, not both"
    alternatives: Any = schema.get("oneOf")
    if (
        error.validator == "oneOf"
        and isinstance(alternatives, list)
        and all(isinstance(a, Mapping) and set(a) == {"required"} for a in alternatives)
    ):
        names = " and ".join(str(a["required"][0]) for a in alternatives)
        return base, f"needs exactly one of: {names}"
    return base, error.message


def check_finite(value: Any, path: tuple[object, ...] = ()) -> None:
    """Raise :class:`NonFiniteNumberError` at the first NaN or infinite float in ``value``, and
    :class:`NumberTooLargeError` at the first integer no double holds (a document built in
    Python may hold any int)."""
    if isinstance(value, float):
        if not math.isfinite(value):
            raise NonFiniteNumberError(
                f"{value!r} is not a finite number", pointer=pointer_of(path)
            )
    elif type(value) is int:
        check_number_range(value, path)
    elif isinstance(value, list | tuple):
        for i, item in enumerate(value):
            t = type(item)
            if t is float:
                if not math.isfinite(item):
                    check_finite(item, (*path, i))
            elif t is int:
                if not -_DOUBLE_MAX <= item <= _DOUBLE_MAX:
                    check_number_range(item, (*path, i))
            elif t is not str and t is not bool and item is not None:
                check_finite(item, (*path, i))
    elif isinstance(value, Mapping):
        for key, item in value.items():
            check_finite(item, (*path, key))


# Arrays that can be huge (a 100,000-vertex outline, its hull, its stable orientations).
# jsonschema is exact but costs ~30 µs per element; these are checked here in one pass against
# the very constraint the schema states (point2 = exactly two JSON numbers; angles = numbers)
# and then shown to jsonschema cut to their first _KEEP elements. If the fast check fails, the
# array is left whole, so jsonschema reports the exact error and pointer.
_KEEP = 64
_PART_POINTS: tuple[tuple[str, ...], ...] = (("vertices",),)
_PLAN_POINTS: tuple[tuple[str, ...], ...] = (("hull",),)
_PLAN_NUMBERS: tuple[tuple[str, ...], ...] = (
    ("stable_orientations",),
    ("final_orientations",),
    ("final_orientations_deg",),
)
_EMBEDDED: dict[str, dict[tuple[str, ...], str]] = {
    "part": {(): "part"},
    "plan_request": {("part",): "part"},
    "sim_reset_request": {("part",): "part"},
    "plan_response": {(): "plan"},
    "execute_request": {("part",): "part", ("plan",): "plan"},
    "execute_result": {("plan",): "plan"},
}


def _all_points(value: list[Any] | tuple[Any, ...]) -> bool:
    return all(
        (type(p) is list or type(p) is tuple)
        and len(p) == 2
        and is_json_number(p[0])
        and is_json_number(p[1])
        for p in value
    )


def _all_numbers(value: list[Any] | tuple[Any, ...]) -> bool:
    return all(is_json_number(x) for x in value)


def _big_arrays(name: str) -> Iterator[tuple[tuple[str, ...], bool]]:
    """(path, is_points) of every possibly huge array in schema ``name``."""
    for prefix, kind in _EMBEDDED.get(name, {}).items():
        for path in _PART_POINTS if kind == "part" else _PLAN_POINTS:
            yield (*prefix, *path), True
        if kind == "plan":
            for path in _PLAN_NUMBERS:
                yield (*prefix, *path), False
    if name == "execute_result":
        yield ("predicted_orientations",), False


def _shrunk(doc: Any, name: str) -> Any:
    """``doc`` with each huge array that passes the fast check cut to ``_KEEP`` elements (the
    containers on the way copied; ``doc`` itself is not changed)."""
    for path, is_points in _big_arrays(name):
        parents = [doc]
        for key in path:
            node = parents[-1]
            if not isinstance(node, dict) or key not in node:
                break
            parents.append(node[key])
        else:
            value = parents[-1]
            if not isinstance(value, list | tuple) or len(value) <= _KEEP:
                continue
            if not (_all_points(value) if is_points else _all_numbers(value)):
                continue
            new: Any = value[:_KEEP]
            for key, parent in zip(reversed(path), reversed(parents[:-1]), strict=True):
                new = {**parent, key: new}
            doc = new
    return doc


def validate(doc: Any, name: str, *, known_finite: bool = False) -> None:
    """Validate ``doc`` against schema ``name``.

    Raises :class:`NonFiniteNumberError` for NaN/infinite numbers (not looked for if
    ``known_finite``) and :class:`InvalidDocumentError` (with the pointer of the offending field)
    otherwise.
    """
    if not known_finite:
        check_finite(doc)
    doc = _shrunk(doc, name)
    fast = _fast_check(name)
    if fast is not None and fast(doc):
        return
    import jsonschema.exceptions

    error = jsonschema.exceptions.best_match(_validator(name).iter_errors(doc))
    if error is not None:
        pointer, message = _describe(error)
        if error.validator == "enum" and pointer.rsplit("/", 1)[-1] == "action":
            raise UnknownActionError(f"unknown action: {message}", pointer=pointer)
        raise InvalidDocumentError(message, pointer=pointer)


# A JSON number too large for a double (it parses as inf, or as an int no double holds): an
# exponent of 3+ digits, or 300+ digits in a row. Only if this matches (or NaN/Infinity appear)
# is the parsed document walked for such values.
_HUGE_NUMBER = re.compile(r"[eE]\+?0*[1-9][0-9]{2,}|[0-9]{300,}")
_DOUBLE_MAX = 1.7976931348623157e308


def check_number_range(value: Any, path: tuple[object, ...] = ()) -> None:
    """Raise :class:`NumberTooLargeError` at the first integer beyond the range of a double."""
    if type(value) is int:
        if abs(value) > _DOUBLE_MAX:
            raise NumberTooLargeError(
                # str() of an int of over 4300 digits raises: count them from its bits
                f"an integer of about {int(value.bit_length() * math.log10(2)) + 1} digits is "
                "beyond the range of a double",
                pointer=pointer_of(path),
            )
    elif isinstance(value, list | tuple):
        for i, item in enumerate(value):
            check_number_range(item, (*path, i))
    elif isinstance(value, Mapping):
        for key, item in value.items():
            check_number_range(item, (*path, key))


def _unique_keys(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    """An object's members as a dict; raises :class:`DuplicateKeyError` for a repeated key."""
    obj = dict(pairs)
    if len(obj) != len(pairs):
        seen: set[str] = set()
        for key, _ in pairs:
            if key in seen:
                raise DuplicateKeyError(f"the key {quoted(key, 80)!r} appears twice in one object")
            seen.add(key)
    return obj


def parse_json(source: str | bytes | bytearray, *, max_bytes: int | None = None) -> Any:
    """Parse JSON text strictly.

    The size is checked first, before the text is decoded or parsed. Raises
    :class:`DocumentTooLargeError` if the UTF-8 text is longer than ``max_bytes``,
    :class:`InvalidJsonError` for empty or malformed text (or text that is not UTF-8),
    :class:`DuplicateKeyError` for an object with a repeated key, :class:`NestingTooDeepError`
    for arrays or objects nested deeper than Python's reader goes (about a thousand levels),
    :class:`NonFiniteNumberError` for ``NaN``/``Infinity`` or reals too large for a double, and
    :class:`NumberTooLargeError` for integers no double holds (including ones with more digits
    than Python's JSON reader converts, 4300).
    """
    # A str's UTF-8 form is at least as long as the str: a long one is refused unencoded.
    if max_bytes is not None and len(source) > max_bytes:
        raise DocumentTooLargeError(
            f"document is at least {len(source)} bytes, at most {max_bytes} accepted"
        )
    raw = source.encode("utf-8", "surrogatepass") if isinstance(source, str) else bytes(source)
    if max_bytes is not None and len(raw) > max_bytes:
        raise DocumentTooLargeError(f"document is {len(raw)} bytes, at most {max_bytes} accepted")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as err:
        raise InvalidJsonError(f"text is not UTF-8: {err}") from err
    if not text.strip():
        raise InvalidJsonError("empty text is not a JSON document")
    constants: list[str] = []

    def constant(name: str) -> float:
        constants.append(name)
        return float(name)

    try:
        data = json.loads(text, parse_constant=constant, object_pairs_hook=_unique_keys)
    except json.JSONDecodeError as err:
        raise InvalidJsonError(
            f"not JSON: {err.msg} at line {err.lineno} column {err.colno}"
        ) from err
    except RecursionError as err:
        raise NestingTooDeepError("JSON nested too deeply for the reader") from err
    except ContractError:  # a repeated key (a ValueError too)
        raise
    except ValueError as err:  # an integer with more digits than int() converts
        raise NumberTooLargeError(f"a number the JSON reader cannot hold: {err}") from err
    if constants or _HUGE_NUMBER.search(text):
        try:
            check_finite(data)
        except NonFiniteNumberError as err:
            if constants:
                raise
            raise NonFiniteNumberError(
                "a number beyond the range of a double (1.8e308)", pointer=err.pointer
            ) from err
    return data


def load_document(
    source: str | bytes | bytearray | Mapping[str, Any], name: str, *, max_bytes: int | None = None
) -> dict[str, Any]:
    """Parse (if text) and validate a document against schema ``name``; return it as a dict.

    Raises :class:`ContractError` subclasses (see :func:`parse_json` and :func:`validate`); a
    JSON value that is not an object is an :class:`InvalidDocumentError` at pointer ``""``.
    """
    parsed = not isinstance(source, Mapping)
    data = source if isinstance(source, Mapping) else parse_json(source, max_bytes=max_bytes)
    if not isinstance(data, Mapping):
        raise InvalidDocumentError(f"expected a JSON object, got {type(data).__name__}", pointer="")
    try:
        validate(data, name, known_finite=parsed)
    except RecursionError as err:  # a document nested nearly as deep as the reader goes
        raise NestingTooDeepError("document nested too deeply to check") from err
    return dict(data)


def dump_json(doc: Mapping[str, Any]) -> str:
    """Serialize compactly; NaN/infinite values raise :class:`NonFiniteNumberError`."""
    try:
        return json.dumps(doc, allow_nan=False, separators=(",", ":"))
    except ValueError as err:
        check_finite(doc)
        raise ContractError(str(err)) from err
