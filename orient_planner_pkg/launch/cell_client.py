"""An in-process rclpy client of a running cell: readiness probe, plan, reset, execute, pose.

It lives in its own rclpy Context with rclpy's signal handlers off (the launcher handles
SIGINT/SIGTERM itself), spun by a SingleThreadedExecutor in a daemon thread. Every call is
bounded by a timeout and raises :class:`~orient_planner_pkg.launch.errors.CellCallError`.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, TypeVar

import rclpy
from diagnostic_msgs.srv import AddDiagnostics
from geometry_msgs.msg import PoseStamped
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions
from std_msgs.msg import String

from orient_msgs_json import (
    ContractError,
    Document,
    ExecuteRequest,
    ExecuteResult,
    ExecutionStatus,
    Part,
    PlanRequest,
    PlanResponse,
    SimResetRequest,
    SimResetResult,
)
from orient_msgs_json.carrier import carrier_response_to, from_string_msg, request_to_carrier
from orient_planner_pkg.launch.errors import CellCallError, NotReadyError
from orient_planner_pkg.ros_conversions import pose_yaw

PLAN_SERVICE = "/orient_planner/plan"
EXECUTE_SERVICE = "/gripper_executor/execute"
RESET_SERVICE = "/feeder_sim/reset"
POSE_TOPIC = "/part/pose"
STATUS_TOPIC = "/gripper_executor/status"

D = TypeVar("D", bound=Document)

_SENSOR_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=10,
    reliability=ReliabilityPolicy.BEST_AVAILABLE,
    durability=DurabilityPolicy.VOLATILE,
)


@dataclass(frozen=True)
class PoseSample:
    """A part yaw (rad, world) from ``/part/pose`` and its monotonic receive time (s)."""

    yaw: float
    received_at: float


class CellClient:
    """See the module docstring. Use as a context manager (``close()`` on exit)."""

    def __init__(self, domain_id: int, node_name: str = "orient_cell_client") -> None:
        self._context = Context()
        rclpy.init(
            context=self._context,
            domain_id=domain_id,
            signal_handler_options=SignalHandlerOptions.NO,
        )
        self.node = rclpy.create_node(node_name, context=self._context)
        self._clients: dict[str, Any] = {}
        self._pose_lock = threading.Condition()
        self._pose: PoseSample | None = None
        self.node.create_subscription(PoseStamped, POSE_TOPIC, self._on_pose, _SENSOR_QOS)
        self._status_callbacks: list[Callable[[ExecutionStatus], None]] = []
        self.node.create_subscription(String, STATUS_TOPIC, self._on_status, 50)
        self._executor = SingleThreadedExecutor(context=self._context)
        self._executor.add_node(self.node)
        self._thread = threading.Thread(target=self._spin, name="cell-client-spin", daemon=True)
        self._thread.start()

    def _spin(self) -> None:
        try:
            self._executor.spin()
        except Exception:  # context shut down under us while closing
            if self._context.ok():
                raise

    def close(self) -> None:
        """Stop spinning, join the thread (bounded), destroy the node, shut the context down."""
        self._executor.shutdown(timeout_sec=5.0)
        self._thread.join(10.0)
        self.node.destroy_node()
        self._context.try_shutdown()

    def __enter__(self) -> CellClient:
        return self

    def __exit__(self, *_exc: object) -> None:
        self.close()

    # -- subscriptions -----------------------------------------------------------------------

    def _on_pose(self, msg: PoseStamped) -> None:
        with self._pose_lock:
            self._pose = PoseSample(pose_yaw(msg), time.monotonic())
            self._pose_lock.notify_all()

    def _on_status(self, msg: String) -> None:
        try:
            status = from_string_msg(msg, ExecutionStatus)
        except ContractError:
            return
        for callback in list(self._status_callbacks):
            callback(status)

    def on_status(self, callback: Callable[[ExecutionStatus], None]) -> None:
        """Call ``callback`` (from the spin thread) with every ExecutionStatus."""
        self._status_callbacks.append(callback)

    def pose_after(self, since: float, timeout: float) -> PoseSample:
        """The first ``/part/pose`` sample received after monotonic time ``since``.

        Raises:
            CellCallError: none arrived within ``timeout`` s.
        """
        deadline = time.monotonic() + timeout
        with self._pose_lock:
            while self._pose is None or self._pose.received_at <= since:
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    raise CellCallError(f"no {POSE_TOPIC} message within {timeout:g} s")
                self._pose_lock.wait(remaining)
            return self._pose

    # -- services ----------------------------------------------------------------------------

    def _client(self, service: str) -> Any:
        if service not in self._clients:
            self._clients[service] = self.node.create_client(AddDiagnostics, service)
        return self._clients[service]

    def _call_raw(self, service: str, payload: Any, timeout: float) -> Any:
        client = self._client(service)
        deadline = time.monotonic() + timeout
        if not client.wait_for_service(timeout_sec=timeout):
            raise CellCallError(f"{service} is not available (waited {timeout:g} s)")
        future = client.call_async(payload)
        done = threading.Event()
        future.add_done_callback(lambda _f: done.set())
        if not done.wait(max(0.0, deadline - time.monotonic())):
            client.remove_pending_request(future)
            raise CellCallError(f"{service} did not answer within {timeout:g} s")
        return future.result()

    def call(self, service: str, request: Document, response_type: type[D], timeout: float) -> D:
        """Send ``request`` through the carrier and read a ``response_type`` document.

        Raises:
            CellCallError: unavailable, no answer in time, an ErrorResponse or a bad document.
        """
        response = self._call_raw(service, request_to_carrier(request), timeout)
        try:
            return carrier_response_to(response, response_type)
        except ContractError as err:
            raise CellCallError(f"{service}: {err.code}: {err}") from err

    def plan(self, part: Part, action: str, timeout: float = 30.0) -> PlanResponse:
        """Ask the planner for a plan (action ``squeeze`` or ``push_grasp``)."""
        request = PlanRequest.from_dict(
            {"schema_version": 1, "part": part.to_dict(), "action": action}
        )
        return self.call(PLAN_SERVICE, request, PlanResponse, timeout)

    def reset(
        self,
        part: Part,
        *,
        seed: int | None = None,
        yaw: float | None = None,
        position: tuple[float, float] | None = None,
        timeout: float = 30.0,
    ) -> SimResetResult:
        """Place the part in the simulator (missing yaw/position: random from ``seed``)."""
        request = SimResetRequest(part=part, yaw=yaw, position=position, seed=seed)
        return self.call(RESET_SERVICE, request, SimResetResult, timeout)

    def execute(
        self, plan: PlanResponse, request_id: str | None = None, timeout: float = 300.0
    ) -> ExecuteResult:
        """Have the executor run ``plan``; bounded by ``timeout`` s."""
        request = ExecuteRequest(plan=plan, request_id=request_id)
        return self.call(EXECUTE_SERVICE, request, ExecuteResult, timeout)

    # -- readiness ---------------------------------------------------------------------------

    def discover(self, services: Sequence[str], timeout: float) -> set[str]:
        """Which of ``services`` the ROS graph shows (servers discovered), polled for up to
        ``timeout`` s or until all are seen. Discovery on one machine takes about 2 s here."""
        deadline = time.monotonic() + timeout
        wanted = set(services)
        while True:
            seen = {name for name, _types in self.node.get_service_names_and_types()}
            found = wanted & seen
            if found == wanted or time.monotonic() >= deadline:
                return found
            time.sleep(0.05)

    def wait_ready(
        self,
        services: Sequence[str],
        timeout: float,
        abort: Callable[[], None] = lambda: None,
    ) -> float:
        """Wait until every carrier service answers a probe (an empty request: any answer,
        an ErrorResponse included, counts). ``abort`` is called between tries and may raise
        (e.g. when a child process has died). Returns the seconds waited.

        Raises:
            NotReadyError: not all answered within ``timeout`` s.
        """
        start = time.monotonic()
        deadline = start + timeout
        pending = list(services)
        while pending:
            abort()
            service = pending[0]
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                raise NotReadyError(f"not answering after {timeout:g} s: {', '.join(pending)}")
            try:
                self._call_raw(
                    service, AddDiagnostics.Request(load_namespace="{}"), min(remaining, 1.0)
                )
            except CellCallError:
                continue
            pending.pop(0)
        return time.monotonic() - start
