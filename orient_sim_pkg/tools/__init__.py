"""Command-line tools of the simulator (no ROS)."""
