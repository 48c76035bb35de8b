"""Exact ties of integer parts, and the centre of mass that push-grasp plans depend on."""

from __future__ import annotations

import math

import numpy as np
import pytest
from planning_fixtures.part_catalogue import NON_CONVEX, TIE_TRAPS, TIES

from orient_planner_pkg import plan
from orient_planner_pkg.core import make_part, run_plan, transfer_function
from orient_planner_pkg.core.tolerances import STRICT_TOL


@pytest.mark.parametrize("action", ["squeeze", "push_grasp"])
@pytest.mark.parametrize("name", sorted(TIES))
def test_tie_part_plan_keeps_a_real_margin_at_every_step(name: str, action: str) -> None:
    result = plan(TIES[name], action)
    for step in result.steps[1:]:
        assert step.margin is not None and step.margin > STRICT_TOL / 2
    for a, b in zip(result.s_intervals, result.s_intervals[1:], strict=False):
        assert b.image_end - b.image_start < (a.end - a.start) - STRICT_TOL


def _exact_ties(f, chain) -> int:
    """How many (s-interval, chain width) pairs tie exactly: image width == current width."""
    _starts, values = f.extended(turns=2)
    m = len(f.starts)
    ties = 0
    for current in chain[:-1]:
        h = current.end - current.start
        for i in range(m):
            for j in range(i + 1, i + m + 1):
                if abs((values[j - 1] - values[i]) - h) < 1e-12:
                    ties += 1
    return ties


def test_tie_catalogue_really_has_exact_ties_and_plans_still_work() -> None:
    with_ties = 0
    for name, vertices in TIES.items():
        for action in ("squeeze", "push_grasp"):
            result = plan(vertices, action)
            f = transfer_function(vertices, action)
            if _exact_ties(f, result.s_intervals):
                with_ties += 1
            yaws = np.linspace(0, 2 * math.pi, 10_000, endpoint=False)
            out = run_plan(f, result.jaw_angles, yaws)
            finals = np.asarray(result.final_orientations)
            gap = np.abs(np.mod(out[:, None] - finals[None, :] + math.pi, 2 * math.pi) - math.pi)
            assert np.all(gap.min(axis=1) < 1e-9), name
    assert with_ties >= len(TIES)


def test_the_papers_greedy_would_take_a_tie_for_progress_and_break_some_plans(monkeypatch) -> None:
    import orient_planner_pkg.core.planner as planner_module
    from orient_planner_pkg.core import VerificationError, transfer_function, verify_plan
    from orient_planner_pkg.core.symmetry import smallest_period

    # Which traps break depends on the last bits of the sines the CPU's libm and numpy's SIMD
    # kernels give (an exact tie can come out a hair wide or narrow): on one AMD EPYC host all
    # five broke, on another three. What must hold everywhere is that taking ties for progress
    # breaks plans that the strict rule keeps whole.
    monkeypatch.setattr(planner_module, "STRICT_TOL", 0.0)
    broken = []
    for name in TIE_TRAPS:
        f = transfer_function(TIES[name], "squeeze")
        period, order = smallest_period(f)
        steps, final = planner_module.recover_plan(planner_module.find_s_intervals(f, period))
        finals = [float(np.mod(final + k * period, 2 * np.pi)) for k in range(order)]
        try:
            verify_plan(f, [s.jaw_angle for s in steps], [s.margin for s in steps], finals)
        except VerificationError:
            broken.append(name)
    assert broken, "no tie trap broke when ties counted as progress"


@pytest.mark.parametrize("name", TIE_TRAPS)
def test_the_widest_margin_plan_of_a_tie_trap_stays_clear_of_the_tie(
    name: str, monkeypatch
) -> None:
    # The margin search never needs the tie: a chain as short with a real margin exists, and it
    # prefers it even when ties are allowed.
    import orient_planner_pkg.core.margins as margins_module

    strict = plan(TIES[name], "squeeze")
    monkeypatch.setattr(margins_module, "STRICT_TOL", 0.0)
    loose = plan(TIES[name], "squeeze")
    assert loose.jaw_angles == strict.jaw_angles
    assert strict.smallest_margin is not None and strict.smallest_margin > 0.05


def test_non_convex_push_grasp_plan_depends_on_the_polygon_centroid_not_the_hulls() -> None:
    vertices = NON_CONVEX["L bracket"]
    part = make_part(vertices)
    hull_centroid = _area_centroid(part.hull)
    assert not np.allclose(part.center_of_mass, hull_centroid)
    by_polygon = plan(vertices, "push_grasp")
    by_hull = plan(vertices, "push_grasp", center_of_mass=hull_centroid)
    assert by_polygon.center_of_mass == pytest.approx(tuple(part.center_of_mass))
    assert by_polygon.stable_orientations != pytest.approx(by_hull.stable_orientations)
    # The plan made with the wrong centre of mass does not orient the real part.
    f_real = transfer_function(vertices, "push_grasp")
    yaws = np.linspace(0, 2 * math.pi, 10_000, endpoint=False)
    wrong = run_plan(f_real, by_hull.jaw_angles, yaws)
    right = run_plan(f_real, by_polygon.jaw_angles, yaws)
    assert len(np.unique(np.round(right, 6))) == 1
    assert len(np.unique(np.round(wrong, 6))) > 1


def test_squeeze_plans_ignore_the_centre_of_mass() -> None:
    vertices = NON_CONVEX["L bracket"]
    assert (
        plan(vertices, "squeeze").jaw_angles
        == plan(vertices, "squeeze", center_of_mass=(30, 10)).jaw_angles
    )


def _area_centroid(poly: np.ndarray) -> np.ndarray:
    x, y = poly[:, 0], poly[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    area = cross.sum() / 2
    return np.array([((x + xn) * cross).sum(), ((y + yn) * cross).sum()]) / (6 * area)
