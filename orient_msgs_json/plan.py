"""The plan document: a plan and everything needed to execute, check and draw it.

One type for both sides: the planning core returns a :class:`Plan` and the PlanResponse
document carries one. Angles are radians; jaw angles and final orientations in the world frame,
s-intervals and stable orientations in the relative frame ψ = φ − α (CONVENTIONS.md). Lengths
are in the part's unit (PlanResponse names it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from .enums import Action
from .errors import ContractError, InvalidDocumentError


@dataclass(frozen=True)
class Tolerance:
    """A tolerance class (part length unit): every vertex anywhere within ``vertex`` (``δ``) of
    its nominal position, the centre of mass within ``center_of_mass`` (``ρ``) of its own."""

    vertex: float = 0.0
    center_of_mass: float = 0.0

    def is_zero(self) -> bool:
        return self.vertex == 0.0 and self.center_of_mass == 0.0

    def scaled(self, factor: float) -> Tolerance:
        return Tolerance(self.vertex * factor, self.center_of_mass * factor)

    def to_dict(self) -> dict[str, float]:
        return {"vertex": self.vertex, "center_of_mass": self.center_of_mass}

    @classmethod
    def from_dict(cls, doc: Any) -> Tolerance:
        """From :meth:`to_dict` output; a missing field is 0."""
        return cls(float(doc.get("vertex", 0.0)), float(doc.get("center_of_mass", 0.0)))


@dataclass(frozen=True)
class Robustness:
    """The largest tolerances (part length unit) for which a plan stays guaranteed.

    Attributes:
        vertex: largest vertex tolerance ``δ``, the centre-of-mass tolerance held at the
            requested one.
        center_of_mass: largest centre-of-mass tolerance ``ρ``, the vertex tolerance held at the
            requested one; None for a squeeze plan (the centre of mass plays no part in it).
    """

    vertex: float
    center_of_mass: float | None

    def to_dict(self) -> dict[str, float | None]:
        return {"vertex": self.vertex, "center_of_mass": self.center_of_mass}


@dataclass(frozen=True)
class Step:
    """One gripper action: its world jaw angle and the margin the part may be off before it."""

    jaw_angle: float
    margin: float | None

    def to_dict(self) -> dict[str, Any]:
        return {
            "jaw_angle": self.jaw_angle,
            "jaw_angle_deg": math.degrees(self.jaw_angle),
            "margin": self.margin,
            "margin_deg": None if self.margin is None else math.degrees(self.margin),
        }


@dataclass(frozen=True)
class SIntervalReport:
    """An s-interval ``[start, end)`` and its image ``[image_start, image_end]`` (radians)."""

    start: float
    end: float
    image_start: float
    image_end: float

    def to_dict(self) -> dict[str, float]:
        return {
            "start": self.start,
            "end": self.end,
            "image_start": self.image_start,
            "image_end": self.image_end,
        }


@dataclass(frozen=True)
class Plan:
    """A shortest orienting plan.

    Attributes:
        action: the gripper action every step uses.
        steps: in execution order; the first jaw angle is 0 and has no margin.
        final_orientations: world yaws in ``[0, 2π)`` the part ends at, ``2π / period`` of them.
        period: smallest period ``T`` of the transfer function (radians).
        symmetry_order: ``2π / T``.
        stable_orientations: relative orientations in ``[0, 2π)`` a part rests at after one
            action.
        hull: counter-clockwise convex hull in the part frame (part length unit).
        center_of_mass: in the part frame (part length unit).
        s_intervals: the planner's chain ``Θ_1 … Θ_k`` (relative frame, lifted radians).
        verified: whether the independent check ran and passed.
        planning_time_ms: wall time of ``plan()``.
        final_orientation_intervals: ``[lo, hi]`` world yaws (radians, ``lo`` in ``[0, 2π)``,
            ``hi ≥ lo``) every part of the tolerance class ends in, one per final orientation;
            zero width for a plan of the nominal part alone.
        robustness: the largest tolerances for which the plan stays guaranteed (part units).
        tolerance: the tolerance class the plan was made for (part units).
        min_margin: the smallest margin that was asked for (radians), if any.
    """

    action: Action
    steps: tuple[Step, ...]
    final_orientations: tuple[float, ...]
    period: float
    symmetry_order: int
    stable_orientations: tuple[float, ...]
    hull: tuple[tuple[float, float], ...]
    center_of_mass: tuple[float, float]
    s_intervals: tuple[SIntervalReport, ...]
    verified: bool
    planning_time_ms: float
    final_orientation_intervals: tuple[tuple[float, float], ...] = ()
    robustness: Robustness | None = None
    tolerance: Tolerance = field(default_factory=Tolerance)
    min_margin: float | None = None

    @property
    def jaw_angles(self) -> tuple[float, ...]:
        """World jaw angles in execution order (radians)."""
        return tuple(step.jaw_angle for step in self.steps)

    @property
    def margins(self) -> tuple[float | None, ...]:
        return tuple(step.margin for step in self.steps)

    @property
    def smallest_margin(self) -> float | None:
        """The smallest margin of the plan (radians); None for a one-step plan."""
        known = [m for m in self.margins if m is not None]
        return min(known) if known else None

    def __len__(self) -> int:
        return len(self.steps)

    def to_dict(self) -> dict[str, Any]:
        """The plan as a JSON-ready document (floats, lists, strings; see the README)."""
        return {
            "action": self.action.value,
            "plan_length": len(self.steps),
            "steps": [step.to_dict() for step in self.steps],
            "final_orientations": list(self.final_orientations),
            "final_orientations_deg": [math.degrees(a) for a in self.final_orientations],
            "period": self.period,
            "symmetry_order": self.symmetry_order,
            "stable_orientations": list(self.stable_orientations),
            "hull": [list(p) for p in self.hull],
            "center_of_mass": list(self.center_of_mass),
            "s_intervals": [iv.to_dict() for iv in self.s_intervals],
            "verified": self.verified,
            "planning_time_ms": self.planning_time_ms,
            "smallest_margin": self.smallest_margin,
            "smallest_margin_deg": _deg(self.smallest_margin),
            "final_orientation_intervals": [list(iv) for iv in self.final_orientation_intervals],
            "final_orientation_intervals_deg": [
                [math.degrees(lo), math.degrees(hi)] for lo, hi in self.final_orientation_intervals
            ],
            "robustness": None if self.robustness is None else self.robustness.to_dict(),
            "tolerance": self.tolerance.to_dict(),
            "min_margin": self.min_margin,
            "min_margin_deg": _deg(self.min_margin),
        }

    @classmethod
    def from_dict(cls, doc: dict[str, Any]) -> Plan:
        """Rebuild a plan from :meth:`to_dict` output (extra keys are ignored).

        Raises:
            InvalidDocumentError: a required key is missing or has the wrong type.
        """
        try:
            return cls(
                action=Action.parse(doc["action"]),
                steps=tuple(
                    Step(
                        float(s["jaw_angle"]),
                        None if s.get("margin") is None else float(s["margin"]),
                    )
                    for s in doc["steps"]
                ),
                final_orientations=tuple(float(a) for a in doc["final_orientations"]),
                period=float(doc["period"]),
                symmetry_order=int(doc["symmetry_order"]),
                stable_orientations=tuple(float(a) for a in doc["stable_orientations"]),
                hull=tuple((float(p[0]), float(p[1])) for p in doc["hull"]),
                center_of_mass=(float(doc["center_of_mass"][0]), float(doc["center_of_mass"][1])),
                s_intervals=tuple(
                    SIntervalReport(
                        float(iv["start"]),
                        float(iv["end"]),
                        float(iv["image_start"]),
                        float(iv["image_end"]),
                    )
                    for iv in doc["s_intervals"]
                ),
                verified=bool(doc["verified"]),
                planning_time_ms=float(doc["planning_time_ms"]),
                final_orientation_intervals=tuple(
                    (float(iv[0]), float(iv[1]))
                    for iv in doc.get("final_orientation_intervals", ())
                ),
                robustness=_robustness_from(doc.get("robustness")),
                tolerance=Tolerance.from_dict(doc.get("tolerance") or {}),
                min_margin=None if doc.get("min_margin") is None else float(doc["min_margin"]),
            )
        except ContractError:
            raise
        except (KeyError, TypeError, ValueError, IndexError) as err:
            raise InvalidDocumentError(f"not a plan document: {err!r}", pointer="") from err


def _deg(angle: float | None) -> float | None:
    return None if angle is None else math.degrees(angle)


def _robustness_from(doc: Any) -> Robustness | None:
    if doc is None:
        return None
    com = doc.get("center_of_mass")
    return Robustness(float(doc["vertex"]), None if com is None else float(com))


@dataclass(frozen=True)
class FeasibilityReason:
    """Why a part cannot be handled the way the planner's model assumes: a stable ``code``
    (e.g. ``taller_than_narrowest_width``) and a sentence for people with the numbers."""

    code: str
    message: str

    def to_dict(self) -> dict[str, str]:
        return {"code": self.code, "message": self.message}


@dataclass(frozen=True)
class Feasibility:
    """Whether the part can be handled the way the model assumes (a flat prism that slides and
    turns on the table, never tips), checked before execution from its physical properties.

    Attributes:
        feasible: no reason against it was found (True when nothing could be checked).
        reasons: every physical reason found, empty when feasible.
        thickness: the thickness checked (part length unit), None when the part gives none.
        narrowest_width: the hull's smallest width over all directions (part length unit).
    """

    feasible: bool
    reasons: tuple[FeasibilityReason, ...]
    thickness: float | None
    narrowest_width: float

    def to_dict(self) -> dict[str, Any]:
        return {
            "feasible": self.feasible,
            "reasons": [r.to_dict() for r in self.reasons],
            "thickness": self.thickness,
            "narrowest_width": self.narrowest_width,
        }

    @classmethod
    def from_dict(cls, doc: Any) -> Feasibility:
        """From :meth:`to_dict` output (a validated document)."""
        thickness = doc.get("thickness")
        return cls(
            feasible=bool(doc["feasible"]),
            reasons=tuple(
                FeasibilityReason(str(r["code"]), str(r["message"])) for r in doc["reasons"]
            ),
            thickness=None if thickness is None else float(thickness),
            narrowest_width=float(doc["narrowest_width"]),
        )
