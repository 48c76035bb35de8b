"""Feasibility before execution: a part taller than its narrowest width is flagged with its
physical reason and the numbers; a flat part, or one that gives no thickness, is not."""

from __future__ import annotations

import math

import numpy as np
import pytest

from orient_planner_pkg.core.errors import InvalidPartError
from orient_planner_pkg.core.feasibility import TALLER_THAN_NARROWEST_WIDTH, assess_feasibility
from orient_planner_pkg.parts.population import population

RECT_HULL = [(-30.0, -20.0), (30.0, -20.0), (30.0, 20.0), (-30.0, 20.0)]


def test_a_tall_part_is_infeasible_with_its_reason_and_numbers() -> None:
    f = assess_feasibility(RECT_HULL, 55.0, "mm")
    assert f.feasible is False
    assert [r.code for r in f.reasons] == [TALLER_THAN_NARROWEST_WIDTH]
    assert f.narrowest_width == pytest.approx(40.0)
    assert f.thickness == 55.0
    message = f.reasons[0].message
    assert "55 mm thick" in message and "40 mm across" in message and "tip" in message


def test_a_flat_part_is_feasible_with_no_reasons() -> None:
    f = assess_feasibility(RECT_HULL, 5.0, "mm")
    assert f.feasible is True and f.reasons == ()
    assert f.to_dict() == {
        "feasible": True,
        "reasons": [],
        "thickness": 5.0,
        "narrowest_width": pytest.approx(40.0),
    }


def test_a_part_exactly_as_thick_as_it_is_narrow_is_still_feasible() -> None:
    assert assess_feasibility(RECT_HULL, 40.0).feasible
    assert not assess_feasibility(RECT_HULL, 40.001).feasible


def test_without_a_thickness_nothing_is_checked_and_the_part_counts_as_feasible() -> None:
    f = assess_feasibility(RECT_HULL, None)
    assert f.feasible and f.thickness is None and f.narrowest_width == pytest.approx(40.0)


def test_the_check_does_not_depend_on_the_length_unit() -> None:
    metres = [(x / 1000.0, y / 1000.0) for x, y in RECT_HULL]
    assert not assess_feasibility(metres, 0.055, "m").feasible
    assert assess_feasibility(metres, 0.005, "m").feasible


def test_the_narrowest_width_of_a_triangle_is_its_smallest_altitude() -> None:
    hull = [(0.0, 0.0), (40.0, 0.0), (0.0, 30.0)]  # altitude to the hypotenuse: 24
    f = assess_feasibility(hull, 25.0)
    assert f.narrowest_width == pytest.approx(24.0)
    assert not f.feasible


def test_the_population_flags_exactly_its_tall_parts() -> None:
    from orient_planner_pkg.core.part import make_part

    parts = population(140)
    for p in parts:
        hull = make_part(p.vertices).hull
        f = assess_feasibility(hull, p.thickness)
        assert f.feasible is (not p.tall), p.name
    assert any(p.tall for p in parts)


@pytest.mark.parametrize(
    ("hull", "thickness"),
    [
        ([(0.0, 0.0), (1.0, 0.0)], 1.0),
        ([(0.0, 0.0), (1.0, 0.0), (math.nan, 1.0)], 1.0),
        (RECT_HULL, 0.0),
        (RECT_HULL, -1.0),
        (RECT_HULL, math.inf),
    ],
)
def test_bad_input_raises_invalid_part(hull: list[tuple[float, float]], thickness: float) -> None:
    with pytest.raises(InvalidPartError):
        assess_feasibility(np.asarray(hull), thickness)
