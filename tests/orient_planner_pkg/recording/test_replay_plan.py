"""How many samples a replay publisher keeps: pure parts of ``orient-replay``."""

from __future__ import annotations

from orient_planner_pkg.recording.bag_metadata import QosProfile
from orient_planner_pkg.recording.bag_reader import RawMessage
from orient_planner_pkg.recording.replay_plan import (
    LOOP_COUNT_MAX,
    ScheduledMessage,
    busiest_window,
)


def _plan(topic_times: list[tuple[str, float]]) -> list[ScheduledMessage]:
    def raw(topic: str, t: float) -> RawMessage:
        return RawMessage(topic, "std_msgs/msg/String", int(t * 1e9), 0, 0, b"")

    return [ScheduledMessage(t, raw(topic, t)) for topic, t in topic_times]


def test_busiest_window_counts_the_most_messages_of_a_topic_in_any_window() -> None:
    plan = _plan([("/a", 0.0), ("/b", 0.1), ("/a", 0.5), ("/a", 0.9), ("/a", 3.0), ("/a", 3.2)])
    assert busiest_window(plan, "/a", 1.0) == 3  # 0.0, 0.5, 0.9
    assert busiest_window(plan, "/a", 0.3) == 2  # 3.0, 3.2
    assert busiest_window(plan, "/b", 1.0) == 1
    assert busiest_window(plan, "/c", 1.0) == 0


def test_busiest_window_of_a_loop_spans_the_passes() -> None:
    # 100 messages 1 ms apart, looped: a pass every 0.099 s, about 5050 messages in 5 s
    plan = _plan([("/s", i * 0.001) for i in range(100)])
    assert busiest_window(plan, "/s", 5.0) == 100
    assert 5000 <= busiest_window(plan, "/s", 5.0, loop=True) <= 5200
    assert busiest_window(_plan([("/s", 0.0)]), "/s", 5.0, loop=True) == LOOP_COUNT_MAX


def test_replay_qos_deepens_only_a_reliable_volatile_history() -> None:
    from rclpy.qos import DurabilityPolicy, ReliabilityPolicy

    from orient_planner_pkg.recording.ros_types import REPLAY_DEPTH_MAX, replay_qos

    reliable = replay_qos([QosProfile(depth=100)], keep=5000)
    assert (reliable.depth, reliable.reliability) == (5000, ReliabilityPolicy.RELIABLE)
    assert replay_qos([QosProfile(depth=100)], keep=7).depth == 100  # never below the recorded
    assert replay_qos([QosProfile(depth=100)], keep=10**9).depth == REPLAY_DEPTH_MAX
    latched = replay_qos([QosProfile(depth=1, durability="transient_local")], keep=5000)
    assert (latched.depth, latched.durability) == (10, DurabilityPolicy.TRANSIENT_LOCAL)
    assert replay_qos([], keep=300).depth == 300
