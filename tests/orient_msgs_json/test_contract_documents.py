"""Every contract type round-trips through JSON, and a wrong document names its bad field."""

from __future__ import annotations

import json
import math
from importlib import resources
from pathlib import Path
from typing import Any

import pytest

import orient_msgs_json as c

EXAMPLES = Path(str(resources.files("orient_msgs_json"))) / "examples"
RECT = c.Part(vertices=((-30.0, -20.0), (30.0, -20.0), (30.0, 20.0), (-30.0, 20.0)), name="rect")
PLAN = c.PlanResponse.from_json((EXAMPLES / "plan_response.json").read_text())

INSTANCES: list[c.Document] = [
    c.PlanRequest(part=RECT, action="squeeze", request_id="r1"),
    c.PlanRequest(part=c.Part(((0, 0), (1, 0), (0, 1)), units="m", center_of_mass=(0.2, 0.2))),
    c.PlanRequest(part=RECT, tolerance=c.Tolerance(0.05, 0.2), min_margin=0.02, request_id="t"),
    c.PlanRequest(part=RECT, tolerance=c.Tolerance(vertex=0.1)),
    PLAN,
    c.ErrorResponse("collinear", "all points on one line", "/part/vertices", "r1"),
    c.ErrorResponse("invalid_json", "not JSON"),
    c.ErrorResponse(
        "margin_unreachable",
        "no plan has every margin at least 20 deg",
        "/min_margin",
        "r2",
        {"best_margin": 0.18, "best_margin_deg": 10.3},
    ),
    c.ExecuteRequest(plan=PLAN, request_id="x"),
    c.ExecuteRequest(part=RECT, action="push_grasp"),
    c.ExecuteResult(True, None, None, "done", 2, PLAN, (0.78, 3.9), 1.5, "x"),
    c.ExecuteResult(False, 1, "planner_error", "collinear", 0, None, (), 0.01),
    c.ExecutionStatus(1, 2, "rotating", 0.5, None, 12.0, "x"),
    c.ExecutionStatus(0, 0, "idle", None, "no plan", 0.0),
    c.GripperCommand(1, "close"),
    c.GripperCommand(2, "push", 0.04),
    c.GripperState(3, "closed", 0.1, 0.1, 0.03, None, 1.25),
    c.GripperState(3, "fault", 0.1, 0.2, 0.03, "seq not increasing", 1.5),
    c.SimResetRequest(part=RECT, yaw=1.0, position=(0.1, -0.2), seed=3),
    c.SimResetRequest(part=RECT),
    c.SimResetResult(0.5, (0.0, 0.1), "rect"),
    c.NodeSettings.of("feeder_sim", {"jaw_friction": 0.0, "seed": 3, "gui": False, "f": "w"}, 2.5),
]


@pytest.mark.parametrize("doc", INSTANCES, ids=lambda d: type(d).__name__)
def test_document_round_trips_through_json_text_and_dict(doc: c.Document) -> None:
    text = doc.to_json()
    again = type(doc).from_json(text)
    assert again == doc
    assert type(doc).from_dict(json.loads(text)) == doc
    assert json.loads(text)["schema_version"] == 1


def test_every_document_type_is_covered_by_the_round_trip_cases() -> None:
    assert {type(d) for d in INSTANCES} == set(c.DOCUMENT_TYPES)


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.json")), ids=lambda p: p.name)
def test_examples_parse_and_serialize_back_to_the_same_json(path: Path) -> None:
    by_schema = {t.SCHEMA: t for t in c.DOCUMENT_TYPES}
    name = max((n for n in by_schema if path.stem.startswith(n)), key=len)
    original = json.loads(path.read_text())
    assert json.loads(by_schema[name].from_json(path.read_text()).to_json()) == original


def _req(**part: Any) -> dict[str, Any]:
    return {"schema_version": 1, "part": {"vertices": [[0, 0], [1, 0], [0, 1]], **part}}


BAD: list[tuple[type[c.Document], Any, str, str]] = [
    (c.PlanRequest, {"schema_version": 1}, "/part", "invalid_document"),
    (c.PlanRequest, {**_req(), "action": "spin"}, "/action", "unknown_action"),
    (c.PlanRequest, {**_req(), "action": 3}, "/action", "unknown_action"),
    (c.PlanRequest, _req(vertices=[[0, 0], [1, "a"]]), "/part/vertices/1/1", "invalid_document"),
    (c.PlanRequest, _req(vertices=[[0, 0], [1, 2, 3]]), "/part/vertices/1", "invalid_document"),
    (c.PlanRequest, _req(vertices={"x": 1}), "/part/vertices", "invalid_document"),
    (c.PlanRequest, _req(units="furlong"), "/part/units", "invalid_document"),
    (c.PlanRequest, _req(centre_of_mass=[0, 0]), "/part/centre_of_mass", "invalid_document"),
    (c.PlanRequest, _req(center_of_mass=[0.1, math.nan]), "/part/center_of_mass/1", "non_finite"),
    (c.PlanRequest, _req(name=7), "/part/name", "invalid_document"),
    (c.PlanRequest, {**_req(), "request_id": 5}, "/request_id", "invalid_document"),
    (
        c.PlanRequest,
        {**_req(), "tolerance": {"vertex": -1}},
        "/tolerance/vertex",
        "invalid_document",
    ),
    (
        c.PlanRequest,
        {**_req(), "tolerance": {"vertex": 0.1, "centre": 1}},
        "/tolerance/centre",
        "invalid_document",
    ),
    (c.PlanRequest, {**_req(), "min_margin": 2.0}, "/min_margin", "invalid_document"),
    (c.PlanRequest, {**_req(), "min_margin": -0.1}, "/min_margin", "invalid_document"),
    (c.GripperCommand, {"schema_version": 1, "seq": 0, "op": "close"}, "/seq", "invalid_document"),
    (
        c.GripperCommand,
        {"schema_version": 1, "seq": 1, "op": "open", "push_distance": 0.1},
        "/push_distance",
        "invalid_document",
    ),
    (
        c.GripperCommand,
        {"schema_version": 1, "seq": True, "op": "open"},
        "/seq",
        "invalid_document",
    ),
    (
        c.GripperState,
        {**json.loads((EXAMPLES / "gripper_state.json").read_text()), "phase": "dancing"},
        "/phase",
        "invalid_document",
    ),
    (
        c.GripperState,
        {k: v for k, v in json.loads((EXAMPLES / "gripper_state.json").read_text()).items()}
        | {"fault": 1},
        "/fault",
        "invalid_document",
    ),
    (c.ExecuteRequest, {"schema_version": 1}, "", "invalid_document"),
    (c.ExecuteRequest, {**_req(), "plan": PLAN.to_dict()}, "", "invalid_document"),
    (
        c.SimResetRequest,
        {**_req(), "position": [0.0]},
        "/position",
        "invalid_document",
    ),
    (
        c.ErrorResponse,
        {"schema_version": 1, "error": {"code": "x"}},
        "/error/message",
        "invalid_document",
    ),
]


@pytest.mark.parametrize(("cls", "doc", "pointer", "code"), BAD)
def test_wrong_document_is_rejected_naming_the_bad_field(
    cls: type[c.Document], doc: Any, pointer: str, code: str
) -> None:
    with pytest.raises(c.ContractError) as info:
        cls.from_dict(doc)
    assert info.value.pointer == pointer
    assert info.value.code == code
    if pointer:
        assert str(info.value).startswith(pointer + ":")


@pytest.mark.parametrize(
    ("text", "code"),
    [
        ("", "invalid_json"),
        ("   \n", "invalid_json"),
        ("{", "invalid_json"),
        ("not json", "invalid_json"),
        (b"\xff\xfe", "invalid_json"),
        ("[1, 2]", "invalid_document"),
        ('"a string"', "invalid_document"),
        ('{"schema_version": 1, "part": {"vertices": [[0, NaN]]}}', "non_finite"),
        ('{"schema_version": 1, "part": {"vertices": [[0, -Infinity]]}}', "non_finite"),
        ('{"schema_version": 1, "part": {"vertices": [[0, 1e999]]}}', "non_finite"),
    ],
)
def test_text_that_is_not_a_json_object_gets_its_own_code(text: str | bytes, code: str) -> None:
    with pytest.raises(c.ContractError) as info:
        c.PlanRequest.from_json(text)
    assert info.value.code == code


def test_text_longer_than_max_bytes_is_refused_before_parsing() -> None:
    text = c.PlanRequest(part=RECT).to_json()
    assert c.PlanRequest.from_json(text, max_bytes=len(text)).part == RECT
    with pytest.raises(c.DocumentTooLargeError) as info:
        c.PlanRequest.from_json(text + " ", max_bytes=len(text))
    assert info.value.code == "request_too_large"


def test_to_json_refuses_a_document_that_breaks_its_own_schema() -> None:
    with pytest.raises(c.InvalidDocumentError) as info:
        c.GripperCommand(0, "close").to_json()
    assert info.value.pointer == "/seq"
    with pytest.raises(c.NonFiniteNumberError):
        c.SimResetResult(math.inf, (0.0, 0.0), "p").to_json()


def test_error_response_from_an_error_with_code_and_field_keeps_both() -> None:
    class Refused(c.OrientCellError):
        code = "collinear"

    refused = Refused("all on one line", field="vertices")
    pointers = {"vertices": "/part/vertices"}
    resp = c.ErrorResponse.from_exception(refused, request_id="q", pointers=pointers)
    assert (resp.code, resp.field, resp.request_id) == ("collinear", "/part/vertices", "q")
    assert resp.message == "all on one line"
    assert c.ErrorResponse.from_exception(KeyError("x")).code == "internal_error"
    err = c.ErrorResponse.from_exception(c.InvalidJsonError("bad"))
    assert (err.code, err.message) == ("invalid_json", "bad")
    remote = resp.to_exception()
    assert isinstance(remote, c.RemoteError)
    assert (remote.code, remote.pointer) == ("collinear", "/part/vertices")


def test_part_converts_its_units_to_metres() -> None:
    part = c.Part(((0.0, 0.0), (2.0, 0.0), (0.0, 1.0)), units="in", center_of_mass=(0.5, 0.25))
    assert part.vertices_m()[1] == pytest.approx((0.0508, 0.0))
    assert part.center_of_mass_m() == pytest.approx((0.0127, 0.00635))
    assert c.Part.from_dict({"vertices": [[0, 0], [1, 0], [0, 1]]}).units == "mm"


def _ellipse(n: int) -> list[list[float]]:
    return [
        [50 * math.cos(2 * math.pi * k / n), 30 * math.sin(2 * math.pi * k / n)] for k in range(n)
    ]


@pytest.mark.parametrize(
    ("bad", "pointer", "code"),
    [
        ("x", "/part/vertices/700/1", "invalid_document"),
        (True, "/part/vertices/700/1", "invalid_document"),
        (None, "/part/vertices/700/1", "invalid_document"),
        (math.inf, "/part/vertices/700/1", "non_finite"),
    ],
)
def test_a_bad_coordinate_deep_in_a_large_outline_is_named_exactly(
    bad: Any, pointer: str, code: str
) -> None:
    vertices: list[Any] = _ellipse(1000)
    assert c.PlanRequest.from_dict(_req(vertices=vertices)).part.vertices[700] == tuple(
        vertices[700]
    )
    vertices[700] = [vertices[700][0], bad]
    with pytest.raises(c.ContractError) as info:
        c.PlanRequest.from_dict(_req(vertices=vertices))
    assert (info.value.pointer, info.value.code) == (pointer, code)


def test_a_short_point_deep_in_a_large_outline_is_named_exactly() -> None:
    vertices: list[Any] = _ellipse(1000)
    vertices[999] = [1.0]
    with pytest.raises(c.InvalidDocumentError) as info:
        c.PlanRequest.from_json(json.dumps(_req(vertices=vertices)))
    assert info.value.pointer == "/part/vertices/999"


def test_a_number_too_large_for_a_double_in_json_text_is_non_finite() -> None:
    text = json.dumps(_req(vertices=_ellipse(100))).replace("50.0", "5e400", 1)
    with pytest.raises(c.NonFiniteNumberError) as info:
        c.PlanRequest.from_json(text)
    assert info.value.pointer == "/part/vertices/0/0"


@pytest.mark.parametrize("doc_type", [c.PlanRequest, c.ExecuteRequest, c.SimResetRequest])
def test_a_request_may_leave_out_schema_version_and_is_read_as_version_1(
    doc_type: type[c.Document],
) -> None:
    doc = doc_type.from_json(json.dumps({"part": RECT.to_dict()}))
    assert doc.to_dict()["schema_version"] == 1


def test_a_command_may_leave_out_schema_version_but_an_answer_may_not() -> None:
    assert c.GripperCommand.from_json('{"seq": 1, "op": "close"}') == c.GripperCommand(1, "close")
    answer = {k: v for k, v in PLAN.to_dict().items() if k != "schema_version"}
    with pytest.raises(c.InvalidDocumentError) as info:
        c.PlanResponse.from_dict(answer)
    assert info.value.pointer == "/schema_version"


def test_a_plan_response_states_the_unit_of_its_lengths_and_older_ones_read_without_it() -> None:
    assert PLAN.units == "mm" and PLAN.to_dict()["units"] == "mm"
    older = {k: v for k, v in PLAN.to_dict().items() if k != "units"}
    assert c.PlanResponse.from_dict(older).units is None
    with pytest.raises(c.InvalidDocumentError):
        c.PlanResponse.from_dict({**PLAN.to_dict(), "units": "furlong"})


def test_an_unknown_action_is_refused_with_its_own_code_in_every_request() -> None:
    for doc_type in (c.PlanRequest, c.ExecuteRequest):
        with pytest.raises(c.UnknownActionError) as info:
            doc_type.from_dict({"part": RECT.to_dict(), "action": "shake"})
        assert (info.value.code, info.value.pointer) == ("unknown_action", "/action")
    with pytest.raises(c.UnknownActionError):
        c.PlanRequest(RECT, "shake")  # type: ignore[arg-type]
    assert c.PlanRequest(RECT, "push-grasp").action is c.Action.PUSH_GRASP  # type: ignore[arg-type]


@pytest.mark.parametrize("digits", [400, 5000, 100_000])
def test_an_integer_the_json_reader_cannot_hold_is_a_coded_contract_error(digits: int) -> None:
    text = json.dumps(_req()).replace("[0, 0]", "[" + "9" * digits + ", 0]", 1)
    with pytest.raises(c.NumberTooLargeError) as info:
        c.PlanRequest.from_json(text)
    assert info.value.code == "number_too_large"
    assert c.ErrorResponse.from_exception(info.value).code == "number_too_large"
    if digits < 4300:  # read, then found out of range: the field is named
        assert info.value.pointer == "/part/vertices/0/0"


def test_a_refusal_keeps_its_details_through_json_and_into_the_raised_error() -> None:
    from orient_planner_pkg.core import NoGuaranteedPlanError

    err = NoGuaranteedPlanError(
        "no plan",
        field="tolerance",
        details={"largest_vertex_tolerance": 0.05, "largest_center_of_mass_tolerance": 0.0},
    )
    doc = c.ErrorResponse.from_exception(err, "r")
    again = c.ErrorResponse.from_json(doc.to_json())
    assert again.code == "no_guaranteed_plan"
    assert again.details == {
        "largest_vertex_tolerance": 0.05,
        "largest_center_of_mass_tolerance": 0.0,
    }
    raised = again.to_exception()
    assert raised.code == "no_guaranteed_plan"
    assert raised.details["largest_vertex_tolerance"] == 0.05


def test_a_plan_request_without_the_new_options_is_unchanged_on_the_wire() -> None:
    assert json.loads(c.PlanRequest(part=RECT).to_json()) == {
        "schema_version": 1,
        "part": RECT.to_dict(),
    }


@pytest.mark.parametrize(
    ("doc_type", "extra"),
    [(c.PlanRequest, {}), (c.ExecuteRequest, {}), (c.SimResetRequest, {})],
)
def test_a_part_that_names_a_drawing_is_refused_in_a_request_at_its_own_pointer(
    doc_type: type[c.Document], extra: dict[str, Any]
) -> None:
    text = json.dumps({"part": {"file": "bracket.dxf"}, **extra})
    with pytest.raises(c.InvalidDocumentError) as refused:
        doc_type.from_json(text)
    assert refused.value.pointer == "/part/file"
    assert "part-file reader" in refused.value.detail


def test_a_part_file_is_a_part_or_a_drawing_reference() -> None:
    from orient_msgs_json.part import DrawingReference, part_file_document

    assert part_file_document('{"vertices": [[0, 0], [1, 0], [0, 1]]}') == c.Part(
        ((0.0, 0.0), (1.0, 0.0), (0.0, 1.0))
    )
    assert part_file_document('{"file": "b.dxf", "units": "in"}') == DrawingReference(
        "b.dxf", units="in"
    )
    ref = part_file_document(
        '{"name": "B", "center_of_mass": [1, 2], '
        '"file": {"path": "d/b.svg", "layer": "cut", "select": "p1", "tolerance_mm": 0.5}}'
    )
    assert ref == DrawingReference("d/b.svg", "cut", "p1", 0.5, None, (1.0, 2.0), "B")
    with pytest.raises(c.InvalidJsonError):
        part_file_document("{not json")
    with pytest.raises(c.InvalidDocumentError):  # vertices or file, not both
        part_file_document('{"file": "b.dxf", "vertices": [[0, 0], [1, 0], [0, 1]]}')
