"""Executing a plan on a parallel-jaw gripper: pure sequencing, state tracking, results.

Nothing here imports rclpy; the ROS node (``orient_planner_pkg.nodes.executor_node``) is a thin
shell that implements :class:`~orient_planner_pkg.execution.port.GripperPort` over topics.
"""
