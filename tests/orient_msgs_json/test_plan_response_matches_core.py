"""The PlanResponse schema describes exactly what the planning core's Plan.to_dict() produces."""

from __future__ import annotations

import pytest

import orient_msgs_json as c
from orient_msgs_json.schema import load_schema
from orient_planner_pkg import plan

PARTS = {
    "rectangle": [(-30, -20), (30, -20), (30, 20), (-30, 20)],
    "4-gon": [(-42, -41), (48, -41), (39, 25), (-34, 59)],
    "house": [(-25, -33), (25, -33), (25, 20), (0, 45), (-25, 20)],
}


@pytest.mark.parametrize("action", ["squeeze", "push_grasp"])
@pytest.mark.parametrize("name", sorted(PARTS))
def test_core_plan_dict_validates_as_plan_response_and_rebuilds_the_plan(
    name: str, action: str
) -> None:
    p = plan(PARTS[name], action)
    resp = c.PlanResponse(p, request_id=name, units="mm")
    again = c.PlanResponse.from_json(resp.to_json())
    assert again == resp
    assert again.plan == p
    assert again.units == "mm"
    assert again.jaw_angles == p.jaw_angles
    assert again.final_orientations == p.final_orientations
    assert again.plan.period == p.period
    assert again.action == action


def test_schema_lists_every_field_of_plan_to_dict_and_no_other() -> None:
    fields = set(plan(PARTS["rectangle"], "squeeze").to_dict())
    response_only = {"schema_version", "request_id", "units", "feasibility"}
    props = set(load_schema("plan_response")["properties"]) - response_only
    assert props == fields


def test_a_class_plan_validates_as_plan_response_with_its_intervals_and_robustness() -> None:
    p = plan(PARTS["4-gon"], "push_grasp", vertex_tolerance=0.2, com_tolerance=0.5)
    resp = c.PlanResponse.from_json(c.PlanResponse(p, "t", "mm").to_json())
    assert resp.plan == p
    assert resp.final_orientation_intervals == p.final_orientation_intervals
    assert p.robustness is not None and resp.robustness == p.robustness
    assert resp.to_dict()["robustness"] == {
        "vertex": p.robustness.vertex,
        "center_of_mass": p.robustness.center_of_mass,
    }
    assert resp.to_dict()["tolerance"] == {"vertex": 0.2, "center_of_mass": 0.5}
    assert resp.plan.tolerance == c.Tolerance(0.2, 0.5)
