"""No shorter plan exists: a brute-force breadth-first search over action classes (written
here, independently of the planner) agrees with the planner's length for small parts."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from planning_fixtures.brute_force_oracle import shortest_plan_length
from planning_fixtures.part_catalogue import (
    FOURGON,
    HOUSE,
    NON_CONVEX,
    RECTANGLE,
    RIGHT_ANGLED,
    TIES,
)
from planning_fixtures.polygon_strategies import convex_parts, integer_parts, star_parts

from orient_planner_pkg import plan
from orient_planner_pkg.core import InvalidPartError, transfer_function

NAMED = {
    "rectangle": RECTANGLE,
    "4-gon": FOURGON,
    "house": HOUSE,
    **TIES,
    **RIGHT_ANGLED,
    **NON_CONVEX,
}


def _assert_shortest(vertices, action: str) -> None:
    try:
        result = plan(vertices, action)
    except InvalidPartError:
        return
    f = transfer_function(vertices, action)
    oracle = shortest_plan_length(f, result.symmetry_order, max_length=len(result))
    assert oracle == len(result)


@pytest.mark.parametrize("action", ["squeeze", "push_grasp"])
@pytest.mark.parametrize("name", sorted(NAMED))
def test_no_shorter_plan_exists_for_a_catalogue_part(name: str, action: str) -> None:
    _assert_shortest(NAMED[name], action)


@settings(max_examples=25, deadline=None)
@given(
    st.one_of(convex_parts(max_n=8), star_parts(max_n=8), integer_parts(max_n=8)),
    st.sampled_from(["squeeze", "push_grasp"]),
)
def test_no_shorter_plan_exists_for_a_random_small_part(vertices, action) -> None:
    _assert_shortest(vertices, action)
