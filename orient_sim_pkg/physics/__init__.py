"""The physics of the simulated feeder cell, without ROS: settings, the part as a rigid prism,
the pybullet world with a floating-mount parallel-jaw gripper, and the gripper actions as
stepping routines that return outcomes (and faults) instead of raising."""
