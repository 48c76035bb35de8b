"""The ROS runtime: what every node and ROS tool of orient-cell does, written once.

- :mod:`.process`: :func:`run_node` (signals, executor, spin thread, ordered shutdown, exit
  code) and :class:`NodeThread` (a node spun inside a tool);
- :mod:`.services`: serving documents through the carrier (the one place an exception becomes
  an ErrorResponse) and bounded service calls;
- :mod:`.topics`: publishers and subscriptions from the protocol's graph table, documents on
  topics;
- :mod:`.parameters`: parameters declared from one settings table; :mod:`.settings_topic`:
  every node's parameters latched on ``/<node>/settings``;
- :mod:`.lifecycle`: managed nodes and a client of their lifecycle services;
- :mod:`.log`: a node's log lines, callable from anywhere (rclpy's logger is not);
- :mod:`.carrier`, :mod:`.qos`, :mod:`.interfaces`: documents in ROS messages, the protocol's
  QoS as rclpy profiles, interface classes from type names.

The workarounds for rclpy's faults live here, each once, each with a test in
``tests/orient_planner_pkg/runtime/test_rclpy_behaviour.py`` that fails if rclpy changes.
"""

from .errors import NotActiveError, RosRuntimeError, ServiceCallError, SettingError, StartupError
from .lifecycle import LifecycleClient, ManagedNode
from .log import NodeLog
from .parameters import Setting, declare_settings, read_settings, settings_as
from .process import NodeThread, run_node
from .services import Outcome, ServiceClient, serve_documents, serve_messages
from .settings_topic import latch_settings
from .topics import publish_document, publisher, subscribe_documents, subscription

__all__ = [
    "LifecycleClient",
    "ManagedNode",
    "NodeLog",
    "NodeThread",
    "NotActiveError",
    "Outcome",
    "RosRuntimeError",
    "ServiceCallError",
    "ServiceClient",
    "Setting",
    "SettingError",
    "StartupError",
    "declare_settings",
    "latch_settings",
    "publish_document",
    "publisher",
    "read_settings",
    "run_node",
    "serve_documents",
    "serve_messages",
    "settings_as",
    "subscribe_documents",
    "subscription",
]
