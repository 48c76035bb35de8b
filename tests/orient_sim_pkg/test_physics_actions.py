"""The gripper actions in real pybullet against the planning core's transfer functions.

Single squeezes land at α + s(ψ) and single push-grasps at α + g(ψ), g = s∘p, with the part
off-centre between the jaws; yaws within 1° of a step (an unstable maximum, where the part may
stay wedged) are allowed to miss. Faults are reported as values.
"""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np
import pybullet as pb
import pytest
from sim_cases import (
    FOURGON,
    NEAR_MAX,
    RECTANGLE,
    TWO_DEG,
    angle_error,
    distance_to_steps,
    place_off_centre,
    push_grasp_tf,
    squeeze_tf,
)

from orient_msgs_json import Part
from orient_sim_pkg.physics.feeder import FeederSim
from orient_sim_pkg.physics.settings import SimSettings


@pytest.fixture(scope="module")
def sim() -> Iterator[FeederSim]:
    s = FeederSim()
    yield s
    s.shutdown()


def _squeeze_errors(sim: FeederSim, part, yaws, seed):  # type: ignore[no-untyped-def]
    tf = squeeze_tf(part)
    rng = np.random.default_rng(seed)
    rows = []
    for yaw in yaws:
        placed = place_off_centre(sim, part, float(yaw), rng)
        outcome = sim.close()
        assert outcome.ok, outcome.fault
        final = sim.part_pose().yaw
        psi = placed.yaw  # jaw angle 0
        rows.append(
            (float(angle_error(final, tf(psi))), distance_to_steps(tf.discontinuities, psi))
        )
    return np.array(rows)


def test_squeezes_of_the_rectangle_from_many_yaws_land_where_the_squeeze_function_says(
    sim: FeederSim,
) -> None:
    rows = _squeeze_errors(sim, RECTANGLE, np.linspace(0, 2 * math.pi, 16, endpoint=False) + 0.1, 1)
    far = rows[:, 1] > NEAR_MAX
    assert far.sum() >= 14
    assert np.all(rows[far, 0] < TWO_DEG), np.degrees(rows[far, 0]).max()


def test_squeezes_of_the_fourgon_from_many_yaws_land_where_the_squeeze_function_says(
    sim: FeederSim,
) -> None:
    yaws = np.linspace(0, 2 * math.pi, 24, endpoint=False) + 0.05
    rows = _squeeze_errors(sim, FOURGON, yaws, 2)
    far = rows[:, 1] > NEAR_MAX
    assert far.sum() >= 20
    assert np.all(rows[far, 0] < TWO_DEG), np.degrees(rows[far, 0]).max()
    assert np.mean(rows[:, 0] < TWO_DEG) >= 0.9


def test_push_grasps_of_the_fourgon_land_where_the_push_grasp_function_says(
    sim: FeederSim,
) -> None:
    tf = push_grasp_tf(FOURGON)
    rng = np.random.default_rng(3)
    checked = 0
    for yaw in np.linspace(0, 2 * math.pi, 5, endpoint=False) + 0.3:
        placed = place_off_centre(sim, FOURGON, float(yaw), rng)
        for step in (lambda: sim.push(None), sim.close, sim.retract, sim.open):
            outcome = step()
            assert outcome.ok, outcome.fault
        if distance_to_steps(tf.discontinuities, placed.yaw) > NEAR_MAX:
            checked += 1
            error = float(angle_error(sim.part_pose().yaw, tf(placed.yaw)))
            assert error < TWO_DEG, math.degrees(error)
    assert checked >= 4


def test_a_squeeze_at_an_angle_lands_at_alpha_plus_s_of_psi(sim: FeederSim) -> None:
    tf = squeeze_tf(FOURGON)
    placed = sim.reset(FOURGON, yaw=2.0, position=(0.0, 0.0))
    alpha = -0.77
    assert sim.rotate_to(alpha).ok
    assert sim.readings().jaw_angle == alpha  # exactly, unwrapped
    assert sim.close().ok
    expect = alpha + float(tf(placed.yaw - alpha))
    assert float(angle_error(sim.part_pose().yaw, expect)) < TWO_DEG


def test_the_first_jaw_to_touch_does_not_push_the_part(sim: FeederSim) -> None:
    # A flat rectangle near jaw A: a fixed mount would shove it 20 mm to the middle.
    sim.reset(RECTANGLE, yaw=0.0, position=(0.0, -0.02))
    before = sim.world.part_com()
    outcome = sim.close()
    assert outcome.ok, outcome.fault
    after = sim.world.part_com()
    assert math.hypot(after[0] - before[0], after[1] - before[1]) < 0.001
    assert abs(sim.part_pose().yaw) < math.radians(0.2)
    # squeezed: the gap is the part's 40 mm height plus the collision margins (< 3 mm)
    assert 0.040 <= sim.readings().gap < 0.043
    assert sim.readings().float_offset == pytest.approx(-0.02, abs=0.002)


def test_open_recentres_the_wrist_on_the_part_without_moving_it(sim: FeederSim) -> None:
    sim.reset(RECTANGLE, yaw=0.3, position=(0.004, -0.012))
    assert sim.close().ok
    before = sim.part_pose()
    assert sim.open().ok
    after = sim.part_pose()
    assert after.position[:2] == pytest.approx(before.position[:2], abs=2e-4)
    readings = sim.readings()
    assert readings.push == 0.0 and readings.float_offset == 0.0
    assert readings.gap == pytest.approx(sim.open_gap, abs=1e-4)
    _along, across = sim.world.to_wrist_frame(*sim.world.part_com()[:2])
    assert abs(across) < 0.002  # the flat rectangle's centre is the jaws' midpoint


def test_a_part_beyond_the_jaw_ends_is_a_left_the_jaws_fault(sim: FeederSim) -> None:
    sim.reset(RECTANGLE, yaw=0.0, position=(0.0, 0.0))
    sim.world.place_part(0.0, (0.5, 0.0))
    outcome = sim.close()
    assert outcome.fault is not None and outcome.fault.code == "part_left_jaws"


def test_a_tipped_part_is_a_fault(sim: FeederSim) -> None:
    sim.reset(RECTANGLE, yaw=0.0, position=(0.0, 0.0))
    world = sim.world
    assert world.part_id is not None
    tilted = pb.getQuaternionFromEuler((0.6, 0.0, 0.0))
    pb.resetBasePositionAndOrientation(
        world.part_id, (0, 0, 0.03), tilted, physicsClientId=world.client
    )
    outcome = sim.close()
    assert outcome.fault is not None and outcome.fault.code == "part_tipped"


def test_a_squeeze_that_cannot_finish_in_time_is_a_timeout() -> None:
    slow = FeederSim(SimSettings(jaw_speed=0.002, action_timeout=1.0))
    try:
        slow.reset(RECTANGLE, yaw=0.5, position=(0.0, 0.0))
        outcome = slow.close()
        assert outcome.fault is not None and outcome.fault.code == "timeout"
        assert outcome.duration == pytest.approx(1.0, abs=0.01)
    finally:
        slow.shutdown()


def test_a_monitor_can_abort_an_action(sim: FeederSim) -> None:
    sim.reset(RECTANGLE, yaw=0.5, position=(0.0, 0.0))
    outcome = sim.close(lambda elapsed: elapsed < 0.05)
    assert outcome.fault is not None and outcome.fault.code == "aborted"
    assert outcome.duration == pytest.approx(0.05, abs=0.002)


def test_bad_push_distances_are_refused_as_bad_commands(sim: FeederSim) -> None:
    sim.reset(RECTANGLE, yaw=0.5, position=(0.0, 0.0))
    for distance in (-0.01, float("inf"), 5.0):
        outcome = sim.push(distance)
        assert outcome.fault is not None and outcome.fault.code == "bad_command"


T_SLOT = Part(
    vertices=((-30, 0), (30, 0), (30, 10), (8, 10), (8, 45), (-8, 45), (-8, 10), (-30, 10)),
    name="T slot",
)


@pytest.mark.parametrize("position", [(0.0, 0.0), (-0.01, -0.005)])
def test_squeezes_of_the_t_slot_just_past_a_maximum_turn_away_from_it(
    sim: FeederSim, position: tuple[float, float]
) -> None:
    # ψ 2–5° past the maximum of d at 139.82° goes to the minimum at 180°; a jaw that touched
    # first and pushed turned it back over the maximum to 122.15° (a plan then ended 90° off).
    tf = squeeze_tf(T_SLOT)
    for deg in (142.0, 145.0, 322.0, 325.0):
        placed = sim.reset(T_SLOT, yaw=math.radians(deg), position=position)
        outcome = sim.close()
        assert outcome.ok, outcome.fault
        error = float(angle_error(sim.part_pose().yaw, tf(placed.yaw)))
        assert error < TWO_DEG, (deg, math.degrees(error))


def test_the_push_speeds_up_and_brakes_no_faster_than_the_gripper_acceleration() -> None:
    settings = SimSettings()
    sim = FeederSim(settings)
    try:
        sim.reset(RECTANGLE, yaw=0.0, position=(0.0, 0.0))
        world = sim.world
        speeds: list[float] = []
        step = world.step

        def sampled_step() -> None:
            step()
            speeds.append(world.joint_velocities()[1])

        world.step = sampled_step  # type: ignore[method-assign]
        assert sim.push(0.05).ok
        world.step = step  # type: ignore[method-assign]
    finally:
        sim.shutdown()
    working = world.physics  # the settings scaled to the rectangle (scaling.dynamics_for)
    accel = np.abs(np.diff([0.0, *speeds])) / working.time_step
    # 50 mm from the wrist the jaw has not reached the part: it moves at the approach speed
    assert max(speeds) <= working.retract_speed * 1.05
    assert float(np.max(accel)) < 2.0 * working.gripper_accel, float(np.max(accel))


def test_retracting_with_the_part_in_the_jaws_does_not_turn_it(sim: FeederSim) -> None:
    rng = np.random.default_rng(5)
    for yaw in (0.4, 1.9, 3.3, 5.0):
        place_off_centre(sim, FOURGON, yaw, rng)
        assert sim.push(None).ok
        assert sim.close().ok
        before = sim.part_pose().yaw
        assert sim.retract().ok
        assert float(angle_error(sim.part_pose().yaw, before)) < math.radians(0.5)
