"""Input checking at the core's public entry points: every refusal has its typed error."""

from __future__ import annotations

import numpy as np
import pytest
from planning_fixtures.part_catalogue import (
    CLOCKWISE_FOURGON,
    COLLINEAR_EXTRA_FOURGON,
    DUPLICATED_FOURGON,
    FOURGON,
    INVALID,
    NON_CONVEX,
    scaled,
)

from orient_planner_pkg import plan
from orient_planner_pkg.core import (
    MAX_COORDINATE,
    MIN_PART_SIZE,
    CenterOfMassOutsideError,
    CoordinatesTooCoarseError,
    InvalidPartError,
    OrientError,
    OutOfRangeError,
    TooManyVerticesError,
    UnknownActionError,
    make_part,
)


@pytest.mark.parametrize("name", sorted(INVALID))
def test_invalid_outline_is_refused_with_its_error_code(name: str) -> None:
    vertices, code = INVALID[name]
    with pytest.raises(InvalidPartError) as info:
        plan(vertices)
    assert info.value.code == code
    assert info.value.field == "vertices"
    assert str(info.value)


def test_more_vertices_than_the_limit_is_refused() -> None:
    angles = np.linspace(0, 2 * np.pi, 50, endpoint=False)
    with pytest.raises(TooManyVerticesError) as info:
        plan(np.c_[np.cos(angles), np.sin(angles)], max_vertices=49)
    assert info.value.code == "too_many_vertices"


def test_default_vertex_limit_is_100000() -> None:
    with pytest.raises(TooManyVerticesError):
        make_part(np.zeros((100_001, 2)))


def test_centre_of_mass_outside_the_hull_is_refused() -> None:
    with pytest.raises(CenterOfMassOutsideError) as info:
        plan(FOURGON, "push_grasp", center_of_mass=(100.0, 0.0))
    assert info.value.code == "com_outside"
    assert info.value.field == "center_of_mass"


def test_centre_of_mass_on_the_hull_boundary_is_refused() -> None:
    with pytest.raises(CenterOfMassOutsideError):
        plan(FOURGON, "push_grasp", center_of_mass=(0.0, -41.0))


@pytest.mark.parametrize("com", [(float("nan"), 0.0), (1.0, 2.0, 3.0), "x"])
def test_malformed_centre_of_mass_is_refused(com) -> None:
    with pytest.raises(InvalidPartError) as info:
        plan(FOURGON, "push_grasp", center_of_mass=com)
    assert info.value.field == "center_of_mass"


def test_unknown_action_is_refused() -> None:
    with pytest.raises(UnknownActionError) as info:
        plan(FOURGON, "shake")
    assert info.value.code == "unknown_action"
    assert isinstance(info.value, OrientError)


def test_push_grasp_spelled_with_a_hyphen_is_accepted() -> None:
    assert plan(FOURGON, "push-grasp").action.value == "push_grasp"


@pytest.mark.parametrize(
    "variant",
    [CLOCKWISE_FOURGON, DUPLICATED_FOURGON, COLLINEAR_EXTRA_FOURGON],
    ids=["clockwise", "duplicate vertices", "extra collinear vertex"],
)
def test_degenerate_but_valid_outline_plans_like_the_clean_one(variant) -> None:
    for action in ("squeeze", "push_grasp"):
        clean, other = plan(FOURGON, action), plan(variant, action)
        assert other.jaw_angles == pytest.approx(clean.jaw_angles, abs=1e-12)
        assert other.final_orientations == pytest.approx(clean.final_orientations, abs=1e-12)


@pytest.mark.parametrize("factor", [1e-55, 1e-9, 1e-3, 1e3, 1e9, 1e55])
def test_tiny_and_huge_parts_plan_like_the_millimetre_one(factor: float) -> None:
    for action in ("squeeze", "push_grasp"):
        clean = plan(FOURGON, action)
        other = plan(scaled(FOURGON, factor), action)
        assert other.jaw_angles == pytest.approx(clean.jaw_angles, abs=1e-9)


def test_part_far_from_the_origin_plans_like_the_centred_one() -> None:
    clean = plan(FOURGON, "push_grasp")
    far = plan(scaled(FOURGON, 1.0, offset=1e7), "push_grasp")
    assert far.jaw_angles == pytest.approx(clean.jaw_angles, abs=1e-6)


def test_hull_is_counter_clockwise_and_drops_the_notch_of_a_non_convex_part() -> None:
    part = make_part(NON_CONVEX["L bracket"])
    hull = part.hull
    edges = np.roll(hull, -1, axis=0) - hull
    cross = edges[:, 0] * np.roll(edges[:, 1], -1) - edges[:, 1] * np.roll(edges[:, 0], -1)
    assert np.all(cross > 0)
    assert len(hull) == 5  # the re-entrant corner (15, 15) is not on the hull


def test_default_centre_of_mass_is_the_polygons_centroid_not_the_hulls() -> None:
    part = make_part(NON_CONVEX["L bracket"])
    # L = 60×15 strip + 15×25 column: centroid by parts.
    a1, c1 = 60 * 15, np.array([30.0, 7.5])
    a2, c2 = 15 * 25, np.array([7.5, 27.5])
    assert part.center_of_mass == pytest.approx((a1 * c1 + a2 * c2) / (a1 + a2))


def test_given_centre_of_mass_in_a_notch_is_accepted_since_it_is_inside_the_hull() -> None:
    notch = (30.0, 20.0)  # inside the C channel's hull, outside the polygon itself
    assert plan(NON_CONVEX["C channel"], "push_grasp", center_of_mass=notch).verified


@pytest.mark.parametrize("factor", [1e62, 1e200, 1e300])
def test_coordinates_whose_products_overflow_are_refused_as_out_of_range(factor: float) -> None:
    # before: a "plan" whose centre of mass was NaN (1e200), or planning_failed
    for action in ("squeeze", "push_grasp"):
        with pytest.raises(OutOfRangeError) as info:
            plan(scaled(FOURGON, factor), action)
        assert (info.value.code, info.value.field) == ("out_of_range", "vertices")


@pytest.mark.parametrize("factor", [1e-62, 1e-200, 1e-300, 1e-315])
def test_a_part_so_small_its_products_underflow_is_refused_as_out_of_range(factor: float) -> None:
    with pytest.raises(OutOfRangeError) as info:
        plan(scaled(FOURGON, factor))
    assert "below" in info.value.message


@pytest.mark.parametrize("factor", [5e-324, 1e-322, 1e-320])
def test_subnormal_coordinates_are_refused_as_too_coarse_not_self_intersecting(
    factor: float,
) -> None:
    with pytest.raises(CoordinatesTooCoarseError) as info:
        plan(scaled(FOURGON, factor))
    assert (info.value.code, info.value.field) == ("coordinates_too_coarse", "vertices")
    assert "subnormal" in info.value.message


@pytest.mark.parametrize("offset", [1e12, 1e17])
def test_a_small_part_far_beyond_its_resolution_is_refused_as_too_coarse(offset: float) -> None:
    with pytest.raises(CoordinatesTooCoarseError):
        plan(scaled(FOURGON, 1.0, offset=offset))


def test_the_range_limits_are_far_from_double_overflow_and_any_physical_unit() -> None:
    # products of three coordinates stay finite and normal within the limits
    assert MAX_COORDINATE**3 < 1e300 and MIN_PART_SIZE**3 > 1e-300
    far = np.array(FOURGON) / 100 * MAX_COORDINATE
    assert plan(far).jaw_angles == pytest.approx(plan(FOURGON).jaw_angles, abs=1e-9)


def test_a_centre_of_mass_beyond_the_range_is_refused_at_its_field() -> None:
    with pytest.raises(OutOfRangeError) as info:
        plan(FOURGON, "push_grasp", center_of_mass=(1e200, 0.0))
    assert info.value.field == "center_of_mass"


def test_a_python_int_no_double_holds_is_refused_as_out_of_range() -> None:
    with pytest.raises(OutOfRangeError):
        plan([(0, 0), (10**400, 0), (0, 1)])
    with pytest.raises(OutOfRangeError):
        plan(FOURGON, "push_grasp", center_of_mass=(10**400, 0))


@pytest.mark.parametrize("factor", [1e-55, 1e-3, 1.0, 1e3, 1e55])
def test_every_number_of_a_plan_at_the_range_limits_is_finite(factor: float) -> None:
    import json

    for action in ("squeeze", "push_grasp"):
        result = plan(scaled(FOURGON, factor), action)
        json.dumps(result.to_dict(), allow_nan=False)  # raises on NaN or infinity
