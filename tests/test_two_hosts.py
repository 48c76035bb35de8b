"""Two hosts: the controller (``orient-cell run``) in one network namespace, the cell
(``orient-cell up``) in another, joined by a veth pair with their own addresses; discovery over
the link with ``--discovery-range SUBNET`` and ``--static-peers``. A plan executes across it;
cutting the link mid-plan fails the run with ``link lost`` within the link timeout; with the
link back, the next run lands. Skipped (saying why) where namespaces cannot be made."""

from __future__ import annotations

import json
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
from netns import TwoHosts, two_hosts, unavailable
from ros_helpers import next_domain_id, ros_env, wait_for

pytestmark = pytest.mark.timeout(420)

WHY_NOT = unavailable()
CLI = [sys.executable, "-m", "orient_planner_pkg.tools.cell_cli"]
LINK_TIMEOUT_S = 5.0
PARAMS = """
feeder_sim:
  ros__parameters:
    real_time_factor: 2.0
"""


@pytest.fixture
def hosts() -> Iterator[TwoHosts]:
    if WHY_NOT is not None:
        pytest.skip(f"network namespaces cannot be made here: {WHY_NOT}")
    with two_hosts() as made:
        yield made


def _run(hosts: TwoHosts, domain: int, logs: Path, *extra: str) -> list[str]:
    argv = [*CLI, "run", "--part", "fourgon", "--action", "squeeze", "--no-bag", "--json"]
    argv += ["--domain-id", str(domain), "--log-dir", str(logs)]
    argv += ["--discovery-range", "SUBNET", "--static-peers", hosts.cell.address]
    argv += ["--discovery-wait", "60", "--ready-timeout", "60", *extra]
    return hosts.controller.argv(*argv)


def test_a_controller_on_another_host_runs_plans_and_a_cut_link_fails_naming_the_cause(
    hosts: TwoHosts, tmp_path: Path
) -> None:
    domain = next_domain_id()
    env = ros_env(domain)
    params = tmp_path / "cell.yaml"
    params.write_text(PARAMS)
    up = [*CLI, "up", "--domain-id", str(domain), "--log-dir", str(tmp_path / "cell")]
    up += ["--discovery-range", "SUBNET", "--static-peers", hosts.controller.address]
    up += ["--no-bag", "--force", "--params-file", str(params)]
    cell_log = (tmp_path / "cell.log").open("wb")
    cell = subprocess.Popen(
        hosts.cell.argv(*up), env=env, stdout=cell_log, stderr=subprocess.STDOUT
    )
    try:
        wait_for(lambda: b"cell up on" in (tmp_path / "cell.log").read_bytes(), 90.0)

        # 1. a plan across the link
        first = subprocess.run(
            _run(hosts, domain, tmp_path / "run1", "--trials", "2", "--seed", "1"),
            env=env, capture_output=True, text=True, timeout=240,
        )  # fmt: skip
        assert first.returncode == 0, first.stderr
        summary = json.loads(first.stdout)
        assert len(summary["trials"]) == 2 and all(t["ok"] for t in summary["trials"])
        assert "using the cell already running" in first.stderr  # not a cell of its own

        # 2. the link cut in the middle of a run
        err_path = tmp_path / "run2.err"
        with err_path.open("w") as err:
            run = subprocess.Popen(
                _run(hosts, domain, tmp_path / "run2", "--trials", "20", "--seed", "3",
                     "--link-timeout", str(LINK_TIMEOUT_S)),
                env=env, stdout=subprocess.PIPE, stderr=err, text=True,
            )  # fmt: skip
            try:
                wait_for(lambda: "[1/20]" in err_path.read_text(), 120.0)
                time.sleep(0.5)  # into the second trial's plan
                hosts.link_down()
                cut_at = time.monotonic()
                code = run.wait(timeout=LINK_TIMEOUT_S + 60.0)
                failed_after = time.monotonic() - cut_at
            finally:
                if run.poll() is None:
                    run.kill()
                    run.wait(10)
        stderr = err_path.read_text()
        print(stderr)  # (shown with -s: the README quotes it)
        assert code == 4, stderr  # the cell stopped answering during the job
        assert "link lost" in stderr and "/gripper/state" in stderr, stderr
        assert failed_after < LINK_TIMEOUT_S + 30.0  # link timeout, then a bounded shutdown
        print(f"failed {failed_after:.1f} s after the cut")

        # 3. the link back: the next run lands
        hosts.link_up()
        again = subprocess.run(
            _run(hosts, domain, tmp_path / "run3", "--trials", "1", "--seed", "5"),
            env=env, capture_output=True, text=True, timeout=240,
        )  # fmt: skip
        assert again.returncode == 0, again.stderr
        assert json.loads(again.stdout)["trials"][0]["ok"]
        assert cell.poll() is None  # the cell rode it out
    finally:
        if cell.poll() is None:
            cell.send_signal(2)
            try:
                cell.wait(60)
            except subprocess.TimeoutExpired:
                cell.kill()
                cell.wait(10)
        cell_log.close()
