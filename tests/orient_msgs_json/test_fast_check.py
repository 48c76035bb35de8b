"""The compiled fast check agrees with jsonschema on valid documents and on broken ones."""

from __future__ import annotations

import copy
import json
from importlib import resources
from pathlib import Path
from typing import Any

import jsonschema
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from orient_msgs_json._fast_check import json_equal
from orient_msgs_json.schema import SCHEMA_NAMES, _fast_check, _validator, load_schema

EXAMPLES = Path(str(resources.files("orient_msgs_json"))) / "examples"


def examples_of(name: str) -> list[Any]:
    names = sorted(SCHEMA_NAMES, key=len, reverse=True)
    docs = []
    for path in sorted(EXAMPLES.glob("*.json")):
        best = next(n for n in names if path.stem == n or path.stem.startswith(n + "_"))
        if best == name:
            docs.append(json.loads(path.read_text()))
    if name == "part":
        docs = [d["part"] for d in examples_of("plan_request")]
    return docs


def jsonschema_says_valid(doc: Any, name: str) -> bool:
    return not any(True for _ in _validator(name).iter_errors(doc))


json_values = st.recursive(
    st.none()
    | st.booleans()
    | st.integers(-3, 3)
    | st.sampled_from([0.0, 1.0, -1.5, 0.25, 1e300, 2.0])
    | st.sampled_from(["", "squeeze", "push_grasp", "push", "close", "mm", "x" * 300, "fault"]),
    lambda inner: (
        st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=3), inner, max_size=2)
    ),
    max_leaves=6,
)


def paths_of(doc: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    out = [prefix]
    if isinstance(doc, dict):
        for k, v in doc.items():
            out += paths_of(v, (*prefix, k))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            out += paths_of(v, (*prefix, i))
    return out


@st.composite
def mutated(draw: st.DrawFn, name: str) -> Any:
    doc = copy.deepcopy(draw(st.sampled_from(examples_of(name))))
    for _ in range(draw(st.integers(1, 2))):
        paths = paths_of(doc)
        path = draw(st.sampled_from(paths))
        kind = draw(st.sampled_from(["replace", "delete", "add", "duplicate"]))
        if not path:
            if kind == "replace":
                doc = draw(json_values)
            continue
        parent = doc
        for key in path[:-1]:
            parent = parent[key]
        last = path[-1]
        if kind == "replace":
            parent[last] = draw(json_values)
        elif kind == "delete":
            del parent[last]
        elif kind == "add" and isinstance(parent, dict):
            parent[draw(st.sampled_from(["extra", "name", "yaw", "seed", "field"]))] = draw(
                json_values
            )
        elif kind == "duplicate" and isinstance(parent, list):
            parent.append(copy.deepcopy(parent[last]))
    return doc


@pytest.mark.parametrize("name", SCHEMA_NAMES)
def test_every_packaged_schema_compiles_to_a_fast_check(name: str) -> None:
    assert _fast_check(name) is not None


@pytest.mark.parametrize("name", SCHEMA_NAMES)
def test_fast_check_accepts_every_example(name: str) -> None:
    check = _fast_check(name)
    assert check is not None
    for doc in examples_of(name):
        assert check(doc)


@pytest.mark.parametrize("name", SCHEMA_NAMES)
@settings(
    max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(data=st.data())
def test_fast_check_agrees_with_jsonschema_on_mutated_documents(name: str, data: Any) -> None:
    doc = data.draw(mutated(name))
    check = _fast_check(name)
    assert check is not None
    assert check(doc) == jsonschema_says_valid(doc, name), json.dumps(doc)[:500]


@pytest.mark.parametrize(
    ("a", "b", "equal"),
    [(1, 1.0, True), (True, 1, False), (False, 0, False), ("1", 1, False), (None, None, True)],
)
def test_json_equality_tells_booleans_from_numbers(a: Any, b: Any, equal: bool) -> None:
    assert json_equal(a, b) is equal
    assert jsonschema.Draft202012Validator({"const": b}).is_valid(a) is equal


def test_schema_version_true_is_not_version_1() -> None:
    check = _fast_check("gripper_command")
    assert check is not None
    doc = {"schema_version": True, "seq": 1, "op": "close"}
    assert not check(doc)
    assert not jsonschema_says_valid(doc, "gripper_command")
    assert load_schema("gripper_command")["properties"]["schema_version"]["const"] == 1
