"""Hostile and fuzzed inputs for every entry point, shared by the DDS fuzz test
(``tests/test_fuzz_over_dds.py``) and the long campaign (``bench/fuzz.py``).

- :func:`document_strategy`: a hypothesis strategy for documents of a packaged JSON Schema,
  built from the schema itself (the subset of draft 2020-12 our schemas use: ``$ref``,
  ``const``, ``enum``, ``type``, ``properties``/``required``, ``items``/``prefixItems``, sizes,
  bounds, ``oneOf``/``anyOf``); the documents are valid or nearly so;
- :func:`mutations`: near-valid texts made from a valid document (a key dropped or added, a
  value of the wrong type, hostile numbers, duplicate keys, deep nesting, huge strings);
- :data:`HOSTILE_TEXTS`: fixed hostile texts (random bytes, invalid UTF-8, 10^5-deep nesting,
  8 MiB strings, 1e308, -0.0, subnormals, huge integers, 100,000-vertex and self-touching
  parts, coordinates far from the origin).

Every text is a ``str`` (what a ``String``/carrier field holds); bytes that are not UTF-8
cannot be sent through rclpy's ``str`` fields, so they arrive as the surrogate-escaped or
replacement-character text a sender could produce.
"""

from __future__ import annotations

import copy
import json
import math
import random
from collections.abc import Iterator
from functools import cache
from typing import Any

from hypothesis import strategies as st

from orient_msgs_json.schema import load_schema

TRIANGLE = [[0, 0], [40, 0], [0, 30]]
HOUSE = [[-25, -33], [25, -33], [25, 20], [0, 45], [-25, 20]]


def _resolve(file: str, fragment: str) -> Any:
    node: Any = load_schema(file)
    for token in (t for t in fragment.split("/") if t):
        node = node[token.replace("~1", "/").replace("~0", "~")]
    return node


@cache
def bundled(name: str) -> dict[str, Any]:
    """Schema ``name`` with every ``$ref`` (into itself or another packaged schema) inlined."""

    def walk(node: Any, file: str) -> Any:
        if isinstance(node, dict):
            if "$ref" in node:
                target_file, _, fragment = node["$ref"].partition("#")
                target = target_file.replace(".schema.json", "") if target_file else file
                inlined = walk(copy.deepcopy(_resolve(target, fragment)), target)
                rest = {k: walk(v, file) for k, v in node.items() if k != "$ref"}
                return {**inlined, **rest}
            return {k: walk(v, file) for k, v in node.items() if k not in ("$defs", "$id")}
        if isinstance(node, list):
            return [walk(v, file) for v in node]
        return node

    out: dict[str, Any] = walk(load_schema(name), name)
    return out


def _number(schema: dict[str, Any], integer: bool) -> st.SearchStrategy[Any]:
    lo = schema.get("minimum", schema.get("exclusiveMinimum"))
    hi = schema.get("maximum", schema.get("exclusiveMaximum"))
    if integer:
        lo_i = None if lo is None else math.ceil(lo) + ("exclusiveMinimum" in schema)
        hi_i = None if hi is None else math.floor(hi) - ("exclusiveMaximum" in schema)
        return st.integers(
            lo_i if lo_i is not None else -(2**31), hi_i if hi_i is not None else 2**31
        )
    return st.floats(
        min_value=lo,
        max_value=hi,
        exclude_min="exclusiveMinimum" in schema,
        exclude_max="exclusiveMaximum" in schema,
        allow_nan=False,
        allow_infinity=False,
    )


def strategy_for(schema: Any) -> st.SearchStrategy[Any]:
    """A strategy for values of a bundled schema (see the module docstring for the subset)."""
    if schema is True or schema == {}:
        return st.one_of(st.none(), st.booleans(), st.integers(), st.text(max_size=8))
    if schema is False:
        return st.nothing()
    if "const" in schema:
        return st.just(schema["const"])
    if "enum" in schema:
        return st.sampled_from(schema["enum"])
    for key in ("oneOf", "anyOf"):
        if key in schema:
            base = {k: v for k, v in schema.items() if k != key}
            return st.one_of([strategy_for({**base, **alt}) for alt in schema[key]])
    kind = schema.get("type")
    if isinstance(kind, list):
        return st.one_of([strategy_for({**schema, "type": k}) for k in kind])
    if kind == "object" or "properties" in schema:
        props = schema.get("properties", {})
        required = [k for k in schema.get("required", []) if k in props]
        optional = {k: strategy_for(v) for k, v in props.items() if k not in required}
        return st.fixed_dictionaries(
            {k: strategy_for(props[k]) for k in required}, optional=optional
        )
    if kind == "array" or "items" in schema or "prefixItems" in schema:
        prefix = schema.get("prefixItems")
        if prefix is not None:
            return st.tuples(*(strategy_for(p) for p in prefix)).map(list)
        lo, hi = schema.get("minItems", 0), schema.get("maxItems")
        return st.lists(
            strategy_for(schema.get("items", True)), min_size=lo, max_size=hi or lo + 12
        )
    if kind == "number":
        return _number(schema, integer=False)
    if kind == "integer":
        return _number(schema, integer=True)
    if kind == "string":
        return st.text(min_size=schema.get("minLength", 0), max_size=schema.get("maxLength", 40))
    if kind == "boolean":
        return st.booleans()
    if kind == "null":
        return st.none()
    return st.none()


def document_strategy(name: str) -> st.SearchStrategy[dict[str, Any]]:
    """Documents of packaged schema ``name`` (e.g. ``"plan_request"``)."""
    return strategy_for(bundled(name))


# -- near-valid texts --------------------------------------------------------------------------

HOSTILE_NUMBERS = [
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "1e309",
    "-0.0",
    "5e-324",
    "2.2250738585072014e-308",
    "1e-320",
    "9" * 400,
    "4" * 5000,
    "NaN",
    "Infinity",
    "-Infinity",
    "0x10",
    "1e",
    "01",
]


def _paths(doc: Any, prefix: tuple[Any, ...] = ()) -> Iterator[tuple[Any, ...]]:
    yield prefix
    if isinstance(doc, dict):
        for k, v in doc.items():
            yield from _paths(v, (*prefix, k))
    elif isinstance(doc, list):
        for i, v in enumerate(doc[:4]):
            yield from _paths(v, (*prefix, i))


def _set(doc: Any, path: tuple[Any, ...], value: Any) -> Any:
    if not path:
        return value
    out = copy.deepcopy(doc)
    node = out
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    return out


MARK = "\u0000MARK\u0000"


def mutations(doc: dict[str, Any], rng: random.Random, count: int) -> Iterator[str]:
    """``count`` near-valid texts made from ``doc``."""
    paths = [p for p in _paths(doc) if p]
    for _ in range(count):
        kind = rng.randrange(9)
        path = rng.choice(paths) if paths else ()
        if kind == 0 and path:  # a hostile number literal in place of any value
            text = json.dumps(_set(doc, path, MARK))
            yield text.replace(json.dumps(MARK), rng.choice(HOSTILE_NUMBERS), 1)
        elif kind == 1 and path:  # a value of another type
            other = rng.choice([None, True, "x", [], {}, 1, 1.5, [[1, 2]], {"a": 1}])
            yield json.dumps(_set(doc, path, other))
        elif kind == 2:  # a key dropped
            victim = copy.deepcopy(doc)
            if victim:
                victim.pop(rng.choice(list(victim)))
            yield json.dumps(victim)
        elif kind == 3:  # an unknown key
            yield json.dumps({**doc, rng.choice(["extra", "", "\u00e9", "a" * 300]): 1})
        elif kind == 4:  # a duplicate key
            text = json.dumps(doc)
            key = rng.choice(list(doc)) if doc else "k"
            yield text[:-1] + ("," if doc else "") + f'"{key}":null}}'
        elif kind == 5 and path:  # nesting in place of a value
            depth = rng.choice([50, 900, 5000, 100_000])
            text = json.dumps(_set(doc, path, MARK))
            yield text.replace(json.dumps(MARK), "[" * depth + "]" * depth, 1)
        elif kind == 6:  # truncated text
            text = json.dumps(doc)
            yield text[: rng.randrange(max(1, len(text)))]
        elif kind == 7 and path:  # a long string
            yield json.dumps(_set(doc, path, "y" * rng.choice([300, 70_000, 1_000_000])))
        else:  # a character flipped
            text = json.dumps(doc)
            i = rng.randrange(max(1, len(text)))
            yield text[:i] + chr(rng.randrange(32, 0x2FF)) + text[i + 1 :]


# -- fixed hostile texts -----------------------------------------------------------------------


def _request(vertices: Any, **extra: Any) -> str:
    return json.dumps({"part": {"vertices": vertices}, **extra})


def _square(k: float, offset: float = 0.0) -> list[list[float]]:
    return [[x * k + offset, y * k] for x, y in ((0, 0), (60, 0), (60, 40), (0, 40))]


def _ellipse(n: int) -> list[list[float]]:
    """An ``n``-gon on a 100 × 60 ellipse, rounded to 1e-9. (Rounded to 1e-6 instead, the
    outline turns slightly non-convex in thousands of places and a 100,000-gon takes about 17
    times longer to plan: 206 s against 12 s, in process at load 28.)"""
    import numpy as np

    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    points: list[list[float]] = np.c_[50 * np.cos(t), 30 * np.sin(t)].round(9).tolist()
    return points


def hostile_texts(rng: random.Random, *, big: bool = True) -> list[tuple[str, str]]:
    """(label, text) of the fixed hostile inputs; ``big`` adds the 8 MiB and 100,000-vertex
    ones."""
    random_bytes = bytes(rng.randrange(256) for _ in range(512))
    out = [
        ("empty", ""),
        ("whitespace", " \n\t "),
        ("random bytes (latin-1)", random_bytes.decode("latin-1")),
        ("invalid UTF-8 (replacement characters)", b"\xff\xfe{\x80}".decode("utf-8", "replace")),
        ("NUL", "\x00"),
        ("10^5-deep arrays", "[" * 100_000 + "]" * 100_000),
        ("10^5-deep objects", '{"a":' * 100_000 + "1" + "}" * 100_000),
        ("duplicate keys", '{"part":{"vertices":[[0,0],[1,0],[0,1]]},"part":{"vertices":[]}}'),
        ("1e308 coordinates", _request(_square(1e306))),
        ("1e200 coordinates", _request(_square(1e200))),
        ("-0.0 coordinates", _request([[-0.0, -0.0], [40, 0], [0, 30]])),
        ("subnormal coordinates", _request(_square(5e-324))),
        ("huge integer", _request(TRIANGLE).replace("40", "4" * 5000)),
        ("400-digit integer", _request(TRIANGLE).replace("40", "9" * 400)),
        ("self-touching outline", _request([[0, 0], [4, 0], [2, 2], [4, 4], [0, 4], [2, 2]])),
        ("bow tie", _request([[0, 0], [40, 40], [40, 0], [0, 40]])),
        ("far from the origin", _request(_square(1.0, 1e17))),
        ("far but resolvable", _request(_square(1.0, 1e6))),
        ("tiny part", _request(_square(1e-55))),
        ("a JSON array", "[1,2,3]"),
        ("a JSON string", '"hello"'),
        ("unknown action", _request(TRIANGLE, action="spin")),
        ("negative tolerance", _request(TRIANGLE, tolerance={"vertex": -1, "center_of_mass": 0})),
        (
            "huge tolerance",
            _request(
                HOUSE, action="push_grasp", tolerance={"vertex": 1e300, "center_of_mass": 1e300}
            ),
        ),
        ("min_margin too big", _request(HOUSE, min_margin=2.0)),
        (
            "com 1e300",
            json.dumps(
                {"part": {"vertices": HOUSE, "center_of_mass": [1e300, 0]}, "action": "push_grasp"}
            ),
        ),
    ]
    if big:
        out += [
            ("8 MiB string", _request(TRIANGLE, request_id="x" * (8 * 1024 * 1024))),
            ("9 MiB of junk", "z" * (9 * 1024 * 1024)),
            ("100,000-vertex part", _request(_ellipse(100_000))),
            ("100,001-vertex part", _request(_ellipse(100_001))),
        ]
    return out


def plan_lands_at_its_finals(request_text: str, answer_text: str, samples: int = 720) -> bool:
    """Check an answered plan independently of the node: run its jaw angles on the requested
    part's transfer function from ``samples`` random yaws; each must end at one of the plan's
    final orientations (in one of its final intervals, for a tolerance class)."""
    import numpy as np

    from orient_msgs_json import PlanRequest, PlanResponse
    from orient_planner_pkg.core import transfer_function
    from orient_planner_pkg.core.verify import run_plan

    request = PlanRequest.from_json(request_text)
    answer = PlanResponse.from_json(answer_text)
    f = transfer_function(
        request.part.vertices, request.action or "squeeze", request.part.center_of_mass
    )
    yaws = np.random.default_rng(7).uniform(0, 2 * math.pi, samples)
    ends = run_plan(f, [s.jaw_angle for s in answer.plan.steps], yaws)
    if request.tolerance is None:
        finals = np.array(answer.plan.final_orientations)
        gap = np.abs((ends[:, None] - finals[None, :] + math.pi) % (2 * math.pi) - math.pi)
        return bool(gap.min(axis=1).max() < 1e-6)
    return all(
        any(
            (end - lo) % (2 * math.pi) <= (hi - lo) + 1e-6
            for lo, hi in answer.plan.final_orientation_intervals
        )
        for end in ends
    )
