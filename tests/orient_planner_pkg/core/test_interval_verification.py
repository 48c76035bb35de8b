"""The interval verification that ``plan()`` runs agrees with the point-set one it replaced, on
plans of the population that hold and on the same plans broken in several ways."""

from __future__ import annotations

import math

import numpy as np
import pytest

from orient_planner_pkg import plan
from orient_planner_pkg.core import VerificationError, transfer_function
from orient_planner_pkg.core.verify import verify_plan, verify_plan_points
from orient_planner_pkg.parts.population import population

SAMPLE = population(70, seed=3)


def _verdict(check, f, jaws, margins, finals) -> bool:  # type: ignore[no-untyped-def]
    try:
        check(f, jaws, margins, finals)
    except VerificationError:
        return False
    return True


def _broken(jaws: list[float], margins: list[float | None], finals: list[float]):  # type: ignore[no-untyped-def]
    """The plan with its last step dropped, its finals moved, its margins too wide, and a jaw
    angle off by more than its margin."""
    yield "last step dropped", jaws[:-1], margins[:-1], finals
    yield "finals moved", jaws, margins, [a + 0.01 for a in finals]
    if len(jaws) > 1:
        yield "margins 1.5x", jaws, [None] + [1.5 * m for m in margins[1:]], finals  # type: ignore[operator]
        off = list(jaws)
        off[1] += 1.5 * margins[1]  # type: ignore[operator]
        yield "second jaw off", off, [None] + [1e-6] * (len(jaws) - 1), finals


@pytest.mark.parametrize("action", ["squeeze", "push_grasp"])
def test_interval_and_point_verification_agree_on_a_population_sample(action: str) -> None:
    compared = rejected = 0
    for part in SAMPLE:
        result = plan(part.vertices, action)
        f = transfer_function(part.vertices, action)
        jaws, margins = list(result.jaw_angles), list(result.margins)
        finals = list(result.final_orientations)
        assert _verdict(verify_plan, f, jaws, margins, finals), part.name
        assert _verdict(verify_plan_points, f, jaws, margins, finals), part.name
        for what, j, m, fin in _broken(jaws, margins, finals):
            fast = _verdict(verify_plan, f, j, m, fin)
            slow = _verdict(verify_plan_points, f, j, m, fin)
            # The interval check covers the middles the point check samples only at the edges:
            # it may refuse more, never accept what the point check refuses.
            assert fast <= slow, (part.name, what)
            assert fast == slow or what in ("margins 1.5x", "second jaw off"), (part.name, what)
            compared += 1
            rejected += not fast
    assert compared >= 3 * len(SAMPLE)
    assert rejected >= len(SAMPLE)  # the broken plans are really broken, most of the time


def test_interval_verification_refuses_a_plan_that_can_end_anywhere() -> None:
    square = [(0, 0), (2, 0), (2, 1), (0, 1)]
    f = transfer_function(square, "squeeze")
    result = plan(square, "squeeze")
    wide = [None] + [math.pi / 2] * (len(result) - 1)
    with pytest.raises(VerificationError):
        verify_plan(f, list(result.jaw_angles), wide, list(result.final_orientations))


def test_interval_verification_of_a_one_step_plan_is_its_stable_orientations() -> None:
    triangle = [(0, 0), (3, 0), (0, 1)]
    f = transfer_function(triangle, "squeeze")
    stable = [float(a) for a in f.stable_orientations()]
    verify_plan(f, [0.0], [None], stable)
    with pytest.raises(VerificationError):
        verify_plan(f, [0.0], [None], stable[:-1])
    assert np.allclose(stable, sorted(stable))
