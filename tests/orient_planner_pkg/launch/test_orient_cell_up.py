"""``orient-cell up`` as a real process: children start, answer, and all stop on a signal."""

from __future__ import annotations

import os
import signal
import sys
from pathlib import Path

import pytest
from ros_helpers import NodeProcess

pytestmark = pytest.mark.timeout(90)


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().split(")")[-1].split()[0] != "Z"
    except FileNotFoundError:
        return False


def test_orient_cell_up_starts_planner_and_executor_and_stops_them_on_ctrl_c(
    ros_domain: int, tmp_path: Path
) -> None:
    """SIGINT here; ``tests/test_end_to_end.py`` stops a full cell with SIGTERM."""
    logs = tmp_path / "logs"
    argv = [sys.executable, "-m", "orient_planner_pkg.tools.cell_cli", "up", "--no-sim"]
    # --force: skip the look for a cell already running (the end-to-end fixture covers it)
    argv += ["--domain-id", str(ros_domain), "--log-dir", str(logs), "--no-bag", "--force"]
    with NodeProcess(argv, ros_domain) as cell:
        match = cell.wait_for_output(r"cell up on ROS_DOMAIN_ID=\d+ \((.*)\)", 60.0)
        pids = {k: int(v) for k, v in (p.split("=") for p in match.group(1).split(", "))}
        assert set(pids) == {"planner", "executor"}
        assert all(_alive(p) for p in pids.values())
        assert os.getpgid(pids["planner"]) != os.getpgid(cell.proc.pid)
        assert cell.stop(signal.SIGINT, timeout=30.0) == 0
    assert not any(_alive(p) for p in pids.values())
    assert "gripper_executor ready" in (logs / "executor.log").read_text()
    assert (logs / "planner.log").stat().st_size > 0
