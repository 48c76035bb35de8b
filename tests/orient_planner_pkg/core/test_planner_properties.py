"""Properties of every plan over random convex and non-convex parts (hypothesis)."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from planning_fixtures.polygon_strategies import convex_parts, integer_parts, star_parts

from orient_planner_pkg import plan
from orient_planner_pkg.core import InvalidPartError, make_part, run_plan, transfer_function
from orient_planner_pkg.core.step_function import unique_angles

SETTINGS = settings(
    max_examples=60, deadline=None, suppress_health_check=[HealthCheck.filter_too_much]
)
ACTIONS = st.sampled_from(["squeeze", "push_grasp"])


def _disturbed_run(f, result, yaws: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Execute the plan, disturbing the part by up to 99 % of each step's margin before it."""
    phi = np.asarray(yaws, dtype=float)
    for step in result.steps:
        if step.margin is not None:
            phi = phi + rng.uniform(-0.99, 0.99, len(phi)) * step.margin
        phi = step.jaw_angle + f(phi - step.jaw_angle)
    return np.mod(phi, 2 * math.pi)


def _check_plan(vertices: np.ndarray, action: str) -> None:
    try:
        result = plan(vertices, action)
    except InvalidPartError:
        return  # a random outline may be self-intersecting after rounding; not our subject
    f = transfer_function(vertices, action)
    rng = np.random.default_rng(0)
    yaws = np.linspace(0, 2 * math.pi, 4000, endpoint=False)
    finals = np.asarray(result.final_orientations)
    for reached in (run_plan(f, result.jaw_angles, yaws), _disturbed_run(f, result, yaws, rng)):
        gaps = np.abs(np.mod(reached[:, None] - finals[None, :] + math.pi, 2 * math.pi) - math.pi)
        assert np.all(gaps.min(axis=1) < 1e-6)
    assert len(finals) == round(2 * math.pi / result.period) == result.symmetry_order
    assert len(unique_angles(run_plan(f, result.jaw_angles, yaws), tol=1e-6)) == len(finals)
    assert result.jaw_angles[0] == 0.0
    assert result.steps[0].margin is None
    assert all(s.margin is not None and s.margin > 0 for s in result.steps[1:])
    if action == "squeeze":
        n = len(make_part(vertices).hull)
        assert len(result) <= 2 * n - 1  # Chen & Ierardi's bound


@SETTINGS
@given(convex_parts(), ACTIONS)
def test_plan_for_a_random_convex_part_orients_it_from_every_disturbed_yaw(vertices, action):
    _check_plan(vertices, action)


@SETTINGS
@given(star_parts(), ACTIONS)
def test_plan_for_a_random_non_convex_part_orients_it_from_every_disturbed_yaw(vertices, action):
    _check_plan(vertices, action)


@SETTINGS
@given(integer_parts(), ACTIONS)
def test_plan_for_a_random_integer_part_with_ties_orients_it(vertices, action):
    _check_plan(vertices, action)


@SETTINGS
@given(convex_parts(), ACTIONS, st.floats(0, 2 * math.pi))
def test_rotating_the_part_frame_does_not_change_the_plan_length(vertices, action, angle):
    c, s = math.cos(angle), math.sin(angle)
    turned = vertices @ np.array([[c, s], [-s, c]])
    try:
        original = plan(vertices, action)
    except InvalidPartError:
        assume(False)  # nearly coincident random angles; refusing is right, not our subject
    assert len(original) == len(plan(turned, action))
