"""rosbag2 metadata YAML (version 9): every key rosbag2 Jazzy's decoder reads is there."""

from __future__ import annotations

from typing import Any

import yaml
from rosbags.rosbag2.metadata import parse_qos

from orient_planner_pkg.recording.bag_metadata import (
    INFINITE_NS,
    BagMetadata,
    FileInformation,
    QosProfile,
    TopicMetadata,
    parse_qos_profiles,
    qos_profiles_yaml,
)

# What rosbag2_storage's YAML decoder (yaml.hpp, qos.cpp) reads for version 9, written out here
# independently of the module under test.
BAG_KEYS = {
    "version": int,
    "storage_identifier": str,
    "duration": dict,
    "starting_time": dict,
    "message_count": int,
    "topics_with_message_count": list,
    "relative_file_paths": list,
    "compression_format": str,
    "compression_mode": str,
    "files": list,
    "custom_data": dict,
    "ros_distro": str,
}
TOPIC_KEYS = {
    "name",
    "type",
    "serialization_format",
    "offered_qos_profiles",
    "type_description_hash",
}
QOS_KEYS = {
    "history",
    "depth",
    "reliability",
    "durability",
    "deadline",
    "lifespan",
    "liveliness",
    "liveliness_lease_duration",
    "avoid_ros_namespace_conventions",
}


def sample() -> BagMetadata:
    qos = QosProfile(history="unknown", depth=0, durability="transient_local", lifespan_ns=10**10)
    return BagMetadata(
        starting_time_ns=1_700_000_000_123_456_789,
        duration_ns=2_500_000_000,
        message_count=7,
        topics=((TopicMetadata("/rosout", "rcl_interfaces/msg/Log", (qos,), "RIHS01_x"), 7),),
        relative_file_paths=("a.mcap",),
        files=(FileInformation("a.mcap", 1_700_000_000_123_456_789, 2_500_000_000, 7),),
        ros_distro="jazzy",
    )


def test_serialized_metadata_has_every_key_rosbag2_reads_with_its_type() -> None:
    node: dict[str, Any] = yaml.safe_load(sample().serialized())
    for key, kind in BAG_KEYS.items():
        assert isinstance(node[key], kind), key
    assert node["version"] == 9
    assert set(node["duration"]) == {"nanoseconds"}
    assert set(node["starting_time"]) == {"nanoseconds_since_epoch"}
    topic = node["topics_with_message_count"][0]
    assert set(topic) == {"topic_metadata", "message_count"}
    assert set(topic["topic_metadata"]) == TOPIC_KEYS
    qos = topic["topic_metadata"]["offered_qos_profiles"][0]
    assert set(qos) == QOS_KEYS
    assert qos["deadline"] == {"sec": 9223372036, "nsec": 854775807}
    assert qos["lifespan"] == {"sec": 10, "nsec": 0}
    assert set(node["files"][0]) == {"path", "starting_time", "duration", "message_count"}


def test_metadata_file_text_wraps_the_document_and_round_trips() -> None:
    meta = sample()
    node = yaml.safe_load(meta.metadata_file_text())
    assert list(node) == ["rosbag2_bagfile_information"]
    assert BagMetadata.from_serialized(meta.metadata_file_text()) == meta
    assert BagMetadata.from_serialized(meta.serialized()) == meta


def test_qos_yaml_uses_rosbag2_v9_words_and_rosbags_reads_it() -> None:
    profiles = (QosProfile(), QosProfile(reliability="best_effort", deadline_ns=1_500_000_000))
    text = qos_profiles_yaml(profiles)
    items = yaml.safe_load(text)
    assert [i["reliability"] for i in items] == ["reliable", "best_effort"]
    assert items[1]["deadline"] == {"sec": 1, "nsec": 500_000_000}
    assert parse_qos_profiles(text) == profiles
    theirs = parse_qos(text)
    assert [q.reliability.name for q in theirs] == ["RELIABLE", "BEST_EFFORT"]
    assert theirs[0].deadline.sec * 10**9 + theirs[0].deadline.nsec == INFINITE_NS
    assert qos_profiles_yaml(()) == "[]" and parse_qos_profiles("[]") == ()
