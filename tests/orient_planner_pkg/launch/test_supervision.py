"""The supervisor with real child processes (no ROS): respawn with a growing delay, give up,
the state file that ``orient-cell status`` reads, and a restart argv per restart."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from ros_helpers import wait_for

from orient_planner_pkg.launch.errors import LaunchError
from orient_planner_pkg.launch.process_group import (
    ChildSpec,
    Discovery,
    ProcessGroup,
    ros_environment,
)
from orient_planner_pkg.launch.supervision import (
    STATE_FILE,
    ChildState,
    RespawnPolicy,
    Supervisor,
    describe_exit,
    format_state,
    read_state,
)

pytestmark = pytest.mark.timeout(60)

PY = sys.executable
SLEEPER = "import time, sys; print('started', sys.argv[1:], flush=True); time.sleep(60)"


def _poll_until(sup: Supervisor, predicate: object, timeout: float) -> None:
    def check() -> bool:
        sup.poll()
        return bool(predicate())  # type: ignore[operator]

    wait_for(check, timeout, interval=0.05)


def test_respawn_delays_grow_by_the_factor_up_to_the_cap() -> None:
    policy = RespawnPolicy(delay_s=0.5, factor=2.0, max_delay_s=3.0)
    assert [policy.delay(k) for k in range(1, 6)] == [0.5, 1.0, 2.0, 3.0, 3.0]


@pytest.mark.parametrize(
    "kwargs",
    [{"delay_s": -1.0}, {"factor": 0.5}, {"window_s": 0.0}, {"delay_s": 5.0, "max_delay_s": 1.0}],
)
def test_a_respawn_policy_that_makes_no_sense_is_refused(kwargs: dict[str, float]) -> None:
    with pytest.raises(LaunchError):
        RespawnPolicy(**kwargs)  # type: ignore[arg-type]


def test_exits_are_described_by_code_or_signal() -> None:
    assert describe_exit(-9) == "signal SIGKILL"
    assert describe_exit(2) == "exit code 2"
    assert describe_exit(None) == "running"


def test_a_killed_child_is_restarted_after_its_delay_and_the_state_file_tells(
    tmp_path: Path,
) -> None:
    specs = [ChildSpec("a", (PY, "-c", SLEEPER)), ChildSpec("b", (PY, "-c", SLEEPER))]
    lines: list[str] = []
    with ProcessGroup(specs, tmp_path, ros_environment(7)) as group:
        state = tmp_path / STATE_FILE
        sup = Supervisor(
            group,
            RespawnPolicy(delay_s=0.3, max_delay_s=5.0),
            log=lines.append,
            state_path=state,
            extra={"domain_id": 7},
        )
        first = group.pids["a"]
        group.kill("a")
        sup.poll()
        assert sup.records["a"].state is ChildState.BACKING_OFF
        died = time.monotonic()
        _poll_until(sup, lambda: sup.records["a"].state is ChildState.RUNNING, 10.0)
        assert time.monotonic() - died >= 0.25  # waited its delay
        assert group.pids["a"] != first and group.returncode("a") is None
        assert group.pids["b"] == sup.records["b"].pid  # the other one untouched
        doc = read_state(state)
        by_name = {c["name"]: c for c in doc["children"]}
        assert by_name["a"]["restarts"] == 1
        assert by_name["a"]["last_exit"] == -signal.SIGKILL
        assert by_name["a"]["last_exit_text"] == "signal SIGKILL"
        assert by_name["a"]["pid"] == group.pids["a"]
        assert by_name["b"]["restarts"] == 0 and by_name["b"]["last_exit"] is None
        assert doc["domain_id"] == 7 and doc["running"] is True
        assert "restarted a (restart 1" in "\n".join(lines)
        assert "restart 1 after signal SIGKILL" in (tmp_path / "a.log").read_text()
        table = format_state(doc)
        assert "a" in table and "signal SIGKILL" in table
        sup.stopped()
    assert read_state(state)["running"] is False


def test_a_child_that_dies_too_often_is_given_up_on_and_the_rest_keeps_running(
    tmp_path: Path,
) -> None:
    crash = "import sys; sys.exit(3)"
    specs = [ChildSpec("crashy", (PY, "-c", crash)), ChildSpec("steady", (PY, "-c", SLEEPER))]
    lines: list[str] = []
    with ProcessGroup(specs, tmp_path, ros_environment(7)) as group:
        sup = Supervisor(
            group,
            RespawnPolicy(delay_s=0.05, factor=2.0, max_delay_s=0.2, max_restarts=3),
            log=lines.append,
            state_path=tmp_path / STATE_FILE,
        )
        _poll_until(sup, lambda: sup.given_up == ["crashy"], 20.0)
        rec = sup.records["crashy"]
        assert rec.restarts == 3 and rec.last_exit == 3
        assert "died 4 times" in rec.reason
        assert group.returncode("steady") is None
        doc = json.loads((tmp_path / STATE_FILE).read_text())
        crashy = next(c for c in doc["children"] if c["name"] == "crashy")
        assert crashy["state"] == "given_up"
        assert "not restarted" in "\n".join(lines)
        time.sleep(0.5)
        sup.poll()
        assert sup.records["crashy"].restarts == 3  # stays given up


def test_each_restart_gets_the_argv_its_spec_makes_for_it(tmp_path: Path) -> None:
    def numbered(argv: tuple[str, ...], k: int) -> tuple[str, ...]:
        return (*argv, f"piece-{k}")

    spec = ChildSpec("rec", (PY, "-c", SLEEPER), restart_argv=numbered)
    with ProcessGroup([spec], tmp_path, ros_environment(7)) as group:
        sup = Supervisor(group, RespawnPolicy(delay_s=0.0))
        wait_for(lambda: "started []" in (tmp_path / "rec.log").read_text(), 10.0)
        for k in (1, 2):
            group.kill("rec")
            _poll_until(sup, lambda k=k: sup.records["rec"].restarts == k, 10.0)
            wait_for(lambda k=k: f"piece-{k}" in (tmp_path / "rec.log").read_text(), 10.0)
    log = (tmp_path / "rec.log").read_text()
    assert "started []" in log and "['piece-1']" in log and "['piece-2']" in log


def test_a_managed_child_that_cannot_be_brought_up_again_counts_as_a_death(
    tmp_path: Path,
) -> None:
    spec = ChildSpec("managed", (PY, "-c", SLEEPER), node="n", managed=True)
    calls: list[str] = []

    def refuse(s: ChildSpec) -> None:
        calls.append(s.name)
        raise LaunchError("configure failed: no part")

    with ProcessGroup([spec], tmp_path, ros_environment(7)) as group:
        sup = Supervisor(group, RespawnPolicy(delay_s=0.0, max_restarts=2), bring_up=refuse)
        group.kill("managed")
        _poll_until(sup, lambda: sup.given_up == ["managed"], 20.0)
        assert len(calls) == 2
        assert group.returncode("managed") is not None  # the inactive one was stopped


def test_the_discovery_range_and_static_peers_reach_the_environment() -> None:
    env = ros_environment(9, {}, Discovery("SUBNET", ("10.7.0.1", "cell.local")))
    assert env["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "SUBNET"
    assert env["ROS_STATIC_PEERS"] == "10.7.0.1;cell.local"
    local = ros_environment(9, {})
    assert local["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"
    assert local["ROS_STATIC_PEERS"] == ""
    with pytest.raises(LaunchError):
        Discovery("EVERYWHERE")  # type: ignore[arg-type]
    with pytest.raises(LaunchError):
        Discovery("SUBNET", ("10.0.0.1;10.0.0.2",))


def test_orient_cell_status_prints_the_state_and_exits_by_it(tmp_path: Path) -> None:
    doc = {
        "schema_version": 1,
        "launcher_pid": 1,  # init: alive
        "running": True,
        "updated_at": time.time(),
        "domain_id": 5,
        "children": [
            {"name": "planner", "state": "running", "pid": 10, "restarts": 0},
            {
                "name": "executor",
                "state": "given_up",
                "pid": None,
                "restarts": 5,
                "last_exit_text": "signal SIGKILL",
                "last_exit_at": time.time(),
                "reason": "died 6 times within 120 s; not restarted",
            },
        ],
    }
    (tmp_path / STATE_FILE).write_text(json.dumps(doc))
    argv = [PY, "-m", "orient_planner_pkg.tools.cell_cli", "status", "--log-dir", str(tmp_path)]
    out = subprocess.run(argv, capture_output=True, text=True, timeout=60)
    assert out.returncode == 1, out.stderr  # one child is not running
    assert "given_up" in out.stdout and "died 6 times" in out.stdout
    assert "ROS_DOMAIN_ID=5" in out.stdout
    as_json = subprocess.run([*argv, "--json"], capture_output=True, text=True, timeout=60)
    assert json.loads(as_json.stdout)["children"][1]["restarts"] == 5
    missing = subprocess.run(
        [*argv[:-1], str(tmp_path / "nothing")], capture_output=True, text=True, timeout=60
    )
    assert missing.returncode == 2 and "cannot read the cell state" in missing.stderr
