"""A supervised cell (``orient-cell up`` as a real process) for fault injection: its children's
pids from the state file, the gripper's phase from ``/gripper/state``, bounded calls.

Used by ``tests/test_fault_injection.py`` (a representative matrix) and ``bench/faults.py``
(every node in every phase). The simulator runs paced to real time with slow jaws, so each
gripper phase lasts long enough (≥ 0.3 s) to be seen on ``/gripper/state`` and hit.
"""

from __future__ import annotations

import json
import os
import signal
import sys
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ros_helpers import NodeProcess, next_domain_id, wait_for

from orient_msgs_json import GripperState, graph
from orient_planner_pkg.launch.cell import use_cell_environment
from orient_planner_pkg.launch.cell_client import CellClient
from orient_planner_pkg.launch.supervision import STATE_FILE, read_state
from orient_planner_pkg.parts import resolve_part
from orient_planner_pkg.runtime import subscribe_documents

NODES = ("planner", "executor", "feeder_sim", "recorder")
PHASES = ("idle", "rotating", "closing", "pushing", "retracting")
#: the executor's waits in this cell (s): a lost gripper is reported within this (+ slack)
COMMAND_TIMEOUT_S = 4.0
#: the cell's nodes with (ROS node name, managed)
READY_NODES = (
    (graph.PLANNER_NODE, False),
    (graph.EXECUTOR_NODE, True),
    (graph.SIMULATOR_NODE, True),
)
SERVICES = (graph.PLAN.name, graph.EXECUTE.name, graph.RESET.name)

PARAMS = f"""
gripper_executor:
  ros__parameters:
    command_timeout: {COMMAND_TIMEOUT_S}
    rotate_timeout: {COMMAND_TIMEOUT_S}
    state_timeout: {COMMAND_TIMEOUT_S}
feeder_sim:
  ros__parameters:
    real_time_factor: 3.0
    state_rate: 50.0
cell_recorder:
  ros__parameters:
    flush_period_s: 0.5
"""


@dataclass(frozen=True)
class FaultOutcome:
    """What one injected fault did: the execution's answer (``result``: the ExecuteResult's
    dict, or None) or the client's error, how long after the kill it came, how long after the
    kill the supervisor started the node again, and the recovery plan's result."""

    node: str
    phase: str
    result: dict[str, Any] | None
    call_error: str | None
    answered_after_s: float
    restarted_after_s: float
    recovery: dict[str, Any]


class FaultCell:
    """The cell and a client of it; see the module docstring."""

    def __init__(self, root: Path) -> None:
        self.root = root
        self.log_dir = root / "logs"
        self.bag = root / "rec.mcap"
        self.domain = next_domain_id()
        use_cell_environment(self.domain)
        params = root / "faults.yaml"
        params.write_text(PARAMS)
        argv = [sys.executable, "-m", "orient_planner_pkg.tools.cell_cli", "up"]
        argv += ["--domain-id", str(self.domain), "--log-dir", str(self.log_dir), "--force"]
        argv += ["--bag", str(self.bag), "--params-file", str(params)]
        argv += ["--respawn-delay", "0.2", "--respawn-max-delay", "1", "--max-restarts", "50"]
        self.proc = NodeProcess(argv, self.domain, log_dir=root)
        self.proc.wait_for_output(r"cell up on ROS_DOMAIN_ID", 90.0)
        self.client = CellClient(self.domain, node_name="fault_client")
        self.part = resolve_part("fourgon")
        self._phase_lock = threading.Condition()
        self._phases: list[tuple[float, str]] = []
        subscribe_documents(self.client.node, graph.GRIPPER_STATE, GripperState, self._on_state)
        self.wait_healthy(60.0)
        self.plan = self.client.plan(self.part, "push_grasp", timeout=30.0)

    # -- observation -------------------------------------------------------------------------

    def _on_state(self, state: GripperState) -> None:
        with self._phase_lock:
            self._phases.append((time.monotonic(), state.phase))
            del self._phases[:-200]
            self._phase_lock.notify_all()

    def wait_phase(self, phase: str, since: float, timeout: float) -> bool:
        """Wait until ``/gripper/state`` shows ``phase`` after monotonic ``since``."""
        deadline = time.monotonic() + timeout
        with self._phase_lock:
            while not any(t > since and p == phase for t, p in self._phases):
                left = deadline - time.monotonic()
                if left <= 0:
                    return False
                self._phase_lock.wait(left)
        return True

    def state(self) -> dict[str, dict[str, Any]]:
        """The supervisor's state file, by child name."""
        return {c["name"]: c for c in read_state(self.log_dir / STATE_FILE)["children"]}

    def wait_healthy(self, timeout: float) -> None:
        """Every child running (state file), managed nodes active, services discovered."""
        wait_for(lambda: all(c["state"] == "running" for c in self.state().values()), timeout)
        self.client.wait_ready(READY_NODES, SERVICES, timeout)

    # -- actions -----------------------------------------------------------------------------

    def kill(self, name: str) -> int:
        """SIGKILL child ``name`` (by the pid in the state file); returns its restart count."""
        child = self.state()[name]
        os.kill(int(child["pid"]), signal.SIGKILL)
        return int(child["restarts"])

    def reset(self, seed: int, attempts: int = 3) -> None:
        """Place the part; a new simulator may miss a first request, so it is sent again."""
        for attempt in range(attempts):
            try:
                self.client.reset(self.part, seed=seed, timeout=10.0)
                return
            except Exception:
                if attempt + 1 == attempts:
                    raise

    def execute_async(self, timeout: float) -> tuple[threading.Thread, dict[str, Any]]:
        """Start executing the push-grasp plan; the dict gets ``result`` or ``error``, and
        ``at`` (monotonic time of the answer)."""
        out: dict[str, Any] = {}

        def run() -> None:
            try:
                out["result"] = self.client.execute(self.plan, timeout=timeout).to_dict()
            except Exception as err:  # the client's bounded call: no answer, no server
                out["error"] = f"{type(err).__name__}: {err}"
            out["at"] = time.monotonic()

        thread = threading.Thread(target=run, daemon=True)
        thread.start()
        return thread, out

    def inject(self, node: str, phase: str, seed: int, call_timeout: float) -> FaultOutcome:
        """SIGKILL ``node`` in ``phase`` of a plan (``idle``: just before one starts), then
        wait for the answer, the restart, and run a recovery plan (planner request, reset,
        execution)."""
        self.wait_healthy(90.0)
        self.reset(seed)
        before = self.state()[node]["restarts"]
        if phase == "idle":
            self.kill(node)
            killed_at, killed_wall = time.monotonic(), time.time()
            thread, out = self.execute_async(call_timeout)
        else:
            start = time.monotonic()
            thread, out = self.execute_async(call_timeout)
            if not self.wait_phase(phase, start, 60.0):
                thread.join(call_timeout)
                raise AssertionError(f"the gripper never showed phase {phase}: {out}")
            self.kill(node)
            killed_at, killed_wall = time.monotonic(), time.time()
        thread.join(call_timeout + 10.0)
        if thread.is_alive():
            raise AssertionError(f"no answer within {call_timeout + 10.0} s of the kill")
        wait_for(lambda: self.state()[node]["restarts"] > before, 60.0)
        restarted = float(self.state()[node]["started_at"]) - killed_wall
        self.wait_healthy(90.0)
        recovery = self.recover(seed + 1)
        return FaultOutcome(
            node,
            phase,
            out.get("result"),
            out.get("error"),
            float(out["at"]) - killed_at,
            restarted,
            recovery,
        )

    def recover(self, seed: int) -> dict[str, Any]:
        """The next plan: a planner request, a reset, an execution; the ExecuteResult's dict."""
        for attempt in range(2):  # a fresh server may miss the first request
            try:
                self.client.plan(self.part, "push_grasp", timeout=15.0)
                break
            except Exception:
                if attempt:
                    raise
        self.reset(seed)
        return self.client.execute(self.plan, timeout=60.0).to_dict()

    def stop(self) -> int:
        """Stop the cell (SIGINT, bounded) and the client; the launcher's exit code."""
        self.client.close()
        if self.proc.proc.poll() is not None:
            return int(self.proc.proc.returncode)
        return self.proc.stop(signal.SIGINT, timeout=60.0)


@contextmanager
def fault_cell(root: Path) -> Iterator[FaultCell]:
    """A :class:`FaultCell` in ``root``, stopped on exit."""
    cell = FaultCell(root)
    try:
        yield cell
    finally:
        cell.stop()


def outcome_dict(outcome: FaultOutcome) -> dict[str, Any]:
    """JSON-ready, for the bench's report."""
    return json.loads(json.dumps(outcome.__dict__, default=str))
