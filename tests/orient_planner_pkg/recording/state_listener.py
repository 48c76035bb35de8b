"""A subscriber process for replay tests: records the ``seq`` of every ``/gripper/state`` message
(reliable, volatile, keep-last 100000) and, on SIGTERM/SIGINT, prints ``RESULT <json>`` with them.

Prints ``UP`` once subscribed and ``FIRST`` at the first message, so a test can stall this very
process (SIGSTOP/SIGCONT) while a replay is publishing to it, like a subscriber on a loaded
machine that is not scheduled for a while.
"""

from __future__ import annotations

import json
import signal
import sys
import threading

import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import QoSProfile
from rclpy.signals import SignalHandlerOptions
from std_msgs.msg import String


def main() -> int:
    stop = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda _s, _f: stop.set())
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    node = rclpy.create_node("state_listener")
    seqs: list[int] = []

    def on_state(msg: String) -> None:
        if not seqs:
            print("FIRST", flush=True)
        seqs.append(int(json.loads(msg.data)["seq"]))

    node.create_subscription(String, "/gripper/state", on_state, QoSProfile(depth=100_000))
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    print("UP", flush=True)
    try:
        while not stop.is_set():
            executor.spin_once(timeout_sec=0.05)
    finally:
        executor.remove_node(node)
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()
    print("RESULT " + json.dumps({"seqs": seqs}), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
