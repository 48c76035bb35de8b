"""The gripper actions as stepping routines on a :class:`FeederWorld`.

Each routine sets the joint motors for its action, steps the physics until the action is done
(or a fault, a timeout after ``action_timeout`` simulated seconds, or the monitor's abort) and
returns an :class:`ActionOutcome`. Every ``CHECK_EVERY`` steps it checks the part: tilted beyond
``tilt_limit`` → ``part_tipped``; centre of mass beyond a jaw end or outside the jaw faces, or
below the table → ``part_left_jaws``.

- :func:`rotate`: jaws held open, the wrist turns to the target; a jaw touching the part on the
  way → ``jaw_hit_part``. On arrival the wrist is set exactly on the target.
- :func:`close`: float joint free, both jaws closing at ``jaw_speed`` with force ``jaw_force``;
  done when both jaws touch the part and over ``settle_time`` the gap changed by less than
  ``settle_gap_tol`` and the part's yaw by less than ``settle_yaw_tol``; then the float is put
  back on the jaws' midpoint (:meth:`FeederWorld.balance_jaws`). The gap falling below
  ``MIN_GAP`` → ``nothing_between_jaws``.
- :func:`open_jaws`: float locked, both jaws open symmetrically about their midpoint to
  ``open_half`` at ``open_speed``; then the
  wrist is moved onto the jaws' midpoint (push and float back to 0) without moving the jaws —
  the robot re-centring on where it let go of the part, which it knows from its own joints.
- :func:`push`: float locked, jaws held, the wrist's push joint moves by ``distance`` at
  ``push_speed`` (the jaw on the (sin α, −cos α) side leads into the part).
- :func:`retract`: float locked, jaws holding their grip, the push joint moves back to 0 at
  ``retract_speed``.
"""

from __future__ import annotations

import math
from collections import deque

from ..backend import ActionOutcome, Fault, StepMonitor
from .settings import SimSettings
from .world import (
    HOLD_FORCE,
    LINK_FLOAT,
    LINK_JAW_A,
    LINK_JAW_B,
    LINK_PUSH,
    LINK_YAW,
    FeederWorld,
)

CHECK_EVERY = 10
"""Steps between part checks and settle samples."""
MIN_GAP = 0.0005
"""A closing gap below this (m) means there was nothing between the jaws."""
POSITION_TOL = 2e-5
"""A prismatic joint within this (m) of its target has arrived."""
ANGLE_TOL = 2e-4
"""The wrist within this (rad) of its target has arrived."""


class _Run:
    """Steps the world and keeps time, with the part checks and the monitor."""

    def __init__(self, world: FeederWorld, monitor: StepMonitor | None) -> None:
        self.world = world
        self.settings: SimSettings = world.settings
        self.monitor = monitor
        self.steps = 0
        self.limit = math.ceil(self.settings.action_timeout / self.settings.time_step)

    @property
    def time(self) -> float:
        return self.steps * self.settings.time_step

    def step(self) -> Fault | None:
        """One step; a fault if the monitor aborts, time is up, or (periodically) the part."""
        self.world.step()
        self.steps += 1
        if self.monitor is not None and not self.monitor(self.time):
            return Fault("aborted", "the action was aborted")
        if self.steps >= self.limit:
            return Fault("timeout", f"not done after {self.settings.action_timeout:g} s")
        if self.steps % CHECK_EVERY == 0:
            return check_part(self.world)
        return None

    def outcome(self, fault: Fault | None = None) -> ActionOutcome:
        return ActionOutcome(fault, self.time, self.steps)


def check_part(world: FeederWorld) -> Fault | None:
    """A fault if the part has tipped over or left the jaws, else None."""
    s = world.settings
    pose = world.part_pose()
    if pose.tilt > s.tilt_limit:
        return Fault(
            "part_tipped",
            f"the part is tilted by {math.degrees(pose.tilt):.1f}° "
            f"(limit {math.degrees(s.tilt_limit):.1f}°)",
        )
    cx, cy, cz = world.part_com()
    if cz < -0.02:
        return Fault("part_left_jaws", "the part fell off the table")
    along, across = world.to_wrist_frame(cx, cy)
    _, push, flt, qa, qb = world.joint_positions()
    if abs(along) > s.jaw_length / 2.0:
        return Fault("part_left_jaws", f"the part slid {abs(along):.3f} m along the jaws")
    centre = push + flt
    if not centre - qa - 0.001 <= across <= centre + qb + 0.001:
        return Fault("part_left_jaws", "the part's centre of mass is not between the jaws")
    return None


def _hold_wrist(world: FeederWorld) -> None:
    yaw, push, _, _, _ = world.joint_positions()
    world.motor_position(LINK_YAW, yaw, max_velocity=10.0, force=HOLD_FORCE)
    world.motor_position(LINK_PUSH, push, max_velocity=1.0, force=HOLD_FORCE)


def _lock_float(world: FeederWorld) -> None:
    flt = world.joint_positions()[LINK_FLOAT]
    world.motor_position(LINK_FLOAT, flt, max_velocity=1.0, force=HOLD_FORCE)


def _hold_jaws(world: FeederWorld, force: float) -> None:
    _, _, _, qa, qb = world.joint_positions()
    world.motor_position(LINK_JAW_A, qa, max_velocity=1.0, force=force)
    world.motor_position(LINK_JAW_B, qb, max_velocity=1.0, force=force)


def rotate(world: FeederWorld, target: float, monitor: StepMonitor | None = None) -> ActionOutcome:
    """Turn the open gripper to jaw angle ``target`` (rad, world)."""
    s = world.settings
    run = _Run(world, monitor)
    _hold_wrist(world)
    _lock_float(world)
    _hold_jaws(world, HOLD_FORCE)
    world.motor_position(LINK_YAW, target, max_velocity=s.rotate_speed, force=HOLD_FORCE)
    while True:
        fault = run.step()
        if fault is not None:
            return run.outcome(fault)
        if run.steps % CHECK_EVERY:
            continue
        if any(world.jaw_contacts()):
            return run.outcome(Fault("jaw_hit_part", "a jaw touched the part while rotating"))
        yaw = world.joint_positions()[LINK_YAW]
        if abs(yaw - target) < ANGLE_TOL:
            world.snap_joint(LINK_YAW, target)
            world.motor_position(LINK_YAW, target, max_velocity=10.0, force=HOLD_FORCE)
            return run.outcome()


def close(world: FeederWorld, monitor: StepMonitor | None = None) -> ActionOutcome:
    """Squeeze: both jaws close with equal force on a free floating mount until still."""
    s = world.settings
    run = _Run(world, monitor)
    _hold_wrist(world)
    world.motor_velocity(LINK_FLOAT, 0.0, force=0.0)
    for link in (LINK_JAW_A, LINK_JAW_B):
        world.motor_velocity(link, -s.jaw_speed, force=s.jaw_force)
    window = max(2, round(s.settle_time / (CHECK_EVERY * s.time_step)))
    samples: deque[tuple[float, float]] = deque(maxlen=window)
    last_yaw = world.part_pose().yaw
    unwrapped = last_yaw
    while True:
        fault = run.step()
        if fault is not None:
            return run.outcome(fault)
        if run.steps % CHECK_EVERY:
            continue
        gap = world.readings().gap
        if gap < MIN_GAP:
            return run.outcome(
                Fault("nothing_between_jaws", "the jaws closed without meeting the part")
            )
        yaw = world.part_pose().yaw
        unwrapped += math.remainder(yaw - last_yaw, 2.0 * math.pi)
        last_yaw = yaw
        if not all(world.jaw_contacts()):
            samples.clear()
            continue
        samples.append((gap, unwrapped))
        if len(samples) == window:
            gaps = [g for g, _ in samples]
            yaws = [y for _, y in samples]
            still_gap = max(gaps) - min(gaps) < s.settle_gap_tol
            if still_gap and max(yaws) - min(yaws) < s.settle_yaw_tol:
                world.balance_jaws()
                return run.outcome()


def open_jaws(
    world: FeederWorld, open_half: float, monitor: StepMonitor | None = None
) -> ActionOutcome:
    """Open both jaws to ``open_half`` (m each side), then centre the wrist on the jaws."""
    s = world.settings
    run = _Run(world, monitor)
    world.balance_jaws()
    _hold_wrist(world)
    _lock_float(world)
    for link in (LINK_JAW_A, LINK_JAW_B):
        world.motor_position(link, open_half, max_velocity=s.open_speed, force=HOLD_FORCE)
    while True:
        fault = run.step()
        if fault is not None:
            return run.outcome(fault)
        _, _, _, qa, qb = world.joint_positions()
        if abs(qa - open_half) < POSITION_TOL and abs(qb - open_half) < POSITION_TOL:
            break
    recentre(world, open_half)
    return run.outcome(check_part(world))


def recentre(world: FeederWorld, open_half: float) -> None:
    """Move the wrist onto the open jaws' midpoint (push and float to 0), jaws unmoved."""
    yaw = world.joint_positions()[LINK_YAW]
    world.set_gripper(wrist=world.jaws_midpoint(), yaw=yaw, push=0.0, flt=0.0, jaw=open_half)
    _hold_wrist(world)
    _lock_float(world)
    _hold_jaws(world, HOLD_FORCE)


def push(world: FeederWorld, distance: float, monitor: StepMonitor | None = None) -> ActionOutcome:
    """Translate the open gripper by ``distance`` (m) along (−sin α, cos α)."""
    s = world.settings
    run = _Run(world, monitor)
    _hold_wrist(world)
    _lock_float(world)
    _hold_jaws(world, HOLD_FORCE)
    target = world.joint_positions()[LINK_PUSH] + distance
    world.motor_position(LINK_PUSH, target, max_velocity=s.push_speed, force=HOLD_FORCE)
    while True:
        fault = run.step()
        if fault is not None:
            return run.outcome(fault)
        if abs(world.joint_positions()[LINK_PUSH] - target) < POSITION_TOL:
            return run.outcome(check_part(world))


def retract(world: FeederWorld, monitor: StepMonitor | None = None) -> ActionOutcome:
    """Translate the gripper back to push 0, jaws holding what they hold."""
    s = world.settings
    run = _Run(world, monitor)
    _hold_wrist(world)
    _lock_float(world)
    _hold_jaws(world, s.jaw_force)
    world.motor_position(LINK_PUSH, 0.0, max_velocity=s.retract_speed, force=HOLD_FORCE)
    while True:
        fault = run.step()
        if fault is not None:
            return run.outcome(fault)
        if abs(world.joint_positions()[LINK_PUSH]) < POSITION_TOL:
            return run.outcome(check_part(world))


def settle(world: FeederWorld, duration: float) -> ActionOutcome:
    """Step ``duration`` s with the gripper held (lets a placed part come to rest)."""
    run = _Run(world, None)
    _hold_wrist(world)
    _lock_float(world)
    _hold_jaws(world, HOLD_FORCE)
    for _ in range(max(1, round(duration / world.settings.time_step))):
        fault = run.step()
        if fault is not None:
            return run.outcome(fault)
    return run.outcome(check_part(world))
