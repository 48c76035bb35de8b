"""The simulated feeder cell: one part, one floating-mount gripper, as a GripperBackend.

:class:`FeederSim` owns a :class:`FeederWorld` and meets
:class:`orient_sim_pkg.backend.GripperBackend`; :meth:`FeederSim.reset` is the simulator-only
extra that places a part. Not thread-safe: call it from one thread.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from orient_msgs_json import Part

from ..backend import ActionOutcome, Fault, GripperReadings, StepMonitor
from ..errors import PlacementError, SimulatorClosedError
from . import actions
from .part_body import PartBody, part_body
from .scaling import dynamics_for
from .settings import SimSettings
from .world import FeederWorld, JawBox, Pose

OPEN_MARGIN = 1.5
"""Extra opening per side, in part radii. After a squeeze the wrist is centred on the jaws'
midpoint, up to half a radius from the centre of mass, and a push can slide the part along the
jaws by up to about a radius (measured: 0.07 m for the 4-gon, radius 0.068 m); the wrist then
turns about a point that far from the part."""
SETTLE_AFTER_RESET = 0.1
"""Simulated time (s) a placed part gets to come to rest on the table."""


@dataclass(frozen=True)
class Placement:
    """Where :meth:`FeederSim.reset` put the part: part-frame ``yaw`` (rad) and ``position``
    (m), world frame, measured after it came to rest; the jaws' ``open_gap`` (m)."""

    yaw: float
    position: tuple[float, float]
    part_name: str
    open_gap: float


@dataclass(frozen=True)
class Snapshot:
    """Everything the node publishes, taken at one instant of simulated time (s)."""

    sim_time: float
    readings: GripperReadings
    part_pose: Pose | None
    part: PartBody | None
    jaws: tuple[JawBox, JawBox]


class FeederSim:
    """The simulated cell. Build with settings; :meth:`reset` before the first action.

    Raises SimulatorClosedError after :meth:`shutdown`.
    """

    def __init__(self, settings: SimSettings | None = None, *, gui: bool = False) -> None:
        self._settings = settings or SimSettings()
        self._gui = gui
        self._world: FeederWorld | None = None
        self._open_half = 0.05
        self._sim_time = 0.0
        self._closed = False

    # ------------------------------------------------------------ configuration
    @property
    def settings(self) -> SimSettings:
        """The settings the next :meth:`reset` uses."""
        return self._settings

    @settings.setter
    def settings(self, value: SimSettings) -> None:
        self._settings = value

    @property
    def world(self) -> FeederWorld:
        """The current world; raises SimulatorClosedError before the first reset."""
        if self._world is None or self._closed:
            raise SimulatorClosedError("no world: call reset() first")
        return self._world

    @property
    def sim_time(self) -> float:
        """Simulated time since the last reset (s)."""
        return self._sim_time

    @property
    def open_gap(self) -> float:
        """Gap (m) the jaws open to in this episode."""
        return 2.0 * self._open_half

    def shutdown(self) -> None:
        """Disconnect pybullet (idempotent)."""
        self._closed = True
        if self._world is not None:
            self._world.close()
            self._world = None

    # -------------------------------------------------------------------- reset
    def reset(
        self,
        part: Part,
        yaw: float | None = None,
        position: tuple[float, float] | None = None,
        seed: int | None = None,
    ) -> Placement:
        """Place ``part`` with its frame at ``yaw`` (rad) and ``position`` (m, world); either
        missing is drawn from ``seed`` (yaw uniform in [0, 2π); the centre of mass uniform in a
        disc of radius ``random_offset`` about the wrist). The gripper is put at the origin,
        jaw angle 0, jaws open wide enough for the part to turn freely between them for the
        whole episode: on each side, the centre of mass's distance from the wrist plus
        1 + ``OPEN_MARGIN`` part radii (about the centre of mass) plus ``jaw_clearance``.

        Raises:
            PartError: the part document cannot be simulated.
            PlacementError: non-finite yaw/position, or the part would not lie between the jaws.
            SimulatorClosedError: after :meth:`shutdown`.
        """
        if self._closed:
            raise SimulatorClosedError("the simulator is closed")
        s = self._settings
        body = part_body(part, thickness=s.part_thickness, density=s.part_density)
        d = dynamics_for(s, body)
        rng = np.random.default_rng(seed)
        if yaw is None:
            yaw = float(rng.uniform(0.0, 2.0 * math.pi))
        if not math.isfinite(yaw):
            raise PlacementError("yaw must be finite", field="yaw")
        c, sn = math.cos(yaw), math.sin(yaw)
        com_rot = (c * body.com[0] - sn * body.com[1], sn * body.com[0] + c * body.com[1])
        if position is None:
            r = d.random_offset * math.sqrt(float(rng.uniform()))
            t = float(rng.uniform(0.0, 2.0 * math.pi))
            position = (r * math.cos(t) - com_rot[0], r * math.sin(t) - com_rot[1])
        if not all(math.isfinite(v) for v in position):
            raise PlacementError("position must be finite", field="position")
        com_world = (position[0] + com_rot[0], position[1] + com_rot[1])
        reach = math.hypot(*com_world) + body.radius
        if reach > d.jaw_length / 2.0:
            raise PlacementError(
                f"the part would reach {reach:.3f} m from the wrist, beyond the jaws' "
                f"half length {d.jaw_length / 2.0:.3f} m",
                field="position",
            )
        if self._world is None or self._world.settings != s:
            if self._world is not None:
                self._world.close()
            self._world = FeederWorld(s, gui=self._gui)
        world = self._world
        self._open_half = reach + OPEN_MARGIN * body.radius + d.jaw_clearance
        world.set_part(body)
        world.set_gripper(wrist=(0.0, 0.0), yaw=0.0, push=0.0, flt=0.0, jaw=self._open_half)
        world.place_part(yaw, position)
        outcome = actions.settle(world, SETTLE_AFTER_RESET)
        if outcome.fault is not None:
            raise PlacementError(f"the placed part did not come to rest: {outcome.fault.text()}")
        self._sim_time = 0.0
        pose = world.part_pose()
        return Placement(pose.yaw, pose.position[:2], body.name, 2.0 * self._open_half)

    # ---------------------------------------------------------- GripperBackend
    def readings(self) -> GripperReadings:
        """The gripper's joints (see GripperReadings)."""
        return self.world.readings()

    def rotate_to(self, angle: float, monitor: StepMonitor | None = None) -> ActionOutcome:
        """Turn the open jaws to world angle ``angle`` (rad)."""
        if not math.isfinite(angle):
            return ActionOutcome(Fault("bad_command", "the jaw angle is not finite"), 0.0)
        return self._timed(actions.rotate(self.world, angle, monitor))

    def close(self, monitor: StepMonitor | None = None) -> ActionOutcome:
        """Squeeze: close both jaws on the floating mount until the part is still."""
        return self._timed(actions.close(self.world, monitor))

    def open(self, monitor: StepMonitor | None = None) -> ActionOutcome:
        """Open the jaws to the episode's open gap and centre the wrist on them."""
        return self._timed(actions.open_jaws(self.world, self._open_half, monitor))

    def push(self, distance: float | None, monitor: StepMonitor | None = None) -> ActionOutcome:
        """Translate the open gripper by ``distance`` m along (−sin α, cos α). None: the
        pushing jaw travels to the wrist's line (the open half gap, which the gripper knows)
        and then ``push_diameters`` − 1 part diameters on, so the push after contact does not
        shrink when the jaws open wider (the part's centre of mass is near the wrist: the
        wrist is re-centred on the jaws after each opening)."""
        if distance is None:
            part = self.world.part
            diameter = part.diameter if part is not None else 0.0
            distance = self._open_half + (self._settings.push_diameters - 1.0) * diameter
            distance = min(max(distance, 0.0), self.world.physics.jaw_length)
        if not (math.isfinite(distance) and 0.0 <= distance <= self.world.physics.jaw_length):
            return ActionOutcome(
                Fault("bad_command", f"push distance {distance!r} m is not in [0, jaw length]"),
                0.0,
            )
        return self._timed(actions.push(self.world, distance, monitor))

    def retract(self, monitor: StepMonitor | None = None) -> ActionOutcome:
        """Translate the gripper back by the distance it was pushed."""
        return self._timed(actions.retract(self.world, monitor))

    def part_pose(self) -> Pose:
        """Ground truth: the part frame's pose in the world."""
        return self.world.part_pose()

    def snapshot(self) -> Snapshot:
        """Readings, part pose and jaw boxes now."""
        world = self.world
        return Snapshot(
            self._sim_time, world.readings(), world.part_pose(), world.part, world.jaw_boxes()
        )

    def _timed(self, outcome: ActionOutcome) -> ActionOutcome:
        self._sim_time += outcome.duration
        if outcome.fault is None and outcome.steps:
            # The part is checked every few steps while an action runs; once more at its end,
            # so a tip in the last steps of a plan's last action is a fault, not a silent miss.
            fault = actions.check_part(self.world)
            if fault is not None:
                return ActionOutcome(fault, outcome.duration, outcome.steps)
        return outcome
