"""Hold a re-simulated trial against its recording, action by action, and name the first action
where they part: the part yaw after it differs by more than ``yaw_threshold_deg``, the jaw gap
while the jaws hold the part (after a close or a retract) by more than ``gap_threshold_mm``, or
one of them faulted and the other did not.

Without ground truth (a hardware bag: no ``/part/pose``) only gaps and faults can be compared;
the report then lists, for every close, the gap the model predicts against the recorded one.
Yaws in the report are rad (world, [0, 2π)); ``*_deg`` and ``*_mm`` fields are for people.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any, Literal

from orient_planner_pkg.recording.recorded_trials import RecordedTrial

from .resimulate import SimulatedTrial

YAW_THRESHOLD_DEG = 0.5
GAP_THRESHOLD_MM = 0.5
#: actions after which the jaws hold the part, so the gap is the part's width there (after the
#: others it is how far the gripper opens, its own setting: not compared)
GAP_ACTIONS = frozenset({"close", "retract"})
ModelGap = Literal["simulator", "drawing"]


def angle_difference_deg(a: float, b: float) -> float:
    """Smallest absolute difference of two angles (rad), in degrees [0, 180]."""
    return abs(math.degrees(math.remainder(a - b, 2.0 * math.pi)))


@dataclass(frozen=True)
class StepComparison:
    """One action: recorded and re-simulated yaw after it (rad, None when unknown), gap (m)
    and fault, and their differences (deg, mm; None when either side is unknown; the gaps are
    compared only where the jaws hold the part, ``holds_part``)."""

    action: int
    label: str
    recorded_yaw: float | None
    resimulated_yaw: float | None
    recorded_gap: float | None
    resimulated_gap: float | None
    recorded_fault: str | None
    resimulated_fault: str | None
    ran: bool
    holds_part: bool = False

    @property
    def yaw_difference_deg(self) -> float | None:
        if self.recorded_yaw is None or self.resimulated_yaw is None:
            return None
        return angle_difference_deg(self.recorded_yaw, self.resimulated_yaw)

    @property
    def gap_difference_mm(self) -> float | None:
        if not self.holds_part or self.recorded_gap is None or self.resimulated_gap is None:
            return None
        return 1000.0 * (self.resimulated_gap - self.recorded_gap)

    def to_dict(self) -> dict[str, Any]:
        yd, gd = self.yaw_difference_deg, self.gap_difference_mm
        return {
            "action": self.action,
            "label": self.label,
            "ran": self.ran,
            "recorded_yaw": self.recorded_yaw,
            "resimulated_yaw": self.resimulated_yaw,
            "yaw_difference_deg": yd,
            "recorded_gap_mm": _mm(self.recorded_gap),
            "resimulated_gap_mm": _mm(self.resimulated_gap),
            "gap_difference_mm": gd,
            "recorded_fault": self.recorded_fault,
            "resimulated_fault": self.resimulated_fault,
        }


def _mm(value: float | None) -> float | None:
    return None if value is None else 1000.0 * value


@dataclass(frozen=True)
class Divergence:
    """The first action that parts: ``action`` (1-based), ``by_deg`` (the yaw difference there,
    None when yaws are unknown), ``by_mm`` (the gap difference), and ``what`` parted."""

    action: int
    label: str
    what: str
    by_deg: float | None
    by_mm: float | None

    def to_dict(self) -> dict[str, Any]:
        return {
            "action": self.action,
            "label": self.label,
            "what": self.what,
            "by_deg": self.by_deg,
            "by_mm": self.by_mm,
        }


@dataclass(frozen=True)
class TrialComparison:
    """A trial's comparison; ``first_divergence`` None when every action agrees."""

    trial: int
    steps: tuple[StepComparison, ...]
    recorded_initial_yaw: float | None
    resimulated_initial_yaw: float
    recorded_final_yaw: float | None
    resimulated_final_yaw: float | None
    first_divergence: Divergence | None
    settings: dict[str, Any]

    @property
    def final_difference_deg(self) -> float | None:
        if self.recorded_final_yaw is None or self.resimulated_final_yaw is None:
            return None
        return angle_difference_deg(self.recorded_final_yaw, self.resimulated_final_yaw)

    def to_dict(self) -> dict[str, Any]:
        return {
            "trial": self.trial,
            "recorded_final_yaw": self.recorded_final_yaw,
            "resimulated_final_yaw": self.resimulated_final_yaw,
            "final_difference_deg": self.final_difference_deg,
            "first_divergence": (
                None if self.first_divergence is None else self.first_divergence.to_dict()
            ),
            "recorded_initial_yaw": self.recorded_initial_yaw,
            "resimulated_initial_yaw": self.resimulated_initial_yaw,
            "actions": len(self.steps),
            "steps": [s.to_dict() for s in self.steps],
            "settings": self.settings,
        }


def _divergence(
    step: StepComparison, yaw_threshold_deg: float, gap_threshold_mm: float
) -> Divergence | None:
    yd, gd = step.yaw_difference_deg, step.gap_difference_mm
    reasons = []
    if not step.ran:
        reasons.append("not run (the re-simulation had stopped)")
    if (step.recorded_fault is None) != (step.resimulated_fault is None):
        side = "recording" if step.recorded_fault is not None else "re-simulation"
        reasons.append(f"fault in the {side} only: {step.recorded_fault or step.resimulated_fault}")
    if yd is not None and yd > yaw_threshold_deg:
        reasons.append(f"yaw differs by {yd:.3f}°")
    if gd is not None and abs(gd) > gap_threshold_mm:
        reasons.append(f"gap differs by {gd:+.3f} mm")
    if not reasons:
        return None
    return Divergence(step.action, step.label, "; ".join(reasons), yd, gd)


def compare_trial(
    recorded: RecordedTrial,
    simulated: SimulatedTrial,
    *,
    yaw_threshold_deg: float = YAW_THRESHOLD_DEG,
    gap_threshold_mm: float = GAP_THRESHOLD_MM,
    model_gap: ModelGap = "simulator",
) -> TrialComparison:
    """Step by step comparison of ``simulated`` with ``recorded`` (see the module docstring).

    ``model_gap`` ``"simulator"`` compares the recorded gaps with the simulator's (a bag from
    the simulator); ``"drawing"`` with the drawing's width across the jaws at the simulated
    yaw (a bag from hardware, whose jaws touch the part itself, not a collision margin)."""
    by_index = {a.index: a for a in simulated.actions}
    steps = []
    first: Divergence | None = None
    for action in recorded.actions:
        sim = by_index.get(action.index)
        step = StepComparison(
            action=action.index,
            label=action.label(),
            recorded_yaw=action.yaw_after,
            resimulated_yaw=None if sim is None else sim.yaw,
            recorded_gap=None if action.ack is None else action.ack.gap,
            resimulated_gap=(
                None if sim is None else sim.gap if model_gap == "simulator" else sim.width
            ),
            recorded_fault=action.fault,
            resimulated_fault=None if sim is None else sim.fault,
            ran=sim is not None,
            holds_part=action.kind in GAP_ACTIONS,
        )
        steps.append(step)
        if first is None:
            first = _divergence(step, yaw_threshold_deg, gap_threshold_mm)
    return TrialComparison(
        trial=recorded.trial,
        steps=tuple(steps),
        recorded_initial_yaw=recorded.initial_yaw,
        resimulated_initial_yaw=simulated.initial_yaw,
        recorded_final_yaw=recorded.final_yaw,
        resimulated_final_yaw=simulated.final_yaw,
        first_divergence=first,
        settings=asdict(simulated.settings),
    )


def format_comparison(c: TrialComparison) -> str:
    """A few lines per trial, for people."""

    def deg(rad: float | None) -> str:
        return "—" if rad is None else f"{math.degrees(rad) % 360.0:.3f}°"

    fd = c.final_difference_deg
    lines = [
        f"trial {c.trial}: {len(c.steps)} actions, recorded final {deg(c.recorded_final_yaw)}, "
        f"re-simulated {deg(c.resimulated_final_yaw)}"
        + ("" if fd is None else f" (difference {fd:.4f}°)")
    ]
    for s in c.steps:
        yd, gd = s.yaw_difference_deg, s.gap_difference_mm
        gap = "" if s.resimulated_gap is None else f"  gap {1000 * s.resimulated_gap:7.2f} mm"
        if gd is not None:
            gap += f" ({gd:+.3f})"
        yaw = "" if s.resimulated_yaw is None else f"  yaw {deg(s.resimulated_yaw)}"
        if yd is not None:
            yaw += f" ({yd:.4f}°)"
        fault = f"  FAULT {s.resimulated_fault}" if s.resimulated_fault else ""
        lines.append(f"  {s.action:3d} {s.label:<20}{yaw}{gap}{fault}")
    d = c.first_divergence
    lines.append(
        "  no divergence"
        if d is None
        else f"  first divergence at action {d.action} ({d.label}): {d.what}"
    )
    return "\n".join(lines)
