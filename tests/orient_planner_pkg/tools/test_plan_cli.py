"""``orient-plan`` as a user runs it: a real process, its stdout, stderr and exit code."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from orient_planner_pkg import plan
from orient_planner_pkg.parts import builtin_part_names, load_builtin_part

EXE = shutil.which("orient-plan", path=str(Path(sys.executable).parent))


def run(*args: str, timeout: float = 60) -> subprocess.CompletedProcess[str]:
    assert EXE is not None, "orient-plan is not installed in this environment"
    return subprocess.run([EXE, *args], capture_output=True, text=True, timeout=timeout)


def test_json_output_is_exactly_the_plan_document() -> None:
    done = run("rectangle", "--json")
    assert done.returncode == 0, done.stderr
    doc = json.loads(done.stdout)
    expected = plan(load_builtin_part("rectangle").vertices).to_dict()
    doc.pop("planning_time_ms"), expected.pop("planning_time_ms")
    assert doc == expected
    assert doc["final_orientations_deg"] == pytest.approx([45.0, 225.0])


def test_table_shows_steps_margins_finals_period_and_timing() -> None:
    done = run("fourgon", "--action", "push-grasp")
    assert done.returncode == 0, done.stderr
    out = done.stdout
    for text in (
        "jaw angle (deg)",
        "margin (deg)",
        "final orientations (deg)",
        "period:",
        "planning time:",
        "action: push_grasp",
    ):
        assert text in out
    assert len([line for line in out.splitlines() if line.strip()[:1].isdigit()]) == 4


def test_part_file_path_and_vertices_option_give_the_same_plan(tmp_path: Path) -> None:
    part = tmp_path / "house.json"
    part.write_text(
        json.dumps({"name": "h", "vertices": [[-25, -33], [25, -33], [25, 20], [0, 45], [-25, 20]]})
    )
    by_file = json.loads(run(str(part), "--action", "push-grasp", "--json").stdout)
    by_vertices = json.loads(
        run(
            "--vertices", "-25,-33 25,-33 25,20 0,45 -25,20", "--action", "push_grasp", "--json"
        ).stdout
    )
    assert by_file["steps"] == by_vertices["steps"]


def test_centre_of_mass_option_changes_a_push_grasp_plan() -> None:
    default = json.loads(run("l_bracket", "--action", "push-grasp", "--json").stdout)
    moved = json.loads(run("l_bracket", "--action", "push-grasp", "--com", "40,8", "--json").stdout)
    assert moved["center_of_mass"] == [40.0, 8.0]
    assert moved["steps"] != default["steps"]


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--vertices", "0,0 1,1 2,2"], "one line"),
        (["--vertices", "0,0 10,0 0,10 10,10"], "crosses"),
        (["--vertices", "0,0 10,0"], "at least 3"),
        (["--vertices", "0,0 10,x 0,10"], "number pairs"),
        (["no_such_part.json"], "cannot read"),
        (["fourgon", "--action", "push-grasp", "--com", "500,0"], "centre of mass"),
    ],
)
def test_invalid_input_exits_2_with_one_error_line(args: list[str], needle: str) -> None:
    done = run(*args)
    assert done.returncode == 2
    assert done.stdout == ""
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and needle in lines[0]


def test_a_file_that_is_not_json_exits_2(tmp_path: Path) -> None:
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    done = run(str(bad))
    assert done.returncode == 2 and "not JSON" in done.stderr


def test_every_shipped_part_file_plans_both_actions() -> None:
    names = builtin_part_names()
    assert {"rectangle", "fourgon", "house"} <= set(names) and len(names) >= 6
    for name in names:
        part = load_builtin_part(name)
        for action in ("squeeze", "push_grasp"):
            assert plan(part.vertices, action, part.center_of_mass).verified


def test_tolerance_options_plan_for_the_class_and_print_its_intervals_and_robustness() -> None:
    done = run("fourgon", "--action", "push-grasp", "--tolerance", "0.2", "--com-tolerance", "0.5")
    assert done.returncode == 0, done.stderr
    out = done.stdout
    assert "tolerance class: vertices ±0.2, centre of mass ±0.5 (part units)" in out
    assert "final orientation intervals (deg), every part of the class: [" in out
    assert "guaranteed up to: vertex tolerance" in out
    doc = json.loads(
        run(
            "fourgon", "--action", "push-grasp", "--tolerance", "0.2", "--com-tolerance", "0.5",
            "--json",
        ).stdout
    )  # fmt: skip
    expected = plan(
        load_builtin_part("fourgon").vertices, "push_grasp", vertex_tolerance=0.2, com_tolerance=0.5
    ).to_dict()
    got = [x for iv in doc["final_orientation_intervals"] for x in iv]
    want = [x for iv in expected["final_orientation_intervals"] for x in iv]
    assert got == pytest.approx(want)
    assert doc["tolerance"] == {"vertex": 0.2, "center_of_mass": 0.5}


def test_min_margin_option_prints_the_margin_asked_for_and_met() -> None:
    done = run("fourgon", "--min-margin", "10")
    assert done.returncode == 0, done.stderr
    assert "(asked ≥ 10.00)" in done.stdout
    smallest = float(done.stdout.split("smallest margin (deg): ")[1].split()[0])
    assert smallest >= 10.0


def test_an_unreachable_min_margin_exits_3_and_names_the_best_margin() -> None:
    done = run("fourgon", "--min-margin", "30")
    assert done.returncode == 3
    assert done.stderr.startswith("error: no plan has every margin at least 30 deg")
    assert "best margin any plan reaches: 10.29 deg" in done.stderr


def test_a_tolerance_without_a_guaranteed_plan_exits_3_and_names_the_largest_one() -> None:
    done = run("fourgon", "--tolerance", "5")
    assert done.returncode == 3
    assert "error: no plan is guaranteed for every part" in done.stderr
    assert "largest tolerance with a guaranteed plan: vertex " in done.stderr


def test_a_negative_tolerance_is_invalid_input() -> None:
    done = run("fourgon", "--tolerance", "-1")
    assert done.returncode == 2
    assert done.stderr.startswith("error: the vertex tolerance must be finite and at least 0")


def test_a_part_file_with_a_thickness_gets_its_feasibility_printed(tmp_path: Path) -> None:
    tall = tmp_path / "tall.json"
    tall.write_text(json.dumps({"vertices": [[-20, -4], [20, -4], [20, 4], [-20, 4]],
                                "thickness": 50, "mass": 0.02}))  # fmt: skip
    done = run(str(tall))
    assert done.returncode == 0, done.stderr  # planned all the same
    assert "feasibility: NOT FEASIBLE (thickness 50 mm (the part's own), narrowest width 8 mm)" in (
        done.stdout
    )
    assert "taller_than_narrowest_width" in done.stdout
    flat = tmp_path / "flat.json"
    flat.write_text(json.dumps({"vertices": [[-20, -4], [20, -4], [20, 4], [-20, 4]],
                                "thickness": 3}))  # fmt: skip
    assert "feasibility: ok" in run(str(flat)).stdout
    assert "feasibility" not in run("rectangle").stdout  # no thickness, nothing to say
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"vertices": [[0, 0], [4, 0], [0, 3]], "thickness": 0}))
    refused = run(str(bad))
    assert refused.returncode == 2 and "/thickness" in refused.stderr
