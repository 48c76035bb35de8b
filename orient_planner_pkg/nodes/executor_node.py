"""ROS 2 managed node ``gripper_executor``: executes plans on the gripper, sensorless.

Serves ``/gripper_executor/execute`` (carrier: ExecuteRequest → ExecuteResult, or
ErrorResponse for a bad, concurrent (``busy``) or refused (``not_active``) request) and
``/gripper_executor/cancel`` (``std_srvs/srv/Trigger``); publishes ExecutionStatus on
``/gripper_executor/status``. Talks to the gripper only through its topics
(:mod:`.gripper_port`). A request that holds a part is first sent to ``/orient_planner/plan``.

Lifecycle (``rclpy.lifecycle``): configure creates the gripper port, the planner client, the
services and the execution thread; activate accepts executions; deactivate refuses new ones
and cancels the one running (it stops before its next command); cleanup frees everything.
The plan runs on the execution thread, so no executor thread waits for a whole plan.
"""

from __future__ import annotations

import sys
import threading
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass
from typing import Any

from rclpy.publisher import Publisher

from orient_msgs_json import ExecuteRequest, ExecuteResult, OrientCellError, PlanResponse, graph
from orient_planner_pkg.execution.job import Job, execute
from orient_planner_pkg.execution.runner import CancelToken, PlanRunner
from orient_planner_pkg.nodes.executor_settings import (
    MAX_REQUEST_BYTES,
    SETTINGS,
    execution_settings,
)
from orient_planner_pkg.nodes.gripper_port import RosGripperPort
from orient_planner_pkg.runtime import (
    ManagedNode,
    ServiceClient,
    declare_settings,
    latch_settings,
    publish_document,
    publisher,
    read_settings,
    run_node,
    serve_documents,
    serve_messages,
)
from orient_planner_pkg.runtime.log import NodeLog


@dataclass(frozen=True)
class _Wiring:
    """What configure builds (the entities are kept by the node and go after cleanup)."""

    runner: PlanRunner
    status: Publisher
    planner: ServiceClient
    worker: ThreadPoolExecutor


class ExecutorNode(ManagedNode):
    """The ``gripper_executor`` node (see the module docstring)."""

    def __init__(self) -> None:
        super().__init__(graph.EXECUTOR_NODE)
        declare_settings(self, SETTINGS)
        latch_settings(self)
        self._cancel = CancelToken()
        self._busy = threading.Lock()
        self._wiring: _Wiring | None = None

    def configure(self) -> None:
        execution_settings(read_settings(self, SETTINGS))  # refuse a bad value now
        port = self.keep(RosGripperPort(self))
        self._wiring = _Wiring(
            PlanRunner(port),
            self.keep(publisher(self, graph.EXECUTION_STATUS)),
            self.keep(ServiceClient(self, graph.PLAN)),
            ThreadPoolExecutor(1, thread_name_prefix="gripper_executor-run"),
        )
        execute = (graph.EXECUTE, ExecuteRequest, self._on_execute)
        self.keep(serve_documents(self, *execute, max_bytes=MAX_REQUEST_BYTES, introspection=True))
        self.keep(serve_messages(self, graph.CANCEL, self._on_cancel))
        self.get_logger().info("gripper_executor ready")

    def deactivate(self) -> None:
        self._cancel.cancel()  # the running plan stops before its next command

    def cleanup(self) -> None:
        wiring, self._wiring = self._wiring, None
        self._cancel.cancel()
        if wiring is not None:
            wiring.worker.shutdown(wait=True)

    # -- services (on the executor's thread; nothing here waits) ----------------------------

    def _on_execute(self, request: ExecuteRequest) -> Future[ExecuteResult]:
        self.require_active("execute")
        wiring = self._wiring
        if wiring is None or not self._busy.acquire(blocking=False):
            raise OrientCellError("an execution is already in progress", code="busy")
        self._cancel.reset()
        try:
            return wiring.worker.submit(self._execute, request, wiring)
        except BaseException:
            self._busy.release()
            raise

    def _on_cancel(self, _req: Any, resp: Any) -> Any:
        resp.success = self._busy.locked()
        if resp.success:
            self._cancel.cancel()
            resp.message = "cancel requested; stopping before the next command"
        else:
            resp.message = "no execution in progress"
        return resp

    # -- the execution thread ---------------------------------------------------------------

    def _execute(self, request: ExecuteRequest, wiring: _Wiring) -> ExecuteResult:
        try:
            timeout = float(self.get_parameter("planner_timeout").value)
            log = NodeLog(self)
            job = Job(
                wiring.runner,
                execution_settings(read_settings(self, SETTINGS)),
                self._cancel,
                plan_for=lambda r: wiring.planner.call(r, PlanResponse, timeout),
                publish=lambda doc: publish_document(wiring.status, doc),
                info=log.info,
                warn=log.warning,
            )
            return execute(request, job)
        finally:
            self._busy.release()

    # -- process shutdown (run_node) ---------------------------------------------------------

    def begin_stop(self) -> None:
        """Ask a running execution to stop at its next command boundary."""
        self._cancel.cancel()

    def busy(self) -> bool:
        """True while an execution runs."""
        return self._busy.locked()


def main(args: list[str] | None = None) -> int:
    """Run the node until SIGINT/SIGTERM; exit code 0, 2 for a bad parameter, 1 if it could
    not start otherwise (see :func:`~orient_planner_pkg.runtime.run_node`)."""
    return run_node(ExecutorNode, name=graph.EXECUTOR_NODE, args=args)


if __name__ == "__main__":
    sys.exit(main())
