"""The simulated feeder cell (fake hardware for the orient cell).

- :mod:`orient_sim_pkg.physics` — pure simulation, no rclpy: settings, the part prism, the
  pybullet world with the floating-mount gripper, actions as stepping routines, ``FeederSim``.
- :mod:`orient_sim_pkg.backend` — the ``GripperBackend`` Protocol (simulator or real gripper).
- :mod:`orient_sim_pkg.controller` — the GripperCommand/GripperState logic on a worker thread.
- :mod:`orient_sim_pkg.ros_conversions` — every ROS message conversion.
- :mod:`orient_sim_pkg.sim_node` — the ``feeder_sim`` node (console script ``feeder_sim``).
- :mod:`orient_sim_pkg.tools.agreement` — measure single actions against the transfer functions.
"""
