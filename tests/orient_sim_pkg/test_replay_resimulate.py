"""``orient-replay BAG --resimulate``: a recorded trial re-runs on a fresh simulator to what was
recorded, a changed setting is found where it first matters, a bag from hardware is held
against the model's gaps, and bad input is one line and exit 2."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from replay_bags import SAMPLE, copy_without, hardware_copy, with_recorded_fault

from orient_planner_pkg.recording.bag_reader import read_bag
from orient_planner_pkg.recording.recorded_trials import recorded_trials
from orient_sim_pkg.errors import SettingsError
from orient_sim_pkg.physics.settings import SimSettings
from orient_sim_pkg.replay.resimulate import parse_overrides, trial_settings

DETERMINISM_DEG = 0.05


def replay(*args: str, timeout: float = 600.0) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "orient_planner_pkg.tools.replay_cli", *args],
        capture_output=True,
        text=True,
        timeout=timeout,
        check=False,
    )


def report_of(run: subprocess.CompletedProcess[str]) -> dict[str, Any]:
    report: dict[str, Any] = json.loads(run.stdout)  # one document, nothing else on stdout
    return report


# -- what the bag holds ---------------------------------------------------------------------


def test_the_sample_bag_holds_placements_settings_part_plan_and_every_acknowledged_action() -> None:
    recorded = recorded_trials(read_bag(SAMPLE))
    assert recorded.has_pose and recorded.has_settings and len(recorded.trials) == 3
    for trial in recorded.trials:
        assert trial.reset is not None and trial.reset.seed is not None
        assert trial.placed is not None and trial.part is not None and trial.plan is not None
        assert trial.settings is not None and trial.settings["jaw_friction"] == 0.0
        assert trial_settings(trial.settings, {}) == SimSettings()  # recorded with defaults
        # push-grasp, 4 steps: push close retract open each, and the 3 jaw angles that move
        assert len(trial.actions) == 4 * 4 + 3
        assert [a.kind for a in trial.actions[:5]] == [
            "push",
            "close",
            "retract",
            "open",
            "jaw_angle",
        ]
        for action in trial.actions:
            assert action.ack is not None and action.fault is None
            assert action.yaw_after is not None
        last = trial.actions[-1].yaw_after
        assert last is not None and trial.final_yaw is not None
        assert abs(math.remainder(last - trial.final_yaw, 2 * math.pi)) < 1e-6


# -- determinism ----------------------------------------------------------------------------


def test_the_sample_bag_resimulates_to_every_recorded_final_yaw_within_0_05_degrees(
    tmp_path: Path,
) -> None:
    figure = tmp_path / "traces.png"
    run = replay(str(SAMPLE), "--resimulate", "--json", "--plot", str(figure))
    assert run.returncode == 0, run.stderr
    report = report_of(run)
    assert report["bag"] == str(SAMPLE) and report["settings_source"] == "recorded"
    assert [t["trial"] for t in report["trials"]] == [1, 2, 3]
    for trial in report["trials"]:
        assert trial["first_divergence"] is None
        assert trial["final_difference_deg"] < DETERMINISM_DEG
        recorded, again = trial["recorded_final_yaw"], trial["resimulated_final_yaw"]
        assert abs(math.degrees(math.remainder(recorded - again, 2 * math.pi))) < DETERMINISM_DEG
        assert all(s["yaw_difference_deg"] < DETERMINISM_DEG for s in trial["steps"])
        gaps = [s["gap_difference_mm"] for s in trial["steps"] if s["label"].endswith("close")]
        assert len(gaps) == 4 and all(abs(g) < 0.05 for g in gaps)
    assert figure.stat().st_size > 10_000 and figure.read_bytes()[:4] == b"\x89PNG"


# -- a changed setting ----------------------------------------------------------------------


def test_a_higher_jaw_friction_is_found_at_the_first_action_it_changes() -> None:
    run = replay(str(SAMPLE), "--resimulate", "--trial", "2", "--set", "jaw_friction=0.3", "--json")
    assert run.returncode == 1, run.stderr  # a divergence was found
    (trial,) = report_of(run)["trials"]
    assert trial["trial"] == 2 and trial["settings"]["jaw_friction"] == 0.3
    found = trial["first_divergence"]
    steps = trial["steps"]
    # the first action whose yaw differs by more than the threshold (0.5°), and nothing before
    first = next(s for s in steps if s["yaw_difference_deg"] > 0.5)
    assert found["action"] == first["action"] and found["by_deg"] == first["yaw_difference_deg"]
    assert all(s["yaw_difference_deg"] <= 0.5 for s in steps[: first["action"] - 1])
    # friction acts only where the jaws touch the part. This trial's first push and squeeze
    # (#17, #18) leave the part on a flat that friction does not move; its second push (#21)
    # slides the part along the pushing jaw, and there friction turns it less
    assert [s["label"] for s in steps[:2]] == ["#17 push", "#18 close"]
    assert found["label"] == "#21 push" and found["by_deg"] > 5.0


def test_a_fault_in_the_recording_only_is_the_divergence_and_a_resent_angle_is_one_action(
    tmp_path: Path,
) -> None:
    bag = with_recorded_fault(tmp_path / "faulted.mcap", seq=38)
    trial = recorded_trials(read_bag(bag)).trials[2]
    assert len(trial.actions) == 19  # the 3 re-sent jaw angles are not actions of their own
    faulted = trial.actions[6]
    assert faulted.label() == "#38 close" and faulted.ack is None
    assert faulted.fault is not None and faulted.fault.startswith("part_tipped")
    assert all(a.fault is None for a in trial.actions[:6])
    run = replay(str(bag), "--resimulate", "--trial", "3", "--json")
    assert run.returncode == 1, run.stderr
    (report,) = report_of(run)["trials"]
    found = report["first_divergence"]
    assert found["action"] == 7 and "fault in the recording only" in found["what"]
    assert all(s["yaw_difference_deg"] == 0.0 for s in report["steps"][:6])


# -- a bag from hardware --------------------------------------------------------------------


def test_a_hardware_bag_is_held_against_the_gaps_the_model_predicts(tmp_path: Path) -> None:
    # the "hardware" is the simulator with its topics taken away: its jaws stop at the part's
    # collision margins, about 0.96 mm wider than the drawing, which is what the report shows
    bag = hardware_copy(tmp_path / "hardware.mcap")
    sample_trial = recorded_trials(read_bag(SAMPLE)).trials[0]
    assert sample_trial.initial_yaw is not None
    start_deg = f"{math.degrees(sample_trial.initial_yaw):.3f}"
    run = replay(str(bag), "--resimulate", "--trial", "1", "--initial-yaw", start_deg, "--json")
    assert run.returncode == 1, run.stderr
    report = report_of(run)
    assert report["ground_truth"] is False and report["settings_source"] == "defaults"
    (trial,) = report["trials"]
    assert trial["recorded_final_yaw"] is None and trial["resimulated_final_yaw"] is not None
    closes = trial["gaps_after_close"]
    assert [c["action"] for c in closes] == [2, 7, 12, 17]
    differences = [c["difference_mm"] for c in closes]
    for close in closes:
        assert close["recorded_gap_mm"] > 80.0
        assert close["difference_mm"] == pytest.approx(
            close["predicted_gap_mm"] - close["recorded_gap_mm"]
        )
    assert all(-1.2 < d < -0.7 for d in differences), differences
    assert max(differences) - min(differences) < 0.1  # one offset: the same part, every close
    found = trial["first_divergence"]
    assert found["action"] == 2 and found["by_mm"] == differences[0] and found["by_deg"] is None


def test_a_sweep_of_initial_yaws_ranks_them_by_how_well_the_gaps_match(tmp_path: Path) -> None:
    bag = hardware_copy(tmp_path / "hardware.mcap")
    run = replay(str(bag), "--resimulate", "--trial", "3", "--sweep", "3", "--json")
    assert run.returncode == 1, run.stderr  # the 0.96 mm offset, as above
    (trial,) = report_of(run)["trials"]
    sweep = trial["sweep"]
    assert [round(p["initial_yaw_deg"]) for p in sweep] == [0, 120, 240]
    rms = [p["rms_gap_difference_mm"] for p in sweep]
    best = min(rms)
    assert trial["gaps_after_close"] and best == pytest.approx(
        math.sqrt(sum(c["difference_mm"] ** 2 for c in trial["gaps_after_close"]) / 4)
    )
    assert max(rms) > best  # the yaws are told apart by their gaps


def test_a_part_larger_than_its_drawing_shows_at_the_first_close(tmp_path: Path) -> None:
    bag = hardware_copy(tmp_path / "hardware.mcap")
    drawing = {"name": "4-gon, 10% larger", "units": "mm"}
    drawing["vertices"] = [
        [1.1 * x, 1.1 * y] for x, y in ((-42, -41), (48, -41), (39, 25), (-34, 59))
    ]
    (tmp_path / "larger.json").write_text(json.dumps(drawing))
    start_deg = f"{math.degrees(recorded_trials(read_bag(SAMPLE)).trials[0].initial_yaw or 0):.3f}"
    run = replay(
        str(bag), "--resimulate", "--trial", "1", "--initial-yaw", start_deg,
        "--part", str(tmp_path / "larger.json"), "--json",
    )  # fmt: skip
    assert run.returncode == 1, run.stderr
    (trial,) = report_of(run)["trials"]
    closes = trial["gaps_after_close"]
    # 10% wider than the recorded part everywhere (less the simulator's 0.96 mm margin)
    for close in closes:
        expected = 0.1 * (close["recorded_gap_mm"] - 0.96) - 0.96
        assert close["difference_mm"] == pytest.approx(expected, abs=0.6)
    assert trial["first_divergence"]["action"] == 2 and trial["first_divergence"]["by_mm"] > 5.0


# -- bad input ------------------------------------------------------------------------------


def one_line_error(capsys: pytest.CaptureFixture[str], *argv: str) -> str:
    """Run the tool in this process (no simulator starts before the input is checked)."""
    from orient_planner_pkg.tools.replay_cli import main

    assert main(list(argv)) == 2
    out, err = capsys.readouterr()
    assert out == ""
    lines = [line for line in err.splitlines() if not line.startswith("pybullet build")]
    assert len(lines) == 1, err
    return lines[0]


def test_an_unknown_setting_is_one_line_naming_it_and_exit_2(
    capsys: pytest.CaptureFixture[str],
) -> None:
    line = one_line_error(capsys, str(SAMPLE), "--resimulate", "--set", "jaw_fricton=0.3")
    assert "unknown setting 'jaw_fricton'" in line and "jaw_friction" in line


def test_a_trial_that_does_not_exist_is_one_line_and_exit_2(
    capsys: pytest.CaptureFixture[str],
) -> None:
    line = one_line_error(capsys, str(SAMPLE), "--resimulate", "--trial", "9")
    assert "no trial 9" in line and "1 to 3" in line


def test_a_bag_without_commands_names_the_missing_topics(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bag = copy_without(SAMPLE, tmp_path / "no_commands.mcap", lambda t: t.startswith("/gripper/"))
    line = one_line_error(capsys, str(bag), "--resimulate")
    assert "/gripper/command" in line and "/gripper/jaw_angle_cmd" in line


def test_a_hardware_bag_without_an_initial_yaw_names_part_pose(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bag = hardware_copy(tmp_path / "hardware.mcap")
    line = one_line_error(capsys, str(bag), "--resimulate")
    assert "/part/pose" in line and "--initial-yaw" in line


def test_a_simulator_bag_without_settings_names_them(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bag = copy_without(SAMPLE, tmp_path / "old.mcap", lambda t: t == "/feeder_sim/settings")
    line = one_line_error(capsys, str(bag), "--resimulate")
    assert "/feeder_sim/settings" in line and "--default-settings" in line


def test_a_bag_without_any_part_names_the_requests_it_looked_for(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bag = copy_without(SAMPLE, tmp_path / "no_part.mcap", lambda t: t.endswith("_service_event"))
    line = one_line_error(capsys, str(bag), "--resimulate", "--default-settings")
    assert "no part" in line and "/feeder_sim/reset" in line


def test_a_part_file_that_cannot_be_read_is_one_line_and_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    line = one_line_error(
        capsys, str(SAMPLE), "--resimulate", "--part", str(tmp_path / "missing.json")
    )
    assert "missing.json" in line


@pytest.mark.parametrize(
    ("pairs", "words"),
    [
        (["jaw_friction"], "NAME=VALUE"),
        (["jaw_friction=much"], "float"),
        (["solver_iterations=2.5"], "int"),
        (["jaw_friction=3"], "outside"),
    ],
)
def test_a_bad_set_value_is_refused_with_its_reason(pairs: list[str], words: str) -> None:
    with pytest.raises(SettingsError, match=words):
        parse_overrides(pairs)


def test_set_values_take_the_kind_of_their_setting() -> None:
    values = parse_overrides(["jaw_friction=0.3", "solver_iterations=200"])
    assert values == {"jaw_friction": 0.3, "solver_iterations": 200}
    assert isinstance(values["solver_iterations"], int)
    assert trial_settings({"jaw_friction": 0.1, "seed": 4}, values).jaw_friction == 0.3
