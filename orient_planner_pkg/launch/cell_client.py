"""An in-process rclpy client of a running cell: readiness, lifecycle, plan, reset, execute,
pose.

It lives in its own rclpy context (:class:`~orient_planner_pkg.runtime.NodeThread`, rclpy's
signal handlers off: the launcher handles SIGINT/SIGTERM itself). Every call is bounded by a
timeout and raises :class:`~orient_planner_pkg.launch.errors.CellCallError`.

Readiness never calls a cell service with a made-up request (the planner's service is
introspected, so a probe would land in every bag as a failed plan request): a node counts as up
when its standard ``/<node>/get_parameters`` service answers (or, for a managed node, its
``get_state``), and a service as ready when a server for it is discovered.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, TypeVar

from rcl_interfaces.srv import GetParameters
from rclpy.parameter import parameter_value_to_python

from orient_msgs_json import (
    Action,
    ContractError,
    Document,
    ExecuteRequest,
    ExecuteResult,
    ExecutionStatus,
    OrientCellError,
    Part,
    PlanRequest,
    PlanResponse,
    SimResetRequest,
    SimResetResult,
    graph,
    qos,
)
from orient_msgs_json.graph import ServiceSpec, node_service
from orient_planner_pkg.launch.errors import CellCallError, NotReadyError
from orient_planner_pkg.ros_conversions import pose_tilt, pose_yaw
from orient_planner_pkg.runtime import (
    LifecycleClient,
    NodeThread,
    ServiceCallError,
    ServiceClient,
    subscribe_documents,
    subscription,
)
from orient_planner_pkg.runtime.carrier import carrier_response_to
from orient_planner_pkg.runtime.lifecycle import ACTIVE
from orient_planner_pkg.runtime.services import wait_future

D = TypeVar("D", bound=Document)
#: how long one parameter request is waited for before it is sent again (s)
PARAMETER_RETRY_S = 1.5


@dataclass(frozen=True)
class PoseSample:
    """A part yaw (rad, world) from ``/part/pose``, its monotonic receive time (s), and its
    tilt (rad; 0: lying flat on its base)."""

    yaw: float
    received_at: float
    tilt: float = 0.0


class CellClient:
    """See the module docstring. Use as a context manager (``close()`` on exit)."""

    def __init__(
        self,
        domain_id: int,
        node_name: str = "orient_cell_client",
        link_timeout: float | None = None,
    ) -> None:
        self.link_timeout = link_timeout
        self._last_state_at: float | None = None
        self._ros = NodeThread(node_name, domain_id=domain_id)
        self.node = self._ros.node
        self._clients: dict[str, ServiceClient] = {}
        self._lifecycle: dict[str, LifecycleClient] = {}
        self._pose_lock = threading.Condition()
        self._pose: PoseSample | None = None
        self._status_callbacks: list[Callable[[ExecutionStatus], None]] = []
        subscription(self.node, graph.PART_POSE, self._on_pose)
        subscription(self.node, graph.GRIPPER_STATE, self._on_gripper_state)
        subscribe_documents(
            self.node, graph.EXECUTION_STATUS, ExecutionStatus, self._on_status, on_invalid=_skip
        )

    def close(self) -> None:
        """Stop spinning, destroy the node, shut the context down (bounded)."""
        self._ros.close()

    def __enter__(self) -> CellClient:
        return self

    def __exit__(self, *_exc: object) -> None:
        self.close()

    # -- subscriptions -----------------------------------------------------------------------

    def _on_pose(self, msg: Any) -> None:
        with self._pose_lock:
            self._pose = PoseSample(pose_yaw(msg), time.monotonic(), pose_tilt(msg))
            self._pose_lock.notify_all()

    def _on_gripper_state(self, _msg: Any) -> None:
        self._last_state_at = time.monotonic()  # a heartbeat of the cell; never parsed here

    @property
    def last_gripper_state_at(self) -> float | None:
        """Monotonic time of the last ``/gripper/state`` message received (None: none yet)."""
        return self._last_state_at

    def _on_status(self, status: ExecutionStatus) -> None:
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
                    raise CellCallError(f"no {graph.PART_POSE.name} message within {timeout:g} s")
                self._pose_lock.wait(remaining)
            return self._pose

    # -- services ----------------------------------------------------------------------------

    def client(self, spec: ServiceSpec) -> ServiceClient:
        """The (cached) client of ``spec``."""
        if spec.name not in self._clients:
            self._clients[spec.name] = ServiceClient(self.node, spec)
        return self._clients[spec.name]

    def call(
        self, spec: ServiceSpec, request: Document, response_type: type[D], timeout: float
    ) -> D:
        """Send ``request`` through the carrier and read a ``response_type`` document.

        Raises:
            CellCallError: unavailable, no answer in time, an ErrorResponse or a bad document.
        """
        try:
            return self.client(spec).call(request, response_type, timeout)
        except ServiceCallError as err:
            raise CellCallError(str(err), code=err.code) from err
        except ContractError as err:
            raise CellCallError(f"{spec.name}: {err.code}: {err}", code=err.code) from err

    def plan(self, part: Part, action: Action | str, timeout: float = 30.0) -> PlanResponse:
        """Ask the planner for a plan (action ``squeeze`` or ``push_grasp``)."""
        request = PlanRequest(part, Action.parse(action))
        return self.call(graph.PLAN, request, PlanResponse, timeout)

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
        return self.call(graph.RESET, request, SimResetResult, timeout)

    def execute(
        self,
        plan: PlanResponse,
        request_id: str | None = None,
        timeout: float = 300.0,
        link_timeout: float | None = None,
    ) -> ExecuteResult:
        """Have the executor run ``plan``; bounded by ``timeout`` s.

        The call ends early when the answer cannot come any more:

        - the executor that took the request is gone from the ROS graph (its
          ``/gripper_executor/status`` publisher dropped; DDS notices a killed process when its
          lease runs out, 20 s here): code ``executor_lost``, even if a restarted executor is
          already up (it knows nothing of this request);
        - with ``link_timeout`` (default: the client's), no ``/gripper/state`` has arrived for
          that long (the gripper publishes it at 10 Hz or so): the cell or the link to it is
          down, and DDS drops a reply whose reader it lost meanwhile: code ``link_lost``.

        Raises:
            CellCallError: unavailable, no answer within ``timeout`` (code ``timeout``),
                ``executor_lost``, ``link_lost``, an ErrorResponse.
        """
        request = ExecuteRequest(plan=plan, request_id=request_id)
        link = self.link_timeout if link_timeout is None else link_timeout
        client = self.client(graph.EXECUTE)
        start = time.monotonic()
        deadline = start + timeout
        wait = timeout if link is None else min(timeout, link)
        if not client.wait_for_service(wait):
            raise CellCallError(
                f"{graph.EXECUTE.name} is not available (waited {wait:g} s)",
                code="service_unavailable",
            )
        executors = self._status_publishers()
        future = client.send(client.request_message(request))
        next_check = start + 1.0
        while not wait_future(future, min(0.2, max(0.0, deadline - time.monotonic()))):
            now = time.monotonic()
            heard = max(start, self._last_state_at or start)
            problem: tuple[str, str] | None = None
            if link is not None and now - heard > link:
                problem = (
                    "link_lost",
                    f"link lost: no {graph.GRIPPER_STATE.name} from the cell for "
                    f"{now - heard:.1f} s (link timeout {link:g} s) while executing; the "
                    "network to the cell or the cell is down",
                )
            elif now >= next_check:
                next_check = now + 1.0
                if executors and not executors & self._status_publishers():
                    problem = (
                        "executor_lost",
                        f"executor lost: the {graph.EXECUTOR_NODE} that took the request left "
                        f"the ROS graph {now - start:.1f} s into the execution",
                    )
            if problem is None and now >= deadline:
                problem = ("timeout", f"did not answer within {timeout:g} s")
            if problem is not None:
                client.forget(future)
                raise CellCallError(f"{graph.EXECUTE.name}: {problem[1]}", code=problem[0])
        try:
            return carrier_response_to(future.result(), ExecuteResult)
        except ContractError as err:
            raise CellCallError(f"{graph.EXECUTE.name}: {err.code}: {err}", code=err.code) from err

    def _status_publishers(self) -> set[bytes]:
        """GIDs of the publishers of ``/gripper_executor/status`` (one per executor)."""
        infos = self.node.get_publishers_info_by_topic(graph.EXECUTION_STATUS.name)
        return {bytes(i.endpoint_gid) for i in infos}

    # -- readiness and lifecycle -------------------------------------------------------------

    def lifecycle(self, node: str) -> LifecycleClient:
        """The (cached) client of ``node``'s lifecycle services."""
        if node not in self._lifecycle:
            self._lifecycle[node] = LifecycleClient(self.node, node)
        return self._lifecycle[node]

    def node_answers(self, node: str, timeout: float) -> bool:
        """True if ``node`` answers its ``get_parameters`` service (so it spins) in time."""
        spec = ServiceSpec(
            node_service(node, "get_parameters"),
            "rcl_interfaces/srv/GetParameters",
            qos.SERVICES_DEFAULT,
        )
        try:
            self.client(spec).call_message(GetParameters.Request(names=[]), timeout)
        except ServiceCallError:
            return False
        return True

    def parameter(self, node: str, name: str, timeout: float = 5.0) -> Any:
        """The value of ``node``'s parameter ``name`` (None if the node has no such parameter
        or it is unset).

        Raises:
            CellCallError: the node did not answer in time.
        """
        spec = ServiceSpec(
            node_service(node, "get_parameters"),
            "rcl_interfaces/srv/GetParameters",
            qos.SERVICES_DEFAULT,
        )
        deadline = time.monotonic() + timeout
        while True:
            # a fresh client's first answer can be lost (rmw_fastrtps drops it while the
            # client's reader is not matched yet: docs/rclpy-7.1.6.md), so it asks again
            left = deadline - time.monotonic()
            try:
                answer = self.client(spec).call_message(
                    GetParameters.Request(names=[name]), max(0.0, min(left, PARAMETER_RETRY_S))
                )
                break
            except ServiceCallError as err:
                if time.monotonic() >= deadline:
                    raise CellCallError(str(err), code=err.code) from err
        if not answer.values:
            return None
        return parameter_value_to_python(answer.values[0])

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
        nodes: Sequence[tuple[str, bool]],
        services: Sequence[str],
        timeout: float,
        abort: Callable[[], None] = lambda: None,
    ) -> float:
        """Wait until every node in ``nodes`` ((name, managed) pairs) answers (a managed one in
        state ``active``) and a server of every one of ``services`` is discovered. ``abort`` is
        called between tries and may raise (e.g. when a child process has died). Returns the
        seconds waited.

        Raises:
            NotReadyError: not all were ready within ``timeout`` s (a managed node that answers
                but is not active is named with its state).
        """
        start = time.monotonic()
        deadline = start + timeout
        for name, managed in nodes:
            while True:
                abort()
                left = min(deadline - time.monotonic(), 1.0)
                if left <= 0:
                    raise NotReadyError(f"{name} is not answering after {timeout:g} s")
                if managed:
                    state = self._state(name, left)
                    if state == ACTIVE:
                        break
                    if state is not None and time.monotonic() + 1.0 > deadline:
                        raise NotReadyError(f"{name} is {state}, not active")
                elif self.node_answers(name, left):
                    break
        for service in services:
            spec = ServiceSpec(service)
            while not self.client(spec).wait_for_service(min(1.0, deadline - time.monotonic())):
                abort()
                if time.monotonic() >= deadline:
                    raise NotReadyError(f"{service} not discovered after {timeout:g} s")
        return time.monotonic() - start

    def _state(self, node: str, timeout: float) -> str | None:
        try:
            return self.lifecycle(node).get_state(timeout)
        except ServiceCallError:
            return None

    def bring_up(
        self,
        node: str,
        reason: Callable[[], str],
        timeout: float,
        abort: Callable[[], None] = lambda: None,
    ) -> None:
        """Drive managed ``node`` from unconfigured (or inactive) to active.

        ``reason`` gives the node's own account of a failed transition (e.g. from its log);
        ``abort`` is called between tries and may raise.

        Raises:
            NotReadyError: the node did not answer in time.
            CellCallError: a transition failed (the node's reason in the message).
        """
        deadline = time.monotonic() + timeout
        while (state := self._state(node, min(1.0, deadline - time.monotonic()))) is None:
            abort()
            if time.monotonic() >= deadline:
                raise NotReadyError(f"{node} is not answering after {timeout:g} s")
        steps = {"unconfigured": ("configure", "activate"), "inactive": ("activate",)}
        for transition in steps.get(state, ()):
            try:
                ok = self.lifecycle(node).change_state(
                    transition, max(0.1, deadline - time.monotonic())
                )
            except OrientCellError as err:
                raise CellCallError(f"{node}: {transition}: {err}") from err
            if not ok:
                raise CellCallError(
                    f"{node} failed to {transition}: {reason()}", code="transition_failed"
                )


def _skip(_err: ContractError) -> None:
    """An unreadable status is not the launcher's business."""
