"""Fault injection on a supervised cell (``orient-cell up``, real processes over DDS, real
pybullet): SIGKILL a node in a phase of a push-grasp plan, read on ``/gripper/state``. The rest
of the cell reports the loss within its timeouts, the supervisor restarts the node (lifecycle
nodes driven back to active), and the next plan runs.

``make test`` runs a representative matrix (each node once, each phase once); the whole
4 × 5 matrix runs with ``ORIENT_FAULTS=full`` (``bench/faults.py``).
"""

from __future__ import annotations

import json
import os
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
from fault_cell import (
    COMMAND_TIMEOUT_S,
    NODES,
    PHASES,
    FaultCell,
    FaultOutcome,
    outcome_dict,
)
from ros_helpers import wait_for

from orient_planner_pkg.recording.bag_reader import read_bag
from orient_planner_pkg.recording.bag_repair import repair_bag
from orient_planner_pkg.recording.pieces import read_recording, recording_pieces, restart_piece

pytestmark = pytest.mark.timeout(240)

QUICK = [
    ("feeder_sim", "pushing"),
    ("executor", "closing"),
    ("planner", "rotating"),
    ("recorder", "retracting"),
    ("feeder_sim", "idle"),
]
CASES = (
    [(n, p) for n in NODES for p in PHASES] if os.environ.get("ORIENT_FAULTS") == "full" else QUICK
)
#: the controller's bound on one execution call (a plan takes ~6 s on this cell)
CALL_TIMEOUT_S = 40.0
#: scheduling slack on this shared machine, beyond a timeout
SLACK_S = 5.0
#: how long Fast DDS takes to drop a killed participant (its default lease duration, s)
DDS_LEASE_S = 20.0


@pytest.fixture(scope="module")
def cell(tmp_path_factory: pytest.TempPathFactory) -> Iterator[FaultCell]:
    cell = FaultCell(tmp_path_factory.mktemp("faults"))
    try:
        yield cell
    finally:
        cell.stop()


def _report(outcome: FaultOutcome) -> None:
    path = os.environ.get("ORIENT_FAULTS_REPORT")
    if path:
        with open(path, "a") as f:
            f.write(json.dumps(outcome_dict(outcome)) + "\n")


@pytest.mark.parametrize(("node", "phase"), CASES)
def test_a_node_killed_in_a_phase_is_reported_and_restarted_and_the_next_plan_runs(
    cell: FaultCell, node: str, phase: str
) -> None:
    seed = 100 + 10 * NODES.index(node) + PHASES.index(phase)
    outcome = cell.inject(node, phase, seed, CALL_TIMEOUT_S)
    _report(outcome)
    child = cell.state()[node]
    assert child["last_exit_text"] == "signal SIGKILL", child
    assert child["state"] == "running"
    result, error = outcome.result, outcome.call_error
    if node == "feeder_sim" and phase != "idle":
        # the executor answers failed, naming the step and the lost gripper, within its timeout
        assert result is not None, error
        assert result["ok"] is False and result["reason"] == "timeout", result
        # silent, or already back but reset (a fast restart)
        assert "gripper lost: " in result["message"], result
        assert outcome.answered_after_s < COMMAND_TIMEOUT_S + SLACK_S
    elif node == "feeder_sim":
        # killed just before the plan: lost; or back already, reset, with the first command
        # sent before it subscribed (the timeout then names the gripper's state)
        assert result is not None, error
        assert result["ok"] or (
            result["reason"] == "timeout"
            and any(
                c in result["message"]
                for c in ("gripper lost", "no fresh gripper state", "gripper phase 'idle'")
            )
        ), result
    elif node == "executor" and phase != "idle":
        # the controller notices that the executor that took the call left the graph (when
        # its DDS lease, 20 s, runs out), even though a new executor is up by then
        assert result is None and error is not None and "executor lost" in error, outcome
        assert outcome.answered_after_s < DDS_LEASE_S + SLACK_S
    elif node == "executor":  # killed before the call: unanswered, or answered by the new one
        assert error is not None or (result is not None and result["ok"]), outcome
    else:  # planner, recorder: a given plan needs neither
        assert result is not None and result["ok"] is True, outcome
    assert outcome.recovery["ok"] is True, json.dumps(outcome.recovery)


def test_a_killed_recorder_leaves_its_piece_readable_and_the_recording_goes_on_in_a_new_one(
    cell: FaultCell,
) -> None:
    """Last in this module: it stops the cell (so the last piece is finished)."""
    cell.wait_healthy(90.0)
    k = int(cell.state()["recorder"]["restarts"])
    piece = cell.bag if k == 0 else restart_piece(cell.bag, k)
    cell.reset(seed=900)
    assert cell.client.execute(cell.plan, timeout=60.0).ok
    time.sleep(1.0)  # past one flush period (0.5 s)
    cell.kill("recorder")
    killed_ns = time.time_ns()
    wait_for(lambda: cell.state()["recorder"]["restarts"] == k + 1, 60.0)
    cell.wait_healthy(90.0)
    wait_for(lambda: restart_piece(cell.bag, k + 1).exists(), 30.0)
    time.sleep(2.0)  # the new recorder discovers the topics
    cell.reset(seed=901)
    assert cell.client.execute(cell.plan, timeout=60.0).ok
    assert cell.stop() == 0  # nobody given up on; the last piece is finished

    killed = read_bag(piece)
    assert killed.truncated and killed.messages
    # readable up to its last flush: the flush period is 0.5 s, and state comes at 50 Hz
    assert killed_ns - killed.end_ns < 2.0e9, (killed_ns - killed.end_ns) / 1e9
    pieces = recording_pieces(cell.bag)
    assert pieces[0] == cell.bag and restart_piece(cell.bag, k + 1) in pieces
    whole = read_recording(cell.bag)
    assert len(whole.messages) == sum(len(read_bag(p).messages) for p in pieces)
    assert whole.pieces == tuple(pieces)
    after = [m for m in whole.messages if m.log_time_ns > killed_ns]
    assert any(m.topic == "/gripper/state" for m in after)
    assert any(m.topic == "/gripper/command" for m in after)  # the plan after the restart

    from rosbags.highlevel import AnyReader

    last = restart_piece(cell.bag, k + 1)
    repaired = cell.root / "killed_repaired.mcap"
    repair_bag(piece, repaired)
    for path, expected in ((last, len(read_bag(last).messages)), (repaired, len(killed.messages))):
        with AnyReader([Path(path)]) as reader:
            count = sum(1 for _ in reader.messages())
        assert count == expected, path

    from orient_planner_pkg.tools.bag_cli import main as orient_bag

    assert orient_bag([str(cell.bag), "--no-timeline"]) == 0
