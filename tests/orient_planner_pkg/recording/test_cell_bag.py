"""A whole cell run (planner, executor, simulator, recorder) records every topic of its graph."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from recording_helpers import decode_everything_with_both_readers
from ros_helpers import ros_env

from orient_planner_pkg.recording.bag_reader import Decoders, read_bag
from orient_planner_pkg.recording.bag_timeline import angular_distance, build_timeline
from orient_planner_pkg.recording.bag_timeline import yaw_of_quaternion as yaw_of
from orient_planner_pkg.recording.service_calls import carrier_calls

CELL_TOPICS = {
    "/gripper/jaw_angle_cmd",
    "/gripper/command",
    "/gripper/state",
    "/gripper/joint_states",
    "/part/pose",
    "/cell/markers",
    "/gripper_executor/status",
    "/orient_planner/plan/_service_event",
}


def test_a_cell_run_records_every_topic_and_ends_at_the_final_yaw(
    ros_domain: int, tmp_path: Path
) -> None:
    bag_path = tmp_path / "run.mcap"
    argv = [sys.executable, "-m", "orient_planner_pkg.tools.cell_cli", "run"]
    argv += ["--part", "fourgon", "--action", "push-grasp", "--trials", "2", "--seed", "3"]
    argv += ["--json", "--bag", str(bag_path), "--domain-id", str(ros_domain), "--no-reuse"]
    argv += ["--log-dir", str(tmp_path / "logs")]
    done = subprocess.run(
        argv,
        env=ros_env(ros_domain),
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=240,
        check=False,
    )
    assert done.returncode in (0, 1), done.stderr  # 1: a trial missed (the simulator's business)
    summary = json.loads(done.stdout)
    assert summary["bag"] == str(bag_path)
    bag = read_bag(bag_path)
    assert not bag.truncated
    assert set(bag.topics) >= CELL_TOPICS, sorted(CELL_TOPICS - set(bag.topics))
    assert all(bag.topics[t].message_count > 0 for t in CELL_TOPICS)
    decoders = Decoders(bag)
    yaws = []
    for raw in bag.select(["/part/pose"]):
        q = decoders.decode(raw).pose.orientation
        yaws.append(yaw_of(q.x, q.y, q.z, q.w))
    final_yaw = summary["trials"][-1]["final_yaw"]
    # the bag holds the very pose message the summary's final yaw was read from ...
    assert min(angular_distance(y, final_yaw) for y in yaws) < 1e-9
    # ... and the last pose before shutdown is still that yaw (the part may settle a little
    # while the gripper opens after the last step: up to ~0.4° was seen)
    assert angular_distance(yaws[-1], final_yaw) < 0.0175  # 1°
    trials = build_timeline(bag, decoders)
    assert [t.index for t in trials if t.index > 0] == [1, 2]
    for trial in trials[-2:]:  # from its placement (the reset is introspected) on
        kinds = [e.kind for e in trial.events]
        assert kinds[:2] == ["reset", "execute_request"], trial.events[:3]
        status = next(e for e in trial.events if e.kind == "status")
        assert status.text.startswith("executor step 0/"), trial.events[:3]
    assert trials[-1].final_yaw is not None
    assert angular_distance(trials[-1].final_yaw, final_yaw) < 0.0175
    assert decode_everything_with_both_readers(bag_path) == len(bag.messages)
    # the launcher asked nothing of the planner to see it ready: every recorded plan call is
    # the job's own, and answered with a plan
    calls = carrier_calls(bag, "/orient_planner/plan", decoders)
    assert calls and all(c.success for c in calls), [c.request[:80] for c in calls]


SAMPLE = Path(__file__).resolve().parents[3] / "bags" / "sample_fourgon_push_grasp.mcap"
REQUESTS = ("--requests", "--json")
SQUARE = [[-20, -20], [20, -20], [20, 20], [-20, 20]]


def test_the_committed_sample_bag_is_small_complete_and_every_trial_lands_as_predicted() -> None:
    assert SAMPLE.stat().st_size < 2 * 2**20
    bag = read_bag(SAMPLE)
    assert not bag.truncated and bag.metadata is not None
    assert bag.statistics is not None and bag.statistics.message_count == len(bag.messages)
    assert set(bag.topics) >= CELL_TOPICS
    assert decode_everything_with_both_readers(SAMPLE) == len(bag.messages)
    trials = [t for t in build_timeline(bag) if t.index > 0]
    assert len(trials) == 3
    for trial in trials:
        assert trial.predicted and trial.error_rad is not None
        assert trial.error_rad < 0.035  # 2°


def test_requests_check_reports_no_difference_on_the_committed_bag(ros_domain: int) -> None:
    from ros_helpers import NodeProcess

    with NodeProcess.module("orient_planner_pkg.nodes.planner_node", ros_domain) as planner:
        planner.wait_for_output(r"serving", timeout=30.0)
        check = subprocess.run(
            [sys.executable, "-m", "orient_planner_pkg.tools.replay_cli", str(SAMPLE), *REQUESTS],
            env=ros_env(ros_domain),
            capture_output=True,
            text=True,
            timeout=120,
            check=False,
        )
    assert check.returncode == 0, check.stdout + check.stderr
    report = json.loads(check.stdout)
    assert report["requests"] and report["different"] == 0
    # today's launcher never probes the planner with a made-up request: every one is real
    assert report["skipped"] == 0 and report["same"] == len(report["requests"]) >= 1
    # fields answers gained since the bag was recorded, if any: feasibility (issue 8)
    assert all(set(r["added"]) <= {"/feasibility"} for r in report["requests"])


def test_orient_cell_up_records_until_sigterm_and_no_bag_turns_it_off(
    ros_domain: int, tmp_path: Path
) -> None:
    import signal
    import time

    from diagnostic_msgs.srv import AddDiagnostics
    from ros_helpers import NodeProcess, ros_node, wait_for

    from orient_planner_pkg.recording.service_calls import carrier_calls
    from orient_planner_pkg.tools.cell_cli import bag_path, build_parser, extra_children

    off = build_parser().parse_args(["up", "--no-bag"])
    assert bag_path(off) is None and extra_children(off) == []
    default = build_parser().parse_args(["up"])
    chosen = bag_path(default)
    assert chosen is not None and chosen.startswith("bags/") and chosen.endswith(".mcap")
    assert bag_path(default) == chosen  # chosen once
    assert [c.name for c in extra_children(default)] == ["recorder"]

    bag_file = tmp_path / "up.mcap"
    argv = [sys.executable, "-m", "orient_planner_pkg.tools.cell_cli", "up", "--bag", str(bag_file)]
    argv += ["--domain-id", str(ros_domain), "--log-dir", str(tmp_path / "logs")]
    with NodeProcess(argv, ros_domain) as cell:
        cell.wait_for_output(r"cell up on", timeout=120.0)
        log = tmp_path / "logs" / "recorder.log"
        wait_for(lambda: "recording /gripper/state [" in log.read_text(), timeout=30.0)
        wait_for(lambda: "recording /part/pose [" in log.read_text(), timeout=30.0)
        wait_for(lambda: "recording /orient_planner/plan/_service_event [" in log.read_text(), 30)
        with ros_node("probe", ros_domain) as node:  # some activity on the idle cell
            client = node.create_client(AddDiagnostics, "/orient_planner/plan")
            assert client.wait_for_service(timeout_sec=30.0)
            request = {"schema_version": 1, "part": {"vertices": SQUARE}, "action": "squeeze"}
            future = client.call_async(AddDiagnostics.Request(load_namespace=json.dumps(request)))
            wait_for(future.done, timeout=30.0)
        time.sleep(1.0)
        assert cell.stop(signal.SIGTERM, timeout=60.0) == 0
    bag = read_bag(bag_file)
    assert not bag.truncated
    assert {"/gripper/state", "/part/pose", "/cell/markers", "/gripper/joint_states"} <= set(
        bag.topics
    )
    calls = carrier_calls(bag, "/orient_planner/plan")
    assert [json.loads(c.request).get("action") for c in calls][-1] == "squeeze"
