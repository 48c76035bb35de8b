"""Child-process supervision with real processes: logs, bounded stop, no orphans."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest
from ros_helpers import wait_for

from orient_planner_pkg.launch.errors import ChildExitedError
from orient_planner_pkg.launch.process_group import ChildSpec, ProcessGroup, ros_environment

pytestmark = pytest.mark.timeout(60)

PY = sys.executable


def _script(tmp_path: Path, name: str, body: str) -> str:
    path = tmp_path / f"{name}.py"
    path.write_text(textwrap.dedent(body))
    return str(path)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    # a zombie still answers kill(0); count it as gone
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().split(")")[-1].split()[0] != "Z"
    except FileNotFoundError:
        return False


def test_children_get_the_ros_environment_and_log_to_their_own_files(tmp_path: Path) -> None:
    echo = _script(
        tmp_path,
        "echo_env",
        """
        import os, time
        print("domain", os.environ["ROS_DOMAIN_ID"], os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"],
              os.environ.get("EXTRA"), flush=True)
        time.sleep(30)
        """,
    )
    specs = [ChildSpec("a", (PY, echo)), ChildSpec("b", (PY, echo), env={"EXTRA": "x"})]
    with ProcessGroup(specs, tmp_path / "logs", ros_environment(42)) as group:
        wait_for(lambda: "domain" in group.log_path("b").read_text(), 20.0)
        wait_for(lambda: "domain" in group.log_path("a").read_text(), 20.0)
        assert group.exited() == []
    assert "domain 42 LOCALHOST None" in (tmp_path / "logs" / "a.log").read_text()
    assert "domain 42 LOCALHOST x" in (tmp_path / "logs" / "b.log").read_text()


def test_stop_terminates_children_and_kills_one_that_ignores_sigterm(tmp_path: Path) -> None:
    stubborn = _script(
        tmp_path,
        "stubborn",
        """
        import signal, time
        signal.signal(signal.SIGTERM, signal.SIG_IGN)
        print("ready", flush=True)
        time.sleep(60)
        """,
    )
    polite = _script(
        tmp_path, "polite", "import time\nprint('ready', flush=True)\ntime.sleep(60)\n"
    )
    group = ProcessGroup(
        [ChildSpec("stubborn", (PY, stubborn)), ChildSpec("polite", (PY, polite))],
        tmp_path,
        ros_environment(7),
        stop_timeout=1.0,
    )
    group.start()
    wait_for(lambda: "ready" in group.log_path("stubborn").read_text(), 20.0)
    wait_for(lambda: "ready" in group.log_path("polite").read_text(), 20.0)
    pids = group.pids
    start = time.monotonic()
    exits = {e.name: e for e in group.stop()}
    assert time.monotonic() - start < 1.0 + 5.0 + 1.0
    assert exits["stubborn"].killed and exits["stubborn"].returncode == -signal.SIGKILL
    assert not exits["polite"].killed and exits["polite"].returncode == -signal.SIGTERM
    assert not any(_alive(pid) for pid in pids.values())


def test_a_child_that_dies_is_reported_with_its_log(tmp_path: Path) -> None:
    dying = _script(
        tmp_path, "dying", "print('bad config: no such part', flush=True)\nraise SystemExit(3)\n"
    )
    with ProcessGroup([ChildSpec("dying", (PY, dying))], tmp_path, ros_environment(7)) as group:
        wait_for(lambda: group.exited(), 20.0)
        with pytest.raises(ChildExitedError, match=r"(?s)dying exited with code 3.*bad config"):
            group.check_running()


def test_children_of_a_killed_launcher_do_not_outlive_it(tmp_path: Path) -> None:
    child = _script(tmp_path, "child", "import time\ntime.sleep(60)\n")
    launcher = _script(
        tmp_path,
        "launcher",
        f"""
        import sys, time
        from pathlib import Path
        from orient_planner_pkg.launch.process_group import ChildSpec, ProcessGroup, ros_environment
        group = ProcessGroup([ChildSpec("c", ({PY!r}, {child!r}))], Path({str(tmp_path)!r}),
                             ros_environment(7))
        group.start()
        print("pid", group.pids["c"], flush=True)
        time.sleep(60)
        """,
    )
    proc = subprocess.Popen([PY, launcher], stdout=subprocess.PIPE, text=True)
    try:
        assert proc.stdout is not None
        line = proc.stdout.readline()
        child_pid = int(line.split()[1])
        assert _alive(child_pid)
        proc.kill()  # SIGKILL: the launcher gets no chance to clean up
        proc.wait(10)
        wait_for(lambda: not _alive(child_pid), 10.0)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait(10)
