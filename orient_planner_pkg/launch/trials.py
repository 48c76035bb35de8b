"""The ``orient-cell run`` job: reset the part at random, execute the plan, compare the final
yaw the simulator reports with the plan's predicted orientations.

The comparison is after the fact: the executor never sees ``/part/pose``; only this job reads
it, through :class:`TrialCell`. A trial that misses has one cause (:data:`MISS_CAUSES`):

- ``off_prediction``: the execution finished, but the part lies away from every prediction;
- ``tipped``: the gripper reported ``part_tipped``, or the part ended tilted off its base;
- ``left_jaws``: the gripper reported the part outside the jaws (``part_left_jaws``,
  ``nothing_between_jaws``);
- ``timeout``: the execution (or the call to the executor) ran out of time;
- ``other``: any other fault or failure.

A faulted trial costs that trial only: the next trial's reset clears the fault.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal, Protocol, get_args

from orient_msgs_json import (
    ExecuteResult,
    FailureReason,
    Feasibility,
    Part,
    PlanResponse,
    SimResetResult,
)
from orient_planner_pkg.core.feasibility import format_feasibility
from orient_planner_pkg.execution.tracker import angle_distance
from orient_planner_pkg.launch.cell_client import PoseSample
from orient_planner_pkg.launch.errors import CellCallError

#: a trial is ok when its final yaw is within this of a predicted orientation (deg)
OK_TOLERANCE_DEG = 2.0
#: longest wait for a /part/pose sample after an execution (s)
POSE_TIMEOUT_S = 5.0
#: a part that ends tilted by more than this (rad, ~10°) has tipped even if no fault said so
#: (the simulator's own ``tilt_limit`` default)
TIPPED_TILT_RAD = 0.17

#: codes of a failed execute call that end the job rather than the trial: the cell is gone
CELL_LOST_CODES = frozenset({"link_lost", "executor_lost", "service_unavailable"})

MissCause = Literal["off_prediction", "tipped", "left_jaws", "timeout", "other"]
MISS_CAUSES: tuple[MissCause, ...] = get_args(MissCause)
#: gripper fault codes (GripperState.fault) and the miss cause each one is
FAULT_CAUSES: dict[str, MissCause] = {
    "part_tipped": "tipped",
    "part_left_jaws": "left_jaws",
    "nothing_between_jaws": "left_jaws",
    "timeout": "timeout",
}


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
    ``wall_s`` the execution's wall time (s), ``message`` the executor's result message (or
    the failed call's error); ``cause`` why it missed (None when ok), ``fault_code`` the
    gripper's fault code if one ended it, ``tilt_deg`` the part's final tilt off its base."""

    initial_yaw: float
    final_yaw: float
    error_deg: float
    ok: bool
    wall_s: float
    seed: int
    message: str = ""
    cause: MissCause | None = None
    fault_code: str | None = None
    tilt_deg: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready, the keys the issue names plus ``seed``, ``message``, ``cause``,
        ``fault_code`` and ``tilt_deg``."""
        return {
            "initial_yaw": self.initial_yaw,
            "final_yaw": self.final_yaw,
            "error_deg": self.error_deg,
            "ok": self.ok,
            "wall_s": self.wall_s,
            "seed": self.seed,
            "message": self.message,
            "cause": self.cause,
            "fault_code": self.fault_code,
            "tilt_deg": self.tilt_deg,
        }


@dataclass(frozen=True)
class RunSummary:
    """The whole job; ``to_dict()`` is the ``orient-cell run --json`` document.

    ``bag`` is the path of the recording made during the job, or None; ``feasibility`` the
    part's, checked before the trials (the plan's, or with the simulator's default thickness
    for a part that gives none), None if it could not be checked.
    """

    part: dict[str, Any]
    action: str
    plan: PlanResponse
    trials: tuple[TrialRecord, ...]
    wall_time_s: float
    bag: str | None = None
    extra: dict[str, Any] = field(default_factory=dict)
    feasibility: Feasibility | None = None

    @property
    def misses(self) -> dict[str, int]:
        """Missed trials by cause, every cause of :data:`MISS_CAUSES` listed (0 if none)."""
        counts: dict[str, int] = dict.fromkeys(MISS_CAUSES, 0)
        for t in self.trials:
            if not t.ok:
                counts[t.cause or "other"] += 1
        return counts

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
            "misses": self.misses,
            "feasibility": None if self.feasibility is None else self.feasibility.to_dict(),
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
    """``trials`` trials, trial ``i`` (0-based) reset with seed ``seed + i``. A trial that
    fails (a fault, a timeout, a call to the executor that timed out or was refused) is
    recorded with its cause and the next one runs: its reset clears the fault.

    Raises:
        CellCallError: a reset failed, the executor or the link to the cell was lost
            (:data:`CELL_LOST_CODES`), or the simulator sent no pose after an execution: the
            cell itself is in trouble.
    """
    predicted = plan.final_orientations
    records = []
    for i in range(trials):
        trial_seed = seed + i
        placed = cell.reset(part, seed=trial_seed)
        start = time.monotonic()
        result: ExecuteResult | None = None
        call_error: CellCallError | None = None
        try:
            result = cell.execute(plan, request_id=f"trial-{i + 1}")
        except CellCallError as err:
            if err.code in CELL_LOST_CODES:
                raise  # not this trial's trouble: the cell (or the link to it) is gone
            call_error = err
        finished = time.monotonic()
        pose = cell.pose_after(finished, POSE_TIMEOUT_S)
        error = error_to_predicted_deg(pose.yaw, predicted)
        cause = miss_cause(result, call_error, error, pose.tilt)
        record = TrialRecord(
            initial_yaw=placed.yaw,
            final_yaw=pose.yaw,
            error_deg=error,
            ok=cause is None,
            wall_s=finished - start,
            seed=trial_seed,
            message=result.message if result is not None else f"execute failed: {call_error}",
            cause=cause,
            fault_code=None if result is None else result.fault_code,
            tilt_deg=math.degrees(pose.tilt),
        )
        records.append(record)
        progress(i + 1, trials, record)
    return tuple(records)


def miss_cause(
    result: ExecuteResult | None,
    call_error: CellCallError | None,
    error_deg: float,
    tilt: float = 0.0,
) -> MissCause | None:
    """Why a trial missed, or None when it is on a prediction (see the module docstring).

    ``result`` is the executor's answer (None when the call failed with ``call_error``),
    ``error_deg`` the final yaw's distance to the nearest prediction, ``tilt`` the part's final
    tilt (rad).
    """
    if result is None:
        return "timeout" if call_error is not None and call_error.code == "timeout" else "other"
    if not result.ok:
        if result.reason is FailureReason.TIMEOUT:
            return "timeout"
        if result.reason is FailureReason.FAULT and result.fault_code is not None:
            return FAULT_CAUSES.get(result.fault_code, "other")
        return "other"
    if tilt > TIPPED_TILT_RAD:
        return "tipped"  # done, yet off its base: never a silent wrong result
    return None if error_deg <= OK_TOLERANCE_DEG else "off_prediction"


def format_table(summary: RunSummary) -> str:
    """A plain-text table of the trials and a summary line, for people."""
    name = summary.part.get("name") or "part"
    angles = ", ".join(f"{math.degrees(a):.1f}" for a in summary.plan.jaw_angles)
    finals = ", ".join(f"{math.degrees(a):.1f}" for a in summary.plan.final_orientations)
    units = str(summary.part.get("units", "mm"))
    lines = [
        f"{name}, {summary.action}: plan [{angles}]° → predicted [{finals}]°",
        format_feasibility(summary.feasibility, units),
        f"{'trial':>5}  {'initial°':>9}  {'final°':>8}  {'error°':>7}  {'ok':>3}  {'wall s':>7}"
        "  miss cause",
    ]
    for i, t in enumerate(summary.trials, start=1):
        lines.append(
            f"{i:>5}  {math.degrees(t.initial_yaw) % 360:>9.2f}  "
            f"{math.degrees(t.final_yaw) % 360:>8.2f}  {t.error_deg:>7.3f}  "
            f"{'yes' if t.ok else 'NO':>3}  {t.wall_s:>7.3f}  {t.cause or ''}".rstrip()
        )
    lines.append(
        f"success {summary.success_rate:.0%} ({sum(t.ok for t in summary.trials)}/"
        f"{len(summary.trials)}), mean error {summary.mean_error_deg:.3f}°, worst "
        f"{summary.worst_error_deg:.3f}°, wall {summary.wall_time_s:.1f} s"
        + (f", bag {summary.bag}" if summary.bag else "")
    )
    lines.append("misses by cause: " + ", ".join(f"{k} {v}" for k, v in summary.misses.items()))
    return "\n".join(lines)


def format_progress(index: int, total: int, record: TrialRecord) -> str:
    """One progress line for stderr."""
    mark = "ok" if record.ok else f"MISS, {record.cause} ({record.message})"
    return (
        f"[{index}/{total}] initial {math.degrees(record.initial_yaw) % 360:7.2f}° → final "
        f"{math.degrees(record.final_yaw) % 360:7.2f}°, error {record.error_deg:6.3f}°, "
        f"{record.wall_s:.2f} s, {mark}"
    )
