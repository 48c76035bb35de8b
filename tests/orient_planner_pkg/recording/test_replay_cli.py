"""``orient-replay`` against live graphs: timing-scaled republishing, plan regression check."""

from __future__ import annotations

import itertools
import json
import subprocess
import sys
import threading
import time
from pathlib import Path
from typing import Any

import pytest
from recording_helpers import run_graph, settle, start_recorder, stop_recorder
from ros_helpers import NodeProcess, next_domain_id, ros_env, ros_node, wait_for

from orient_planner_pkg.recording.bag_reader import Decoders, read_bag

SAMPLE = Path(__file__).resolve().parents[3] / "bags" / "sample_fourgon_push_grasp.mcap"
FOUR_GON = {
    "schema_version": 1,
    "part": {
        "name": "4-gon",
        "vertices": [[-42, -41], [48, -41], [39, 25], [-34, 59]],
        "units": "mm",
    },
    "action": "push_grasp",
    "request_id": "4gon-1",
}
RECTANGLE = {
    "schema_version": 1,
    "part": {"name": "rect", "vertices": [[-30, -20], [30, -20], [30, 20], [-30, 20]]},
    "action": "squeeze",
    "request_id": "rect-1",
}


def replay(domain_id: int, *args: str, timeout: float = 60.0) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "orient_planner_pkg.tools.replay_cli", *args],
        env=ros_env(domain_id),
        capture_output=True,
        text=True,
        timeout=timeout,
        check=False,
    )


@pytest.fixture(scope="module")
def graph_bag(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A bag of the stand-in graph (100 messages per topic, 10 ms apart)."""
    domain = next_domain_id()
    out = tmp_path_factory.mktemp("bags") / "graph.mcap"
    recorder = start_recorder(domain, out)
    graph, _ = run_graph(domain, "--count", "100", "--linger")
    with graph:
        settle()
        code, _ = stop_recorder(recorder)
    assert code == 0, recorder.output()
    return out


def assert_replay_at_rate_10_delivers_every_gripper_state(bag_path: Path, ros_domain: int) -> None:
    from rclpy.qos import QoSProfile
    from std_msgs.msg import String

    bag = read_bag(bag_path)
    recorded = [m for m in bag.messages if m.topic == "/gripper/state"]
    decoders = Decoders(bag)
    expected = [decoders.decode(m).data for m in recorded]
    span_s = (recorded[-1].log_time_ns - recorded[0].log_time_ns) / 1e9
    got: list[str] = []
    arrivals: list[float] = []
    lock = threading.Lock()

    def on_state(msg: Any) -> None:
        with lock:
            got.append(msg.data)
            arrivals.append(time.monotonic())

    with ros_node("replay_listener", ros_domain) as node:
        node.create_subscription(String, "/gripper/state", on_state, QoSProfile(depth=1000))
        done = replay(ros_domain, str(bag_path), "--rate", "10", "--topics", "/gripper/state")
        assert done.returncode == 0, done.stderr
        wait_for(lambda: len(got) >= len(expected), timeout=10.0)
    assert got == expected
    report = json.loads(done.stdout.splitlines()[-1])
    assert report["replayed"] == len(expected)
    # published with the original spacing divided by 10 (at rate 1 this would take span_s,
    # at rate 2 span_s / 2); up to 1 s late on a loaded machine
    assert span_s / 10 * 0.95 <= report["wall_s"] < span_s / 10 + min(1.0, span_s / 2)
    assert arrivals[-1] - arrivals[0] < span_s / 2


def test_replay_at_rate_10_delivers_every_recorded_gripper_state(
    graph_bag: Path, ros_domain: int
) -> None:
    assert_replay_at_rate_10_delivers_every_gripper_state(graph_bag, ros_domain)


def test_replay_of_the_committed_cell_bag_delivers_every_gripper_state(ros_domain: int) -> None:
    assert_replay_at_rate_10_delivers_every_gripper_state(SAMPLE, ros_domain)


def test_replay_window_and_rate_choose_and_space_the_messages(graph_bag: Path) -> None:
    from orient_planner_pkg.recording.replay_plan import schedule

    bag = read_bag(graph_bag)
    full = schedule(bag, rate=1.0, topics=["/gripper/state"])
    fast = schedule(bag, rate=4.0, topics=["/gripper/state"])
    assert [s.message for s in full] == [s.message for s in fast]
    assert fast[-1].offset_s == pytest.approx(full[-1].offset_s / 4.0)
    start_s = (full[10].message.log_time_ns - bag.start_ns) / 1e9
    window = schedule(bag, topics=["/gripper/state"], start_s=start_s)
    assert window[0].message == full[10].message and window[0].offset_s == 0.0
    default = {s.message.topic for s in schedule(bag)}
    assert "/gripper/state" in default
    assert not {"/rosout", "/parameter_events", "/orient_planner/plan/_service_event"} & default


def test_requests_check_finds_no_difference_with_the_same_planner(
    ros_domain: int, tmp_path: Path
) -> None:
    from diagnostic_msgs.srv import AddDiagnostics

    out = tmp_path / "plans.mcap"
    with NodeProcess.module("orient_planner_pkg.nodes.planner_node", ros_domain) as planner:
        planner.wait_for_output(r"serving", timeout=30.0)
        recorder = start_recorder(ros_domain, out)
        with ros_node("plan_client", ros_domain) as node:
            client = node.create_client(AddDiagnostics, "/orient_planner/plan")
            assert client.wait_for_service(timeout_sec=20.0)
            wait_for(lambda: node.count_subscribers("/orient_planner/plan/_service_event"), 10.0)
            settle(0.5)
            for doc in (FOUR_GON, RECTANGLE):
                future = client.call_async(AddDiagnostics.Request(load_namespace=json.dumps(doc)))
                wait_for(future.done, timeout=30.0)
                assert future.result().success
        settle()
        code, summary = stop_recorder(recorder)
        assert code == 0, recorder.output()
        assert summary["topics"]["/orient_planner/plan/_service_event"] >= 4
        check = replay(ros_domain, str(out), "--requests", "--json")
    assert check.returncode == 0, check.stdout + check.stderr
    report = json.loads(check.stdout)
    assert [r["request_id"] for r in report["requests"]] == ["4gon-1", "rect-1"]
    assert report["different"] == 0


def test_requests_check_reports_a_changed_answer(graph_bag: Path, ros_domain: int) -> None:
    # The stand-in graph's /orient_planner/plan echoed its request; the real planner answers
    # those requests differently, so every one must be reported.
    with NodeProcess.module("orient_planner_pkg.nodes.planner_node", ros_domain) as planner:
        planner.wait_for_output(r"serving", timeout=30.0)
        check = replay(ros_domain, str(graph_bag), "--requests")
    assert check.returncode == 1, check.stdout + check.stderr
    assert check.stdout.count("DIFFERENT") == 3
    assert "3 requests: 0 same, 3 different" in check.stdout


def test_loop_repeats_the_bag_until_sigint_and_then_exits_0(
    graph_bag: Path, ros_domain: int
) -> None:
    import signal

    from rclpy.qos import QoSProfile
    from std_msgs.msg import String

    per_pass = read_bag(graph_bag).topics["/gripper/state"].message_count
    got: list[str] = []
    with ros_node("loop_listener", ros_domain) as node:
        node.create_subscription(
            String, "/gripper/state", lambda m: got.append(m.data), QoSProfile(depth=10_000)
        )
        argv = [sys.executable, "-m", "orient_planner_pkg.tools.replay_cli", str(graph_bag)]
        argv += ["--rate", "10", "--loop", "--topics", "/gripper/state"]
        with NodeProcess(argv, ros_domain) as looping:
            wait_for(lambda: len(got) > 2 * per_pass, timeout=30.0)
            assert looping.stop(signal.SIGINT, timeout=20.0) == 0
    assert got[:per_pass] == got[per_pass : 2 * per_pass]  # the same messages again


def test_a_subscriber_that_stalls_for_a_second_still_gets_every_message_of_a_fast_loop(
    graph_bag: Path, ros_domain: int
) -> None:
    # At --rate 10 the stand-in graph's /gripper/state comes 1000 times a second, ten times
    # what its recorded keep-last depth (100) was sized for. A subscriber process that is not
    # scheduled for a second (SIGSTOP here; a loaded machine in CI) misses samples, and they
    # are sent again only after the publisher's next heartbeat: its history must still hold
    # them then, or they are lost for good (a gap in the sequence).
    import os
    import signal

    listener_py = Path(__file__).parent / "state_listener.py"
    with NodeProcess([sys.executable, str(listener_py)], ros_domain) as listener:
        listener.wait_for_output(r"UP", timeout=30.0)
        argv = [sys.executable, "-m", "orient_planner_pkg.tools.replay_cli", str(graph_bag)]
        argv += ["--rate", "10", "--loop", "--topics", "/gripper/state"]
        with NodeProcess(argv, ros_domain) as looping:
            listener.wait_for_output(r"FIRST", timeout=30.0)
            time.sleep(0.3)
            os.kill(listener.proc.pid, signal.SIGSTOP)
            try:
                time.sleep(1.0)
            finally:
                os.kill(listener.proc.pid, signal.SIGCONT)
            time.sleep(5.0)  # past the next heartbeat (3 s): every missed sample resent
            assert looping.stop(signal.SIGINT, timeout=20.0) == 0, looping.output()
        assert listener.stop() == 0, listener.output()
        seqs = json.loads(listener.wait_for_output(r"RESULT (.*)", 5.0).group(1))["seqs"]
    bag = read_bag(graph_bag)
    decoders = Decoders(bag)
    cycle = [json.loads(decoders.decode(m).data)["seq"] for m in bag.select(["/gripper/state"])]
    after = {a: b for a, b in itertools.pairwise([*cycle, cycle[0]])}  # the loop's order
    assert len(seqs) > 3 * len(cycle)  # the stall fell inside the replay, not after it
    assert seqs[0] == cycle[0]
    assert [(a, b) for a, b in itertools.pairwise(seqs) if after[a] != b] == []
