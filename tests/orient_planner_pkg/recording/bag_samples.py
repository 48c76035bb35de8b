"""Exactly-sized CDR messages for writer tests without a live graph (rosbags' serializer, which
writes the size rosbags and mcap expect; rclpy's ``serialize_message`` pads)."""

from __future__ import annotations

from typing import Any

from rosbags.typesys import Stores, get_typestore

STORE = get_typestore(Stores.ROS2_JAZZY)


def _t(name: str) -> Any:
    return STORE.types[name]


def string_cdr(text: str) -> bytes:
    return bytes(STORE.serialize_cdr(_t("std_msgs/msg/String")(data=text), "std_msgs/msg/String"))


def float64_cdr(value: float) -> bytes:
    msg = _t("std_msgs/msg/Float64")(data=value)
    return bytes(STORE.serialize_cdr(msg, "std_msgs/msg/Float64"))


def _header(ns: int) -> Any:
    time_cls = _t("builtin_interfaces/msg/Time")
    return _t("std_msgs/msg/Header")(
        stamp=time_cls(sec=ns // 10**9, nanosec=ns % 10**9), frame_id="gripper"
    )


def joint_state_cdr(i: int, ns: int) -> bytes:
    import numpy as np

    msg = _t("sensor_msgs/msg/JointState")(
        header=_header(ns),
        name=["gripper_yaw", "jaw_left", "jaw_right"],
        position=np.array([0.01 * i, 0.05, -0.05]),
        velocity=np.array([], dtype=np.float64),
        effort=np.array([], dtype=np.float64),
    )
    return bytes(STORE.serialize_cdr(msg, "sensor_msgs/msg/JointState"))


def pose_cdr(yaw: float, ns: int) -> bytes:
    import math

    pose_cls = _t("geometry_msgs/msg/Pose")
    msg = _t("geometry_msgs/msg/PoseStamped")(
        header=_header(ns),
        pose=pose_cls(
            position=_t("geometry_msgs/msg/Point")(x=0.0, y=0.0, z=0.0),
            orientation=_t("geometry_msgs/msg/Quaternion")(
                x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2)
            ),
        ),
    )
    return bytes(STORE.serialize_cdr(msg, "geometry_msgs/msg/PoseStamped"))


def _event_store() -> Any:
    from rosbags.typesys.msg import get_types_from_msg

    from orient_planner_pkg.recording.msg_definitions import LocalDefinitionSource

    store = get_typestore(Stores.ROS2_JAZZY)
    text = LocalDefinitionSource().full_text("diagnostic_msgs/srv/AddDiagnostics_Event").text
    store.register(get_types_from_msg(text, "diagnostic_msgs/srv/AddDiagnostics_Event"))
    return store


EVENT_TYPE = "diagnostic_msgs/srv/msg/AddDiagnostics_Event"  # rosbags' name for it


def service_event_cdr(
    event_type: int,
    sequence: int,
    ns: int,
    request: str | None = None,
    response: tuple[bool, str] | None = None,
) -> bytes:
    """A carrier service event (``diagnostic_msgs/srv/AddDiagnostics_Event``) as exact CDR."""
    import numpy as np

    store = _event_store()
    types = store.types
    info = types["service_msgs/msg/ServiceEventInfo"](
        event_type=event_type,
        stamp=types["builtin_interfaces/msg/Time"](sec=ns // 10**9, nanosec=ns % 10**9),
        client_gid=np.arange(16, dtype=np.uint8),
        sequence_number=sequence,
    )
    req = [] if request is None else [types["diagnostic_msgs/msg/AddDiagnostics_Request"](request)]
    resp = (
        []
        if response is None
        else [types["diagnostic_msgs/msg/AddDiagnostics_Response"](*response)]
    )
    event = types[EVENT_TYPE](info=info, request=req, response=resp)
    return bytes(store.serialize_cdr(event, EVENT_TYPE))
