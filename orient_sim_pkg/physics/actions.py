"""The gripper actions as stepping routines on a :class:`FeederWorld`.

Each routine sets the joint motors for its action, steps the physics until the action is done
(or a fault, a timeout after ``action_timeout`` simulated seconds, or the monitor's abort) and
returns an :class:`ActionOutcome`. Every ``CHECK_EVERY`` steps it checks the part: tilted beyond
``tilt_limit`` → ``part_tipped``; centre of mass beyond a jaw end or outside the jaw faces, or
below the table → ``part_left_jaws``.

- :func:`rotate`: jaws held open, the wrist turns to the target; a jaw touching the part on the
  way → ``jaw_hit_part``. On arrival the wrist is set exactly on the target.
- :func:`close`: the floating-mount squeeze (:func:`_set_closing_mode`, contacts read every
  step): jaws close at ``jaw_speed`` (slowing to ``squeeze_speed`` within ``NEAR_PART`` of the
  part); the first jaw to touch stands still while the other comes on; with both touching the
  float is free and both press with ``jaw_force`` at no more than ``squeeze_speed``. Done when
  both jaws touch the part and over ``settle_time`` the gap changed by less than
  ``settle_gap_tol`` and the part's yaw by less than ``settle_yaw_tol``; then the float is put
  back on the jaws' midpoint (:meth:`FeederWorld.balance_jaws`). The gap falling below
  ``MIN_GAP`` → ``nothing_between_jaws``.
- :func:`open_jaws`: float locked, both jaws open symmetrically about their midpoint to
  ``open_half`` at ``open_speed``; then the wrist is moved onto the jaws' midpoint (push and
  float back to 0) without moving the jaws — the robot re-centring on where it let go of the
  part, which it knows from its own joints (it does not know where along the jaws the part is).
- :func:`push`: float locked, jaws held, the wrist's push joint moves by ``distance`` at up to
  ``push_speed`` (accelerating and braking at ``gripper_accel``); the trailing jaw, on the
  (sin α, −cos α) side, pushes the part.
- :func:`retract`: float locked, both jaws still pressing with ``jaw_force`` (a grip, not a
  position hold, which let the part slip and turn), the push joint moves back to 0 at up to
  ``retract_speed`` (``gripper_accel`` again).
"""

from __future__ import annotations

import math
from collections import deque

from ..backend import ActionOutcome, Fault, StepMonitor
from .scaling import Dynamics
from .world import (
    LINK_FLOAT,
    LINK_JAW_A,
    LINK_JAW_B,
    LINK_PUSH,
    LINK_YAW,
    FeederWorld,
)

CHECK_EVERY = 10
FOLLOW_GAIN = 0.05
FOLLOW_FORCE = 4.0
"""Share of jaw B's opening error to jaw A that :func:`_follow` corrects per step."""
FREE_ACCEL = 4.0
"""Acceleration of the gripper retracting with the part clamped, in ``gripper_accel``."""
APPROACH_LOOKAHEAD = 1.0
"""How far (in jaw lengths) the push looks for the part ahead of the pushing jaw."""
"""Steps between part checks and settle samples."""
ANGLE_TOL = 2e-4
"""The wrist within this (rad) of its target has arrived."""


class _Run:
    """Steps the world and keeps time, with the part checks and the monitor."""

    def __init__(self, world: FeederWorld, monitor: StepMonitor | None) -> None:
        self.world = world
        self.settings: Dynamics = world.physics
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
    s = world.physics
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
    slack = s.between_jaws_tol
    if not centre - qa - slack <= across <= centre + qb + slack:
        return Fault("part_left_jaws", "the part's centre of mass is not between the jaws")
    return None


def _hold_wrist(world: FeederWorld) -> None:
    yaw, push, _, _, _ = world.joint_positions()
    world.motor_position(LINK_YAW, yaw, max_velocity=10.0, force=world.physics.hold_force)
    world.motor_position(LINK_PUSH, push, max_velocity=1.0, force=world.physics.hold_force)


def _lock_float(world: FeederWorld) -> None:
    flt = world.joint_positions()[LINK_FLOAT]
    world.motor_position(LINK_FLOAT, flt, max_velocity=1.0, force=world.physics.hold_force)


def _hold_jaws(world: FeederWorld, force: float) -> None:
    _, _, _, qa, qb = world.joint_positions()
    world.motor_position(LINK_JAW_A, qa, max_velocity=1.0, force=force)
    world.motor_position(LINK_JAW_B, qb, max_velocity=1.0, force=force)


def rotate(world: FeederWorld, target: float, monitor: StepMonitor | None = None) -> ActionOutcome:
    """Turn the open gripper to jaw angle ``target`` (rad, world)."""
    s = world.physics
    run = _Run(world, monitor)
    _hold_wrist(world)
    _lock_float(world)
    _hold_jaws(world, world.physics.hold_force)
    world.motor_position(
        LINK_YAW, target, max_velocity=s.rotate_speed, force=world.physics.hold_force
    )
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
            world.motor_position(
                LINK_YAW, target, max_velocity=10.0, force=world.physics.hold_force
            )
            return run.outcome()


def _set_closing_mode(
    world: FeederWorld, contacts: tuple[bool, bool], near: tuple[bool, bool]
) -> None:
    """Motors of the floating mount for the jaws' contacts with the part (jaw A, jaw B) and
    whether each jaw is within ``NEAR_PART`` of it.

    Neither jaw touching: float held, both jaws close at ``jaw_speed``, slowed to
    ``squeeze_speed`` within ``NEAR_PART`` of the part (a jaw meeting the part at full speed
    would knock it away: a velocity-controlled jaw brings the part to its own speed in one
    step). One jaw touching: that jaw stands still (it only holds the part, with at most
    ``jaw_force``) and the other closes at twice ``jaw_speed`` (the mount's whole closing rate,
    as the float would give it); the float is held. Both touching: the float is
    free and both jaws press with ``jaw_force`` while closing no faster than ``squeeze_speed``
    (the part turns at the gap's rate divided by the diameter function's slope: fast where
    that slope is flat, and a fast squeeze there throws or tips it), so the squeeze forces are
    equal and opposite.
    """
    s = world.physics
    a, b = contacts
    if a and b:
        # One actuator (see _follow): jaw A's motor closes, jaw B follows it.
        world.balance_jaws()
        world.motor_velocity(LINK_FLOAT, 0.0, force=0.0)
        world.motor_velocity(LINK_JAW_A, -s.squeeze_speed, force=s.jaw_force)
        _follow(world)
        return
    _lock_float(world)
    free = 2.0 * s.jaw_speed if a or b else s.jaw_speed
    for link, touching, close_by in ((LINK_JAW_A, a, near[0]), (LINK_JAW_B, b, near[1])):
        speed = 0.0 if touching else s.squeeze_speed if close_by else free
        world.motor_velocity(link, -speed, force=s.jaw_force)


def _follow(world: FeederWorld) -> None:
    """Jaw B mirrors jaw A (the same opening, held stiff), for the next step: one actuator on a
    floating mount. The float is free, so the mount takes no net force and the part is pressed
    by two equal and opposite forces, ``jaw_force`` at most. Two independent velocity-controlled
    jaws stalled against the part with unequal forces; the free float then carried the net
    force along the redundant mode (float + δ, jaw A + δ, jaw B − δ), the part was dragged
    along the closing axis and kept turning, and the squeeze never settled."""
    s = world.physics
    _, _, _, qa, qb = world.joint_positions()
    va = world.joint_velocities()[LINK_JAW_A]
    target = va + FOLLOW_GAIN * (qa - qb) / s.time_step
    world.motor_velocity(LINK_JAW_B, target, force=FOLLOW_FORCE * s.jaw_force)


def _drift(samples: deque[tuple[float, float]]) -> tuple[float, float]:
    """How far gap and yaw moved over the window: the difference of the means of its two
    halves. A part pressed at its minimum chatters by up to a few tenths of a degree and tens
    of µm (contacts at a vertex coming and going); the range over the window then never fell
    below the tolerances and such squeezes timed out. The drift is what tells a part still
    turning from one that has arrived."""
    half = len(samples) // 2
    first = list(samples)[:half]
    second = list(samples)[half:]

    def mean(values: list[tuple[float, float]], k: int) -> float:
        return sum(v[k] for v in values) / len(values)

    return (
        abs(mean(second, 0) - mean(first, 0)),
        abs(mean(second, 1) - mean(first, 1)),
    )


def close(world: FeederWorld, monitor: StepMonitor | None = None) -> ActionOutcome:
    """Squeeze: both jaws close with equal force on a floating mount until still.

    The mount is modelled, not left to inertia: a real floating mount's jaw carriage is light
    and slides freely, so the jaw that touches first stops and the other catches up (the part
    is not pushed, assumption 7 of the seed paper). Here the carriage has mass, so the first
    contact would shove the part for as long as the carriage takes to speed up (a push that
    turns the part down its radius function, across maxima of its diameter function); instead
    the contacts are read every step and the motors switched (:func:`_set_closing_mode`).
    """
    s = world.physics
    run = _Run(world, monitor)
    _hold_wrist(world)
    contacts = world.jaw_contacts()
    near = world.jaws_near_part(s.near_part)
    _set_closing_mode(world, contacts, near)
    window = max(2, round(s.settle_time / (CHECK_EVERY * s.time_step)))
    samples: deque[tuple[float, float]] = deque(maxlen=window)
    last_yaw = world.part_pose().yaw
    unwrapped = last_yaw
    while True:
        if all(contacts):
            _follow(world)
        fault = run.step()
        if fault is not None:
            return run.outcome(fault)
        now = world.jaw_contacts()
        now_near = world.jaws_near_part(s.near_part) if not all(now) else (True, True)
        if now != contacts or now_near != near:
            contacts, near = now, now_near
            _set_closing_mode(world, contacts, near)
        if run.steps % CHECK_EVERY:
            continue
        gap = world.readings().gap
        if gap < s.min_gap:
            return run.outcome(
                Fault("nothing_between_jaws", "the jaws closed without meeting the part")
            )
        yaw = world.part_pose().yaw
        unwrapped += math.remainder(yaw - last_yaw, 2.0 * math.pi)
        last_yaw = yaw
        if not all(contacts):
            samples.clear()
            continue
        samples.append((gap, unwrapped))
        if len(samples) == window:
            gap_drift, yaw_drift = _drift(samples)
            if gap_drift < s.settle_gap_tol and yaw_drift < s.settle_yaw_tol:
                world.balance_jaws()
                return run.outcome()


def open_jaws(
    world: FeederWorld, open_half: float, monitor: StepMonitor | None = None
) -> ActionOutcome:
    """Open both jaws to ``open_half`` (m each side), then centre the wrist on the jaws.

    The jaws first back off the part by ``near_part`` at ``squeeze_speed``, then open at
    ``open_speed``: jaws leaving a pressed part at full opening speed in one step kicked it,
    3–7° off the orientation the squeeze had left it in (1-step squeeze plans of population
    parts: 25 of 102 trials off the prediction)."""
    s = world.physics
    run = _Run(world, monitor)
    world.balance_jaws()
    _hold_wrist(world)
    _lock_float(world)
    _, _, _, qa0, _ = world.joint_positions()
    release = min(open_half, qa0 + s.near_part)
    for target, speed in ((release, s.squeeze_speed), (open_half, s.open_speed)):
        for link in (LINK_JAW_A, LINK_JAW_B):
            world.motor_position(link, target, max_velocity=speed, force=s.hold_force)
        while True:
            fault = run.step()
            if fault is not None:
                return run.outcome(fault)
            _, _, _, qa, qb = world.joint_positions()
            if abs(qa - target) < s.position_tol and abs(qb - target) < s.position_tol:
                break
    recentre(world, open_half)
    return run.outcome(check_part(world))


def recentre(world: FeederWorld, open_half: float) -> None:
    """Move the wrist onto the open jaws' midpoint (push and float to 0), jaws unmoved."""
    yaw = world.joint_positions()[LINK_YAW]
    world.set_gripper(wrist=world.jaws_midpoint(), yaw=yaw, push=0.0, flt=0.0, jaw=open_half)
    _hold_wrist(world)
    _lock_float(world)
    _hold_jaws(world, world.physics.hold_force)


def _travel(
    run: _Run,
    target: float,
    speed: float,
    approach: float | None = None,
    free_accel: float | None = None,
) -> ActionOutcome:
    """Move the push joint to ``target`` (m) on a trapezoidal profile: at most ``speed`` (m/s),
    accelerating and braking at ``gripper_accel`` (m/s²). An instant jump to full speed would
    hit whatever the jaws touch or hold with a large inertial force (at 0.5 m/s in one 1 ms
    step, 500 m/s², more than the grip) and turn the part.

    With ``approach`` (m/s), the pushing jaw A moves at up to that speed until it is about to
    touch the part, braking so that it meets the part at ``speed``. ``free_accel`` (m/s²,
    default ``gripper_accel``) replaces ``gripper_accel`` when nothing loose is touched (a
    retract: the part is clamped). A faster approach of the push changed where parts near a
    step of the push function went, so the push keeps ``gripper_accel`` throughout."""
    world, s = run.world, run.settings
    start = world.joint_positions()[LINK_PUSH]
    total = abs(target - start)
    fast = s.gripper_accel if free_accel is None else free_accel
    braking = fast
    while True:
        travelled = min(total, abs(world.joint_positions()[LINK_PUSH] - start))
        ramp_up = math.sqrt(2.0 * fast * travelled) + fast * s.time_step
        ramp_down = math.sqrt(2.0 * braking * (total - travelled))
        limit = speed
        if approach is not None:
            ahead = world.distance_to_part(LINK_JAW_A, APPROACH_LOOKAHEAD * s.jaw_length)
            if ahead > s.near_part:
                limit = min(approach, math.sqrt(speed**2 + 2.0 * fast * ahead))
            else:
                approach = None  # in contact from here on: push at ``speed``
        velocity = max(1e-3, min(limit, ramp_up, ramp_down))
        world.motor_position(
            LINK_PUSH, target, max_velocity=velocity, force=world.physics.hold_force, gain=0.5
        )
        fault = run.step()
        if fault is not None:
            return run.outcome(fault)
        if abs(world.joint_positions()[LINK_PUSH] - target) < s.position_tol:
            return run.outcome(check_part(world))


def push(world: FeederWorld, distance: float, monitor: StepMonitor | None = None) -> ActionOutcome:
    """Translate the open gripper by ``distance`` (m) along (−sin α, cos α)."""
    s = world.physics
    run = _Run(world, monitor)
    _hold_wrist(world)
    _lock_float(world)
    _hold_jaws(world, world.physics.hold_force)
    target = world.joint_positions()[LINK_PUSH] + distance
    return _travel(run, target, s.push_speed, approach=s.retract_speed)


def retract(world: FeederWorld, monitor: StepMonitor | None = None) -> ActionOutcome:
    """Translate the gripper back to push 0, jaws holding what they hold."""
    s = world.physics
    run = _Run(world, monitor)
    _hold_wrist(world)
    _lock_float(world)
    # The gripper clamps the squeezed part for the move (a non-backdrivable grip: the gap
    # cannot open, so the part cannot turn). Jaws that kept pressing in the simulation did
    # not: velocity-controlled jaws pressed with a fraction of their force (their contacts
    # settled where the jaws stood still) and let the part turn over a shallow maximum of its
    # diameter function; force-controlled ones float and did not drag it.
    _hold_jaws(world, s.hold_force)
    world.clamp_part(s.hold_force)
    try:
        return _travel(run, 0.0, s.retract_speed, free_accel=FREE_ACCEL * s.gripper_accel)
    finally:
        world.release_part()


def settle(world: FeederWorld, duration: float) -> ActionOutcome:
    """Step ``duration`` s with the gripper held (lets a placed part come to rest)."""
    run = _Run(world, None)
    _hold_wrist(world)
    _lock_float(world)
    _hold_jaws(world, world.physics.hold_force)
    for _ in range(max(1, round(duration / world.physics.time_step))):
        fault = run.step()
        if fault is not None:
            return run.outcome(fault)
    return run.outcome(check_part(world))
