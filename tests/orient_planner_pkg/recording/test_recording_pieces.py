"""A recording in pieces (a restarted recorder): which files belong to it, in which order, and
reading them as one bag (no ROS: pieces written with the bag writer)."""

from __future__ import annotations

from pathlib import Path

import pytest
from bag_samples import float64_cdr, string_cdr

from orient_planner_pkg.recording.bag_reader import read_bag
from orient_planner_pkg.recording.errors import BagReadError
from orient_planner_pkg.recording.mcap_bag_writer import McapBagWriter, TopicSpec
from orient_planner_pkg.recording.pieces import read_recording, recording_pieces, restart_piece

STATE = TopicSpec("/gripper/state", "std_msgs/msg/String")
JAW = TopicSpec("/gripper/jaw_angle_cmd", "std_msgs/msg/Float64")


def test_restart_pieces_are_named_after_the_recording_not_after_the_previous_piece(
    tmp_path: Path,
) -> None:
    bag = tmp_path / "run.mcap"
    assert restart_piece(bag, 1) == tmp_path / "run.restart1.mcap"
    assert restart_piece(tmp_path / "run.restart1.mcap", 2) == tmp_path / "run.restart2.mcap"
    with pytest.raises(BagReadError):
        restart_piece(bag, 0)


def test_the_pieces_are_the_first_file_its_splits_then_each_restart_and_its_splits(
    tmp_path: Path,
) -> None:
    names = [
        "run.restart2.mcap", "run_1.mcap", "run.mcap", "run.restart1_1.mcap",
        "run.restart10.mcap", "run.restart1.mcap", "other.mcap", "run_x.mcap", "runner.mcap",
    ]  # fmt: skip
    for name in names:
        (tmp_path / name).write_bytes(b"")
    expected = [
        "run.mcap", "run_1.mcap", "run.restart1.mcap", "run.restart1_1.mcap",
        "run.restart2.mcap", "run.restart10.mcap",
    ]  # fmt: skip
    for start in ("run.mcap", "run.restart2.mcap", "run_1.mcap"):
        assert [p.name for p in recording_pieces(tmp_path / start)] == expected
    with pytest.raises(BagReadError):
        recording_pieces(tmp_path / "missing.mcap")


def test_a_killed_piece_and_the_next_read_as_one_bag_in_time_order(tmp_path: Path) -> None:
    bag = tmp_path / "rec.mcap"
    first = McapBagWriter(bag)
    first.add_topic(STATE)
    for i in range(5):
        first.write(STATE.name, string_cdr(f"a{i}"), 1_000 + i, 1_000 + i)
    first.flush()  # what a killed recorder leaves: flushed chunks, no summary
    first._stream.close()  # type: ignore[union-attr]  # (killed: never finished)
    second = McapBagWriter(restart_piece(bag, 1))
    second.add_topic(JAW)
    second.add_topic(STATE)
    for i in range(3):
        second.write(JAW.name, float64_cdr(float(i)), 2_000 + i, 2_000 + i)
        second.write(STATE.name, string_cdr(f"b{i}"), 2_000 + i, 2_000 + i)
    second.close()

    assert read_bag(bag).truncated
    whole = read_recording(bag)
    assert whole.files == (bag, restart_piece(bag, 1))
    assert len(whole.messages) == 11
    times = [m.log_time_ns for m in whole.messages]
    assert times == sorted(times) and times[0] == 1_000 and times[-1] == 2_002
    assert {t.name: t.message_count for t in whole.topics.values()} == {
        "/gripper/state": 8,
        "/gripper/jaw_angle_cmd": 3,
    }
    assert whole.topics["/gripper/jaw_angle_cmd"].type_name == "std_msgs/msg/Float64"
    assert whole.truncated  # one piece was
    alone = read_recording(restart_piece(bag, 1))  # any piece names the whole recording
    assert len(alone.messages) == 11
