"""rosbag2 bag metadata (``metadata.yaml`` version 9) and QoS profile YAML, as rosbag2 writes them.

Times are integer nanoseconds (``starting_time`` since the Unix epoch). The same YAML document,
without the top-level ``rosbag2_bagfile_information`` key, goes into the MCAP metadata record
named ``rosbag2`` (key ``serialized_metadata``); a channel's ``offered_qos_profiles`` metadata is
the YAML list of :class:`QosProfile` dictionaries. Pure: no rclpy.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import yaml

from orient_planner_pkg.recording.errors import BagReadError

METADATA_VERSION = 9
STORAGE_IDENTIFIER = "mcap"
# RMW_DURATION_INFINITE as rosbag2 writes it: {sec: 9223372036, nsec: 854775807}.
INFINITE_NS = 9_223_372_036_854_775_807

History = Literal["keep_last", "keep_all", "system_default", "unknown"]
Reliability = Literal["reliable", "best_effort", "system_default", "best_available", "unknown"]
Durability = Literal["volatile", "transient_local", "system_default", "best_available", "unknown"]
Liveliness = Literal["automatic", "manual_by_topic", "system_default", "best_available", "unknown"]

_QOS_KEYS = (
    "history",
    "depth",
    "reliability",
    "durability",
    "deadline",
    "lifespan",
    "liveliness",
    "liveliness_lease_duration",
    "avoid_ros_namespace_conventions",
)
# Keys rosbag2 (Jazzy) reads from a version-9 metadata document.
METADATA_KEYS = (
    "version",
    "storage_identifier",
    "duration",
    "starting_time",
    "message_count",
    "topics_with_message_count",
    "compression_format",
    "compression_mode",
    "relative_file_paths",
    "files",
    "custom_data",
    "ros_distro",
)
TOPIC_METADATA_KEYS = (
    "name",
    "type",
    "serialization_format",
    "offered_qos_profiles",
    "type_description_hash",
)
FILE_KEYS = ("path", "starting_time", "duration", "message_count")


def _time_dict(ns: int) -> dict[str, int]:
    return {"sec": ns // 1_000_000_000, "nsec": ns % 1_000_000_000}


def _time_ns(node: Mapping[str, Any]) -> int:
    return int(node["sec"]) * 1_000_000_000 + int(node["nsec"])


@dataclass(frozen=True)
class QosProfile:
    """One publisher's offered QoS, in rosbag2's vocabulary. Durations in nanoseconds."""

    history: History = "keep_last"
    depth: int = 10
    reliability: Reliability = "reliable"
    durability: Durability = "volatile"
    deadline_ns: int = INFINITE_NS
    lifespan_ns: int = INFINITE_NS
    liveliness: Liveliness = "automatic"
    liveliness_lease_duration_ns: int = INFINITE_NS
    avoid_ros_namespace_conventions: bool = False

    def to_dict(self) -> dict[str, Any]:
        """The mapping rosbag2 writes for one profile (keys in rosbag2's order)."""
        return {
            "history": self.history,
            "depth": self.depth,
            "reliability": self.reliability,
            "durability": self.durability,
            "deadline": _time_dict(self.deadline_ns),
            "lifespan": _time_dict(self.lifespan_ns),
            "liveliness": self.liveliness,
            "liveliness_lease_duration": _time_dict(self.liveliness_lease_duration_ns),
            "avoid_ros_namespace_conventions": self.avoid_ros_namespace_conventions,
        }

    @classmethod
    def from_dict(cls, node: Mapping[str, Any]) -> QosProfile:
        """Inverse of :meth:`to_dict`.

        Raises:
            BagReadError: a key is missing or has the wrong type.
        """
        try:
            return cls(
                history=node["history"],
                depth=int(node["depth"]),
                reliability=node["reliability"],
                durability=node["durability"],
                deadline_ns=_time_ns(node["deadline"]),
                lifespan_ns=_time_ns(node["lifespan"]),
                liveliness=node["liveliness"],
                liveliness_lease_duration_ns=_time_ns(node["liveliness_lease_duration"]),
                avoid_ros_namespace_conventions=bool(node["avoid_ros_namespace_conventions"]),
            )
        except (KeyError, TypeError, ValueError) as err:
            raise BagReadError(f"bad QoS profile {node!r}: {err}") from err


class _Rosbag2Dumper(yaml.SafeDumper):
    """Block-style YAML with indented sequences, like yaml-cpp's ``YAML::Dump``."""

    def increase_indent(self, flow: bool = False, indentless: bool = False) -> None:
        super().increase_indent(flow, False)


def dump_yaml(node: Any) -> str:
    """YAML text of ``node``, keys in insertion order."""
    return yaml.dump(
        node, Dumper=_Rosbag2Dumper, sort_keys=False, default_flow_style=False, width=10_000
    )


def qos_profiles_yaml(profiles: Sequence[QosProfile]) -> str:
    """The ``offered_qos_profiles`` channel metadata string (a YAML list; ``[]`` when empty)."""
    if not profiles:
        return "[]"
    return dump_yaml([p.to_dict() for p in profiles])


def parse_qos_profiles(text: str) -> tuple[QosProfile, ...]:
    """Inverse of :func:`qos_profiles_yaml`.

    Raises:
        BagReadError: not a YAML list of profiles.
    """
    try:
        node = yaml.safe_load(text) if text else []
    except yaml.YAMLError as err:
        raise BagReadError(f"offered_qos_profiles is not YAML: {err}") from err
    if not isinstance(node, list):
        raise BagReadError("offered_qos_profiles is not a list")
    return tuple(QosProfile.from_dict(item) for item in node)


@dataclass(frozen=True)
class TopicMetadata:
    """A topic as rosbag2 describes it."""

    name: str
    type: str
    offered_qos_profiles: tuple[QosProfile, ...] = ()
    type_description_hash: str = ""
    serialization_format: str = "cdr"

    def to_dict(self) -> dict[str, Any]:
        """rosbag2's ``topic_metadata`` mapping."""
        return {
            "name": self.name,
            "type": self.type,
            "serialization_format": self.serialization_format,
            "offered_qos_profiles": [p.to_dict() for p in self.offered_qos_profiles],
            "type_description_hash": self.type_description_hash,
        }


@dataclass(frozen=True)
class FileInformation:
    """One file of a (possibly split) bag. Times in ns."""

    path: str
    starting_time_ns: int
    duration_ns: int
    message_count: int

    def to_dict(self) -> dict[str, Any]:
        """rosbag2's ``files`` entry."""
        return {
            "path": self.path,
            "starting_time": {"nanoseconds_since_epoch": self.starting_time_ns},
            "duration": {"nanoseconds": self.duration_ns},
            "message_count": self.message_count,
        }


@dataclass(frozen=True)
class BagMetadata:
    """The whole bag's metadata (rosbag2 ``BagMetadata``, version 9). Times in ns."""

    starting_time_ns: int
    duration_ns: int
    message_count: int
    topics: tuple[tuple[TopicMetadata, int], ...]
    relative_file_paths: tuple[str, ...]
    files: tuple[FileInformation, ...]
    compression_format: str = ""
    compression_mode: str = ""
    custom_data: Mapping[str, str] = field(default_factory=dict)
    ros_distro: str = field(default_factory=lambda: os.environ.get("ROS_DISTRO", "jazzy"))
    version: int = METADATA_VERSION
    storage_identifier: str = STORAGE_IDENTIFIER

    def to_dict(self) -> dict[str, Any]:
        """rosbag2's metadata mapping, keys in rosbag2's order."""
        return {
            "version": self.version,
            "storage_identifier": self.storage_identifier,
            "duration": {"nanoseconds": self.duration_ns},
            "starting_time": {"nanoseconds_since_epoch": self.starting_time_ns},
            "message_count": self.message_count,
            "topics_with_message_count": [
                {"topic_metadata": t.to_dict(), "message_count": n} for t, n in self.topics
            ],
            "compression_format": self.compression_format,
            "compression_mode": self.compression_mode,
            "relative_file_paths": list(self.relative_file_paths),
            "files": [f.to_dict() for f in self.files],
            "custom_data": dict(self.custom_data),
            "ros_distro": self.ros_distro,
        }

    def serialized(self) -> str:
        """The ``serialized_metadata`` string of the MCAP ``rosbag2`` metadata record."""
        return dump_yaml(self.to_dict())

    def metadata_file_text(self) -> str:
        """A ``metadata.yaml`` file's text (top-level key ``rosbag2_bagfile_information``)."""
        return dump_yaml({"rosbag2_bagfile_information": self.to_dict()})

    @classmethod
    def from_serialized(cls, text: str) -> BagMetadata:
        """Parse :meth:`serialized` (or :meth:`metadata_file_text`) output.

        Raises:
            BagReadError: not a version-9 rosbag2 metadata document.
        """
        try:
            node = yaml.safe_load(text)
            if isinstance(node, dict) and "rosbag2_bagfile_information" in node:
                node = node["rosbag2_bagfile_information"]
            topics = tuple(
                (
                    TopicMetadata(
                        name=t["topic_metadata"]["name"],
                        type=t["topic_metadata"]["type"],
                        offered_qos_profiles=tuple(
                            QosProfile.from_dict(q)
                            for q in t["topic_metadata"]["offered_qos_profiles"]
                        ),
                        type_description_hash=t["topic_metadata"]["type_description_hash"],
                        serialization_format=t["topic_metadata"]["serialization_format"],
                    ),
                    int(t["message_count"]),
                )
                for t in node["topics_with_message_count"]
            )
            files = tuple(
                FileInformation(
                    path=f["path"],
                    starting_time_ns=int(f["starting_time"]["nanoseconds_since_epoch"]),
                    duration_ns=int(f["duration"]["nanoseconds"]),
                    message_count=int(f["message_count"]),
                )
                for f in node["files"]
            )
            return cls(
                starting_time_ns=int(node["starting_time"]["nanoseconds_since_epoch"]),
                duration_ns=int(node["duration"]["nanoseconds"]),
                message_count=int(node["message_count"]),
                topics=topics,
                relative_file_paths=tuple(node["relative_file_paths"]),
                files=files,
                compression_format=node["compression_format"],
                compression_mode=node["compression_mode"],
                custom_data=dict(node["custom_data"] or {}),
                ros_distro=node["ros_distro"],
                version=int(node["version"]),
                storage_identifier=node["storage_identifier"],
            )
        except (yaml.YAMLError, KeyError, TypeError, ValueError) as err:
            raise BagReadError(f"not a rosbag2 metadata document: {err}") from err
