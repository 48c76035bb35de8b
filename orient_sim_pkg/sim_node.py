"""``feeder_sim``: the simulated feeder cell (fake hardware) as a ROS 2 node.

A pybullet world (DIRECT mode; parameter ``gui`` opens the GUI where a display exists) with a
table, the part as a prism extruded from its convex hull, and a parallel-jaw gripper whose two
long jaws sit on a *floating mount*: the first jaw to touch the part stops while the other
comes on, and once both touch their carriage slides freely along the closing axis and both press
with the same force, so the first jaw to touch does not push the part (assumption 7 of the seed
paper). See
``orient_sim_pkg.physics.world`` and ``…physics.actions`` for the mechanics.

Topics (lengths m, angles rad, world frame ``frame_id``; CONVENTIONS.md):

- subscribes ``/gripper/jaw_angle_cmd`` (std_msgs/Float64) and ``/gripper/command``
  (std_msgs/String, GripperCommand JSON), both reliable, depth 10;
- publishes ``/gripper/state`` (String, GripperState JSON; reliable, volatile, depth 10) on
  every change and at ``state_rate``; ``/gripper/joint_states`` (sensor_msgs/JointState:
  gripper_yaw, gripper_push, gripper_float, jaw_a, jaw_b), ``/part/pose``
  (geometry_msgs/PoseStamped of the part frame: world = R(φ)·v + p) and ``/cell/markers``
  (visualization_msgs/MarkerArray: part outline, both jaws) at ``publish_rate``, reliable,
  depth 10;
- serves ``/feeder_sim/reset`` (carrier diagnostic_msgs/srv/AddDiagnostics): SimResetRequest →
  SimResetResult (or ErrorResponse, ``success=false``).

Behaviour (the GripperCommand/GripperState contract):

- After start (and after every reset) the part lies between the open jaws, phase ``idle``,
  ``seq`` 0, jaw angle 0. At start the part is ``initial_part`` (a part document as JSON text or
  a file path; empty: the seed paper's 4-gon) at a yaw and position drawn from ``seed``.
- A jaw angle while the jaws are open and the gripper is not pushed (phase ``idle``/``open``):
  ``rotating``, then back to ``idle``/``open`` with ``jaw_angle`` = ``jaw_angle_target`` = the
  angle, unwrapped, exactly. The same angle again while turning to it or once there is a
  repeat: no action, no fault.
- ``close`` → ``closing`` → ``closed``: the floating-mount squeeze, done when both jaws touch
  the part and it is still. ``open`` → ``opening`` → ``open``: jaws open to the episode's open
  gap, then the wrist moves onto the jaws' midpoint (push and float back to 0, jaws and part
  unmoved). ``push`` → ``pushing`` → ``pushed``: the open gripper translates by
  ``push_distance`` (default: the half open gap plus ``push_diameters`` − 1 part diameters)
  along (−sin α, cos α), so the
  jaw on the (sin α, −cos α) side pushes the part. ``retract`` → ``retracting`` →
  ``retracted``: back by the pushed distance, jaws as they are. Push-grasp = push, close,
  retract, open. Each completed command is acknowledged by ``seq``. Accepted phases per op:
  close/open/retract in idle, open, pushed, closed, retracted; push in idle, open.
- Faults → phase ``fault`` with ``fault`` = ``"<code>: <reason>"``, sticky until a reset, no
  acknowledgement: the part tipped over (``part_tipped``) or left the jaws
  (``part_left_jaws``), the jaws closed on nothing (``nothing_between_jaws``), a jaw hit the part
  while rotating (``jaw_hit_part``), an action not done in ``action_timeout`` simulated seconds
  (``timeout``), a command or angle while another action runs (``busy``; the running action is
  aborted), a seq not greater than the last since the reset (``out_of_order``), an op or angle
  not allowed in the phase or before any part is loaded (``not_allowed``), an unreadable
  command or a non-finite angle (``bad_command``).
- ``gap`` is the distance between the jaw faces; pybullet's collision margins make a squeezed
  gap read about 2 mm more than the part's width. The open gap (set at each reset) is, per
  side, the centre of mass's distance from the wrist + 2.5 part radii + ``jaw_clearance``.
- Physics runs only while an action runs, as fast as the machine allows; ``real_time_factor``
  r > 0 paces it at r × real time (read at every state tick). The physical parameters (ranges
  in their descriptors) take effect at the next reset.
- SIGINT/SIGTERM: the running action is aborted, pybullet disconnected, exit code 0.
"""

from __future__ import annotations

import math
import os
import signal
import sys
import threading
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import rclpy
from diagnostic_msgs.srv import AddDiagnostics  # type: ignore[import-untyped]
from geometry_msgs.msg import PoseStamped  # type: ignore[import-untyped]
from rcl_interfaces.msg import (  # type: ignore[import-untyped]
    FloatingPointRange,
    IntegerRange,
    ParameterDescriptor,
    ParameterType,
)
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions
from rclpy.utilities import try_shutdown
from sensor_msgs.msg import JointState  # type: ignore[import-untyped]
from std_msgs.msg import Float64, String  # type: ignore[import-untyped]
from visualization_msgs.msg import MarkerArray  # type: ignore[import-untyped]

from orient_msgs_json import ContractError, GripperState, Part

from . import ros_conversions as conv
from .backend import Fault
from .controller import CellController
from .errors import SimError
from .physics.feeder import FeederSim
from .physics.settings import PARAMETERS, SimSettings

NODE_NAME = "feeder_sim"
DEFAULT_PART: dict[str, Any] = {
    "name": "4-gon",
    "vertices": [[-42, -41], [48, -41], [39, 25], [-34, 59]],
    "units": "mm",
}
RELIABLE = QoSProfile(  # type: ignore[no-untyped-call]
    depth=10,
    history=HistoryPolicy.KEEP_LAST,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.VOLATILE,
)


def _float_param(name: str, value: float, low: float, high: float, doc: str) -> Any:
    return (
        name,
        float(value),
        ParameterDescriptor(
            name=name,
            type=ParameterType.PARAMETER_DOUBLE,
            description=doc,
            floating_point_range=[FloatingPointRange(from_value=low, to_value=high, step=0.0)],
        ),
    )


def _int_param(name: str, value: int, low: int, high: int, doc: str) -> Any:
    return (
        name,
        int(value),
        ParameterDescriptor(
            name=name,
            type=ParameterType.PARAMETER_INTEGER,
            description=doc,
            integer_range=[IntegerRange(from_value=low, to_value=high, step=1)],
        ),
    )


def _fixed_param(name: str, value: Any, kind: int, doc: str) -> Any:
    return (name, value, ParameterDescriptor(name=name, type=kind, description=doc, read_only=True))


def _read_only(param: Any) -> Any:
    param[2].read_only = True
    return param


def load_part(text: str) -> Part:
    """A part document from JSON text or a file path (empty: the 4-gon); raises ContractError
    or OSError."""
    if not text.strip():
        return Part.from_dict(DEFAULT_PART)
    if text.lstrip().startswith("{"):
        return Part.from_json(text)
    return Part.from_json(Path(text).read_text(encoding="utf-8"))


class FeederSimNode(Node):
    """The node; see the module docstring. Raises SimError/ContractError from the constructor
    if the initial part cannot be placed."""

    def __init__(self) -> None:
        super().__init__(NODE_NAME)
        self._log = self.get_logger()  # type: ignore[no-untyped-call]
        params = [
            _float_param(s.name, s.default, s.low, s.high, f"{s.doc} [{s.unit}]")
            if s.kind == "float"
            else _int_param(s.name, int(s.default), int(s.low), int(s.high), s.doc)
            for s in PARAMETERS
        ]
        params += [
            _float_param("real_time_factor", 0.0, 0.0, 100.0, "0: as fast as possible"),
            _read_only(_float_param("publish_rate", 20.0, 0.5, 200.0, "pose/markers/joints [Hz]")),
            _read_only(_float_param("state_rate", 10.0, 0.5, 100.0, "/gripper/state [Hz]")),
            _float_param("reset_timeout", 30.0, 1.0, 600.0, "reset service wait [s]"),
            _int_param("seed", 0, 0, 2**31 - 1, "random placement of the initial part"),
            _fixed_param("gui", False, ParameterType.PARAMETER_BOOL, "open the pybullet GUI"),
            _fixed_param("frame_id", "world", ParameterType.PARAMETER_STRING, "world frame"),
            _fixed_param(
                "initial_part", "", ParameterType.PARAMETER_STRING, "part JSON or file; '' 4-gon"
            ),
        ]
        self.declare_parameters("", params)
        self._frame_id = str(self.get_parameter("frame_id").value)
        self._alive = threading.Event()
        self._alive.set()
        self._state_pub = self.create_publisher(String, "/gripper/state", RELIABLE)
        self._joint_pub = self.create_publisher(JointState, "/gripper/joint_states", RELIABLE)
        self._pose_pub = self.create_publisher(PoseStamped, "/part/pose", RELIABLE)
        self._marker_pub = self.create_publisher(MarkerArray, "/cell/markers", RELIABLE)
        gui = bool(self.get_parameter("gui").value)
        if gui and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
            self._log.warning("gui:=true but there is no display; running pybullet DIRECT")
            gui = False
        sim = FeederSim(self._settings(), gui=gui)
        self._controller = CellController(
            sim,
            on_state=self._publish_state,
            clock=self._now,
            real_time_factor=float(self.get_parameter("real_time_factor").value),
        )
        self._controller.start()
        try:
            part = load_part(str(self.get_parameter("initial_part").value))
            placement = self._controller.reset(
                part, seed=int(self.get_parameter("seed").value), timeout=self._reset_timeout()
            )
        except BaseException:
            self._controller.stop(timeout=10.0)
            raise
        self.create_subscription(Float64, "/gripper/jaw_angle_cmd", self._on_angle, RELIABLE)
        self.create_subscription(String, "/gripper/command", self._on_command, RELIABLE)
        self.create_service(AddDiagnostics, "/feeder_sim/reset", self._on_reset)
        self.create_timer(1.0 / float(self.get_parameter("state_rate").value), self._tick_state)
        self.create_timer(1.0 / float(self.get_parameter("publish_rate").value), self._tick_world)
        self._log.info(
            f"feeder_sim ready: part {placement.part_name!r} at yaw {placement.yaw:.4f} rad, "
            f"position ({placement.position[0]:.4f}, {placement.position[1]:.4f}) m"
        )

    # --------------------------------------------------------------- helpers
    def _now(self) -> float:
        return float(self.get_clock().now().nanoseconds) * 1e-9

    def _settings(self) -> SimSettings:
        values = {s.name: self.get_parameter(s.name).value for s in PARAMETERS}
        return SimSettings.from_mapping(values)

    def _reset_timeout(self) -> float:
        return float(self.get_parameter("reset_timeout").value)

    def _publish_state(self, state: GripperState) -> None:
        if self._alive.is_set():
            self._state_pub.publish(conv.state_msg(state))

    # ------------------------------------------------------------- callbacks
    def _on_angle(self, msg: Any) -> None:
        self._controller.jaw_angle(float(msg.data))

    def _on_command(self, msg: Any) -> None:
        try:
            command = conv.command_from_msg(msg)
        except ContractError as err:
            self._log.warning(f"bad gripper command: {err}")
            self._controller.reject(Fault("bad_command", str(err)))
            return
        self._controller.command(command)

    def _on_reset(self, request: Any, response: Any) -> Any:
        try:
            doc = conv.reset_request_from_carrier(request)
            placement = self._controller.reset(
                doc.part,
                yaw=doc.yaw,
                position=doc.position,
                seed=doc.seed,
                settings=self._settings(),
                timeout=self._reset_timeout(),
            )
        except (ContractError, SimError) as err:
            self._log.warning(f"reset refused: {err}")
            return conv.fill_reset_error(response, err)
        self._log.info(
            f"reset: {placement.part_name!r} at yaw {placement.yaw:.4f} rad, "
            f"position ({placement.position[0]:.4f}, {placement.position[1]:.4f}) m"
        )
        return conv.fill_reset_result(response, placement)

    def _tick_state(self) -> None:
        rtf = float(self.get_parameter("real_time_factor").value)
        if math.isfinite(rtf):
            self._controller.real_time_factor = rtf
        self._controller.publish()

    def _tick_world(self) -> None:
        snap = self._controller.snapshot()
        if snap is None:
            return
        stamp = self.get_clock().now().to_msg()
        self._joint_pub.publish(conv.joint_state_msg(snap, stamp))
        pose = conv.part_pose_msg(snap, stamp, self._frame_id)
        if pose is not None:
            self._pose_pub.publish(pose)
        self._marker_pub.publish(conv.markers_msg(snap, stamp, self._frame_id))

    def shutdown(self) -> None:
        """Stop publishing, abort the running action and disconnect pybullet."""
        self._alive.clear()
        if not self._controller.stop(timeout=10.0):
            self._log.error("the simulation thread did not stop within 10 s")


def main(argv: Sequence[str] | None = None) -> int:
    """Run the node until SIGINT/SIGTERM; exit code 0 on a clean stop (a signal at any moment,
    start-up included), 1 if it cannot start (bad parameter, unreadable initial part, rcl
    failure).

    rclpy's signal handlers are not installed (``SignalHandlerOptions.NO``): with them a
    SIGTERM could shut the context down under the spinning executor, which then raised
    ``RCLError: failed to initialize wait set`` (exit 1). Python's handlers only set an event;
    the executor spins in a thread; the main thread waits for the event, then shuts the
    executor down, joins the spinning thread, stops the simulation, destroys the node and
    shuts the context down, in that order.
    """
    stop = threading.Event()

    def on_signal(_signum: int, _frame: object) -> None:
        stop.set()

    previous = {sig: signal.signal(sig, on_signal) for sig in (signal.SIGINT, signal.SIGTERM)}
    node: FeederSimNode | None = None
    executor: SingleThreadedExecutor | None = None
    spinner: threading.Thread | None = None
    code = 0
    try:
        rclpy.init(
            args=list(argv) if argv is not None else None,
            signal_handler_options=SignalHandlerOptions.NO,
        )
        node = FeederSimNode()
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        spinner = threading.Thread(target=_spin, args=(executor, stop), name="feeder_sim-spin")
        spinner.start()
        while not stop.wait(1.0):
            pass
    except Exception as err:  # the process boundary: report why it could not start
        if not stop.is_set():
            print(f"feeder_sim: cannot start: {type(err).__name__}: {err}", file=sys.stderr)
            code = 1
    finally:
        if executor is not None:
            executor.shutdown(timeout_sec=10.0)
        if spinner is not None:
            spinner.join(15.0)
        if node is not None:
            node.shutdown()
            node.destroy_node()  # type: ignore[no-untyped-call]
        try_shutdown()
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    return code


def _spin(executor: SingleThreadedExecutor, stop: threading.Event) -> None:
    """Spin until the executor is shut down; if spinning ends any other way, stop the node."""
    try:
        executor.spin()
    except ExternalShutdownException:
        pass
    except Exception as err:  # a callback that raised: say so, then stop like on a signal
        print(f"feeder_sim: the executor stopped: {type(err).__name__}: {err}", file=sys.stderr)
    finally:
        stop.set()


if __name__ == "__main__":
    sys.exit(main())
