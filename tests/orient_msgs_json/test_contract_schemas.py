"""The packaged schemas are valid draft 2020-12 schemas and every example meets its schema."""

from __future__ import annotations

import json
from importlib import resources
from pathlib import Path

import jsonschema
import pytest

import orient_msgs_json as contracts
from orient_msgs_json.schema import SCHEMA_NAMES, load_schema, validate

PACKAGE = Path(str(resources.files("orient_msgs_json")))
EXAMPLES = sorted((PACKAGE / "examples").glob("*.json"))
BY_SCHEMA = {t.SCHEMA: t for t in contracts.DOCUMENT_TYPES}


def schema_of_example(path: Path) -> str:
    """Examples are named ``<schema>.json`` or ``<schema>_<variant>.json``."""
    names = sorted(BY_SCHEMA, key=len, reverse=True)
    return next(n for n in names if path.stem == n or path.stem.startswith(n + "_"))


def test_every_document_type_has_its_schema_file_and_at_least_one_example() -> None:
    files = {p.name for p in (PACKAGE / "schemas").glob("*.schema.json")}
    assert files == {f"{n}.schema.json" for n in SCHEMA_NAMES}
    assert len(contracts.DOCUMENT_TYPES) == 11
    covered = {schema_of_example(p) for p in EXAMPLES}
    assert covered == set(BY_SCHEMA)


@pytest.mark.parametrize("name", SCHEMA_NAMES)
def test_schema_is_a_valid_draft_2020_12_schema_with_a_unique_id(name: str) -> None:
    schema = load_schema(name)
    jsonschema.Draft202012Validator.check_schema(schema)
    assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    assert schema["$id"].endswith(f"/{name}.schema.json")


REQUESTS = {"plan_request", "execute_request", "sim_reset_request", "gripper_command"}


@pytest.mark.parametrize("name", [n for n in SCHEMA_NAMES if n != "part"])
def test_every_top_level_schema_fixes_schema_version_1_and_answers_require_it(name: str) -> None:
    schema = load_schema(name)
    assert ("schema_version" in schema.get("required", [])) is (name not in REQUESTS)
    assert schema["properties"]["schema_version"]["const"] == 1


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_example_validates_against_its_schema(path: Path) -> None:
    validate(json.loads(path.read_text()), schema_of_example(path))


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_example_with_wrong_schema_version_is_rejected_at_that_field(path: Path) -> None:
    doc = json.loads(path.read_text())
    doc["schema_version"] = 2
    with pytest.raises(contracts.InvalidDocumentError) as info:
        BY_SCHEMA[schema_of_example(path)].from_dict(doc)
    assert info.value.pointer == "/schema_version"
