"""The writer queue: nothing written on the caller's thread, drops counted, everything flushed."""

from __future__ import annotations

import time
from pathlib import Path

from bag_samples import string_cdr

from orient_planner_pkg.recording.bag_reader import read_bag
from orient_planner_pkg.recording.mcap_bag_writer import McapBagWriter, TopicSpec
from orient_planner_pkg.recording.queued_recorder import QueuedRecorder

T0 = 1_700_000_000_000_000_000
TOPIC = TopicSpec("/gripper/state", "std_msgs/msg/String")


def test_a_full_queue_drops_and_counts_and_the_rest_is_written(tmp_path: Path) -> None:
    path = tmp_path / "q.mcap"
    recorder = QueuedRecorder(McapBagWriter(path), queue_size=10)
    recorder.add_topic(TOPIC)
    accepted = [recorder.push(TOPIC.name, string_cdr(str(i)), T0 + i, T0 + i) for i in range(15)]
    assert accepted == [True] * 9 + [False] * 6  # the topic announcement takes one slot
    recorder.start()
    summary = recorder.stop(timeout_s=10.0)
    stats = recorder.stats()
    assert (stats.received, stats.written, stats.dropped) == (15, 9, 6)
    assert stats.dropped_by_topic == {TOPIC.name: 6}
    assert summary.message_count == 9
    assert len(read_bag(path).messages) == 9


def test_the_writer_thread_flushes_chunks_while_recording(tmp_path: Path) -> None:
    path = tmp_path / "live.mcap"
    recorder = QueuedRecorder(McapBagWriter(path), flush_period_s=0.05)
    recorder.start()
    recorder.add_topic(TOPIC)
    for i in range(20):
        recorder.push(TOPIC.name, string_cdr(str(i)), T0 + i, T0 + i)
    deadline = time.monotonic() + 5.0
    seen = 0
    while time.monotonic() < deadline:
        bag = read_bag(path)  # read while the writer still runs: no summary yet
        seen = len(bag.messages)
        if seen == 20:
            break
        time.sleep(0.05)
    assert seen == 20 and read_bag(path).truncated
    recorder.stop(timeout_s=10.0)
    final = read_bag(path)
    assert not final.truncated and final.statistics is not None
    assert final.statistics.message_count == 20
