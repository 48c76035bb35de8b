"""The one place orient_planner_pkg converts core types to and from ROS messages.

Functions here are independent of each other (the planner and the executor nodes each add
their own); none plans or validates. Lengths on ROS messages are metres, angles radians.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from geometry_msgs.msg import Point32, PolygonStamped

from .core import Plan

#: Frame of a part's own outline (the part frame of CONVENTIONS.md).
PART_FRAME = "part"


def polygon_stamped(
    points_m: Sequence[tuple[float, float]], frame_id: str, stamp: Any
) -> PolygonStamped:
    """A ``geometry_msgs/msg/PolygonStamped`` of planar points (m) at z = 0.

    ``stamp`` is a ``builtin_interfaces/msg/Time`` (e.g. ``node.get_clock().now().to_msg()``).
    """
    msg = PolygonStamped()
    msg.header.frame_id = frame_id
    msg.header.stamp = stamp
    msg.polygon.points = [Point32(x=float(x), y=float(y), z=0.0) for x, y in points_m]
    return msg


def hull_outline_msg(
    plan: Plan, metres_per_unit: float, stamp: Any, frame_id: str = PART_FRAME
) -> PolygonStamped:
    """The plan's convex hull (part frame, part units) as a PolygonStamped in metres."""
    k = float(metres_per_unit)
    return polygon_stamped([(x * k, y * k) for x, y in plan.hull], frame_id, stamp)


def yaw_from_quaternion(x: float, y: float, z: float, w: float) -> float:
    """Rotation about the world z axis (rad, in (−π, π]) of a unit quaternion (x, y, z, w).

    Used by the cell's trial job to read the simulator's ground truth on ``/part/pose``
    (the executor never reads it).
    """
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def pose_yaw(msg: Any) -> float:
    """Yaw (rad, world) of a ``geometry_msgs/msg/PoseStamped`` or ``Pose``."""
    pose = getattr(msg, "pose", msg)
    q = pose.orientation
    return yaw_from_quaternion(q.x, q.y, q.z, q.w)


def tilt_from_quaternion(x: float, y: float, z: float, w: float) -> float:
    """Angle (rad, in [0, π]) between a body's z axis and the world's z axis for a unit
    quaternion (x, y, z, w): 0 for a part lying flat on its base."""
    cos_tilt = 1.0 - 2.0 * (x * x + y * y)
    return math.acos(max(-1.0, min(1.0, cos_tilt)))


def pose_tilt(msg: Any) -> float:
    """Tilt (rad) of a ``geometry_msgs/msg/PoseStamped`` or ``Pose`` (see
    :func:`tilt_from_quaternion`)."""
    pose = getattr(msg, "pose", msg)
    q = pose.orientation
    return tilt_from_quaternion(q.x, q.y, q.z, q.w)
