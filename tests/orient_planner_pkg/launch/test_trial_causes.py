"""Every missed trial of ``orient-cell run`` has one cause, and the exit code says what ended a
command: 0 all on a prediction, 1 some missed, 2 bad input, 4 a cell that could not start."""

from __future__ import annotations

import pytest

from orient_msgs_json import ExecuteResult, FailureReason, InvalidDocumentError, PlanResponse
from orient_planner_pkg import plan
from orient_planner_pkg.core.feasibility import assess_feasibility, format_feasibility
from orient_planner_pkg.launch.errors import (
    BadInputError,
    CellCallError,
    ChildExitedError,
    NotReadyError,
    ParamsFileError,
)
from orient_planner_pkg.launch.trials import (
    MISS_CAUSES,
    OK_TOLERANCE_DEG,
    TIPPED_TILT_RAD,
    RunSummary,
    TrialRecord,
    format_table,
    miss_cause,
)
from orient_planner_pkg.parts import PartFileError
from orient_planner_pkg.tools.cell_cli import EXIT_BAD_INPUT, EXIT_CELL, exit_code_of

RECT = [(-30.0, -20.0), (30.0, -20.0), (30.0, 20.0), (-30.0, 20.0)]
PLAN = PlanResponse(plan(RECT, "squeeze"), "p", "mm")


def _result(
    ok: bool, reason: FailureReason | None = None, fault_code: str | None = None
) -> ExecuteResult:
    return ExecuteResult(
        ok=ok,
        failed_step=None if ok else 1,
        reason=reason,
        message="done" if ok else "failed at step 1",
        steps_done=2 if ok else 0,
        plan=PLAN,
        predicted_orientations=PLAN.final_orientations,
        wall_s=1.0,
        fault_code=fault_code,
    )


@pytest.mark.parametrize(
    ("fault_code", "cause"),
    [
        ("part_tipped", "tipped"),
        ("part_left_jaws", "left_jaws"),
        ("nothing_between_jaws", "left_jaws"),
        ("timeout", "timeout"),
        ("busy", "other"),
        ("jaw_hit_part", "other"),
        (None, "other"),
    ],
)
def test_a_gripper_fault_is_a_miss_with_the_cause_of_its_code(
    fault_code: str | None, cause: str
) -> None:
    assert miss_cause(_result(False, FailureReason.FAULT, fault_code), None, 0.0) == cause


def test_an_execution_timeout_and_a_timed_out_call_are_timeouts() -> None:
    assert miss_cause(_result(False, FailureReason.TIMEOUT), None, 0.0) == "timeout"
    late = CellCallError("/gripper_executor/execute did not answer", code="timeout")
    assert miss_cause(None, late, 0.0) == "timeout"
    gone = CellCallError("/gripper_executor/execute is not available")
    assert miss_cause(None, gone, 0.0) == "other"
    assert miss_cause(_result(False, FailureReason.CANCELLED), None, 0.0) == "other"


def test_a_finished_execution_is_on_a_prediction_off_it_or_tipped() -> None:
    assert miss_cause(_result(True), None, OK_TOLERANCE_DEG) is None
    assert miss_cause(_result(True), None, OK_TOLERANCE_DEG + 0.01) == "off_prediction"
    # done, on the predicted yaw, but lying on a side: tipped, never a silent wrong result
    assert miss_cause(_result(True), None, 0.1, tilt=TIPPED_TILT_RAD + 0.01) == "tipped"
    assert miss_cause(_result(True), None, 0.1, tilt=TIPPED_TILT_RAD - 0.01) is None


def _trial(cause: str | None) -> TrialRecord:
    return TrialRecord(0.1, 0.2, 0.0 if cause is None else 30.0, cause is None, 1.0, 0,
                       cause=cause)  # type: ignore[arg-type]  # fmt: skip


def test_the_summary_counts_misses_by_every_cause_and_prints_them() -> None:
    trials = tuple(_trial(c) for c in (None, "tipped", "tipped", "timeout", None, "left_jaws"))
    summary = RunSummary({"name": "r", "units": "mm"}, "squeeze", PLAN, trials, 3.0)
    assert summary.misses == {
        "off_prediction": 0, "tipped": 2, "left_jaws": 1, "timeout": 1, "other": 0
    }  # fmt: skip
    assert list(summary.misses) == list(MISS_CAUSES)
    assert summary.to_dict()["misses"] == summary.misses
    table = format_table(summary)
    assert "misses by cause: off_prediction 0, tipped 2, left_jaws 1, timeout 1, other 0" in table
    assert table.splitlines()[4].endswith("tipped")


def test_feasibility_lines_name_the_reason_and_where_the_thickness_came_from() -> None:
    tall = assess_feasibility(RECT, 55.0, "mm")
    text = format_feasibility(tall, "mm", "the part's own")
    assert text.startswith("feasibility: NOT FEASIBLE (thickness 55 mm (the part's own)")
    assert "taller_than_narrowest_width:" in text
    flat = format_feasibility(assess_feasibility(RECT, 5.0, "mm"), "mm")
    assert flat == "feasibility: ok (thickness 5 mm, narrowest width 40 mm)"
    assert "not checked" in format_feasibility(assess_feasibility(RECT, None), "mm")
    assert "not checked" in format_feasibility(None, "mm")


@pytest.mark.parametrize(
    ("error", "code"),
    [
        (BadInputError("the planner refused the part"), EXIT_BAD_INPUT),
        (PartFileError("no such part file"), EXIT_BAD_INPUT),
        (ParamsFileError("not a parameters file"), EXIT_BAD_INPUT),
        (InvalidDocumentError("unknown action", pointer="/action"), EXIT_BAD_INPUT),
        (ChildExitedError("planner exited with code 2", exit_code=2), EXIT_BAD_INPUT),
        (ChildExitedError("planner exited with code 1", exit_code=1), EXIT_CELL),
        (ChildExitedError("planner exited with code -9", exit_code=-9), EXIT_CELL),
        (NotReadyError("feeder_sim is not answering"), EXIT_CELL),
        (CellCallError("/feeder_sim/reset did not answer", code="timeout"), EXIT_CELL),
    ],
)
def test_what_ended_a_command_decides_its_exit_code(error: Exception, code: int) -> None:
    assert exit_code_of(error) == code  # type: ignore[arg-type]
    assert EXIT_CELL == 4 and EXIT_BAD_INPUT == 2


def test_the_help_documents_every_exit_code() -> None:
    from orient_planner_pkg.tools.cell_cli import build_parser

    text = build_parser().format_help()
    for line in ("0    run: every trial", "1    run: some trial missed", "2    bad input",
                 "4    the cell could not start", "130  interrupted"):  # fmt: skip
        assert line in text, text


def test_a_lost_cell_ends_the_job_while_a_timed_out_call_costs_one_trial() -> None:
    from orient_msgs_json import Part, SimResetResult
    from orient_planner_pkg.launch.cell_client import PoseSample
    from orient_planner_pkg.launch.trials import CELL_LOST_CODES, run_trials

    class Cell:
        """A cell whose executor call fails with ``code`` on the first trial only."""

        def __init__(self, code: str) -> None:
            self.code, self.calls = code, 0

        def reset(self, part: Part, *, seed: int | None = None) -> SimResetResult:
            return SimResetResult(0.1, (0.0, 0.0), "r")

        def execute(self, plan: PlanResponse, request_id: str | None = None) -> ExecuteResult:
            self.calls += 1
            if self.calls == 1:
                raise CellCallError("execute failed", code=self.code)
            return _result(True)

        def pose_after(self, since: float, timeout: float) -> PoseSample:
            return PoseSample(PLAN.final_orientations[0], since + 0.01)

    part = Part(tuple(RECT))
    records = run_trials(Cell("timeout"), part, PLAN, 2, 0)
    assert [r.cause for r in records] == ["timeout", None]
    for code in sorted(CELL_LOST_CODES):
        with pytest.raises(CellCallError):
            run_trials(Cell(code), part, PLAN, 2, 0)
