"""The ROS graph of the cell: node names, topics and services with their types and QoS.

This is the one place in code that declares these names (CONVENTIONS.md, "The ROS graph").
Type names are strings (``pkg/msg/Type``); the ROS runtime imports the classes. Payloads no
standard message fits are documents of this package, carried in ``std_msgs/msg/String`` on
topics and in the carrier service ``diagnostic_msgs/srv/AddDiagnostics``.
"""

from __future__ import annotations

from dataclasses import dataclass

from . import qos
from .qos import QosSpec

# -- nodes -------------------------------------------------------------------------------------
PLANNER_NODE = "orient_planner"
EXECUTOR_NODE = "gripper_executor"
SIMULATOR_NODE = "feeder_sim"
RECORDER_NODE = "cell_recorder"
LIVE_VIEW_NODE = "cell_live_view"

# -- types -------------------------------------------------------------------------------------
STRING = "std_msgs/msg/String"
FLOAT64 = "std_msgs/msg/Float64"
CARRIER = "diagnostic_msgs/srv/AddDiagnostics"
TRIGGER = "std_srvs/srv/Trigger"


@dataclass(frozen=True)
class TopicSpec:
    """A topic: name, message type, the QoS its publishers offer and its subscribers ask for."""

    name: str
    type_name: str
    publish_qos: QosSpec = qos.RELIABLE
    subscribe_qos: QosSpec = qos.RELIABLE


@dataclass(frozen=True)
class ServiceSpec:
    """A service: name, service type and the QoS of its server and clients."""

    name: str
    type_name: str = CARRIER
    qos: QosSpec = qos.SERVICES_DEFAULT


# -- topics ------------------------------------------------------------------------------------
LAST_PLAN = TopicSpec("/orient_planner/last_plan", STRING, qos.LATCHED, qos.LATCHED)
PART_OUTLINE = TopicSpec(
    "/orient_planner/part_outline", "geometry_msgs/msg/PolygonStamped", qos.LATCHED, qos.LATCHED
)
EXECUTION_STATUS = TopicSpec("/gripper_executor/status", STRING)
JAW_ANGLE_CMD = TopicSpec("/gripper/jaw_angle_cmd", FLOAT64)
GRIPPER_COMMAND = TopicSpec("/gripper/command", STRING)
#: hardware may publish best effort; the executor takes either
GRIPPER_STATE = TopicSpec("/gripper/state", STRING, qos.RELIABLE, qos.BEST_AVAILABLE)
JOINT_STATES = TopicSpec("/gripper/joint_states", "sensor_msgs/msg/JointState")
PART_POSE = TopicSpec(
    "/part/pose", "geometry_msgs/msg/PoseStamped", qos.RELIABLE, qos.BEST_AVAILABLE
)
CELL_MARKERS = TopicSpec("/cell/markers", "visualization_msgs/msg/MarkerArray")
#: rcl's own topics, which every node has: the log and parameter changes
ROSOUT = TopicSpec("/rosout", "rcl_interfaces/msg/Log", qos.ROSOUT, qos.VIEWER)
PARAMETER_EVENTS = TopicSpec(
    "/parameter_events",
    "rcl_interfaces/msg/ParameterEvent",
    qos.PARAMETER_EVENTS,
    qos.PARAMETER_EVENTS,
)

# -- services ----------------------------------------------------------------------------------
PLAN = ServiceSpec("/orient_planner/plan", CARRIER, qos.PLAN_SERVICE)
EXECUTE = ServiceSpec("/gripper_executor/execute")
CANCEL = ServiceSpec("/gripper_executor/cancel", TRIGGER)
RESET = ServiceSpec("/feeder_sim/reset")

#: the topics a cell publishes (what a recording of a cell must hold)
CELL_TOPICS: tuple[TopicSpec, ...] = (
    JAW_ANGLE_CMD,
    GRIPPER_COMMAND,
    GRIPPER_STATE,
    JOINT_STATES,
    PART_POSE,
    CELL_MARKERS,
    EXECUTION_STATUS,
)

#: what the Foxglove live view serves, under these names (so one layout shows a live cell and a
#: bag alike): the cell's topics a person watches, and the log
LIVE_VIEW_TOPICS: tuple[TopicSpec, ...] = (
    CELL_MARKERS,
    GRIPPER_STATE,
    JOINT_STATES,
    JAW_ANGLE_CMD,
    PART_POSE,
    LAST_PLAN,
    EXECUTION_STATUS,
    ROSOUT,
)


#: the suffix of a service's introspection topic (rclpy's service introspection)
SERVICE_EVENT_SUFFIX = "/_service_event"


def service_event_topic(service: str | ServiceSpec) -> str:
    """The introspection topic of a service: ``/srv`` → ``/srv/_service_event``."""
    name = service.name if isinstance(service, ServiceSpec) else service
    return name.rstrip("/") + SERVICE_EVENT_SUFFIX


#: the last part of every node's settings topic, ``/<node>/settings`` (a NodeSettings document)
SETTINGS_SUFFIX = "/settings"


def settings_topic(node: str) -> TopicSpec:
    """The latched topic on which node ``node`` (a name, or a fully qualified ``/ns/name``)
    publishes its parameters: ``/<node>/settings``, String (NodeSettings), transient local."""
    return TopicSpec("/" + node.strip("/") + SETTINGS_SUFFIX, STRING, qos.LATCHED, qos.LATCHED)


#: where the simulator's settings are (what re-simulating a bag starts its simulator with)
SIMULATOR_SETTINGS = settings_topic(SIMULATOR_NODE)


def node_service(node: str, service: str) -> str:
    """A node's own service, e.g. ``node_service("feeder_sim", "change_state")``."""
    return f"/{node}/{service}"
