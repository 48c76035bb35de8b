"""Every node's parameters on a latched topic: ``/<node>/settings`` (a NodeSettings document),
published once the parameters are declared and again after every successful change, so a bag
recorded at any time holds what each node ran with."""

from __future__ import annotations

from typing import Any

from rclpy.node import Node
from rclpy.publisher import Publisher

from orient_msgs_json import NodeSettings, ParameterValue, graph

from .topics import publish_document, publisher


def parameter_values(node: Node) -> dict[str, ParameterValue]:
    """``node``'s scalar parameters by name (arrays, bytes and unset ones are left out)."""
    out: dict[str, ParameterValue] = {}
    for name, param in sorted(node.get_parameters_by_prefix("").items()):
        value: Any = getattr(param, "value", param)
        if isinstance(value, bool | int | float | str):
            out[name] = value
    return out


def latch_settings(node: Node) -> Publisher:
    """Publish ``node``'s parameters on its settings topic now and after every change
    (call it once, after the node has declared its parameters). Returns the publisher."""
    pub = publisher(node, graph.settings_topic(node.get_fully_qualified_name()))

    def send(_changed: object = None) -> None:
        stamp = float(node.get_clock().now().nanoseconds) * 1e-9
        doc = NodeSettings.of(node.get_fully_qualified_name(), parameter_values(node), stamp)
        publish_document(pub, doc)

    node.add_post_set_parameters_callback(send)
    send()
    return pub
