"""The worked checks of CONVENTIONS.md, which tie our angle conventions to the paper's plans."""

from __future__ import annotations

import math

import numpy as np
import pytest
from planning_fixtures.part_catalogue import FOURGON, HOUSE, RECTANGLE

from orient_planner_pkg import plan
from orient_planner_pkg.core import run_plan, transfer_function
from orient_planner_pkg.core.step_function import unique_angles

DENSE = np.linspace(0.0, 2 * np.pi, 20_000, endpoint=False)


def test_rectangle_squeeze_plan_is_zero_then_45_degrees_ending_at_45_and_225() -> None:
    result = plan(RECTANGLE, "squeeze")
    assert [round(math.degrees(a), 9) for a in result.jaw_angles] == [0.0, 45.0]
    assert [round(math.degrees(a), 9) for a in result.final_orientations] == [45.0, 225.0]
    assert result.symmetry_order == 2


def test_rectangle_margin_is_half_the_gap_between_first_step_and_second_image() -> None:
    # ε1 = a − π/4 with a = atan2(3, 2) (section 4.1 of the paper).
    result = plan(RECTANGLE, "squeeze")
    assert result.steps[1].margin == pytest.approx(math.atan2(3, 2) - math.pi / 4, abs=1e-12)


@pytest.mark.parametrize(
    ("vertices", "paper_plan_deg", "expected_final_deg"),
    [(FOURGON, [0, -44, -96, -146], None), (HOUSE, [0, 72, 135], 45.0)],
    ids=["4-gon", "house"],
)
def test_papers_push_grasp_plan_orients_the_part_from_every_yaw(
    vertices, paper_plan_deg, expected_final_deg
) -> None:
    f = transfer_function(vertices, "push_grasp")
    finals = unique_angles(run_plan(f, np.radians(paper_plan_deg), DENSE), tol=1e-6)
    assert len(finals) == 1
    if expected_final_deg is not None:
        assert math.degrees(finals[0]) == pytest.approx(expected_final_deg, abs=1e-6)


@pytest.mark.parametrize(
    ("vertices", "paper_length"), [(FOURGON, 4), (HOUSE, 3)], ids=["4-gon", "house"]
)
def test_our_push_grasp_plan_is_as_short_as_the_papers(vertices, paper_length) -> None:
    result = plan(vertices, "push_grasp")
    assert len(result) == paper_length
    assert len(result.final_orientations) == 1


def test_rectangle_squeeze_plan_from_every_yaw_ends_at_45_or_225_degrees() -> None:
    result = plan(RECTANGLE, "squeeze")
    f = transfer_function(RECTANGLE, "squeeze")
    finals = unique_angles(run_plan(f, result.jaw_angles, DENSE), tol=1e-6)
    assert np.degrees(finals) == pytest.approx([45.0, 225.0])
