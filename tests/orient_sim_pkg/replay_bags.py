"""Bags for the re-simulation tests: the committed sample, and copies of it with topics left
out (a bag from hardware has no ground truth; an older bag has no settings)."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import cast

from orient_planner_pkg.recording.bag_reader import read_bag
from orient_planner_pkg.recording.mcap_bag_writer import McapBagWriter, TopicSpec
from orient_planner_pkg.recording.msg_definitions import MessageDefinition, SchemaEncoding

SAMPLE = Path(__file__).resolve().parents[2] / "bags" / "sample_fourgon_push_grasp.mcap"
#: what a bag from a real gripper lacks: the simulator's ground truth, placements and settings
SIMULATOR_ONLY = ("/part/pose", "/cell/markers", "/feeder_sim/", "/gripper/joint_states")


def copy_without(source: Path, target: Path, drop: Callable[[str], bool]) -> Path:
    """Copy ``source`` into ``target`` leaving out every topic ``drop`` says yes to."""
    bag = read_bag(source)
    with McapBagWriter(target) as writer:
        for ch in sorted(bag.channels.values(), key=lambda c: c.id):
            if drop(ch.topic):
                continue
            schema = bag.schemas[ch.schema_id]
            topic = bag.topics[ch.topic]
            definition = MessageDefinition(
                schema.name, cast(SchemaEncoding, schema.encoding), schema.data.decode("utf-8")
            )
            writer.add_topic(
                TopicSpec(
                    ch.topic,
                    topic.type_name,
                    topic.offered_qos_profiles,
                    topic.type_description_hash,
                    definition,
                )
            )
        for msg in bag.messages:
            if not drop(msg.topic):
                writer.write(msg.topic, msg.data, msg.log_time_ns, msg.publish_time_ns)
    return target


def hardware_copy(target: Path) -> Path:
    """The sample as a real gripper would have recorded it (no simulator topics)."""
    return copy_without(SAMPLE, target, lambda t: t.startswith(SIMULATOR_ONLY))
