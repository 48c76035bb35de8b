"""orient-cell's planning package: the pure core, the ROS nodes and the tools.

``from orient_planner_pkg import plan`` needs no rclpy.
"""

from .core import OrientError, Plan, plan, transfer_function

__all__ = ["OrientError", "Plan", "plan", "transfer_function"]
