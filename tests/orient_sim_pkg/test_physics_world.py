"""The pybullet world: poses are the part frame's, settings reach pybullet, jaws open wide."""

from __future__ import annotations

import math
from collections.abc import Iterator

import pybullet as pb
import pytest
from sim_cases import FOURGON, RECTANGLE

from orient_msgs_json import Part
from orient_sim_pkg.errors import PlacementError
from orient_sim_pkg.physics.feeder import FeederSim
from orient_sim_pkg.physics.settings import SimSettings
from orient_sim_pkg.physics.world import LINK_JAW_A, LINK_JAW_B


@pytest.fixture
def sim() -> Iterator[FeederSim]:
    s = FeederSim(SimSettings(jaw_friction=0.01, table_friction=0.5))
    yield s
    s.shutdown()


def test_part_pose_is_the_part_frame_even_when_the_vertices_are_far_from_the_origin(
    sim: FeederSim,
) -> None:
    far = Part(vertices=tuple((x + 100.0, y + 40.0) for x, y in FOURGON.vertices))
    yaw, position = 0.7, (-0.09, -0.05)
    placement = sim.reset(far, yaw=yaw, position=position)
    pose = sim.part_pose()
    assert pose.yaw == pytest.approx(yaw, abs=1e-4)
    assert pose.position[:2] == pytest.approx(position, abs=1e-4)
    assert pose.position[2] == pytest.approx(0.0, abs=1.5e-3)  # on the table, within margins
    assert placement.yaw == pytest.approx(yaw, abs=1e-4)
    # pybullet's own body position is the centre of mass: R(φ)·c + p
    com = sim.world.part_com()
    body = sim.world.part
    assert body is not None
    c, s = math.cos(yaw), math.sin(yaw)
    expect = (
        position[0] + c * body.com[0] - s * body.com[1],
        position[1] + s * body.com[0] + c * body.com[1],
    )
    assert com[:2] == pytest.approx(expect, abs=1e-4)


def test_friction_and_inertia_settings_read_back_from_pybullet(sim: FeederSim) -> None:
    sim.reset(RECTANGLE, yaw=0.0, position=(0.0, 0.0))
    world = sim.world
    assert world.part_id is not None and world.part is not None
    part_info = world.dynamics_info(world.part_id, -1)
    assert part_info[1] == pytest.approx(0.5)  # lateral friction = table friction
    assert part_info[2] == pytest.approx(tuple(world.part.inertia))
    for link in (LINK_JAW_A, LINK_JAW_B):
        # pybullet multiplies the two coefficients: jaw value × 0.5 = μ_jaw
        assert world.dynamics_info(world.gripper_id, link)[1] * 0.5 == pytest.approx(0.01)
    contacts = pb.getContactPoints(world.part_id, physicsClientId=world.client)
    assert contacts, "the part should rest on the table"


def test_reset_opens_the_jaws_so_the_part_can_turn_freely_between_them(sim: FeederSim) -> None:
    placement = sim.reset(FOURGON, yaw=1.0, position=(0.01, -0.005))
    body = sim.world.part
    assert body is not None
    readings = sim.readings()
    assert readings.jaw_angle == 0.0 and readings.push == 0.0 and readings.float_offset == 0.0
    assert readings.gap == pytest.approx(placement.open_gap)
    assert readings.gap / 2.0 > body.radius + math.hypot(0.01, 0.005)
    assert sim.world.jaw_contacts() == (False, False)


def test_a_placement_beyond_the_jaws_is_refused(sim: FeederSim) -> None:
    with pytest.raises(PlacementError) as err:
        sim.reset(RECTANGLE, yaw=0.0, position=(0.5, 0.0))
    assert err.value.field == "position"
    with pytest.raises(PlacementError):
        sim.reset(RECTANGLE, yaw=float("nan"))


def test_a_random_placement_repeats_with_its_seed(sim: FeederSim) -> None:
    first = sim.reset(FOURGON, seed=42)
    second = sim.reset(FOURGON, seed=42)
    assert first.yaw == pytest.approx(second.yaw, abs=1e-4)
    assert first.position == pytest.approx(second.position, abs=1e-4)
    other = sim.reset(FOURGON, seed=43)
    assert other.yaw != pytest.approx(first.yaw, abs=1e-3)
