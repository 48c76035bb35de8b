"""The part prism's mass properties come from the part's own polygon, in metres."""

from __future__ import annotations

import math

import numpy as np
import pytest
from sim_cases import FOURGON, RECTANGLE

from orient_msgs_json import Part
from orient_sim_pkg.errors import PartError
from orient_sim_pkg.physics.part_body import part_body


def test_rectangle_prism_has_the_mass_and_inertia_of_a_uniform_plate() -> None:
    body = part_body(RECTANGLE, thickness=0.01, density=1200.0)
    a, b, t = 0.06, 0.04, 0.01
    mass = 1200.0 * a * b * t
    assert body.mass == pytest.approx(mass)
    assert body.inertia[2] == pytest.approx(mass * (a * a + b * b) / 12.0)
    assert sorted(body.inertia[:2]) == pytest.approx(
        sorted([mass * (b * b + t * t) / 12.0, mass * (a * a + t * t) / 12.0])
    )
    assert body.com == pytest.approx([0.0, 0.0], abs=1e-12)
    assert body.diameter == pytest.approx(math.hypot(a, b))
    assert body.radius == pytest.approx(math.hypot(a, b) / 2.0)


def test_moving_the_part_frame_origin_moves_the_centre_of_mass_only() -> None:
    shifted = Part(vertices=tuple((x + 100.0, y - 50.0) for x, y in RECTANGLE.vertices))
    body = part_body(shifted, thickness=0.01, density=1200.0)
    base = part_body(RECTANGLE, thickness=0.01, density=1200.0)
    assert body.com == pytest.approx([0.1, -0.05])
    assert body.inertia == pytest.approx(base.inertia)


def test_units_scale_the_outline_to_metres() -> None:
    cm = Part(vertices=tuple((x / 10.0, y / 10.0) for x, y in FOURGON.vertices), units="cm")
    assert part_body(cm, thickness=0.01, density=1.0).hull == pytest.approx(
        part_body(FOURGON, thickness=0.01, density=1.0).hull
    )


def test_principal_axes_of_a_tilted_rectangle_follow_its_long_side() -> None:
    angle = 0.4
    c, s = math.cos(angle), math.sin(angle)
    tilted = Part(vertices=tuple((c * x - s * y, s * x + c * y) for x, y in RECTANGLE.vertices))
    body = part_body(tilted, thickness=0.01, density=1200.0)
    axis = np.array([math.cos(body.principal_angle), math.sin(body.principal_angle)])
    # the smaller in-plane moment is about the long side's direction
    long_axis = np.array([c, s]) if body.inertia[0] < body.inertia[1] else np.array([-s, c])
    assert abs(float(axis @ long_axis)) == pytest.approx(1.0)


def test_a_self_intersecting_outline_is_a_part_error_with_the_cores_code() -> None:
    bow = Part(vertices=((0.0, 0.0), (10.0, 10.0), (10.0, 0.0), (0.0, 10.0)))
    with pytest.raises(PartError) as err:
        part_body(bow, thickness=0.01, density=1200.0)
    assert err.value.code == "self_intersecting" and err.value.field == "vertices"


def test_the_parts_own_thickness_in_its_units_wins_over_the_default() -> None:
    part = Part(vertices=RECTANGLE.vertices, units="mm", thickness=4.0)
    body = part_body(part, thickness=0.01, density=1200.0)
    assert body.thickness == pytest.approx(0.004)
    assert body.mass == pytest.approx(1200.0 * 0.06 * 0.04 * 0.004)


def test_a_given_mass_sets_the_density_and_a_given_density_is_used_as_is() -> None:
    by_mass = part_body(Part(RECTANGLE.vertices, thickness=5.0, mass=0.05), thickness=0.01,
                        density=1200.0)  # fmt: skip
    assert by_mass.mass == pytest.approx(0.05)
    assert by_mass.thickness == pytest.approx(0.005)
    by_density = part_body(Part(RECTANGLE.vertices, density=2700.0), thickness=0.01, density=1.0)
    assert by_density.mass == pytest.approx(2700.0 * 0.06 * 0.04 * 0.01)


@pytest.mark.parametrize(
    ("part", "field"),
    [
        (Part(RECTANGLE.vertices, thickness=500.0), "thickness"),  # 0.5 m
        (Part(RECTANGLE.vertices, thickness=0.1), "thickness"),  # 0.1 mm
        (Part(RECTANGLE.vertices, mass=1e-9), "mass"),
        (Part(RECTANGLE.vertices, density=1e6), "density"),
    ],
)
def test_a_thickness_or_density_the_simulator_cannot_handle_is_a_part_error(
    part: Part, field: str
) -> None:
    with pytest.raises(PartError) as info:
        part_body(part, thickness=0.01, density=1200.0)
    assert info.value.code == "invalid_part"
    assert info.value.field == field
    assert "outside what the simulator handles" in str(info.value)
