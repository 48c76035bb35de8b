"""``orient-validate`` as a user runs it: a real process, its stdout, stderr and exit code."""

from __future__ import annotations

import json
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from orient_planner_pkg.parts import builtin_part_path

EXE = shutil.which("orient-validate", path=str(Path(sys.executable).parent))
PLAN = shutil.which("orient-plan", path=str(Path(sys.executable).parent))


def run(*args: str, timeout: float = 120) -> subprocess.CompletedProcess[str]:
    assert EXE is not None, "orient-validate is not installed in this environment"
    return subprocess.run([EXE, *args], capture_output=True, text=True, timeout=timeout)


def test_json_is_exactly_one_document_with_the_rate_and_its_interval() -> None:
    done = run(
        "fourgon",
        "--mode",
        "math",
        "--samples",
        "3000",
        "--tolerance",
        "0.3",
        "--workers",
        "2",
        "--json",
    )
    assert done.returncode == 0, done.stderr
    doc = json.loads(done.stdout)  # the whole of stdout is one document
    assert doc["samples"] == doc["trials"] == 3000
    assert doc["success_rate"] == 1.0
    lo, hi = doc["confidence_interval"]
    assert 0.998 < lo < 1.0 and hi == 1.0
    assert set(doc["misses"]) == {"off_prediction", "tipped", "left_jaws", "fault"}
    assert len(doc["plan"]["jaw_angles_deg"]) == 4


def test_the_same_seed_gives_the_same_digest_with_one_or_two_workers() -> None:
    common = (
        "house",
        "--action",
        "push-grasp",
        "--mode",
        "math",
        "--samples",
        "2000",
        "--tolerance",
        "1.5",
        "--com-tolerance",
        "1.5",
        "--nominal-plan",
        "--json",
    )
    one = json.loads(run(*common, "--workers", "1").stdout)
    two = json.loads(run(*common, "--workers", "2").stdout)
    assert one["digest"] == two["digest"]
    assert one["misses"] == two["misses"]


def test_table_and_figure(tmp_path: Path) -> None:
    figure = tmp_path / "v.png"
    done = run(
        "rectangle",
        "--mode",
        "math",
        "--samples",
        "500",
        "--tolerance",
        "0.5",
        "--plot",
        str(figure),
    )
    assert done.returncode == 0, done.stderr
    assert "success: 500 of 500 = 100.00%" in done.stdout
    assert "95% interval [99.24%, 100.00%]" in done.stdout
    assert figure.stat().st_size > 10_000


def test_a_plan_file_from_orient_plan_is_validated_and_one_of_another_part_is_refused(
    tmp_path: Path,
) -> None:
    plan_file = tmp_path / "plan.json"
    made = subprocess.run([PLAN, "fourgon", "--json"], capture_output=True, text=True, timeout=60)
    plan_file.write_text(made.stdout)
    done = run("fourgon", "--plan", str(plan_file), "--mode", "math", "--samples", "200", "--json")
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["successes"] == 200
    wrong = run("house", "--plan", str(plan_file), "--mode", "math", "--samples", "20")
    assert wrong.returncode == 2
    assert wrong.stderr.startswith("error: the plan was made for another part")


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("nosuchpart",), "error: no built-in part 'nosuchpart'"),
        (("fourgon", "--tolerance", "80"), "error: the vertex tolerance 80 is not smaller"),
        (("fourgon", "--friction", "0,3"), "error: jaw friction must lie in [0.0, 1.0]"),
        (("fourgon", "--friction", "a,b"), "error: --friction must be LO,HI numbers"),
        (("fourgon", "--set", "time_step=9"), "error: --set: time_step = 9.0 is outside"),
    ],
)
def test_bad_input_is_one_error_line_and_exit_2(args: tuple[str, ...], message: str) -> None:
    done = run(*args, "--samples", "10")
    assert done.returncode == 2
    assert done.stdout == ""
    assert done.stderr.startswith(message), done.stderr
    assert done.stderr.count("\n") == 1


def test_an_unreachable_cluster_is_an_error_within_the_bound() -> None:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    started = time.monotonic()
    done = run("fourgon", "--samples", "10", "--backend", "ray", "--address", f"127.0.0.1:{port}")
    assert done.returncode == 2
    assert done.stderr.startswith(f"error: no Ray cluster answers at 127.0.0.1:{port}")
    assert time.monotonic() - started < 30


def test_a_tolerance_without_a_guaranteed_plan_is_a_refusal_with_exit_3(tmp_path: Path) -> None:
    from orient_planner_pkg.parts.population import population_part

    part = tmp_path / "narrow.json"
    part.write_text(json.dumps(population_part(50).to_part().to_dict()))
    done = run(str(part), "--mode", "math", "--samples", "10", "--tolerance", "0.5")
    assert done.returncode == 3
    assert "--nominal-plan" in done.stderr
    nominal = run(
        str(part),
        "--mode",
        "math",
        "--samples",
        "500",
        "--tolerance",
        "0.5",
        "--nominal-plan",
        "--json",
    )
    assert nominal.returncode == 0
    assert json.loads(nominal.stdout)["misses"]["off_prediction"] > 50


def test_a_catalogue_gives_one_table_and_figure_and_names_a_bad_file(tmp_path: Path) -> None:
    folder = tmp_path / "parts"
    folder.mkdir()
    for name in ("rectangle", "house"):
        shutil.copy(builtin_part_path(name), folder / f"{name}.json")
    (folder / "broken.json").write_text('{"vertices": [[0, 0], [1, 1]]}')
    (folder / "notes.txt").write_text("not a part")
    figure, report = tmp_path / "cat.png", tmp_path / "cat.md"
    done = run(
        "--catalogue",
        str(folder),
        "--mode",
        "math",
        "--samples",
        "300",
        "--tolerance",
        "0.2",
        "--plot",
        str(figure),
        "--report",
        str(report),
    )
    assert done.returncode == 0, done.stderr
    lines = [ln for ln in done.stdout.splitlines() if ln.startswith("| ")]
    assert len(lines) == 2 + 3  # header, rule, one row per part file (not notes.txt)
    assert lines[2].startswith("| broken.json | error:")
    assert lines[3].startswith("| house.json | squeeze | 2 | 300 | 100.00% |")
    assert lines[4].startswith("| rectangle.json | squeeze | 2 | 300 | 100.00% |")
    assert figure.stat().st_size > 5_000
    assert "| house.json |" in report.read_text()
    as_json = run("--catalogue", str(folder), "--mode", "math", "--samples", "50", "--json")
    assert [r["file"] for r in json.loads(as_json.stdout)["parts"]] == [
        "broken.json",
        "house.json",
        "rectangle.json",
    ]


def test_a_part_too_large_for_the_jaws_is_refused_before_any_trial(tmp_path: Path) -> None:
    big = tmp_path / "plate.json"
    big.write_text(json.dumps({"vertices": [[0, 0], [400, 0], [400, 200], [0, 200]]}))
    done = run(str(big), "--samples", "10")
    assert done.returncode == 2
    # 0.067 m placement (0.015 m scaled to its 447 mm diameter) + 0.224 m radius
    assert done.stderr.startswith("error: the part reaches 0.291 m from the wrist")


def test_the_ray_backend_starts_ray_here_and_gives_the_local_digest() -> None:
    pytest.importorskip("ray", reason="Ray is not installed (it is in the test extras)")
    common = ("fourgon", "--mode", "math", "--samples", "3000", "--tolerance", "0.3", "--json")
    on_ray = run(*common, "--backend", "ray", "--workers", "2", timeout=240)
    assert on_ray.returncode == 0, on_ray.stderr
    assert on_ray.stderr == ""
    local = run(*common)
    assert json.loads(on_ray.stdout)["digest"] == json.loads(local.stdout)["digest"]
    assert json.loads(on_ray.stdout)["backend"] == "ray"


def test_the_part_files_own_thickness_is_used_unless_thickness_is_given(tmp_path: Path) -> None:
    part = tmp_path / "thick.json"
    doc = json.loads(builtin_part_path("rectangle").read_text())
    doc["thickness"] = 25
    part.write_text(json.dumps(doc))
    own = run(str(part), "--mode", "math", "--samples", "10", "--json")
    assert own.returncode == 0, own.stderr
    assert json.loads(own.stdout)["thickness_m"] == pytest.approx(0.025)
    given = run(str(part), "--mode", "math", "--samples", "10", "--thickness", "5", "--json")
    assert json.loads(given.stdout)["thickness_m"] == pytest.approx(0.005)
