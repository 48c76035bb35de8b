"""Planner contracts: PlanRequest, PlanResponse and ErrorResponse (service /orient_planner/plan)."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar, cast

from ._document import Document
from .enums import Action
from .errors import ContractError, OrientCellError, RemoteError
from .part import Part, Units
from .plan import Feasibility, Plan, Robustness, Tolerance


@dataclass(frozen=True)
class PlanRequest(Document):
    """Ask for a plan orienting ``part`` with ``action`` (None: the planner's default action);
    ``request_id`` is echoed back. ``tolerance`` asks for a plan guaranteed for the whole
    tolerance class, ``min_margin`` (rad) for the shortest plan whose every margin is at least
    that large. ``schema_version`` may be left out of the JSON (it is 1)."""

    SCHEMA: ClassVar[str] = "plan_request"

    part: Part
    action: Action | None = None
    request_id: str | None = None
    tolerance: Tolerance | None = None
    min_margin: float | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "action", Action.optional(self.action))  # "push-grasp" too

    @classmethod
    def _from_valid(cls, data: dict[str, Any]) -> PlanRequest:
        tol = data.get("tolerance")
        return cls(
            part=Part._from_valid(data["part"], "/part"),
            action=None if data.get("action") is None else Action(data["action"]),
            request_id=data.get("request_id"),
            tolerance=None if tol is None else Tolerance.from_dict(tol),
            min_margin=None if data.get("min_margin") is None else float(data["min_margin"]),
        )

    def _body(self) -> dict[str, Any]:
        out: dict[str, Any] = {"part": self.part.to_dict()}
        if self.action is not None:
            out["action"] = self.action.value
        if self.request_id is not None:
            out["request_id"] = self.request_id
        if self.tolerance is not None:
            out["tolerance"] = self.tolerance.to_dict()
        if self.min_margin is not None:
            out["min_margin"] = self.min_margin
        return out


@dataclass(frozen=True)
class PlanResponse(Document):
    """A plan (the core's :class:`~orient_msgs_json.plan.Plan`, its fields at the top level of
    the document) plus ``request_id``, ``units``, the length unit of ``hull`` and
    ``center_of_mass`` (the part's own; None in documents from before it was stated), and
    ``feasibility``, whether the part can be handled the way the model assumes (None in
    documents from before it was reported).

    Angles are rad, world frame; see :mod:`orient_msgs_json.plan`.
    """

    SCHEMA: ClassVar[str] = "plan_response"

    plan: Plan
    request_id: str | None = None
    units: Units | None = None
    feasibility: Feasibility | None = None

    @classmethod
    def _from_valid(cls, data: dict[str, Any]) -> PlanResponse:
        feasibility = data.get("feasibility")
        return cls(
            plan=Plan.from_dict(data),
            request_id=data.get("request_id"),
            units=cast("Units | None", data.get("units")),
            feasibility=None if feasibility is None else Feasibility.from_dict(feasibility),
        )

    def _body(self) -> dict[str, Any]:
        out = {**self.plan.to_dict(), "request_id": self.request_id}
        if self.units is not None:
            out["units"] = self.units
        if self.feasibility is not None:
            out["feasibility"] = self.feasibility.to_dict()
        return out

    @property
    def action(self) -> Action:
        """The action the plan uses."""
        return self.plan.action

    @property
    def jaw_angles(self) -> tuple[float, ...]:
        """Jaw angles α₁…α_k (rad, world frame), first to last; the first is 0."""
        return self.plan.jaw_angles

    @property
    def final_orientations(self) -> tuple[float, ...]:
        """The possible final part yaws (rad, world frame, in [0, 2π))."""
        return self.plan.final_orientations

    @property
    def final_orientation_intervals(self) -> tuple[tuple[float, float], ...]:
        """``[lo, hi]`` world yaws (rad) every part of the tolerance class ends in; empty for a
        plan from before tolerance classes."""
        return self.plan.final_orientation_intervals

    @property
    def robustness(self) -> Robustness | None:
        """Largest vertex and centre-of-mass tolerances the plan survives (part length unit)."""
        return self.plan.robustness


@dataclass(frozen=True)
class ErrorResponse(Document):
    """A failed request: ``code``, ``message`` and, when known, ``field`` (a JSON pointer) and
    ``details`` (numbers that explain a refusal, e.g. ``best_margin``)."""

    SCHEMA: ClassVar[str] = "error_response"

    code: str
    message: str
    field: str | None = None
    request_id: str | None = None
    # ``dataclasses.field``: the class body's ``field`` is the attribute above.
    details: Mapping[str, float | None] | None = dataclasses.field(default=None, hash=False)

    @classmethod
    def from_exception(
        cls,
        err: BaseException,
        request_id: str | None = None,
        pointers: Mapping[str, str] | None = None,
    ) -> ErrorResponse:
        """The ErrorResponse for an exception: an :class:`OrientCellError` keeps its code and
        field (a ContractError's field is already a JSON pointer; another layer's field name is
        looked up in ``pointers``, e.g. ``{"vertices": "/part/vertices"}``); anything else is
        ``internal_error``.
        """
        if isinstance(err, ContractError):
            return cls(err.code, err.detail, err.pointer, request_id, dict(err.details) or None)
        if isinstance(err, OrientCellError):
            fld = err.field
            if fld is not None and pointers is not None:
                fld = pointers.get(fld.lstrip("/"), fld)
            return cls(err.code, str(err), fld, request_id, dict(err.details) or None)
        return cls("internal_error", f"{type(err).__name__}: {err}", None, request_id)

    @classmethod
    def _from_valid(cls, data: dict[str, Any]) -> ErrorResponse:
        err = data["error"]
        return cls(
            err["code"],
            err["message"],
            err.get("field"),
            data.get("request_id"),
            err.get("details"),
        )

    def _body(self) -> dict[str, Any]:
        err: dict[str, Any] = {"code": self.code, "message": self.message}
        if self.field is not None:
            err["field"] = self.field
        if self.details:
            err["details"] = dict(self.details)
        out: dict[str, Any] = {"error": err}
        if self.request_id is not None:
            out["request_id"] = self.request_id
        return out

    def to_exception(self) -> RemoteError:
        """The error to raise on the calling side."""
        return RemoteError(
            self.code,
            self.message,
            self.field,
            None if self.details is None else dict(self.details),
        )
