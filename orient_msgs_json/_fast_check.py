"""A fast yes/no pre-check of a document against the packaged schemas.

``jsonschema`` is the authority on validity and the source of every error message, but it
creates a validator object per keyword and element and costs ~1 ms for a small PlanResponse.
This module compiles the subset of draft 2020-12 that the packaged schemas use into plain
closures that only answer "valid?". :func:`orient_msgs_json.schema.validate` trusts a "yes" and
asks ``jsonschema`` for the error on a "no"; a schema using any keyword outside the subset is
not compiled at all (:class:`Unsupported`), and ``jsonschema`` alone checks it. The tests compare
both on many valid and broken documents (``tests/orient_msgs_json/test_fast_check.py``).
"""

from __future__ import annotations

import numbers
from collections.abc import Callable, Mapping
from typing import Any
from urllib.parse import urldefrag, urljoin

Check = Callable[[Any], bool]

#: Keywords that never affect validity.
_ANNOTATIONS = frozenset(
    {"$schema", "$id", "$defs", "title", "description", "default", "examples", "$comment"}
)


class Unsupported(Exception):
    """The schema uses a keyword (or form) this compiler does not implement."""


def is_json_number(x: object) -> bool:
    """JSON number, as jsonschema decides it (numbers.Number, but not bool)."""
    t = type(x)
    if t is float or t is int:
        return True
    return t is not bool and isinstance(x, numbers.Number)


def _is_integer(x: object) -> bool:
    """JSON integer, as jsonschema decides it (an int, or a float with no fraction)."""
    if isinstance(x, float):
        return x.is_integer()
    return isinstance(x, int) and type(x) is not bool


_TYPES: dict[str, Check] = {
    "null": lambda x: x is None,
    "boolean": lambda x: type(x) is bool,
    "string": lambda x: type(x) is str,
    "number": is_json_number,
    "integer": _is_integer,
    "array": lambda x: type(x) is list or isinstance(x, list | tuple),
    "object": lambda x: type(x) is dict or isinstance(x, Mapping),
}
_is_array = _TYPES["array"]
_is_object = _TYPES["object"]


def json_equal(a: object, b: object) -> bool:
    """Equality as JSON Schema defines it: ``true`` is not ``1``, ``1`` is ``1.0``."""
    if type(a) is bool or type(b) is bool:
        return type(a) is type(b) and a == b
    if isinstance(a, list | tuple) and isinstance(b, list | tuple):
        return len(a) == len(b) and all(json_equal(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, Mapping) and isinstance(b, Mapping):
        return a.keys() == b.keys() and all(json_equal(a[k], b[k]) for k in a)
    if is_json_number(a) and is_json_number(b):
        return a == b
    return type(a) is type(b) and a == b


class Compiler:
    """Compiles schemas (by ``$id``) from ``schemas`` into checks; ``$ref`` may point into any
    of them (relative to the referring schema's ``$id``)."""

    def __init__(self, schemas: Mapping[str, Mapping[str, Any]]):
        self._schemas = schemas
        self._compiled: dict[str, Check] = {}

    def check_for(self, uri: str) -> Check:
        """The check of the schema at ``uri`` (``$id`` plus an optional ``#/json/pointer``)."""
        if uri not in self._compiled:
            holder: list[Check] = []
            # Placeholder first, so a (hypothetical) recursive $ref terminates.
            self._compiled[uri] = lambda x: holder[0](x)
            base, fragment = urldefrag(uri)
            try:
                holder.append(self._compile(self._resolve(base, fragment), base))
            except Unsupported:
                del self._compiled[uri]
                raise
            self._compiled[uri] = holder[0]
        return self._compiled[uri]

    def _resolve(self, base: str, fragment: str) -> Any:
        if base not in self._schemas:
            raise Unsupported(f"unknown schema {base}")
        node: Any = self._schemas[base]
        if fragment:
            if not fragment.startswith("/"):
                raise Unsupported(f"anchor {fragment!r}")
            for token in fragment[1:].split("/"):
                key = token.replace("~1", "/").replace("~0", "~")
                node = node[int(key)] if isinstance(node, list) else node[key]
        return node

    def _compile(self, schema: Any, base: str) -> Check:
        if schema is True:
            return _always
        if schema is False:
            return _never
        if not isinstance(schema, Mapping):
            raise Unsupported(f"schema {schema!r}")
        base = urljoin(base, schema["$id"]) if "$id" in schema else base
        checks: list[Check] = []
        for key, value in schema.items():
            if key in _ANNOTATIONS or key in ("then", "else", "additionalProperties"):
                continue
            if key == "prefixItems":
                continue  # compiled with "items"
            checks.append(self._keyword(schema, key, value, base))
        if "additionalProperties" in schema and "properties" not in schema:
            checks.append(self._properties(schema, base))
        return _all_of(checks)

    def _keyword(self, schema: Mapping[str, Any], key: str, value: Any, base: str) -> Check:
        if key == "type":
            return _any_of([_TYPES[n] for n in ([value] if isinstance(value, str) else value)])
        if key == "const":
            return _enum((value,))
        if key == "enum":
            return _enum(tuple(value))
        if key == "$ref":
            return self._ref(urljoin(base, value))
        if key == "properties":
            return self._properties(schema, base)
        if key == "required":
            return _required(tuple(value))
        if key == "items":
            return self._items(schema, base)
        if key in ("minItems", "maxItems", "minLength", "maxLength"):
            return _size_check(key, int(value))
        if key in ("minimum", "exclusiveMinimum", "maximum", "exclusiveMaximum"):
            return _bound_check(key, value)
        if key == "oneOf":
            return _one_of([self._compile(s, base) for s in value])
        if key == "anyOf":
            return _any_of([self._compile(s, base) for s in value])
        if key == "allOf":
            return _all_of([self._compile(s, base) for s in value])
        if key == "not":
            return _not(self._compile(value, base))
        if key == "if":
            return _if_then_else(
                self._compile(value, base),
                self._compile(schema.get("then", True), base),
                self._compile(schema.get("else", True), base),
            )
        raise Unsupported(f"keyword {key!r}")

    def _ref(self, target: str) -> Check:
        def check(x: Any) -> bool:
            return self.check_for(target)(x)

        return check

    def _properties(self, schema: Mapping[str, Any], base: str) -> Check:
        props = {k: self._compile(v, base) for k, v in schema.get("properties", {}).items()}
        extra = self._compile(schema.get("additionalProperties", True), base)

        def check(x: Any) -> bool:
            if not _is_object(x):
                return True
            for k, v in x.items():
                prop = props.get(k)
                if not (extra(v) if prop is None else prop(v)):
                    return False
            return True

        return check

    def _items(self, schema: Mapping[str, Any], base: str) -> Check:
        prefix = [self._compile(s, base) for s in schema.get("prefixItems", [])]
        rest = self._compile(schema.get("items", True), base)
        n = len(prefix)

        def check(x: Any) -> bool:
            if not _is_array(x):
                return True
            for i, item in enumerate(x):  # noqa: SIM110 (a loop is faster than all())
                if not (prefix[i](item) if i < n else rest(item)):
                    return False
            return True

        return check


def _always(_x: Any) -> bool:
    return True


def _never(_x: Any) -> bool:
    return False


def _all_of(checks: list[Check]) -> Check:
    if len(checks) == 1:
        return checks[0]
    cs = tuple(checks)

    def check(x: Any) -> bool:
        for c in cs:  # noqa: SIM110 (a loop is faster than all())
            if not c(x):
                return False
        return True

    return check


def _any_of(checks: list[Check]) -> Check:
    if len(checks) == 1:
        return checks[0]
    cs = tuple(checks)

    def check(x: Any) -> bool:
        for c in cs:  # noqa: SIM110 (a loop is faster than any())
            if c(x):
                return True
        return False

    return check


def _one_of(checks: list[Check]) -> Check:
    cs = tuple(checks)
    return lambda x: sum(1 for c in cs if c(x)) == 1


def _not(check: Check) -> Check:
    return lambda x: not check(x)


def _if_then_else(cond: Check, then: Check, else_: Check) -> Check:
    return lambda x: then(x) if cond(x) else else_(x)


def _enum(values: tuple[Any, ...]) -> Check:
    if all(type(v) is str for v in values):  # the common case: a fast set lookup
        strings = frozenset(values)
        return lambda x: type(x) is str and x in strings
    return lambda x: any(json_equal(x, v) for v in values)


def _required(names: tuple[str, ...]) -> Check:
    def check(x: Any) -> bool:
        if not _is_object(x):
            return True
        for k in names:  # noqa: SIM110 (a loop is faster than all())
            if k not in x:
                return False
        return True

    return check


def _size_check(key: str, limit: int) -> Check:
    is_sized: Check = _TYPES["string"] if key.endswith("Length") else _TYPES["array"]
    if key.startswith("min"):
        return lambda x: not is_sized(x) or len(x) >= limit
    return lambda x: not is_sized(x) or len(x) <= limit


def _bound_check(key: str, bound: float) -> Check:
    ops: dict[str, Check] = {
        "minimum": lambda x: bool(x >= bound),
        "exclusiveMinimum": lambda x: bool(x > bound),
        "maximum": lambda x: bool(x <= bound),
        "exclusiveMaximum": lambda x: bool(x < bound),
    }
    op = ops[key]
    return lambda x: not is_json_number(x) or op(x)
