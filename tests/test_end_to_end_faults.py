"""Faults against the real simulator: the simulator killed mid-plan, and cancel. The executor
must answer with the failing step and reason, within its timeout, and survive both."""

from __future__ import annotations

import json
import signal
import threading
import time
from collections.abc import Iterator
from contextlib import ExitStack, contextmanager
from pathlib import Path
from typing import Any

import pytest
from ros_helpers import NodeProcess, ros_node, wait_for

from orient_planner_pkg import plan

pytestmark = pytest.mark.timeout(120)

EXECUTOR = "orient_planner_pkg.nodes.executor_node"
SIM = "orient_sim_pkg.sim_node"
FOURGON = [(-42.0, -41.0), (48.0, -41.0), (39.0, 25.0), (-34.0, 59.0)]
PART = {"name": "fourgon", "vertices": [list(v) for v in FOURGON], "units": "mm"}
TIMEOUT_S = 2.0


def _plan_doc(action: str) -> dict[str, Any]:
    return {"schema_version": 1, **plan(FOURGON, action=action).to_dict(), "request_id": None}


class _Cell:
    """Client side: execute (async), cancel, reset, status; bounded waits only."""

    def __init__(self, node: Any) -> None:
        from diagnostic_msgs.srv import AddDiagnostics
        from std_msgs.msg import String
        from std_srvs.srv import Trigger

        self.execute = node.create_client(AddDiagnostics, "/gripper_executor/execute")
        self.reset_client = node.create_client(AddDiagnostics, "/feeder_sim/reset")
        self.cancel = node.create_client(Trigger, "/gripper_executor/cancel")
        self.statuses: list[dict[str, Any]] = []
        node.create_subscription(
            String,
            "/gripper_executor/status",
            lambda m: self.statuses.append(json.loads(m.data)),
            100,
        )
        for client in (self.execute, self.cancel, self.reset_client):
            assert client.wait_for_service(timeout_sec=60.0)

    @staticmethod
    def wait(future: Any, timeout: float) -> Any:
        done = threading.Event()
        future.add_done_callback(lambda _f: done.set())
        assert done.wait(timeout), f"no answer within {timeout} s"
        return future.result()

    def reset(self, seed: int, attempts: int = 1) -> None:
        """Reset the simulator; a new simulator may not have matched this client yet, so a
        request can be lost: retried ``attempts`` times, 10 s each."""
        from diagnostic_msgs.srv import AddDiagnostics

        doc = {"schema_version": 1, "part": PART, "seed": seed}
        req = AddDiagnostics.Request(load_namespace=json.dumps(doc))
        for attempt in range(attempts):
            future = self.reset_client.call_async(req)
            done = threading.Event()
            future.add_done_callback(lambda _f, d=done: d.set())
            if done.wait(10.0):
                resp = future.result()
                assert resp.success, resp.message
                return
            self.reset_client.remove_pending_request(future)
            assert attempt + 1 < attempts, "the simulator never answered the reset"

    def start(self, action: str) -> Any:
        from diagnostic_msgs.srv import AddDiagnostics

        doc = {"schema_version": 1, "plan": _plan_doc(action)}
        return self.execute.call_async(AddDiagnostics.Request(load_namespace=json.dumps(doc)))

    def result(self, future: Any, timeout: float = 60.0) -> dict[str, Any]:
        resp = self.wait(future, timeout)
        assert resp.success, resp.message
        return dict(json.loads(resp.message))


@contextmanager
def _executor(domain: int) -> Iterator[NodeProcess]:
    params = [f"command_timeout:={TIMEOUT_S}", f"rotate_timeout:={TIMEOUT_S}"]
    args = ["--ros-args", *(x for p in params for x in ("-p", p))]
    with NodeProcess.module(EXECUTOR, domain, args=args) as proc:
        proc.wait_for_output("gripper_executor ready", 30.0)
        yield proc
        assert proc.stop() == 0, proc.log_path.read_text()


def test_killing_the_simulator_mid_plan_gives_a_timeout_at_that_step_and_the_executor_lives(
    ros_domain: int, tmp_path: Path
) -> None:
    with ExitStack() as stack:
        executor = stack.enter_context(_executor(ros_domain))
        sim = stack.enter_context(NodeProcess.module(SIM, ros_domain))
        node = stack.enter_context(ros_node("fault_client", ros_domain))
        cell = _Cell(node)
        cell.reset(seed=5)
        future = cell.start("push_grasp")
        _wait_for_step(cell, future, 2)
        sim.proc.send_signal(signal.SIGKILL)
        killed_at = time.monotonic()
        step_at_kill = max(s["step"] for s in cell.statuses)
        result = cell.result(future)
        answered_after = time.monotonic() - killed_at
        assert result["ok"] is False
        assert result["reason"] == "timeout", result
        assert result["failed_step"] in (step_at_kill, step_at_kill + 1)
        assert result["message"].startswith(f"failed at step {result['failed_step']}: timeout")
        assert result["steps_done"] == result["failed_step"] - 1
        assert answered_after < TIMEOUT_S + 3.0
        assert executor.proc.poll() is None
        # a new simulator: the same executor runs a whole plan again
        sim2 = stack.enter_context(NodeProcess.module(SIM, ros_domain))
        sim2.wait_for_output("feeder_sim ready", 60.0)
        cell.reset(seed=6, attempts=3)
        again = cell.result(cell.start("squeeze"))
        assert again["ok"] is True, again


def test_cancel_stops_a_plan_on_the_simulator_and_the_next_plan_runs(
    ros_domain: int, tmp_path: Path
) -> None:
    with ExitStack() as stack:
        executor = stack.enter_context(_executor(ros_domain))
        stack.enter_context(NodeProcess.module(SIM, ros_domain))
        node = stack.enter_context(ros_node("cancel_client", ros_domain))
        cell = _Cell(node)
        cell.reset(seed=7)
        future = cell.start("push_grasp")
        _wait_for_step(cell, future, 2)
        resp = cell.wait(cell.cancel.call_async(_trigger()), 10.0)
        assert resp.success
        result = cell.result(future)
        assert result["ok"] is False and result["reason"] == "cancelled", result
        assert 2 <= result["failed_step"] <= 4
        assert any(s["phase"] == "cancelled" for s in cell.statuses)
        cell.reset(seed=8)
        again = cell.result(cell.start("squeeze"))
        assert again["ok"] is True, again
        assert executor.proc.poll() is None


def _trigger() -> Any:
    from std_srvs.srv import Trigger

    return Trigger.Request()


def _wait_for_step(cell: _Cell, future: Any, step: int) -> None:
    """Wait until the executor reports ``step``; fail with its answer if it ended before."""
    wait_for(lambda: future.done() or any(s["step"] >= step for s in cell.statuses), 60.0)
    if future.done():
        pytest.fail(f"the plan ended before step {step}: {future.result().message}")
