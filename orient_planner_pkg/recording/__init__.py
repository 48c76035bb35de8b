"""Recording the cell: rosbag2-style MCAP bags, reading them back, replay and inspection.

rclpy-free modules (importable anywhere): :mod:`.msg_definitions` (schema text as rosbag2 builds
it), :mod:`.bag_metadata` (metadata YAML v9, QoS YAML), :mod:`.mcap_bag_writer` (the file
layout, chunking, compression, splits), :mod:`.queued_recorder` (queue + writer thread),
:mod:`.bag_reader` (complete or truncated files, decoding), :mod:`.bag_repair`,
:mod:`.service_calls`, :mod:`.plan_compare`, :mod:`.replay_plan`, :mod:`.bag_timeline`,
:mod:`.bag_plot`, :mod:`.cell_recording` (the recorder as a launcher child). With rclpy:
:mod:`.ros_types` (QoS and message classes). The node is
:mod:`orient_planner_pkg.nodes.recorder_node`; the tools ``orient-replay`` and ``orient-bag``.
"""
