"""``feeder_sim``: the simulated feeder cell (fake hardware) as a managed ROS 2 node.

A pybullet world behind the gripper's topics (m, rad, world frame ``frame_id``): subscribes
``/gripper/jaw_angle_cmd`` and ``/gripper/command``; publishes ``/gripper/state`` on every change
and at ``state_rate``, ``/gripper/joint_states``, ``/part/pose`` (ground truth) and
``/cell/markers`` at ``publish_rate`` and once more at every action's end (right after the state
that acknowledges it); serves ``/feeder_sim/reset`` (introspected, so placements are in a bag)
and latches its parameters on ``/feeder_sim/settings``. The command/state contract is
:class:`~orient_sim_pkg.controller.CellController`'s; the settings are :mod:`.node_settings`.

Lifecycle: configure builds the world and places ``initial_part`` (yaw and position from
``seed``); activate starts publishing and accepting commands; deactivate stops both (commands
are refused and logged, resets answered ``not_active``); cleanup disconnects pybullet.
"""

from __future__ import annotations

import sys
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from typing import Any

from rclpy.publisher import Publisher
from rclpy.timer import Timer

from orient_msgs_json import (
    RUNNING_PHASE,
    ContractError,
    GripperCommand,
    GripperState,
    SimResetRequest,
    SimResetResult,
    graph,
)
from orient_planner_pkg import runtime as rt

from . import ros_conversions as conv
from .backend import Fault
from .controller import CellController
from .node_settings import RESET_POINTERS, SETTINGS, feeder_sim, initial_part, physics_settings

#: phases of a running action (the world is published at every other new state)
_MOVING = frozenset({*RUNNING_PHASE.values(), "rotating"})


@dataclass(frozen=True)
class _Cell:
    """What configure builds: the controller, a thread for resets, the world's publishers."""

    controller: CellController
    resets: ThreadPoolExecutor
    world: tuple[Publisher, ...]  # joint states, part pose, markers


class FeederSimNode(rt.ManagedNode):
    """The node; see the module docstring."""

    def __init__(self) -> None:
        super().__init__(graph.SIMULATOR_NODE)
        self.values = rt.declare_settings(self, SETTINGS)
        rt.latch_settings(self)  # what a re-simulation of a bag starts from
        self._cell: _Cell | None = None
        self._timers: list[Timer] = []
        self._settled: tuple[object, ...] | None = None

    def configure(self) -> None:
        v = self.values = rt.read_settings(self, SETTINGS)
        state = self.keep(rt.publisher(self, graph.GRIPPER_STATE))
        controller = CellController(
            feeder_sim(v, rt.NodeLog(self).warning),
            on_state=lambda s: self._publish_state(state, s),
            clock=lambda: float(self.get_clock().now().nanoseconds) * 1e-9,
            real_time_factor=float(v["real_time_factor"]),
        )
        topics = (graph.JOINT_STATES, graph.PART_POSE, graph.CELL_MARKERS)
        world = tuple(self.keep(rt.publisher(self, t)) for t in topics)
        self._cell = _Cell(controller, ThreadPoolExecutor(1), world)
        controller.start()
        part, timeout = initial_part(str(v["initial_part"])), float(v["reset_timeout"])
        placed = controller.reset(part, seed=int(v["seed"]), timeout=timeout)
        on_angle = self.when_active("a jaw angle", self._on_angle)
        on_command = self.when_active("a command", self._on_command)
        on_bad = self.when_active("a bad command", self._on_bad_command)
        self.keep(rt.subscription(self, graph.JAW_ANGLE_CMD, on_angle))
        commands = (graph.GRIPPER_COMMAND, GripperCommand, on_command)
        self.keep(rt.subscribe_documents(self, *commands, on_invalid=on_bad, max_bytes=4096))
        reset = rt.serve_documents(
            self, graph.RESET, SimResetRequest, self._on_reset, max_bytes=1_000_000,
            pointers=RESET_POINTERS, workers=self._cell.resets, introspection=True,
        )  # fmt: skip
        self.keep(reset)
        self.get_logger().info(f"feeder_sim ready: {conv.placement_text(placed)}")

    def activate(self) -> None:
        rates = (float(self.values["state_rate"]), float(self.values["publish_rate"]))
        ticks = (self._tick_state, self._tick_world)
        self._timers = [self.create_timer(1.0 / r, t) for r, t in zip(rates, ticks, strict=True)]

    def deactivate(self) -> None:
        for timer in self._timers:
            self.destroy_timer(timer)
        self._timers = []

    def cleanup(self) -> None:
        cell, self._cell = self._cell, None
        if cell is not None:
            if not cell.controller.stop(timeout=10.0):
                self.get_logger().error("the simulation thread did not stop within 10 s")
            cell.resets.shutdown(wait=True)

    def _publish_state(self, pub: Publisher, state: GripperState) -> None:
        if self.is_active:
            rt.publish_document(pub, state)
            settled = (state.seq, state.phase, state.jaw_angle_target, state.fault)
            if state.phase not in _MOVING and settled != self._settled:
                # the pose an action ended with, right after the state that acknowledges it
                # (a bag then holds the part yaw after every action, for re-simulation)
                self._settled = settled
                self._tick_world()

    # -- commands (only while active: see ManagedNode.when_active) ---------------------------

    def _controller(self, what: str) -> CellController:
        self.require_active(what)
        if self._cell is None:
            raise rt.NotActiveError(f"{what} refused: feeder_sim has no world")
        return self._cell.controller

    def _on_angle(self, msg: Any) -> None:
        self._controller("a jaw angle").jaw_angle(float(msg.data))

    def _on_command(self, command: GripperCommand) -> None:
        self._controller("a command").command(command)

    def _on_bad_command(self, err: ContractError) -> None:
        self.get_logger().warning(f"bad gripper command: {err}")
        self._controller("a bad command").reject(Fault("bad_command", str(err)))

    def _on_reset(self, doc: SimResetRequest) -> SimResetResult:
        controller, v = self._controller("reset"), rt.read_settings(self, SETTINGS)
        placed = controller.reset(
            doc.part,
            yaw=doc.yaw,
            position=doc.position,
            seed=doc.seed,
            settings=physics_settings(v),
            timeout=float(v["reset_timeout"]),
        )
        self.get_logger().info(f"reset: {conv.placement_text(placed)}")
        return SimResetResult(placed.yaw, placed.position, placed.part_name)

    # -- periodic publications ----------------------------------------------------------------

    def _tick_state(self) -> None:
        if self._cell is not None:
            rtf = float(self.get_parameter("real_time_factor").value)
            self._cell.controller.real_time_factor = rtf
            self._cell.controller.publish()

    def _tick_world(self) -> None:
        snap = None if self._cell is None else self._cell.controller.snapshot()
        if self._cell is not None and snap is not None:
            stamp, frame = self.get_clock().now().to_msg(), str(self.values["frame_id"])
            for pub, msg in zip(self._cell.world, conv.world_msgs(snap, stamp, frame), strict=True):
                if msg is not None:
                    pub.publish(msg)


def main(argv: list[str] | None = None) -> int:
    """Run the node until SIGINT/SIGTERM; exit code 0 on a clean stop (a signal at any moment,
    start-up included), 2 for a bad parameter, 1 if it cannot start otherwise (an unreadable
    initial part: configure fails)."""
    return rt.run_node(FeederSimNode, name=graph.SIMULATOR_NODE, args=argv)


if __name__ == "__main__":
    sys.exit(main())
