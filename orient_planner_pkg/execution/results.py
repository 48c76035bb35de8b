"""Value types an execution reports: progress updates and the final outcome."""

from __future__ import annotations

from dataclasses import dataclass

from orient_msgs_json import ExecutionPhase, FailureReason


@dataclass(frozen=True)
class StatusUpdate:
    """Progress: working on ``step`` (1-based; 0 before the first) of ``of`` steps.

    ``jaw_angle`` is the step's commanded angle (rad, world) or None; ``error`` names a failure.
    """

    step: int
    of: int
    phase: ExecutionPhase
    jaw_angle: float | None = None
    error: str | None = None


@dataclass(frozen=True)
class ExecutionOutcome:
    """How an execution ended.

    ``failed_step`` is 1-based (None when ``ok`` or when no step was reached, e.g. planning
    failed); ``steps_done`` counts completed steps; ``wall_s`` is the wall time in seconds;
    ``fault`` is the gripper's fault code (e.g. ``part_tipped``) when it reported one.
    """

    ok: bool
    steps_done: int
    wall_s: float
    failed_step: int | None = None
    reason: FailureReason | None = None
    message: str = ""
    fault: str | None = None

    @staticmethod
    def failure_message(step: int | None, reason: FailureReason, detail: str) -> str:
        """``"failed at step k: reason (detail)"``, the wording the issue asks for."""
        where = f"failed at step {step}" if step is not None else "failed"
        return f"{where}: {reason.value} ({detail})" if detail else f"{where}: {reason.value}"
