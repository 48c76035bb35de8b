"""Physics mode (headless pybullet, the cell's own settings) agrees with math mode on parts
with large margins, and does not depend on the worker count."""

from __future__ import annotations

import math

import numpy as np
import pytest

from orient_planner_pkg.core import plan
from orient_planner_pkg.parts import load_builtin_part
from orient_planner_pkg.validation import Span, job_for_plan, run_job
from orient_planner_pkg.validation.outcomes import CODE
from orient_sim_pkg import plan_trials


@pytest.mark.parametrize(("name", "action"), [("fourgon", "squeeze"), ("house", "squeeze")])
def test_physics_lands_where_math_mode_says_on_parts_with_wide_margins(
    name: str, action: str
) -> None:
    doc = load_builtin_part(name)
    result = plan(doc.vertices, action, doc.center_of_mass, vertex_tolerance=0.2)
    assert result.smallest_margin is not None and math.degrees(result.smallest_margin) > 5
    # table friction about the cell's 0.2 (the physics of issue 8 stalls squeezes at 0.4)
    options = dict(vertex_tolerance=0.2, samples=6, seed=3, table_friction=Span(0.1, 0.3))
    physics = run_job(job_for_plan(doc, result, mode="physics", **options), workers=2)
    maths = run_job(job_for_plan(doc, result, mode="math", **options), workers=1)
    assert list(physics.cause) == [CODE["ok"]] * 6
    assert list(maths.cause) == [CODE["ok"]] * 6
    err = np.abs(np.remainder(physics.final_yaw - maths.final_yaw + math.pi, 2 * math.pi) - math.pi)
    assert np.degrees(err).max() < 2.0


def test_physics_outcomes_do_not_depend_on_the_worker_count_or_the_chunks() -> None:
    doc = load_builtin_part("rectangle")
    result = plan(doc.vertices, "squeeze")
    job = job_for_plan(
        doc,
        result,
        vertex_tolerance=0.3,
        samples=4,
        seed=9,
        mode="physics",
        jaw_friction=Span(0.0, 0.1),
    )
    one = run_job(job, workers=1)
    two = run_job(job, workers=2, chunk_size=1)
    assert one.digest() == two.digest()
    assert np.array_equal(one.final_yaw, two.final_yaw)  # bit for bit


def test_a_part_that_tips_is_a_miss_named_tipped_not_an_error() -> None:
    # a 40 × 4 mm lath 100 mm tall stands on its narrow base: a push at mid height topples it
    # (μ·t/2 = 20 mm at the table friction 0.4, beyond the 2 mm from its centre to its edge)
    from orient_msgs_json import Part

    doc = Part(vertices=((0, 0), (40, 0), (40, 4), (0, 4)), name="lath")
    result = plan(doc.vertices, "push_grasp")
    job = job_for_plan(
        doc, result, samples=4, seed=0, mode="physics", thickness=0.1, table_friction=Span(0.4, 0.4)
    )
    out = run_job(job, workers=1)
    plan_trials.shutdown()
    tipped = out.cause == CODE["tipped"]
    assert tipped.sum() >= 1
    assert np.isnan(out.final_yaw[tipped]).all()
    assert (out.cause[~tipped] == CODE["ok"]).all()


def test_a_job_defaults_to_the_cells_table_friction() -> None:
    from orient_planner_pkg.validation.job import CELL_TABLE_FRICTION
    from orient_sim_pkg.physics.settings import SimSettings

    assert SimSettings().table_friction == CELL_TABLE_FRICTION
