"""The recorder as a process on a real DDS graph: every topic, late topics, service events, QoS,
clean finish on SIGTERM and SIGINT, a readable file after SIGKILL."""

from __future__ import annotations

import signal
from pathlib import Path

import pytest
from mcap.reader import make_reader
from recording_helpers import (
    decode_everything_with_both_readers,
    run_graph,
    settle,
    start_recorder,
    stop_recorder,
)

from orient_planner_pkg.recording.bag_reader import Decoders, read_bag
from orient_planner_pkg.recording.bag_repair import repair_bag

SERVICE_TOPIC = "/orient_planner/plan/_service_event"


def test_every_topic_of_the_graph_is_recorded_even_ones_that_appear_later(
    ros_domain: int, tmp_path: Path
) -> None:
    out = tmp_path / "graph.mcap"
    recorder = start_recorder(ros_domain, out)
    graph, sent = run_graph(ros_domain, "--count", "30", "--linger")  # starts after the recorder
    with graph:
        settle()
        code, summary = stop_recorder(recorder)
    assert code == 0, recorder.output()
    assert summary["dropped"] == 0 and summary["lost"] == 0 and summary["bag"] == str(out)
    bag = read_bag(out)
    assert not bag.truncated
    topics = bag.topics
    for topic, count in sent.items():
        assert topic in topics, topic
        if topic == "/gripper/joint_states":  # best effort: allowed to lose, not to invent
            assert 0.9 * count <= topics[topic].message_count <= count
        else:
            assert topics[topic].message_count == count, topic
    assert topics[SERVICE_TOPIC].type_name == "diagnostic_msgs/srv/AddDiagnostics_Event"
    assert {"/rosout", "/parameter_events"} <= set(topics)
    assert topics["/gripper/joint_states"].offered_qos_profiles[0].reliability == "best_effort"
    assert topics["/part/outline"].offered_qos_profiles[0].durability == "transient_local"
    assert all(t.type_description_hash.startswith("RIHS01_") for t in topics.values())
    assert summary["topics"] == {name: t.message_count for name, t in topics.items()}
    assert decode_everything_with_both_readers(out) == summary["messages"]
    meta = bag.metadata
    assert meta is not None and meta.message_count == summary["messages"]
    # log time = when the recorder received it, publish time = DDS source time, a little earlier
    lags = [m.log_time_ns - m.publish_time_ns for m in bag.messages]
    assert all(0 <= lag < 1_000_000_000 for lag in lags) and any(lags)


@pytest.mark.parametrize(
    ("executor", "sig"), [("single", signal.SIGINT), ("events", signal.SIGTERM)]
)
def test_sigint_or_sigterm_finish_a_compressed_bag_with_either_executor(
    ros_domain: int, tmp_path: Path, executor: str, sig: int
) -> None:
    out = tmp_path / "stopped.mcap"
    recorder = start_recorder(ros_domain, out, compression="zstd", executor=executor)
    graph, sent = run_graph(ros_domain, "--count", "5", "--linger")
    with graph:
        settle()
        code, summary = stop_recorder(recorder, sig)
    assert code == 0, recorder.output()
    bag = read_bag(out)
    assert not bag.truncated and bag.statistics is not None
    assert bag.topics["/gripper/state"].message_count == sent["/gripper/state"]
    with out.open("rb") as f:
        summary_records = make_reader(f).get_summary()
    assert summary_records is not None
    assert {c.compression for c in summary_records.chunk_indexes} == {"zstd"}
    assert decode_everything_with_both_readers(out) == summary["messages"]


def test_after_sigkill_the_bag_is_readable_up_to_its_last_flushed_chunk(
    ros_domain: int, tmp_path: Path
) -> None:
    out = tmp_path / "killed.mcap"
    recorder = start_recorder(ros_domain, out, flush_period_s=0.1)
    graph, sent = run_graph(ros_domain, "--count", "20", "--linger")
    with graph:
        settle(1.5)  # > flush period: every message is in a complete chunk
        assert recorder.stop(signal.SIGKILL) == -signal.SIGKILL
    bag = read_bag(out)
    assert bag.truncated and bag.statistics is None and bag.metadata is None
    assert bag.topics["/gripper/state"].message_count == sent["/gripper/state"]
    decoders = Decoders(bag)
    assert all(decoders.decode(m) is not None for m in bag.messages)
    fixed = repair_bag(out, tmp_path / "repaired.mcap")
    assert fixed.message_count == len(bag.messages)
    assert decode_everything_with_both_readers(tmp_path / "repaired.mcap") == len(bag.messages)


def test_a_latched_message_published_before_the_recorder_started_is_recorded(
    ros_domain: int, tmp_path: Path
) -> None:
    out = tmp_path / "latched.mcap"
    graph, sent = run_graph(ros_domain, "--count", "1", "--wait-subscribers", "0", "--linger")
    with graph:
        recorder = start_recorder(ros_domain, out)  # after everything was published
        recorder.wait_for_output(r"recording /gripper/state \[", timeout=20.0)  # discovery
        settle(1.0)
        code, _ = stop_recorder(recorder)
    assert code == 0, recorder.output()
    topics = read_bag(out).topics
    assert sent["/part/outline"] == 1, sent
    assert topics["/part/outline"].message_count == 1  # transient local: delivered late
    assert topics["/part/outline"].offered_qos_profiles[0].durability == "transient_local"
    assert topics["/gripper/state"].message_count == 0  # volatile: gone before we came


def test_bad_parameters_stop_the_recorder_with_exit_code_2(ros_domain: int, tmp_path: Path) -> None:
    from ros_helpers import NodeProcess

    args = ["--ros-args", "-p", f"output:={tmp_path / 'x.mcap'}", "-p", "compression:=brotli"]
    with NodeProcess.module("orient_planner_pkg.nodes.recorder_node", ros_domain, args=args) as p:
        assert p.proc.wait(30) == 2
        assert "compression must be one of" in p.output()
