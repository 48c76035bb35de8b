"""The ``orient-cell run`` job: reset the part at random, execute the plan, compare the final
yaw the simulator reports with the plan's predicted orientations.

The comparison is after the fact: the executor never sees ``/part/pose``; only this job reads
it, through :class:`TrialCell`.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

from orient_msgs_json import ExecuteResult, Part, PlanResponse, SimResetResult
from orient_planner_pkg.execution.tracker import angle_distance
from orient_planner_pkg.launch.cell_client import PoseSample

#: a trial is ok when its final yaw is within this of a predicted orientation (deg)
OK_TOLERANCE_DEG = 2.0
#: longest wait for a /part/pose sample after an execution (s)
POSE_TIMEOUT_S = 5.0


class TrialCell(Protocol):
    """What a trial needs from the cell (``CellClient`` implements it)."""

    def reset(self, part: Part, *, seed: int | None = None) -> SimResetResult:
        """Place the part at a random yaw and position drawn from ``seed``."""

    def execute(self, plan: PlanResponse, request_id: str | None = None) -> ExecuteResult:
        """Run the plan on the gripper."""

    def pose_after(self, since: float, timeout: float) -> PoseSample:
        """The first ground-truth pose received after monotonic time ``since``."""


@dataclass(frozen=True)
class TrialRecord:
    """One trial. Yaws in rad (world), ``error_deg`` to the nearest predicted orientation,
    ``wall_s`` the execution's wall time (s), ``message`` the executor's result message."""

    initial_yaw: float
    final_yaw: float
    error_deg: float
    ok: bool
    wall_s: float
    seed: int
    message: str = ""

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready, the keys the issue names plus ``seed`` and ``message``."""
        return {
            "initial_yaw": self.initial_yaw,
            "final_yaw": self.final_yaw,
            "error_deg": self.error_deg,
            "ok": self.ok,
            "wall_s": self.wall_s,
            "seed": self.seed,
            "message": self.message,
        }


@dataclass(frozen=True)
class RunSummary:
    """The whole job; ``to_dict()`` is the ``orient-cell run --json`` document.

    ``bag`` is the path of the recording made during the job, or None.
    """

    part: dict[str, Any]
    action: str
    plan: PlanResponse
    trials: tuple[TrialRecord, ...]
    wall_time_s: float
    bag: str | None = None
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def success_rate(self) -> float:
        """Fraction of trials within OK_TOLERANCE_DEG of a predicted orientation."""
        return sum(t.ok for t in self.trials) / len(self.trials) if self.trials else 0.0

    @property
    def mean_error_deg(self) -> float:
        """Mean error over all trials (deg); NaN with no trials."""
        return sum(t.error_deg for t in self.trials) / len(self.trials) if self.trials else math.nan

    @property
    def worst_error_deg(self) -> float:
        """Largest error over all trials (deg); NaN with no trials."""
        return max((t.error_deg for t in self.trials), default=math.nan)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary."""
        return {
            "part": self.part,
            "action": self.action,
            "plan": self.plan.to_dict(),
            "trials": [t.to_dict() for t in self.trials],
            "success_rate": self.success_rate,
            "mean_error_deg": self.mean_error_deg,
            "worst_error_deg": self.worst_error_deg,
            "wall_time_s": self.wall_time_s,
            "bag": self.bag,
            **self.extra,
        }


def error_to_predicted_deg(final_yaw: float, predicted: Sequence[float]) -> float:
    """Angle (deg) from ``final_yaw`` to the nearest predicted orientation, modulo 2π.

    Raises:
        ValueError: ``predicted`` is empty.
    """
    if not predicted:
        raise ValueError("no predicted orientations to compare with")
    return math.degrees(min(angle_distance(final_yaw, p) for p in predicted))


def run_trials(
    cell: TrialCell,
    part: Part,
    plan: PlanResponse,
    trials: int,
    seed: int,
    progress: Callable[[int, int, TrialRecord], None] = lambda _i, _n, _r: None,
) -> tuple[TrialRecord, ...]:
    """``trials`` trials, trial ``i`` (0-based) reset with seed ``seed + i``.

    Raises:
        CellCallError: a service call failed (an execution that fails is a failed trial, not
            an exception).
    """
    predicted = plan.final_orientations
    records = []
    for i in range(trials):
        trial_seed = seed + i
        placed = cell.reset(part, seed=trial_seed)
        start = time.monotonic()
        result = cell.execute(plan, request_id=f"trial-{i + 1}")
        finished = time.monotonic()
        final = cell.pose_after(finished, POSE_TIMEOUT_S).yaw
        error = error_to_predicted_deg(final, predicted)
        record = TrialRecord(
            initial_yaw=placed.yaw,
            final_yaw=final,
            error_deg=error,
            ok=result.ok and error <= OK_TOLERANCE_DEG,
            wall_s=finished - start,
            seed=trial_seed,
            message=result.message,
        )
        records.append(record)
        progress(i + 1, trials, record)
    return tuple(records)


def format_table(summary: RunSummary) -> str:
    """A plain-text table of the trials and a summary line, for people."""
    name = summary.part.get("name") or "part"
    angles = ", ".join(f"{math.degrees(a):.1f}" for a in summary.plan.jaw_angles)
    finals = ", ".join(f"{math.degrees(a):.1f}" for a in summary.plan.final_orientations)
    lines = [
        f"{name}, {summary.action}: plan [{angles}]° → predicted [{finals}]°",
        f"{'trial':>5}  {'initial°':>9}  {'final°':>8}  {'error°':>7}  {'ok':>3}  {'wall s':>7}",
    ]
    for i, t in enumerate(summary.trials, start=1):
        lines.append(
            f"{i:>5}  {math.degrees(t.initial_yaw) % 360:>9.2f}  "
            f"{math.degrees(t.final_yaw) % 360:>8.2f}  {t.error_deg:>7.3f}  "
            f"{'yes' if t.ok else 'NO':>3}  {t.wall_s:>7.3f}"
        )
    lines.append(
        f"success {summary.success_rate:.0%} ({sum(t.ok for t in summary.trials)}/"
        f"{len(summary.trials)}), mean error {summary.mean_error_deg:.3f}°, worst "
        f"{summary.worst_error_deg:.3f}°, wall {summary.wall_time_s:.1f} s"
        + (f", bag {summary.bag}" if summary.bag else "")
    )
    return "\n".join(lines)


def format_progress(index: int, total: int, record: TrialRecord) -> str:
    """One progress line for stderr."""
    mark = "ok" if record.ok else f"MISS ({record.message})"
    return (
        f"[{index}/{total}] initial {math.degrees(record.initial_yaw) % 360:7.2f}° → final "
        f"{math.degrees(record.final_yaw) % 360:7.2f}°, error {record.error_deg:6.3f}°, "
        f"{record.wall_s:.2f} s, {mark}"
    )
