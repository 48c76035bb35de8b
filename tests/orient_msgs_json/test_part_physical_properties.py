"""A part document may carry its thickness (in its own length unit) and its mass (kg) or its
density (kg/m³); a bad value is refused with a code and the pointer of the field."""

from __future__ import annotations

import json
from typing import Any

import pytest

import orient_msgs_json as c

RECT = [[-30, -20], [30, -20], [30, 20], [-30, 20]]


def _request(**part: Any) -> str:
    return json.dumps({"part": {"vertices": RECT, **part}, "action": "squeeze"})


def test_thickness_and_mass_round_trip_through_a_plan_request() -> None:
    request = c.PlanRequest.from_json(_request(thickness=5, mass=0.0144, units="mm"))
    assert request.part.thickness == 5.0 and request.part.mass == 0.0144
    assert request.part.density is None
    again = c.PlanRequest.from_json(request.to_json())
    assert again == request
    assert again.part.to_dict()["thickness"] == 5.0


def test_thickness_is_in_the_parts_own_unit_and_converts_to_metres() -> None:
    part = c.Part.from_dict({"vertices": [[-3, -2], [3, -2], [3, 2], [-3, 2]], "units": "cm",
                             "thickness": 0.5, "density": 2700})  # fmt: skip
    assert part.thickness == 0.5
    assert part.thickness_m() == pytest.approx(0.005)
    assert part.density == 2700.0


def test_a_part_without_physical_properties_leaves_them_out_of_its_document() -> None:
    part = c.Part.from_dict({"vertices": RECT})
    assert part.thickness is None and part.mass is None and part.density is None
    assert set(part.to_dict()) == {"vertices", "units"}
    assert part.thickness_m() is None


@pytest.mark.parametrize(
    ("fields", "pointer"),
    [
        ({"thickness": 0}, "/part/thickness"),
        ({"thickness": -2.5}, "/part/thickness"),
        ({"thickness": "5"}, "/part/thickness"),
        ({"thickness": True}, "/part/thickness"),
        ({"mass": 0}, "/part/mass"),
        ({"mass": -1.0}, "/part/mass"),
        ({"density": 0.0}, "/part/density"),
        ({"density": [1000]}, "/part/density"),
        ({"mass": 0.01, "density": 1000}, "/part/density"),
    ],
)
def test_a_bad_thickness_mass_or_density_is_an_invalid_document_naming_its_field(
    fields: dict[str, Any], pointer: str
) -> None:
    with pytest.raises(c.InvalidDocumentError) as info:
        c.PlanRequest.from_json(_request(**fields))
    assert info.value.code == "invalid_document"
    assert info.value.pointer == pointer


def test_both_mass_and_density_is_refused_with_a_sentence_that_says_so() -> None:
    with pytest.raises(c.InvalidDocumentError, match="mass or density, not both"):
        c.SimResetRequest.from_json(
            json.dumps({"part": {"vertices": RECT, "mass": 0.1, "density": 900}})
        )


@pytest.mark.parametrize("text", ['{"thickness": NaN}', '{"mass": Infinity}', '{"density": 1e999}'])
def test_a_non_finite_physical_property_is_refused_as_non_finite(text: str) -> None:
    extra = text[1:-1]
    doc = '{"part": {"vertices": [[0, 0], [1, 0], [0, 1]], ' + extra + "}}"
    with pytest.raises(c.NonFiniteNumberError) as info:
        c.PlanRequest.from_json(doc)
    assert info.value.code == "non_finite"
    assert info.value.pointer is not None and info.value.pointer.startswith("/part/")


@pytest.mark.parametrize(
    "fields",
    [{"thickness": 0.0}, {"thickness": float("nan")}, {"mass": -1.0}, {"density": float("inf")},
     {"mass": 1.0, "density": 2.0}],
)  # fmt: skip
def test_a_part_built_in_python_is_held_to_the_same_rules(fields: dict[str, float]) -> None:
    with pytest.raises(c.InvalidDocumentError):
        c.Part(vertices=((0.0, 0.0), (1.0, 0.0), (0.0, 1.0)), **fields)


def test_a_plan_response_carries_the_feasibility_and_reads_it_back() -> None:
    from orient_planner_pkg import plan
    from orient_planner_pkg.core.feasibility import assess_feasibility

    p = plan([tuple(v) for v in RECT], "squeeze")
    feasibility = assess_feasibility(p.hull, 50.0, "mm")
    resp = c.PlanResponse(p, "f", "mm", feasibility)
    again = c.PlanResponse.from_json(resp.to_json())
    assert again.feasibility == feasibility
    assert again.to_dict()["feasibility"]["reasons"][0]["code"] == "taller_than_narrowest_width"
    assert c.PlanResponse.from_json(c.PlanResponse(p, "old", "mm").to_json()).feasibility is None
