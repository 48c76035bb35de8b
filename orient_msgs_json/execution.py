"""Executor contracts: ExecuteRequest, ExecuteResult (service /gripper_executor/execute) and
ExecutionStatus (topic /gripper_executor/status)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

from ._document import Document
from .enums import Action, FailureReason
from .part import Part
from .planning import PlanResponse


@dataclass(frozen=True)
class ExecuteRequest(Document):
    """Run ``plan``, or plan for ``part`` first; exactly one of the two. ``action`` goes with a
    part (None: the planner's ``default_action``). ``schema_version`` may be left out."""

    SCHEMA: ClassVar[str] = "execute_request"

    plan: PlanResponse | None = None
    part: Part | None = None
    action: Action | None = None
    request_id: str | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "action", Action.optional(self.action))  # "push-grasp" too

    @classmethod
    def _from_valid(cls, data: dict[str, Any]) -> ExecuteRequest:
        plan = data.get("plan")
        part = data.get("part")
        return cls(
            plan=None if plan is None else PlanResponse._from_valid(plan),
            part=None if part is None else Part._from_valid(part, "/part"),
            action=None if data.get("action") is None else Action(data["action"]),
            request_id=data.get("request_id"),
        )

    def _body(self) -> dict[str, Any]:
        out: dict[str, Any] = {}
        if self.plan is not None:
            out["plan"] = self.plan.to_dict()
        if self.part is not None:
            out["part"] = self.part.to_dict()
        if self.action is not None:
            out["action"] = self.action.value
        if self.request_id is not None:
            out["request_id"] = self.request_id
        return out


@dataclass(frozen=True)
class ExecuteResult(Document):
    """Outcome of one execution.

    ``failed_step`` is 1-based (None if ok); ``plan`` is None only when planning failed;
    ``predicted_orientations`` are world yaws (rad); ``wall_s`` is wall time (s);
    ``fault_code`` is the gripper's fault code (``part_tipped``, ``part_left_jaws``, …) when
    the execution ended on a gripper fault, else None.
    """

    SCHEMA: ClassVar[str] = "execute_result"

    ok: bool
    failed_step: int | None
    reason: FailureReason | None
    message: str
    steps_done: int
    plan: PlanResponse | None
    predicted_orientations: tuple[float, ...]
    wall_s: float
    request_id: str | None = None
    fault_code: str | None = None

    def __post_init__(self) -> None:
        if self.reason is not None and not isinstance(self.reason, FailureReason):
            object.__setattr__(self, "reason", FailureReason(self.reason))

    @classmethod
    def _from_valid(cls, data: dict[str, Any]) -> ExecuteResult:
        plan = data["plan"]
        fs = data["failed_step"]
        return cls(
            ok=bool(data["ok"]),
            failed_step=None if fs is None else int(fs),
            reason=None if data["reason"] is None else FailureReason(data["reason"]),
            message=data["message"],
            steps_done=int(data["steps_done"]),
            plan=None if plan is None else PlanResponse._from_valid(plan),
            predicted_orientations=tuple(float(x) for x in data["predicted_orientations"]),
            wall_s=float(data["wall_s"]),
            request_id=data.get("request_id"),
            fault_code=data.get("fault_code"),
        )

    def _body(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "ok": self.ok,
            "failed_step": self.failed_step,
            "reason": None if self.reason is None else self.reason.value,
            "message": self.message,
            "steps_done": self.steps_done,
            "plan": None if self.plan is None else self.plan.to_dict(),
            "predicted_orientations": list(self.predicted_orientations),
            "wall_s": self.wall_s,
        }
        if self.request_id is not None:
            out["request_id"] = self.request_id
        if self.fault_code is not None:
            out["fault_code"] = self.fault_code
        return out


@dataclass(frozen=True)
class ExecutionStatus(Document):
    """Progress: ``step`` of ``of``, gripper ``phase``, ``jaw_angle`` (rad, world) or None,
    ``error`` text or None, ``stamp`` (s)."""

    SCHEMA: ClassVar[str] = "execution_status"

    step: int
    of: int
    phase: str
    jaw_angle: float | None
    error: str | None
    stamp: float
    request_id: str | None = None

    @classmethod
    def _from_valid(cls, data: dict[str, Any]) -> ExecutionStatus:
        ja = data["jaw_angle"]
        return cls(
            step=int(data["step"]),
            of=int(data["of"]),
            phase=data["phase"],
            jaw_angle=None if ja is None else float(ja),
            error=data["error"],
            stamp=float(data["stamp"]),
            request_id=data.get("request_id"),
        )

    def _body(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "step": self.step,
            "of": self.of,
            "phase": self.phase,
            "jaw_angle": self.jaw_angle,
            "error": self.error,
            "stamp": self.stamp,
        }
        if self.request_id is not None:
            out["request_id"] = self.request_id
        return out
