"""Conversions between the JSON contracts (``orient_msgs_json``) and the execution types."""

from __future__ import annotations

from orient_msgs_json import (
    ExecuteResult,
    ExecutionStatus,
    FailureReason,
    GripperCommand,
    GripperState,
    PlanResponse,
)
from orient_planner_pkg.execution.port import GripperOrder
from orient_planner_pkg.execution.results import ExecutionOutcome, StatusUpdate
from orient_planner_pkg.execution.tracker import GripperSnapshot


def snapshot_from_state(state: GripperState) -> GripperSnapshot:
    """The executor's view of one GripperState document."""
    return GripperSnapshot(
        seq=state.seq,
        phase=state.phase,
        jaw_angle=state.jaw_angle,
        jaw_angle_target=state.jaw_angle_target,
        fault=state.fault,
    )


def command_from_order(order: GripperOrder) -> GripperCommand:
    """The GripperCommand document for one order (push_distance in m, push only)."""
    return GripperCommand(seq=order.seq, op=order.op, push_distance=order.push_distance)


def status_document(
    update: StatusUpdate, stamp: float, request_id: str | None = None
) -> ExecutionStatus:
    """The ExecutionStatus document for a progress update; ``stamp`` in s."""
    return ExecutionStatus(
        step=update.step,
        of=update.of,
        phase=update.phase.value,
        jaw_angle=update.jaw_angle,
        error=update.error,
        stamp=stamp,
        request_id=request_id,
    )


def result_document(
    outcome: ExecutionOutcome, plan: PlanResponse, request_id: str | None = None
) -> ExecuteResult:
    """The ExecuteResult for an execution of ``plan``, predicting its final orientations."""
    return ExecuteResult(
        ok=outcome.ok,
        failed_step=outcome.failed_step,
        reason=outcome.reason,
        message=outcome.message,
        steps_done=outcome.steps_done,
        plan=plan,
        predicted_orientations=plan.final_orientations,
        wall_s=outcome.wall_s,
        request_id=request_id,
        fault_code=outcome.fault,
    )


def planner_failure_document(
    message: str, wall_s: float, request_id: str | None = None
) -> ExecuteResult:
    """The ExecuteResult when no plan could be obtained (reason ``planner_error``)."""
    return ExecuteResult(
        ok=False,
        failed_step=None,
        reason=FailureReason.PLANNER_ERROR,
        message=ExecutionOutcome.failure_message(None, FailureReason.PLANNER_ERROR, message),
        steps_done=0,
        plan=None,
        predicted_orientations=(),
        wall_s=wall_s,
        request_id=request_id,
    )
