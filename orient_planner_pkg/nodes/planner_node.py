"""ROS 2 node ``orient_planner``: the planning core as a service a cell controller can call.

Serves ``/orient_planner/plan`` (carrier: PlanRequest → PlanResponse or ErrorResponse) with
introspection on (contents), so every call also appears on ``…/plan/_service_event``. Publishes
the last plan (latched) on ``/orient_planner/last_plan`` (the answer's own JSON) and that part's
hull on ``/orient_planner/part_outline`` (``PolygonStamped``, metres, frame ``part``).
Parameters: :data:`~.planner_service.SETTINGS`, ``planning_threads``, ``planning_processes`` and
``large_part_vertices``.

Requests are planned on the ``planning_threads`` worker threads of a MultiThreadedExecutor, and
each answer leaves from its worker, so a huge part does not hold up small ones. An outline of more
than ``large_part_vertices`` vertices is planned in one of ``planning_processes`` worker
processes instead (:mod:`.plan_workers`): threads share one interpreter lock, and a long plan on
a thread would slow every small request beside it. The log line and
the two publications of a request are made by a reporter thread after its answer (rclpy's logger
inspects the caller's frame, and publishing takes time; neither should delay the answer).
"""

from __future__ import annotations

import sys
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import replace

from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter

from orient_msgs_json import ACTIONS, ErrorResponse, PlanRequest, PlanResponse, graph
from orient_planner_pkg.nodes.plan_workers import PlanWorkers
from orient_planner_pkg.nodes.planner_service import (
    CORE_FIELD_POINTERS,
    LARGE_PART,
    PROCESSES,
    SETTINGS,
    THREADS,
    WARM_UP,
    PlannerSettings,
    answer,
    log_line,
)
from orient_planner_pkg.ros_conversions import hull_outline_msg
from orient_planner_pkg.runtime import (
    Outcome,
    declare_settings,
    latch_settings,
    publisher,
    read_settings,
    run_node,
    serve_documents,
    settings_as,
)
from orient_planner_pkg.runtime.carrier import string_msg


class PlannerNode(Node):
    """The ``orient_planner`` node (see the module docstring)."""

    def __init__(self) -> None:
        super().__init__(graph.PLANNER_NODE)
        self.settings = settings_as(PlannerSettings, declare_settings(self, SETTINGS))
        fixed = declare_settings(self, [THREADS, PROCESSES, LARGE_PART])
        self.threads = int(fixed["planning_threads"])
        self.large_part = int(fixed["large_part_vertices"])
        self._workers = PlanWorkers(int(fixed["planning_processes"]))
        self.add_post_set_parameters_callback(self._reread)
        latch_settings(self)
        self._reporter = ThreadPoolExecutor(1, thread_name_prefix="orient_planner-report")
        self._last_plan = publisher(self, graph.LAST_PLAN)
        self._outline = publisher(self, graph.PART_OUTLINE)
        for action in ACTIONS:
            warm = replace(self.settings, default_action=action)
            PlanResponse.from_json(answer(PlanRequest.from_json(WARM_UP), warm).to_json())
            if self._workers.processes:
                # start the worker now, without waiting for it: a spawned interpreter takes a
                # second or more to import, and the service should not wait for that
                self._workers.submit(PlanRequest.from_json(WARM_UP), warm)
        serve_documents(
            self,
            graph.PLAN,
            PlanRequest,
            self._handle,
            max_bytes=lambda: self.settings.max_request_bytes,
            pointers=CORE_FIELD_POINTERS,
            introspection=True,
            observe=self._observe,
        )
        shown = ", ".join(f"{k}={v}" for k, v in vars(self.settings).items())
        self.get_logger().info(
            f"serving {graph.PLAN.name} ({self.threads} planning threads, "
            f"{self._workers.processes} worker processes for outlines of more than "
            f"{self.large_part} vertices, {shown})"
        )

    def _handle(self, request: PlanRequest) -> PlanResponse | Future[PlanResponse | ErrorResponse]:
        settings = self.settings  # one read: the whole request sees the same settings
        if self._workers.processes and len(request.part.vertices) > self.large_part:
            return self._workers.submit(request, settings)
        return answer(request, settings)

    def _reread(self, _params: list[Parameter]) -> None:
        # one reference swap: a request sees the old settings or the new, never a mix
        self.settings = settings_as(PlannerSettings, read_settings(self, SETTINGS))

    def _observe(self, outcome: Outcome[PlanRequest]) -> None:
        self._reporter.submit(self._report, outcome)

    def _report(self, outcome: Outcome[PlanRequest]) -> None:
        """Log the request's line and publish a successful plan; never raises."""
        try:
            line = log_line(outcome, self.settings.default_action)
            doc, request = outcome.answer, outcome.request
            if not isinstance(doc, PlanResponse) or request is None:
                self.get_logger().warning(line)
                return
            self.get_logger().info(line)
            self._last_plan.publish(string_msg(outcome.text))
            stamp = self.get_clock().now().to_msg()
            self._outline.publish(hull_outline_msg(doc.plan, request.part.metres_per_unit, stamp))
        except Exception as err:  # publishing during shutdown must not break anything
            self.get_logger().error(f"could not publish or log: {type(err).__name__}: {err}")

    def close(self) -> int:
        """Finish the queued log lines and publications (run_node has waited for the plans in
        progress)."""
        self._workers.close()
        self._reporter.shutdown(wait=True)
        return 0


def main(args: list[str] | None = None) -> int:
    """Run the node until SIGINT or SIGTERM; exit code 0, 2 for a bad parameter at start-up
    (see :func:`~orient_planner_pkg.runtime.run_node`)."""
    return run_node(
        PlannerNode,
        name=graph.PLANNER_NODE,
        args=args,
        executor_factory=lambda node: MultiThreadedExecutor(num_threads=node.threads),
    )


if __name__ == "__main__":
    sys.exit(main())
