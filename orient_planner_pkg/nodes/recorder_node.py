"""``cell_recorder``: records every topic of the ROS graph into one MCAP bag, rosbag2 style.

A shell around :mod:`orient_planner_pkg.recording`: a discovery timer finds topics that have
publishers (late ones and ``/_service_event`` topics too), subscribes to each raw (CDR, never
decoded) with the QoS rosbag2 would ask for, and hands every message to a
:class:`~orient_planner_pkg.recording.queued_recorder.QueuedRecorder`, whose thread writes the
bag. On SIGINT/SIGTERM it first records what has already arrived (until 0.1 s bring nothing
new, at most ``DRAIN_MAX_S``), then finishes the bag and prints its JSON summary line
(:func:`~orient_planner_pkg.recording.queued_recorder.summary_document`); exit code 0, 2 for
a bad parameter or a bag that cannot be written. Parameters:
:data:`~.recorder_settings.SETTINGS`, e.g.
``recorder --ros-args -p output:=bags/run.mcap -p compression:=zstd``.
"""

from __future__ import annotations

import json
import re
import sys
import time
from collections.abc import Sequence
from functools import partial
from typing import Any

from rclpy.event_handler import QoSMessageLostInfo, SubscriptionEventCallbacks
from rclpy.executors import Executor, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.subscription import Subscription

from orient_msgs_json import graph
from orient_planner_pkg.nodes.recorder_settings import SETTINGS, bag_recorder
from orient_planner_pkg.recording.errors import RecordingError
from orient_planner_pkg.recording.mcap_bag_writer import TopicSpec
from orient_planner_pkg.recording.queued_recorder import summary_document
from orient_planner_pkg.recording.ros_types import (
    import_message_class,
    qos_record,
    subscription_qos,
)
from orient_planner_pkg.runtime import declare_settings, latch_settings, run_node
from orient_planner_pkg.runtime.topics import raw_subscription

DRAIN_MAX_S = 2.0  # longest time (s) spent after a signal recording what had already arrived
DRAIN_IDLE_S = 0.1  # that long (s) with no new message ends it
BURST = 256  # messages a callback takes beyond its own (Python executor only)


class RecorderNode(Node):
    """The ``cell_recorder`` node. Raises SettingError for invalid parameters."""

    def __init__(self) -> None:
        super().__init__(graph.RECORDER_NODE)
        v = declare_settings(self, SETTINGS)
        latch_settings(self)
        self.output, self._recorder = bag_recorder(v)
        self._depth = int(v["depth"])
        self.executor_kind = str(v["executor"])
        self._exclude = re.compile(str(v["exclude_regex"])) if v["exclude_regex"] else None
        self._recorded: dict[str, Subscription | None] = {}
        self._lost = self._last_dropped = 0
        self._last_count, self._last_change = 0, time.monotonic()
        self._discover()
        self.create_timer(float(v["discovery_period_s"]), self._discover)
        if float(v["status_period_s"]) > 0.0:
            self.create_timer(float(v["status_period_s"]), self._report)
        self.get_logger().info(f"recording every topic to {self.output}")

    def _discover(self) -> None:
        for topic, types in self.get_topic_names_and_types():
            if topic in self._recorded or not types:
                continue
            if self._exclude is not None and self._exclude.search(topic):
                self._recorded[topic] = None
                continue
            publishers = self.get_publishers_info_by_topic(topic)
            if publishers:  # else: once somebody publishes (QoS and type hash known then)
                self._subscribe(topic, types[0], publishers)

    def _subscribe(self, topic: str, type_name: str, publishers: Sequence[Any]) -> None:
        try:
            msg_class = import_message_class(type_name)
        except RecordingError as err:
            self.get_logger().warning(f"not recording {topic}: {err}")
            self._recorded[topic] = None
            return
        offered = tuple(qos_record(info.qos_profile) for info in publishers)
        type_hash = next(
            (str(i.topic_type_hash) for i in publishers if i.topic_type == type_name), ""
        )
        self._recorder.add_topic(TopicSpec(topic, type_name, offered, type_hash))

        def on_lost(event: QoSMessageLostInfo) -> None:
            self._lost += int(event.total_count_change)

        self._recorded[topic] = raw_subscription(
            self,
            topic,
            msg_class,
            subscription_qos(offered, self._depth),
            partial(self._recorder.push, topic),
            message_info=self.executor_kind != "events",
            burst=BURST,
            event_callbacks=SubscriptionEventCallbacks(message_lost=on_lost),
        )
        self.get_logger().info(f"recording {topic} [{type_name}]")

    def _report(self) -> None:
        stats = self._recorder.stats()
        if stats.dropped != self._last_dropped:
            self.get_logger().warning(
                f"dropped {stats.dropped} messages so far (queue full): {stats.dropped_by_topic}"
            )
            self._last_dropped = stats.dropped

    # -- process shutdown (run_node) ---------------------------------------------------------

    def begin_stop(self) -> None:
        """Keep recording what has already arrived (see :meth:`busy`)."""
        self._last_change = time.monotonic()

    def busy(self) -> bool:
        """True until ``DRAIN_IDLE_S`` pass without a new message (at most ``DRAIN_MAX_S``)."""
        count, now = self._recorder.stats().received, time.monotonic()
        if count != self._last_count:
            self._last_count, self._last_change = count, now
        return now - self._last_change < DRAIN_IDLE_S

    def close(self) -> int:
        """Stop recording, finish the bag, print the JSON summary; 1 if the bag failed."""
        for sub in self._recorded.values():
            if sub is not None:
                self.destroy_subscription(sub)
        self._recorded.clear()
        try:
            summary = self._recorder.stop()
        except RecordingError as err:
            print(f"recorder: {err}", file=sys.stderr)
            return 1
        doc = summary_document(
            graph.RECORDER_NODE, self.output, summary, self._recorder.stats(), self._lost
        )
        print(json.dumps(doc), flush=True)
        return 0


def _executor(node: RecorderNode) -> Executor:
    """rclpy's C++ ``EventsExecutor`` (``executor:=events``: far less overhead per message) or
    its Python ``SingleThreadedExecutor`` (``single``)."""
    if node.executor_kind == "events":
        from rclpy.experimental.events_executor import EventsExecutor

        return EventsExecutor()
    return SingleThreadedExecutor()


def main(argv: Sequence[str] | None = None) -> int:
    """Console entry point ``recorder``: record until SIGINT/SIGTERM, then print the summary."""
    return run_node(
        RecorderNode,
        name="recorder",
        args=argv,
        executor_factory=_executor,
        grace_s=DRAIN_MAX_S,
        exit_codes={RecordingError: 2},  # the bag cannot be written
    )


if __name__ == "__main__":
    sys.exit(main())
