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


# -- who uses what -----------------------------------------------------------------------------
#: the controller's enclave: ``orient-cell run``, the cell client, ``orient-plan --service``
CONTROLLER = "controller"
#: the enclave of ``orient-replay`` (it republishes recorded topics and re-sends plan requests)
REPLAY = "replay"


@dataclass(frozen=True)
class NodeAccess:
    """What one process of the cell does on the graph, besides what rcl gives every node
    (``/rosout``, ``/parameter_events``, its parameter services, and the lifecycle services
    of a managed node): the topics it publishes and subscribes (``"*"`` for every topic, the
    recorder's), the services it serves and calls. ``node`` is the node's name (for its own
    ``/<node>/…`` services); the SROS2 permissions (``orient_msgs_json.sros2``) are made from
    this table."""

    node: str
    publishes: tuple[TopicSpec, ...] = ()
    subscribes: tuple[TopicSpec | str, ...] = ()
    serves: tuple[ServiceSpec, ...] = ()
    calls: tuple[ServiceSpec | str, ...] = ()
    introspected: tuple[ServiceSpec, ...] = ()
    lifecycle: bool = False
    parameter_services: bool = True


#: the lifecycle services every managed node serves (rclpy.lifecycle, Jazzy)
LIFECYCLE_SERVICES = (
    "change_state",
    "get_state",
    "get_available_states",
    "get_available_transitions",
    "get_transition_graph",
)
#: the parameter services every node serves (and ``get_type_description``, Jazzy)
PARAMETER_SERVICES = (
    "describe_parameters",
    "get_parameter_types",
    "get_parameters",
    "get_type_description",
    "list_parameters",
    "set_parameters",
    "set_parameters_atomically",
)
#: the topic a managed node publishes its transitions on
TRANSITION_EVENT = "transition_event"

#: every process of the cell, by enclave name; the controller and replay tools too
ACCESS: dict[str, NodeAccess] = {
    PLANNER_NODE: NodeAccess(
        PLANNER_NODE,
        publishes=(LAST_PLAN, PART_OUTLINE, settings_topic(PLANNER_NODE)),
        serves=(PLAN,),
        introspected=(PLAN,),
    ),
    EXECUTOR_NODE: NodeAccess(
        EXECUTOR_NODE,
        publishes=(JAW_ANGLE_CMD, GRIPPER_COMMAND, EXECUTION_STATUS, settings_topic(EXECUTOR_NODE)),
        subscribes=(GRIPPER_STATE,),
        serves=(EXECUTE, CANCEL),
        calls=(PLAN,),
        introspected=(EXECUTE,),
        lifecycle=True,
    ),
    SIMULATOR_NODE: NodeAccess(
        SIMULATOR_NODE,
        publishes=(GRIPPER_STATE, JOINT_STATES, PART_POSE, CELL_MARKERS, SIMULATOR_SETTINGS),
        subscribes=(JAW_ANGLE_CMD, GRIPPER_COMMAND),
        serves=(RESET,),
        introspected=(RESET,),
        lifecycle=True,
    ),
    RECORDER_NODE: NodeAccess(
        RECORDER_NODE, publishes=(settings_topic(RECORDER_NODE),), subscribes=("*",)
    ),
    LIVE_VIEW_NODE: NodeAccess(
        LIVE_VIEW_NODE, publishes=(settings_topic(LIVE_VIEW_NODE),), subscribes=LIVE_VIEW_TOPICS
    ),
    CONTROLLER: NodeAccess(
        "orient_cell_client",
        subscribes=(EXECUTION_STATUS, PART_POSE, LAST_PLAN),
        calls=(
            PLAN,
            EXECUTE,
            CANCEL,
            RESET,
            *(
                node_service(n, s)
                for n in (EXECUTOR_NODE, SIMULATOR_NODE)
                for s in LIFECYCLE_SERVICES
            ),
            *(
                node_service(n, "get_parameters")
                for n in (
                    PLANNER_NODE,
                    EXECUTOR_NODE,
                    SIMULATOR_NODE,
                    RECORDER_NODE,
                    LIVE_VIEW_NODE,
                )
            ),
        ),
    ),
    REPLAY: NodeAccess(
        "orient_replay",
        publishes=(*CELL_TOPICS, LAST_PLAN, PART_OUTLINE),
        calls=(PLAN,),
    ),
}
