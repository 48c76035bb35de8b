"""``cell_live_view``: the running cell over the Foxglove WebSocket protocol (foxglove-sdk).

A shell around :mod:`orient_planner_pkg.live_view`: it subscribes to the protocol's
``LIVE_VIEW_TOPICS`` (the viewer QoS: whatever a publisher offers; ``/orient_planner/last_plan``
transient local, so a plan made before a client connects is served too) and hands each message
to the Foxglove server, which serves ``/cell/markers`` as scene updates (part and jaws),
``/rosout`` as logs and the rest as JSON. Open ``ws://HOST:PORT`` in Foxglove with the layout
``foxglove/orient-cell.json``.

Usage (what ``orient-cell up --foxglove [PORT]`` runs)::

    live_view --ros-args -p port:=8765 [-p host:=127.0.0.1]

Parameters: :data:`~.live_view_settings.SETTINGS`. The log line ``live view on ws://HOST:PORT``
gives the address. Exit codes are every node's (:func:`~orient_planner_pkg.runtime.run_node`):
0 after SIGINT/SIGTERM, 2 for a bad parameter, 1 if the server cannot listen (port in use).
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Sequence
from typing import Any

from rclpy.node import Node

from orient_msgs_json import graph, qos
from orient_msgs_json.graph import TopicSpec
from orient_planner_pkg.live_view import LiveView
from orient_planner_pkg.nodes.live_view_settings import SETTINGS
from orient_planner_pkg.runtime import declare_settings, latch_settings, run_node, subscription


def viewer_spec(spec: TopicSpec) -> TopicSpec:
    """``spec`` as a viewer subscribes to it: latched topics stay latched (the last value comes
    on joining), every other one takes whatever its publishers offer."""
    latched = spec.subscribe_qos.durability == "transient_local"
    return spec if latched else TopicSpec(spec.name, spec.type_name, spec.publish_qos, qos.VIEWER)


class LiveViewNode(Node):
    """The node; see the module docstring. Raises SettingError or rclpy's ParameterException
    for a bad parameter, CannotServeError when the server cannot listen."""

    def __init__(self) -> None:
        super().__init__(graph.LIVE_VIEW_NODE)
        v = declare_settings(self, SETTINGS)
        latch_settings(self)
        self.view = LiveView(host=str(v["host"]), port=int(v["port"]))
        for spec in graph.LIVE_VIEW_TOPICS:
            subscription(self, viewer_spec(spec), self._forward(spec.name))
        self.get_logger().info(f"live view on {self.view.url}")

    def _forward(self, topic: str) -> Callable[[Any], None]:
        clock = self.get_clock()

        def callback(msg: Any) -> None:
            self.view.publish(topic, msg, clock.now().nanoseconds)

        return callback

    def close(self) -> int:
        """Stop the server (after spinning has ended: no callback is publishing)."""
        self.view.stop()
        return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Console entry point ``live_view``: serve until SIGINT/SIGTERM."""
    return run_node(LiveViewNode, name=graph.LIVE_VIEW_NODE, args=argv)


if __name__ == "__main__":
    sys.exit(main())
