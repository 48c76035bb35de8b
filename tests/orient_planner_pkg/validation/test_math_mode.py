"""Math mode agrees with the planning core's own transfer function of every sampled instance."""

from __future__ import annotations

import math

import numpy as np
import pytest

from orient_msgs_json import Action, Part
from orient_planner_pkg.core import make_part, plan, run_plan, transfer_function_of
from orient_planner_pkg.core.part import Part as CorePart
from orient_planner_pkg.core.part import convex_hull
from orient_planner_pkg.parts import builtin_part_names, load_builtin_part
from orient_planner_pkg.validation import job_for_plan
from orient_planner_pkg.validation.math_mode import MAX_PAIR_POINTS, final_yaws, hull_candidates
from orient_planner_pkg.validation.sampling import draw

TWO_PI = 2 * math.pi


def _core_finals(job, inst, k: int) -> float:
    nominal = make_part(job.part.vertices, job.part.center_of_mass)
    outline = inst.outline[k]
    member = CorePart(
        outline=outline,
        hull=convex_hull(outline, nominal.size),
        center_of_mass=inst.com[k],
        size=nominal.size,
    )
    f = transfer_function_of(member, job.action)
    return float(run_plan(f, job.jaw_angles, np.array([inst.yaw[k]]))[0])


@pytest.mark.parametrize("name", builtin_part_names())
@pytest.mark.parametrize("action", ["squeeze", "push_grasp"])
def test_final_yaws_equal_the_cores_on_each_instances_own_transfer_function(
    name: str, action: str
) -> None:
    doc = load_builtin_part(name)
    nominal = make_part(doc.vertices, doc.center_of_mass)
    result = plan(doc.vertices, action, doc.center_of_mass)
    delta = 0.02 * nominal.size
    job = job_for_plan(
        doc, result, vertex_tolerance=delta, com_tolerance=delta, samples=150, seed=7, mode="math"
    )
    inst = draw(job, list(range(150)))
    assert inst.valid.all()
    cand = hull_candidates(np.asarray(doc.vertices, dtype=float), delta)
    got = final_yaws(
        inst.outline, inst.com, cand, Action.parse(action), job.jaw_angles, inst.yaw, nominal.size
    )
    want = np.array([_core_finals(job, inst, k) for k in range(len(inst))])
    err = np.abs(np.remainder(got - want + math.pi, TWO_PI) - math.pi)
    assert np.max(err) < 1e-9


def test_many_hull_vertices_take_the_per_instance_hull_path_and_still_agree() -> None:
    # a convex 24-gon, slightly oval: every vertex is on the hull
    angles = np.linspace(0.0, TWO_PI, MAX_PAIR_POINTS + 8, endpoint=False)
    radii = 40.0 / np.sqrt(1.0 + 0.4 * np.sin(angles) ** 2)
    vertices = [
        (float(r * math.cos(a)), float(r * math.sin(a))) for r, a in zip(radii, angles, strict=True)
    ]

    doc = Part(vertices=tuple(vertices), name="lobed")
    result = plan(doc.vertices, "squeeze")
    job = job_for_plan(doc, result, vertex_tolerance=0.05, samples=60, seed=3, mode="math")
    inst = draw(job, list(range(60)))
    cand = hull_candidates(np.asarray(vertices), 0.05)
    assert len(cand) > MAX_PAIR_POINTS
    size = make_part(vertices).size
    got = final_yaws(inst.outline, inst.com, cand, Action.SQUEEZE, job.jaw_angles, inst.yaw, size)
    want = np.array([_core_finals(job, inst, k) for k in range(len(inst))])
    err = np.abs(np.remainder(got - want + math.pi, TWO_PI) - math.pi)
    assert np.max(err) < 1e-9


def test_interior_vertices_far_from_the_hull_are_not_candidates() -> None:
    l_shape = np.array([(0, 0), (60, 0), (60, 10), (10, 10), (10, 50), (0, 50)], dtype=float)
    assert list(hull_candidates(l_shape, 0.1)) == [0, 1, 2, 4, 5]
    # within 2δ of the hull's edge from (60, 10) to (10, 50) the notch corner becomes one
    assert 3 in hull_candidates(l_shape, 20.0)
