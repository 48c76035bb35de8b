"""Bags for the re-simulation tests: the committed sample, and copies of it with topics left
out (a bag from hardware has no ground truth; an older bag has no settings)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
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


def _string_cdr(text: str) -> bytes:
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.ROS2_JAZZY)
    msg = store.types["std_msgs/msg/String"](data=text)
    return bytes(store.serialize_cdr(msg, "std_msgs/msg/String"))


def with_recorded_fault(target: Path, seq: int) -> Path:
    """The sample as if command ``seq`` had faulted (every gripper state from its sending on
    reports a tipped part), and with every jaw-angle command sent twice (as the executor
    re-sends one that is not acknowledged in time)."""
    import json

    from orient_planner_pkg.recording.bag_reader import Decoders, RawMessage

    bag = read_bag(SAMPLE)
    dec = Decoders(bag)
    sent = next(
        m.log_time_ns
        for m in bag.select(["/gripper/command"])
        if json.loads(dec.decode(m).data)["seq"] == seq
    )
    messages: list[RawMessage] = []
    for msg in bag.messages:
        if msg.topic == "/gripper/state" and msg.log_time_ns >= sent:
            state = json.loads(dec.decode(msg).data)
            state.update(phase="fault", fault="part_tipped: the part tipped over (made up)")
            msg = replace(msg, data=_string_cdr(json.dumps(state)))
        messages.append(msg)
        if msg.topic == "/gripper/jaw_angle_cmd":
            messages.append(replace(msg, log_time_ns=msg.log_time_ns + 1_000_000))
    messages.sort(key=lambda m: m.log_time_ns)
    with McapBagWriter(target) as writer:
        for ch in sorted(bag.channels.values(), key=lambda c: c.id):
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
        for msg in messages:
            writer.write(msg.topic, msg.data, msg.log_time_ns, msg.publish_time_ns)
    return target
