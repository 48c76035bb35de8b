"""Planner contracts: PlanRequest, PlanResponse and ErrorResponse (service /orient_planner/plan)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, ClassVar, Literal, cast

from ._document import Document
from .errors import ContractError, RemoteError
from .part import Part

Action = Literal["squeeze", "push_grasp"]


@dataclass(frozen=True)
class PlanRequest(Document):
    """Ask for a plan orienting ``part`` with ``action`` (None: the planner's default action);
    ``request_id`` is echoed back."""

    SCHEMA: ClassVar[str] = "plan_request"

    part: Part
    action: Action | None = None
    request_id: str | None = None

    @classmethod
    def _from_valid(cls, data: dict[str, Any]) -> PlanRequest:
        return cls(
            part=Part._from_valid(data["part"]),
            action=cast("Action | None", data.get("action")),
            request_id=data.get("request_id"),
        )

    def _body(self) -> dict[str, Any]:
        out: dict[str, Any] = {"part": self.part.to_dict()}
        if self.action is not None:
            out["action"] = self.action
        if self.request_id is not None:
            out["request_id"] = self.request_id
        return out


@dataclass(frozen=True)
class PlanResponse(Document):
    """A plan: the core's ``Plan.to_dict()`` (in ``plan``) plus ``request_id``.

    ``plan`` holds the core's fields unchanged (angles rad, world frame); the properties give the
    ones every consumer needs. Build a core ``Plan`` with ``Plan.from_dict(resp.plan)``.
    """

    SCHEMA: ClassVar[str] = "plan_response"

    plan: Mapping[str, Any] = field(hash=False)
    request_id: str | None = None

    @classmethod
    def from_plan_dict(cls, plan: Mapping[str, Any], request_id: str | None = None) -> PlanResponse:
        """Wrap a ``Plan.to_dict()`` result (validated against the schema)."""
        body = {k: v for k, v in plan.items() if k not in ("schema_version", "request_id")}
        return cls.from_dict({"schema_version": 1, **body, "request_id": request_id})

    @classmethod
    def _from_valid(cls, data: dict[str, Any]) -> PlanResponse:
        body = {k: v for k, v in data.items() if k not in ("schema_version", "request_id")}
        return cls(plan=body, request_id=data.get("request_id"))

    def _body(self) -> dict[str, Any]:
        return {**self.plan, "request_id": self.request_id}

    @property
    def action(self) -> Action:
        """The action the plan uses."""
        return cast(Action, self.plan["action"])

    @property
    def jaw_angles(self) -> tuple[float, ...]:
        """Jaw angles α₁…α_k (rad, world frame), first to last; the first is 0."""
        return tuple(float(s["jaw_angle"]) for s in self.plan["steps"])

    @property
    def margins(self) -> tuple[float | None, ...]:
        """Margin of each step (rad); None for the first."""
        return tuple(
            None if s["margin"] is None else float(s["margin"]) for s in self.plan["steps"]
        )

    @property
    def final_orientations(self) -> tuple[float, ...]:
        """The possible final part yaws (rad, world frame, in [0, 2π))."""
        return tuple(float(a) for a in self.plan["final_orientations"])

    @property
    def period(self) -> float:
        """Smallest period T of the transfer function (rad)."""
        return float(self.plan["period"])


@dataclass(frozen=True)
class ErrorResponse(Document):
    """A failed request: ``code``, ``message`` and, when known, ``field`` (a JSON pointer)."""

    SCHEMA: ClassVar[str] = "error_response"

    code: str
    message: str
    field: str | None = None
    request_id: str | None = None

    @classmethod
    def from_exception(cls, err: BaseException, request_id: str | None = None) -> ErrorResponse:
        """Build from a ContractError or any error with ``.code``/``.field`` (e.g. OrientError).

        Anything else becomes code ``internal_error``.
        """
        if isinstance(err, ContractError):
            return cls(err.code, err.detail, err.pointer, request_id)
        code = getattr(err, "code", None)
        if isinstance(code, str) and code:
            fld = getattr(err, "field", None)
            return cls(code, str(err), fld if isinstance(fld, str) else None, request_id)
        return cls("internal_error", f"{type(err).__name__}: {err}", None, request_id)

    @classmethod
    def _from_valid(cls, data: dict[str, Any]) -> ErrorResponse:
        err = data["error"]
        return cls(err["code"], err["message"], err.get("field"), data.get("request_id"))

    def _body(self) -> dict[str, Any]:
        err: dict[str, Any] = {"code": self.code, "message": self.message}
        if self.field is not None:
            err["field"] = self.field
        out: dict[str, Any] = {"error": err}
        if self.request_id is not None:
            out["request_id"] = self.request_id
        return out

    def to_exception(self) -> RemoteError:
        """The error to raise on the calling side."""
        return RemoteError(self.code, self.message, self.field)
