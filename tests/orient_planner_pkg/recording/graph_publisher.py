"""A stand-in ROS graph for recorder tests, run as its own process (``python graph_publisher.py``).

Publishes every message type the cell uses, on the cell's topic names, with mixed QoS (reliable,
best effort, transient local), and serves ``/orient_planner/plan`` with service introspection
(``CONTENTS``) and calls it, so ``/orient_planner/plan/_service_event`` carries requests and
responses. Before publishing it waits (bounded) until ``--wait-subscribers`` subscriptions match
each publisher, so a recorder that is already running sees everything.

Prints ``READY`` once publishers exist, ``DONE <json>`` (messages sent per topic) when done, then
waits for SIGTERM/SIGINT (``--linger``) or exits. With ``--rate-hz`` and ``--duration-s`` it keeps
publishing JointState at that rate instead (``--only-joint-states``) for the benchmarks.
"""

from __future__ import annotations

import argparse
import json
import math
import signal
import sys
import threading
import time
from typing import Any

import rclpy
from builtin_interfaces.msg import Duration as DurationMsg
from diagnostic_msgs.srv import AddDiagnostics
from geometry_msgs.msg import Point, Point32, PolygonStamped, PoseStamped
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rclpy.service_introspection import ServiceIntrospectionState
from rclpy.signals import SignalHandlerOptions
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64, String
from visualization_msgs.msg import Marker, MarkerArray

RELIABLE = QoSProfile(depth=100)
BEST_EFFORT = QoSProfile(depth=100, reliability=ReliabilityPolicy.BEST_EFFORT)
LATCHED = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)


def joint_state(i: int, stamp: Any) -> JointState:
    msg = JointState()
    msg.header.stamp = stamp
    msg.header.frame_id = "gripper"
    msg.name = ["gripper_yaw", "jaw_left", "jaw_right"]
    msg.position = [0.01 * i, 0.05, -0.05]
    msg.velocity = [0.0, 0.0, 0.0]
    msg.effort = []
    return msg


def marker_array(i: int, stamp: Any, markers: int) -> MarkerArray:
    out = MarkerArray()
    for k in range(markers):
        m = Marker()
        m.header.stamp = stamp
        m.header.frame_id = "world"
        m.ns = "part"
        m.id = k
        m.type = Marker.LINE_STRIP
        m.scale.x = 0.002
        m.color.a = 1.0
        m.lifetime = DurationMsg(sec=1)
        m.points = [Point(x=math.cos(t / 8.0 + i), y=math.sin(t / 8.0), z=0.0) for t in range(50)]
        out.markers.append(m)
    return out


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--count", type=int, default=20, help="messages per topic")
    ap.add_argument("--period-s", type=float, default=0.01)
    ap.add_argument("--wait-subscribers", type=int, default=1)
    ap.add_argument("--wait-timeout-s", type=float, default=20.0)
    ap.add_argument("--linger", action="store_true", help="stay alive until a signal")
    ap.add_argument("--only-joint-states", action="store_true")
    ap.add_argument("--only-markers", action="store_true")
    ap.add_argument("--rate-hz", type=float, default=0.0)
    ap.add_argument("--duration-s", type=float, default=0.0)
    ap.add_argument("--markers", type=int, default=3, help="markers per MarkerArray")
    args = ap.parse_args(argv)

    # Own SIGINT/SIGTERM handlers (rclpy's off): a signal only sets ``stop``, so a publish in
    # progress never meets an invalidated context; the shutdown below then runs in order.
    stop = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda _s, _f: stop.set())
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    node = rclpy.create_node("graph_publisher")
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    pubs: dict[str, Any] = {}
    if args.only_joint_states:
        pubs["/gripper/joint_states"] = node.create_publisher(
            JointState, "/gripper/joint_states", RELIABLE
        )
    elif args.only_markers:
        pubs["/cell/markers"] = node.create_publisher(MarkerArray, "/cell/markers", RELIABLE)
    else:
        pubs = {
            "/gripper/jaw_angle_cmd": node.create_publisher(
                Float64, "/gripper/jaw_angle_cmd", RELIABLE
            ),
            "/gripper/command": node.create_publisher(String, "/gripper/command", RELIABLE),
            "/gripper/state": node.create_publisher(String, "/gripper/state", RELIABLE),
            "/gripper/joint_states": node.create_publisher(
                JointState, "/gripper/joint_states", BEST_EFFORT
            ),
            "/part/pose": node.create_publisher(PoseStamped, "/part/pose", RELIABLE),
            "/part/outline": node.create_publisher(PolygonStamped, "/part/outline", LATCHED),
            "/cell/markers": node.create_publisher(MarkerArray, "/cell/markers", RELIABLE),
        }

        def plan(req: Any, resp: Any) -> Any:
            resp.success = True
            resp.message = json.dumps({"schema_version": 1, "echo": req.load_namespace})
            return resp

        service = node.create_service(AddDiagnostics, "/orient_planner/plan", plan)
        service.configure_introspection(
            node.get_clock(), RELIABLE, ServiceIntrospectionState.CONTENTS
        )
        client = node.create_client(AddDiagnostics, "/orient_planner/plan")
        client.configure_introspection(
            node.get_clock(), RELIABLE, ServiceIntrospectionState.CONTENTS
        )

    def spin() -> None:
        while not stop.is_set():
            executor.spin_once(timeout_sec=0.05)

    spinner = threading.Thread(target=spin, daemon=True)
    spinner.start()
    print("READY", flush=True)
    sent: dict[str, int] = {}
    try:
        deadline = time.monotonic() + args.wait_timeout_s
        for pub in pubs.values():
            while pub.get_subscription_count() < args.wait_subscribers and not stop.is_set():
                if time.monotonic() > deadline:
                    print("NO SUBSCRIBERS", flush=True)
                    return 3
                time.sleep(0.02)
        if args.rate_hz > 0.0:
            # Paced in small bursts: publish whatever is due, then sleep 1 ms. One message object
            # is reused (only its stamp and first value change) so the publisher keeps up.
            start = time.monotonic()
            i = 0
            topic = next(iter(pubs))
            pub = pubs[topic]
            template = (
                marker_array(0, node.get_clock().now().to_msg(), args.markers)
                if args.only_markers
                else joint_state(0, node.get_clock().now().to_msg())
            )
            total = int(args.rate_hz * args.duration_s)
            while i < total and not stop.is_set():
                due = min(total, int((time.monotonic() - start) * args.rate_hz) + 1)
                while i < due:
                    if args.only_markers:
                        template.markers[0].id = i
                    else:
                        template.header.stamp.nanosec = i % 1_000_000_000
                        template.position[0] = 0.01 * i
                    pub.publish(template)
                    i += 1
                time.sleep(0.001)
            sent[topic] = i
            sent["seconds"] = time.monotonic() - start  # type: ignore[assignment]
        else:
            for i in range(args.count):
                if stop.is_set():
                    break
                stamp = node.get_clock().now().to_msg()
                for topic, pub in pubs.items():
                    if topic == "/gripper/jaw_angle_cmd":
                        pub.publish(Float64(data=0.1 * i))
                    elif topic == "/gripper/command":
                        pub.publish(String(data=json.dumps({"schema_version": 1, "seq": i + 1})))
                    elif topic == "/gripper/state":
                        pub.publish(String(data=json.dumps({"schema_version": 1, "seq": i})))
                    elif topic == "/gripper/joint_states":
                        pub.publish(joint_state(i, stamp))
                    elif topic == "/part/pose":
                        msg = PoseStamped()
                        msg.header.stamp = stamp
                        msg.header.frame_id = "world"
                        msg.pose.orientation.z = math.sin(0.05 * i)
                        msg.pose.orientation.w = math.cos(0.05 * i)
                        pub.publish(msg)
                    elif topic == "/part/outline":
                        if i > 0:
                            continue
                        poly = PolygonStamped()
                        poly.header.frame_id = "world"
                        poly.polygon.points = [Point32(x=0.0, y=0.0), Point32(x=1.0, y=0.0)]
                        pub.publish(poly)
                    elif topic == "/cell/markers":
                        pub.publish(marker_array(i, stamp, args.markers))
                    sent[topic] = sent.get(topic, 0) + 1
                time.sleep(args.period_s)
            if "/gripper/command" in pubs:
                calls = 3
                if not client.wait_for_service(timeout_sec=10.0):
                    print("NO SERVICE", flush=True)
                    return 4
                for k in range(calls):
                    future = client.call_async(
                        AddDiagnostics.Request(load_namespace=f'{{"k":{k}}}')
                    )
                    end = time.monotonic() + 10.0
                    while not future.done() and time.monotonic() < end:
                        time.sleep(0.01)
                    if not future.done():
                        print("CALL TIMEOUT", flush=True)
                        return 5
                # request sent + received, response sent + received per call
                sent["/orient_planner/plan/_service_event"] = 4 * calls
        print("DONE " + json.dumps(sent), flush=True)
        if args.linger:
            stop.wait()
    finally:
        stop.set()
        spinner.join(10.0)  # before the executor goes: no callback may still be running
        executor.shutdown(timeout_sec=5.0)
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
