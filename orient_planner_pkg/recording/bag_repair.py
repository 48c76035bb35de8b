"""Rewrite a bag whose recorder was killed (no summary, torn last chunk) into a complete one.

Every message that :func:`~.bag_reader.read_bag` recovers is copied with its schema text, channel
metadata and times, and the copy gets the statistics, indexes and ``rosbag2`` metadata record the
original lacks, so rosbags, ``ros2 bag`` and Foxglove read it. Pure: no rclpy.
"""

from __future__ import annotations

from pathlib import Path
from typing import cast

from orient_planner_pkg.recording.bag_reader import read_bag
from orient_planner_pkg.recording.errors import BagWriteError
from orient_planner_pkg.recording.mcap_bag_writer import McapBagWriter, TopicSpec, WriteSummary
from orient_planner_pkg.recording.msg_definitions import MessageDefinition, SchemaEncoding


def repair_bag(source: Path, target: Path) -> WriteSummary:
    """Copy what is readable in ``source`` into a finalised bag at ``target``.

    Everything before the first damaged record is kept (a torn tail, or a record that fails its
    CRC or cannot be parsed).

    Raises:
        BagReadError: ``source`` is not an MCAP file.
        BagWriteError: ``target`` is ``source`` or cannot be written.
    """
    if Path(source).resolve() == Path(target).resolve():
        raise BagWriteError("repair needs a different target file")
    bag = read_bag(source, salvage=True)
    writer = McapBagWriter(Path(target))
    for ch in sorted(bag.channels.values(), key=lambda c: c.id):
        schema = bag.schemas.get(ch.schema_id)
        topic = bag.topics[ch.topic]
        definition = None
        if schema is not None:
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
        writer.write(msg.topic, msg.data, msg.log_time_ns, msg.publish_time_ns, msg.sequence)
    return writer.close()
