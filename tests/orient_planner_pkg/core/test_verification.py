"""The independent verification refuses wrong plans, and every returned plan passed it."""

from __future__ import annotations

import math

import pytest
from planning_fixtures.part_catalogue import FOURGON, RECTANGLE

from orient_planner_pkg import plan
from orient_planner_pkg.core import VerificationError, transfer_function, verify_plan


def test_every_returned_plan_is_marked_verified() -> None:
    assert plan(FOURGON, "squeeze").verified
    assert not plan(FOURGON, "squeeze", verify=False).verified


def test_a_plan_missing_its_last_step_fails_verification() -> None:
    result = plan(FOURGON, "push_grasp")
    f = transfer_function(FOURGON, "push_grasp")
    with pytest.raises(VerificationError) as info:
        verify_plan(f, result.jaw_angles[:-1], result.margins[:-1], result.final_orientations)
    assert info.value.code == "verification_failed"


def test_a_plan_with_a_wrong_final_orientation_fails_verification() -> None:
    result = plan(RECTANGLE, "squeeze")
    f = transfer_function(RECTANGLE, "squeeze")
    shifted = [a + 0.01 for a in result.final_orientations]
    with pytest.raises(VerificationError):
        verify_plan(f, result.jaw_angles, result.margins, shifted)


def test_a_plan_whose_claimed_margin_is_too_wide_fails_verification() -> None:
    result = plan(RECTANGLE, "squeeze")
    f = transfer_function(RECTANGLE, "squeeze")
    too_wide = [None, result.margins[1] * 1.2]
    with pytest.raises(VerificationError):
        verify_plan(f, result.jaw_angles, too_wide, result.final_orientations)


def test_a_jaw_angle_off_by_more_than_its_margin_fails_verification() -> None:
    result = plan(RECTANGLE, "squeeze")
    f = transfer_function(RECTANGLE, "squeeze")
    off = [0.0, result.jaw_angles[1] + 1.05 * result.margins[1]]
    with pytest.raises(VerificationError):
        verify_plan(f, off, [None, 0.01 * math.pi / 180], result.final_orientations)
