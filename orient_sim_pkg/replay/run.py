"""``orient-replay BAG --resimulate``: re-simulate the recorded trials of a bag and report where
each parted from its recording (see :mod:`.resimulate` and :mod:`.compare`).

A bag from the simulator holds everything: the placements (the reset service's introspection),
the settings (``/feeder_sim/settings``), the commands and the part's ground truth. A bag from
hardware has no placements, settings or ground truth: it is re-simulated from a chosen initial
yaw, or from each of ``sweep`` evenly spaced ones (the one whose gaps after every close match
the recorded gaps best is reported), with the default settings unless ``--set`` changes some;
its recorded gaps are held against the drawing's width across the jaws at the simulated yaw
(what the model predicts a gripper reads), not against the simulator's own contact gap.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

from orient_msgs_json import Part, graph
from orient_planner_pkg.recording.bag_reader import Bag
from orient_planner_pkg.recording.recorded_trials import (
    MissingInBagError,
    RecordedBag,
    RecordedTrial,
    recorded_trials,
)

from .compare import (
    GAP_THRESHOLD_MM,
    YAW_THRESHOLD_DEG,
    ModelGap,
    TrialComparison,
    compare_trial,
)
from .resimulate import resimulate, trial_settings


@dataclass(frozen=True)
class SweepPoint:
    """One initial yaw of a sweep (rad) and how well its gaps after each close matched (RMS,
    mm; None when the trial has no close)."""

    initial_yaw: float
    rms_gap_difference_mm: float | None
    comparison: TrialComparison


@dataclass(frozen=True)
class TrialReport:
    """A trial's comparison, and the sweep that chose its initial yaw (empty without one)."""

    comparison: TrialComparison
    sweep: tuple[SweepPoint, ...] = ()

    def to_dict(self) -> dict[str, Any]:
        out = self.comparison.to_dict()
        closes = [s for s in self.comparison.steps if s.label.endswith(" close")]
        out["gaps_after_close"] = [
            {
                "action": s.action,
                "recorded_gap_mm": None if s.recorded_gap is None else 1000 * s.recorded_gap,
                "predicted_gap_mm": (
                    None if s.resimulated_gap is None else 1000 * s.resimulated_gap
                ),
                "difference_mm": s.gap_difference_mm,
            }
            for s in closes
        ]
        if self.sweep:
            out["sweep"] = [
                {
                    "initial_yaw": p.initial_yaw,
                    "initial_yaw_deg": math.degrees(p.initial_yaw),
                    "rms_gap_difference_mm": p.rms_gap_difference_mm,
                    "first_divergence": (
                        None
                        if p.comparison.first_divergence is None
                        else p.comparison.first_divergence.to_dict()
                    ),
                }
                for p in self.sweep
            ]
        return out


@dataclass(frozen=True)
class Report:
    """The whole report; ``to_dict()`` is the ``--json`` document."""

    bag: str
    ground_truth: bool
    settings_source: str
    trials: tuple[TrialReport, ...]

    def to_dict(self) -> dict[str, Any]:
        return {
            "bag": self.bag,
            "ground_truth": self.ground_truth,
            "settings_source": self.settings_source,
            "trials": [t.to_dict() for t in self.trials],
        }


def rms_gap_difference_mm(c: TrialComparison) -> float | None:
    """RMS of the gap differences after every close (mm), None without a comparable close."""
    diffs = [
        s.gap_difference_mm
        for s in c.steps
        if s.label.endswith(" close") and s.gap_difference_mm is not None
    ]
    if not diffs:
        return None
    return math.sqrt(sum(d * d for d in diffs) / len(diffs))


def with_part(trial: RecordedTrial, part: Part) -> RecordedTrial:
    """``trial`` with ``part`` in place of its recorded one (a recorded reset keeps the yaw and
    position it placed the part at)."""
    reset = trial.reset
    if reset is not None:
        placed = trial.placed
        yaw = reset.yaw if placed is None else placed.yaw
        position = reset.position if placed is None else placed.position
        reset = replace(reset, part=part, yaw=yaw, position=position, seed=None)
    return replace(trial, part=part, reset=reset)


def _sweep_key(p: SweepPoint) -> float:
    return math.inf if p.rms_gap_difference_mm is None else p.rms_gap_difference_mm


def _choose(recorded: RecordedBag, trial: int | None) -> list[RecordedTrial]:
    if trial is None:
        return list(recorded.trials)
    chosen = [t for t in recorded.trials if t.trial == trial]
    if not chosen:
        n = len(recorded.trials)
        raise MissingInBagError(f"no trial {trial} in {recorded.path}: it has trials 1 to {n}")
    return chosen


def resimulate_bag(
    bag: Bag,
    *,
    trial: int | None = None,
    overrides: Mapping[str, float | int] | None = None,
    initial_yaw: float | None = None,
    sweep: int | None = None,
    yaw_threshold_deg: float = YAW_THRESHOLD_DEG,
    gap_threshold_mm: float = GAP_THRESHOLD_MM,
    default_settings: bool = False,
    part: Part | None = None,
) -> Report:
    """Re-simulate ``trial`` (all when None) of ``bag`` and compare (module docstring).

    ``part`` replaces every trial's recorded part (the part a bag from hardware does not name,
    or another drawing to hold against the recording); a recorded placement then keeps its yaw
    and position, its seed is not used.

    Raises:
        MissingInBagError: no commands, no such trial, no part, a simulator bag without
            ``/feeder_sim/settings`` (unless ``default_settings``), a hardware bag without an
            ``initial_yaw`` or ``sweep``.
        SimError: the simulator cannot run the recorded part or placement.
    """
    recorded = recorded_trials(bag)
    chosen = _choose(recorded, trial)
    changes = dict(overrides or {})
    hardware = not recorded.has_pose
    if hardware and initial_yaw is None and sweep is None:
        raise MissingInBagError(
            f"{bag.path} has no {graph.PART_POSE.name} (a bag from hardware?): give "
            "--initial-yaw DEG or --sweep N to re-simulate it"
        )
    if not hardware and not recorded.has_settings and not default_settings:
        raise MissingInBagError(
            f"{bag.path} has no {graph.SIMULATOR_SETTINGS.name} (recorded before the simulator "
            "latched its settings?): pass --default-settings to re-simulate with the defaults"
        )
    source = "recorded" if recorded.has_settings else "defaults"
    if changes:
        source += " with " + ", ".join(f"{k}={v}" for k, v in sorted(changes.items()))
    reports = []
    for t in chosen:
        if part is not None:
            t = with_part(t, part)
        if t.part is None:
            raise MissingInBagError(
                f"trial {t.trial} of {bag.path} has no part: no {graph.RESET.name}, "
                f"{graph.EXECUTE.name} or {graph.PLAN.name} request with one"
            )
        if not t.actions:
            raise MissingInBagError(f"trial {t.trial} of {bag.path} has no gripper commands")
        settings = trial_settings(t.settings, changes)
        model: ModelGap = "drawing" if hardware else "simulator"
        if sweep is not None and initial_yaw is None:
            points = []
            for k in range(sweep):
                yaw = 2.0 * math.pi * k / sweep
                sim = resimulate(t, settings, initial_yaw=yaw)
                c = compare_trial(
                    t, sim, yaw_threshold_deg=yaw_threshold_deg,
                    gap_threshold_mm=gap_threshold_mm, model_gap=model,
                )  # fmt: skip
                points.append(SweepPoint(yaw, rms_gap_difference_mm(c), c))
            best = min(points, key=_sweep_key)
            reports.append(TrialReport(best.comparison, tuple(points)))
        else:
            sim = resimulate(t, settings, initial_yaw=initial_yaw)
            c = compare_trial(
                t, sim, yaw_threshold_deg=yaw_threshold_deg,
                gap_threshold_mm=gap_threshold_mm, model_gap=model,
            )  # fmt: skip
            reports.append(TrialReport(c))
    return Report(str(bag.path), not hardware, source, tuple(reports))
