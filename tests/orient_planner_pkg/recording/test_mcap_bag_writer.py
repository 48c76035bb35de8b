"""The MCAP writer's files read back with rosbags and mcap-ros2-support, laid out like rosbag2's."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from bag_samples import float64_cdr, joint_state_cdr, pose_cdr, string_cdr
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rosbags.highlevel import AnyReader
from rosbags.rosbag2.metadata import parse_qos

from orient_planner_pkg.recording.bag_metadata import QosProfile
from orient_planner_pkg.recording.bag_reader import Decoders, read_bag
from orient_planner_pkg.recording.errors import BagWriteError
from orient_planner_pkg.recording.mcap_bag_writer import McapBagWriter, TopicSpec, WriterOptions
from orient_planner_pkg.recording.msg_definitions import LocalDefinitionSource

T0 = 1_700_000_000_000_000_000
RELIABLE = QosProfile(history="unknown", depth=0)
BEST_EFFORT = QosProfile(history="unknown", depth=0, reliability="best_effort")

TOPICS = (
    TopicSpec("/gripper/state", "std_msgs/msg/String", (RELIABLE,), "RIHS01_aa"),
    TopicSpec("/gripper/jaw_angle_cmd", "std_msgs/msg/Float64", (RELIABLE,), "RIHS01_bb"),
    TopicSpec("/gripper/joint_states", "sensor_msgs/msg/JointState", (BEST_EFFORT,), "RIHS01_cc"),
    TopicSpec("/part/pose", "geometry_msgs/msg/PoseStamped", (RELIABLE,), "RIHS01_dd"),
)


def write_sample(path: Path, n: int = 50, options: WriterOptions | None = None) -> McapBagWriter:
    writer = McapBagWriter(path, options)
    for spec in TOPICS:
        writer.add_topic(spec)
    for i in range(n):
        t = T0 + i * 10_000_000
        writer.write("/gripper/state", string_cdr(f'{{"seq": {i}}}'), t, t - 1000, i)
        writer.write("/gripper/jaw_angle_cmd", float64_cdr(0.1 * i), t + 1, t - 999)
        writer.write("/gripper/joint_states", joint_state_cdr(i, t), t + 2, t - 998)
        writer.write("/part/pose", pose_cdr(0.01 * i, t), t + 3, t - 997)
    return writer


def test_a_closed_bag_is_read_by_rosbags_and_mcap_with_matching_counts(tmp_path: Path) -> None:
    path = tmp_path / "bag.mcap"
    write_sample(path).close()
    with path.open("rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        header = reader.get_header()
        summary = reader.get_summary()
        assert summary is not None and summary.statistics is not None
        decoded = sum(1 for _ in reader.iter_decoded_messages())
    assert header.profile == "ros2"
    assert summary.statistics.message_count == decoded == 200
    assert sorted(summary.statistics.channel_message_counts.values()) == [50, 50, 50, 50]
    assert all(s.encoding == "ros2msg" for s in summary.schemas.values())
    assert {c.message_encoding for c in summary.channels.values()} == {"cdr"}
    assert summary.chunk_indexes, "the file is chunked"
    with AnyReader([path]) as bag:
        assert bag.message_count == 200
        per_topic = {c.topic: c.msgcount for c in bag.connections}
        decoded_rosbags = sum(1 for c, _, raw in bag.messages() if bag.deserialize(raw, c.msgtype))
    assert per_topic == {spec.name: 50 for spec in TOPICS}
    assert decoded_rosbags == 200


def test_schemas_channels_and_times_follow_rosbag2(tmp_path: Path) -> None:
    path = tmp_path / "bag.mcap"
    write_sample(path, n=3).close()
    defs = LocalDefinitionSource()
    with path.open("rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        assert summary is not None
        schemas = {s.name: s for s in summary.schemas.values()}
        channels = {c.topic: c for c in summary.channels.values()}
        first = next(reader.iter_messages(topics=["/gripper/state"]))
    for spec in TOPICS:
        assert schemas[spec.type_name].data.decode() == defs.full_text(spec.type_name).text
        channel = channels[spec.name]
        assert channel.metadata["topic_type_hash"] == spec.type_description_hash
        offered = yaml.safe_load(channel.metadata["offered_qos_profiles"])
        assert [QosProfile.from_dict(q) for q in offered] == list(spec.offered_qos_profiles)
        parsed = parse_qos(channel.metadata["offered_qos_profiles"])  # rosbags' own parser
        assert parsed[0].reliability.name.lower() == spec.offered_qos_profiles[0].reliability
    _, _, message = first
    assert (message.log_time, message.publish_time) == (T0, T0 - 1000)


def test_the_rosbag2_metadata_record_describes_the_whole_bag(tmp_path: Path) -> None:
    path = tmp_path / "bag.mcap"
    write_sample(path, n=5).close()
    with path.open("rb") as f:
        records = {m.name: m.metadata for m in make_reader(f).iter_metadata()}
    node = yaml.safe_load(records["rosbag2"]["serialized_metadata"])
    assert node["version"] == 9 and node["storage_identifier"] == "mcap"
    assert node["message_count"] == 20
    assert node["starting_time"]["nanoseconds_since_epoch"] == T0
    assert node["duration"]["nanoseconds"] == 4 * 10_000_000 + 3
    counts = {
        t["topic_metadata"]["name"]: t["message_count"] for t in node["topics_with_message_count"]
    }
    assert counts == {spec.name: 5 for spec in TOPICS}
    assert node["relative_file_paths"] == ["bag.mcap"] == [f["path"] for f in node["files"]]


def test_zstd_chunks_and_size_splits_give_several_complete_bags(tmp_path: Path) -> None:
    path = tmp_path / "run.mcap"
    options = WriterOptions(compression="zstd", chunk_size=4096, split_size_bytes=20_000)
    summary = write_sample(path, n=200, options=options).close()
    assert len(summary.paths) >= 2
    assert summary.paths[0] == path and summary.paths[1] == tmp_path / "run_1.mcap"
    total = 0
    for part in summary.paths:
        bag = read_bag(part)
        assert not bag.truncated and bag.statistics is not None
        assert bag.statistics.message_count == len(bag.messages)
        assert set(bag.topics) == {spec.name for spec in TOPICS}
        total += len(bag.messages)
        with AnyReader([part]) as reader:
            assert sum(1 for _ in reader.messages()) == len(bag.messages)
    assert total == summary.message_count == 800
    last = read_bag(summary.paths[-1]).metadata
    assert last is not None and list(last.relative_file_paths) == [p.name for p in summary.paths]


def test_a_file_cut_after_a_flush_is_readable_up_to_the_flushed_chunk(tmp_path: Path) -> None:
    path = tmp_path / "killed.mcap"
    writer = write_sample(path, n=10)
    writer.flush()
    flushed = path.stat().st_size
    for i in range(10, 20):
        t = T0 + i * 10_000_000
        writer.write("/gripper/state", string_cdr("late"), t, t)
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(path.read_bytes()[: flushed + 7])  # a torn record after the chunk
    bag = read_bag(cut)
    assert bag.truncated and bag.statistics is None
    assert len(bag.messages) == 40
    decoders = Decoders(bag)
    assert all(decoders.decode(m) is not None for m in bag.messages)
    writer.close()


def test_misuse_of_the_writer_raises_bag_write_error(tmp_path: Path) -> None:
    writer = McapBagWriter(tmp_path / "x.mcap")
    with pytest.raises(BagWriteError):
        writer.write("/never/added", b"\x00\x01\x00\x00", T0, T0)
    writer.close()
    with pytest.raises(BagWriteError):
        writer.add_topic(TOPICS[0])
    with pytest.raises(BagWriteError):
        WriterOptions(compression="brotli")  # type: ignore[arg-type]


def test_a_duration_split_starts_a_new_file_every_period(tmp_path: Path) -> None:
    options = WriterOptions(split_duration_ns=100_000_000)  # 0.1 s; samples are 10 ms apart
    summary = write_sample(tmp_path / "d.mcap", n=50, options=options).close()
    assert len(summary.paths) == 5
    counts = [len(read_bag(p).messages) for p in summary.paths]
    assert sum(counts) == 200 and all(c == 40 for c in counts)
