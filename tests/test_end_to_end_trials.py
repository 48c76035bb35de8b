"""End to end, over real DDS with the real pybullet simulator: a fault costs one trial only,
``orient-cell run`` reports feasibility and misses by cause with its documented exit codes, and
one seeded part of every category of the population runs through the whole cell."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import threading
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from ros_helpers import NodeProcess, next_domain_id, ros_env

from orient_msgs_json import GripperState, Part
from orient_planner_pkg.launch.cell_client import CellClient
from orient_planner_pkg.launch.trials import MISS_CAUSES
from orient_planner_pkg.parts.population import CATEGORIES, population_part

pytestmark = pytest.mark.timeout(240)

CELL = [sys.executable, "-m", "orient_planner_pkg.tools.cell_cli"]
#: 6 mm wide and 60 mm tall: it tips whenever a jaw pushes it across its width (table friction
#: 0.4 holds its base while the jaw pushes at least a few mm up)
TALL_BAR = Part(
    vertices=((-20.0, -3.0), (20.0, -3.0), (20.0, 3.0), (-20.0, 3.0)),
    units="mm",
    name="tall_bar",
    thickness=60.0,
)
FLAT_RECT = Part(
    vertices=((-30.0, -20.0), (30.0, -20.0), (30.0, 20.0), (-30.0, 20.0)),
    units="mm",
    name="flat_rect",
    thickness=5.0,
)
#: one seeded member of each category (seed 0; index, action): flat (not tall), 20–150 mm
#: across, at least 2 mm thick, plans of at most 9 steps whose margins are all ≥ 1°
CATEGORY_MEMBERS: dict[str, tuple[int, str]] = {
    "convex": (0, "squeeze"),
    "integer": (8, "push-grasp"),
    "acute": (9, "push-grasp"),
    "sliver": (10, "squeeze"),
    "symmetric": (11, "squeeze"),
    "near_regular": (5, "squeeze"),
    "non_convex": (27, "push-grasp"),
}


@pytest.fixture(scope="module")
def running_cell(tmp_path_factory: pytest.TempPathFactory) -> Iterator[int]:
    """``orient-cell up`` in the background; the tests' jobs and clients use it."""
    domain = next_domain_id()
    logs = tmp_path_factory.mktemp("cell-logs")
    argv = [*CELL, "up", "--domain-id", str(domain), "--log-dir", str(logs), "--no-bag"]
    with NodeProcess(argv, domain) as cell:
        cell.wait_for_output(r"cell up on ROS_DOMAIN_ID", 90.0)
        yield domain
        assert cell.stop(signal.SIGTERM, timeout=30.0) == 0


def _write_part(path: Path, part: Part) -> str:
    path.write_text(json.dumps(part.to_dict()), encoding="utf-8")
    return str(path)


def _run(
    domain: int, part: str, action: str, trials: int, seed: int, *extra: str
) -> subprocess.CompletedProcess[str]:
    argv = [*CELL, "run", "--part", part, "--action", action, "--trials", str(trials)]
    argv += ["--seed", str(seed), "--json", "--domain-id", str(domain), "--no-bag", *extra]
    return subprocess.run(
        argv, env=ros_env(domain), capture_output=True, text=True, timeout=200, check=False
    )


class _States:
    """Every /gripper/state the client's node receives (bounded waits)."""

    def __init__(self, client: CellClient) -> None:
        from std_msgs.msg import String

        self.states: list[GripperState] = []
        self._cond = threading.Condition()
        client.node.create_subscription(String, "/gripper/state", self._on, 50)

    def _on(self, msg: Any) -> None:
        with self._cond:
            self.states.append(GripperState.from_json(msg.data))
            self._cond.notify_all()

    def wait_newer(self, count: int, timeout: float = 10.0) -> GripperState:
        with self._cond:
            assert self._cond.wait_for(lambda: len(self.states) > count, timeout), "no state"
            return self.states[-1]


def test_a_reset_after_a_fault_clears_it_and_the_next_plan_runs_at_once(
    running_cell: int,
) -> None:
    domain = running_cell
    with CellClient(domain, "fault_reset_client") as cell:
        states = _States(cell)
        tall_plan = cell.plan(TALL_BAR, "push_grasp")
        flat_plan = cell.plan(FLAT_RECT, "squeeze")
        assert tall_plan.feasibility is not None and not tall_plan.feasibility.feasible
        assert flat_plan.feasibility is not None and flat_plan.feasibility.feasible
        for cycle in range(3):
            # across the bar's width at the first push: it tips over
            cell.reset(TALL_BAR, yaw=0.3 * cycle, position=(0.0, 0.0))
            tipped = cell.execute(tall_plan, request_id=f"tip-{cycle}")
            assert not tipped.ok and tipped.failed_step == 1, tipped.message
            assert tipped.reason == "fault" and tipped.fault_code == "part_tipped", tipped
            assert "before the plan" not in tipped.message
            seen = len(states.states)
            cell.reset(FLAT_RECT, seed=cycle)
            # the cleared state: idle, no fault, the jaws open wider than the part
            cleared = states.wait_newer(seen)
            assert (cleared.phase, cleared.fault, cleared.seq) == ("idle", None, 0), cleared
            assert cleared.gap > 0.072  # the rectangle's diagonal
            done = cell.execute(flat_plan, request_id=f"after-{cycle}")  # no wait in between
            assert done.ok, done.message
            assert done.fault_code is None


def test_orient_cell_run_goes_on_after_faulted_trials_and_counts_them_by_cause(
    running_cell: int, tmp_path: Path
) -> None:
    part = _write_part(tmp_path / "tall_bar.json", TALL_BAR)
    done = _run(running_cell, part, "push-grasp", 3, 5)
    assert done.returncode == 1, done.stderr  # some trial missed
    doc = json.loads(done.stdout)
    assert len(doc["trials"]) == 3
    assert doc["misses"] == {c: (3 if c == "tipped" else 0) for c in MISS_CAUSES}
    for trial in doc["trials"]:
        assert trial["cause"] == "tipped" and trial["fault_code"] == "part_tipped", trial
        assert "before the plan" not in trial["message"]  # each trial really ran
    feasibility = doc["feasibility"]
    assert feasibility["feasible"] is False
    assert [r["code"] for r in feasibility["reasons"]] == ["taller_than_narrowest_width"]
    assert feasibility["thickness"] == 60.0 and feasibility["narrowest_width"] == 6.0
    err = done.stderr
    assert "feasibility: NOT FEASIBLE" in err
    assert err.index("feasibility: NOT FEASIBLE") < err.index("[1/3]")  # before the trials


def test_the_table_summary_lists_misses_by_cause(running_cell: int, tmp_path: Path) -> None:
    part = _write_part(tmp_path / "tall_bar.json", TALL_BAR)
    argv = [*CELL, "run", "--part", part, "--action", "push-grasp", "--trials", "1"]
    argv += ["--seed", "2", "--domain-id", str(running_cell), "--no-bag"]
    done = subprocess.run(
        argv, env=ros_env(running_cell), capture_output=True, text=True, timeout=200, check=False
    )
    assert done.returncode == 1, done.stderr
    assert "misses by cause: off_prediction 0, tipped 1, left_jaws 0, timeout 0, other 0" in (
        done.stdout
    )
    assert "taller_than_narrowest_width" in done.stdout


def test_a_part_without_thickness_is_checked_with_the_simulators_default(
    running_cell: int, tmp_path: Path
) -> None:
    # 8 mm wide: the simulator's default 10 mm thickness is taller than that
    narrow = Part(((-20.0, -4.0), (20.0, -4.0), (20.0, 4.0), (-20.0, 4.0)), name="narrow")
    done = _run(running_cell, _write_part(tmp_path / "narrow.json", narrow), "squeeze", 1, 1)
    assert done.returncode in (0, 1), done.stderr
    doc = json.loads(done.stdout)
    assert doc["feasibility"]["feasible"] is False
    assert doc["feasibility"]["thickness"] == pytest.approx(10.0)
    assert "the simulator's default, 0.01 m" in done.stderr
    assert doc["plan"]["feasibility"]["thickness"] is None  # the planner got none


def test_a_thickness_the_simulator_cannot_build_exits_2(running_cell: int, tmp_path: Path) -> None:
    huge = Part(FLAT_RECT.vertices, name="slab", thickness=500.0)  # 0.5 m
    done = _run(running_cell, _write_part(tmp_path / "slab.json", huge), "squeeze", 1, 1)
    assert done.returncode == 2, done.stderr
    assert "invalid_part" in done.stderr and "thickness" in done.stderr


def test_a_bad_thickness_in_the_part_file_exits_2_before_any_cell_starts(tmp_path: Path) -> None:
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"vertices": [[0, 0], [40, 0], [0, 30]], "thickness": -1}))
    done = subprocess.run(
        [*CELL, "run", "--part", str(bad), "--action", "squeeze", "--domain-id", "201"],
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    assert done.returncode == 2, done.stderr
    assert "/thickness" in done.stderr
    assert "starting" not in done.stderr


def test_a_second_cell_on_a_busy_domain_cannot_start_and_exits_4(running_cell: int) -> None:
    done = subprocess.run(
        [*CELL, "up", "--domain-id", str(running_cell), "--no-bag"],
        env=ros_env(running_cell),
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    assert done.returncode == 4, done.stderr
    assert "a cell already runs" in done.stderr


def test_a_cell_that_is_not_ready_in_time_exits_4(ros_domain: int, tmp_path: Path) -> None:
    argv = [*CELL, "run", "--part", "rectangle", "--action", "squeeze", "--trials", "1"]
    argv += ["--domain-id", str(ros_domain), "--no-bag", "--ready-timeout", "0.5"]
    argv += ["--log-dir", str(tmp_path / "logs")]
    done = subprocess.run(
        argv, env=ros_env(ros_domain), capture_output=True, text=True, timeout=90, check=False
    )
    assert done.returncode == 4, done.stderr
    assert "run failed" in done.stderr


class MissedPredictions(AssertionError):
    """Some trial of a feasible part did not end on a predicted orientation."""


#: members whose plans land less reliably than the rest on the physics of issue 8 (merged at
#: 37d4153). Before it, convex-s0-i0000 tipped on 5 of 5 squeezes, integer-s0-i0008 tipped or
#: left the jaws on 5 of 5 push-grasps, symmetric-s0-i0011 faulted on 4 of 5 and
#: near_regular-s0-i0005 ran out of a command timeout. With it none faults, but
#: bench/cell_population.py lands only 76-96 % of those categories' trials (README), and in one
#: run of this test integer-s0-i0008's push-grasps landed off their prediction while the other
#: three landed. Not strict: two trials of a category that lands 76 % of the time would make a
#: strict mark flaky. Only the prediction check is expected to fail: every other assertion
#: (causes named, faults categorised, the job going on, exit codes) holds for all members.
PHYSICS_PENDING = {
    "convex": False,
    "integer": False,
    "symmetric": False,
    "near_regular": False,
}


def _category_params() -> list[Any]:
    params = []
    for category in CATEGORIES:
        marks = []
        if category in PHYSICS_PENDING:
            marks.append(
                pytest.mark.xfail(
                    raises=MissedPredictions,
                    strict=PHYSICS_PENDING[category],
                    reason="plans of this category land 76-96 % of the time (issue 8 physics)",
                )
            )
        params.append(pytest.param(category, marks=marks, id=category))
    return params


@pytest.mark.parametrize("category", _category_params())
def test_one_seeded_part_of_each_category_runs_end_to_end_and_lands_on_its_predictions(
    running_cell: int, tmp_path: Path, category: str
) -> None:
    index, action = CATEGORY_MEMBERS[category]
    member = population_part(index, seed=0)
    assert member.category == category and not member.tall
    part = _write_part(tmp_path / f"{member.name}.json", member.to_part())
    done = _run(running_cell, part, action, 2, 100 + index)
    assert done.returncode in (0, 1), done.stderr
    doc = json.loads(done.stdout)
    assert doc["part"]["thickness"] == member.thickness  # the simulator built this prism
    assert doc["feasibility"]["feasible"] is True
    assert len(doc["trials"]) == 2  # a faulted trial does not end the job
    trials = [(t["cause"], round(t["error_deg"], 2), t["message"]) for t in doc["trials"]]
    for trial in doc["trials"]:  # every miss has its cause, never a silent wrong result
        assert trial["ok"] is (trial["cause"] is None), trial
        if trial["fault_code"] is not None:
            assert trial["cause"] in ("tipped", "left_jaws", "timeout"), trial
        assert trial["cause"] != "other", trial
    missed = sum(doc["misses"].values())
    assert missed == sum(not t["ok"] for t in doc["trials"])
    assert done.returncode == (1 if missed else 0), done.stderr
    if missed:
        raise MissedPredictions(f"{member.name} ({action}): {trials}")
