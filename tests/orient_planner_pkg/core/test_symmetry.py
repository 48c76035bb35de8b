"""The smallest period of the transfer function, for float-coordinate and integer parts."""

from __future__ import annotations

import math

import numpy as np
import pytest
from planning_fixtures.part_catalogue import FOURGON, SYMMETRIC

from orient_planner_pkg import plan
from orient_planner_pkg.core import run_plan, transfer_function
from orient_planner_pkg.core.step_function import unique_angles
from orient_planner_pkg.core.symmetry import smallest_period


@pytest.mark.parametrize("name", sorted(SYMMETRIC))
def test_symmetric_part_has_the_period_of_its_rotational_symmetry(name: str) -> None:
    vertices, squeeze_order, push_order = SYMMETRIC[name]
    for action, order in (("squeeze", squeeze_order), ("push_grasp", push_order)):
        period, k = smallest_period(transfer_function(vertices, action))
        assert k == order
        assert period == pytest.approx(2 * math.pi / order)


@pytest.mark.parametrize("name", sorted(SYMMETRIC))
def test_symmetric_part_ends_at_equally_spaced_final_orientations(name: str) -> None:
    vertices, squeeze_order, push_order = SYMMETRIC[name]
    for action, order in (("squeeze", squeeze_order), ("push_grasp", push_order)):
        result = plan(vertices, action)
        finals = np.asarray(result.final_orientations)
        assert len(finals) == order == result.symmetry_order
        gaps = np.diff(np.append(finals, finals[0] + 2 * math.pi))
        assert gaps == pytest.approx(np.full(order, 2 * math.pi / order), abs=1e-9)
        f = transfer_function(vertices, action)
        yaws = np.linspace(0, 2 * math.pi, 5000, endpoint=False)
        reached = unique_angles(run_plan(f, result.jaw_angles, yaws), tol=1e-6)
        assert reached == pytest.approx(finals, abs=1e-6)


def test_asymmetric_part_has_period_pi_for_squeezes_and_two_pi_for_push_grasps() -> None:
    assert smallest_period(transfer_function(FOURGON, "squeeze"))[1] == 2
    assert smallest_period(transfer_function(FOURGON, "push_grasp"))[1] == 1


def test_nearly_symmetric_part_is_not_taken_for_a_symmetric_one() -> None:
    hexagon = np.asarray(SYMMETRIC["regular hexagon"][0])
    hexagon[0] *= 1.001  # one vertex pushed out by 0.1 %
    _, k = smallest_period(transfer_function(hexagon, "squeeze"))
    assert k == 2
