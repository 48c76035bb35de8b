# Every parameter of every node of the cell, with its default value (orient-cell, ROS 2 Jazzy).
# Made from the nodes' settings tables:
#   python -m orient_planner_pkg.launch.cell_parameters config/cell.yaml
#
# Use it whole, or a copy with the lines you change:
#   orient-cell up --params-file config/cell.yaml         (passed to every child)
#   planner --ros-args --params-file config/cell.yaml     (any one node; `ros2 run` likewise)
# A node reads only its own section (or `/**:`, which every node reads). A value outside a
# parameter's range, or of the wrong type (1 for a double: write 1.0), is refused at start-up:
# the node names the parameter and exits with code 2. `orient-cell` also refuses a section or a
# parameter name that no node has (a typo would otherwise be ignored). Read-only parameters can
# only be set at start-up. `orient-cell` starts the managed nodes with autostart:=false after
# this file, and drives them to active itself. tests/test_parameter_files.py checks that this
# file is what the nodes declare, with their defaults. (rclpy's own use_sim_time and
# start_type_description_service are accepted too.)

# planner (orient_planner_pkg planner): the plan service
orient_planner:
  ros__parameters:
    # Action for a PlanRequest that names none; one of: squeeze, push_grasp
    default_action: "squeeze"
    # Outlines with more vertices are refused (too_many_vertices); 3..10000000
    max_vertices: 100000
    # Requests longer than this (UTF-8 bytes) are refused unread; 1024..268435456
    max_request_bytes: 8388608
    # Check every plan independently before answering
    verify_plans: true
    # Worker threads: how many requests are planned at once; 1..64; read-only
    planning_threads: 4
    # Worker processes for large parts (0: plan every request on the planning threads); 0..64; read-only
    planning_processes: 1
    # Outlines with more vertices than this are planned in a worker process, so they never hold the node's interpreter lock against small requests; 3..10000000; read-only
    large_part_vertices: 200

# gripper executor (orient_planner_pkg executor): runs plans on the gripper; managed
gripper_executor:
  ros__parameters:
    # longest wait for one close/open/push/retract [s]; 0.05..600.0
    command_timeout: 5.0
    # longest wait for the jaws to reach an angle [s]; 0.05..600.0
    rotate_timeout: 5.0
    # longest wait for a fresh /gripper/state [s]; 0.05..600.0
    state_timeout: 10.0
    # jaw angle counted as reached within this [rad]; 1.0e-05..0.2
    angle_tolerance: 0.005
    # push-grasp push distance; 0 = the gripper's [m]; 0.0..1.0
    push_distance: 0.0
    # longest wait for /orient_planner/plan [s]; 0.1..600.0
    planner_timeout: 10.0
    # at start, configure and activate this node without waiting for a lifecycle manager; read-only
    autostart: true

# simulated feeder cell (orient_sim_pkg feeder_sim); managed; the physical settings apply at the next reset
feeder_sim:
  ros__parameters:
    # physics time step, 0.1 m part (× √(diameter/0.1 m)) [s]; 0.0002..0.005
    time_step: 0.002
    # constraint solver iterations; 10..1000
    solver_iterations: 100
    # closing speed of each jaw, 0.1 m part (× √(d/0.1 m)) [m/s]; 0.002..0.5
    jaw_speed: 0.3
    # closing speed once both jaws touch, 0.1 m part (× √(d/0.1 m)) [m/s]; 0.001..0.5
    squeeze_speed: 0.02
    # closing force of each jaw, for a part weighing 1 N (× weight) [N]; 0.5..50.0
    jaw_force: 10.0
    # opening speed of each jaw, 0.1 m part (× √(d/0.1 m)) [m/s]; 0.002..1.0
    open_speed: 0.5
    # gripper speed when pushing, 0.1 m part (× √(d/0.1 m)) [m/s]; 0.002..0.5
    push_speed: 0.15
    # gripper speed when retracting, 0.1 m part (× √(d/0.1 m)) [m/s]; 0.002..1.0
    retract_speed: 0.5
    # push/retract acceleration [m/s^2]; 0.05..50.0
    gripper_accel: 1.0
    # gripper rotation speed [rad/s]; 0.05..20.0
    rotate_speed: 2.0
    # part-jaw friction coefficient; 0.0..1.0
    jaw_friction: 0.0
    # part-table friction coefficient; 0.05..1.5
    table_friction: 0.2
    # extrusion height of the part [m]; 0.0002..0.1
    part_thickness: 0.01
    # density of the part [kg/m^3]; 10.0..20000.0
    part_density: 1200.0
    # length of each jaw along its face (at least 3 part diameters) [m]; 0.05..2.0
    jaw_length: 0.4
    # free space beside the part, jaws open, 0.1 m part (× d/0.1 m) [m]; 0.001..0.2
    jaw_clearance: 0.01
    # max distance of a random placement, 0.1 m part (× d/0.1 m) [m]; 0.0..0.2
    random_offset: 0.015
    # push: half open gap + (this-1) diameters; 0.1..10.0
    push_diameters: 1.8
    # window in which a squeeze must be still, 0.1 m part (× √(d/0.1 m)) [s]; 0.05..5.0
    settle_time: 0.15
    # gap drift allowed in that window, 0.1 m part (× d/0.1 m) [m]; 1.0e-06..0.001
    settle_gap_tol: 5.0e-05
    # yaw drift allowed in that window [rad]; 1.0e-05..0.05
    settle_yaw_tol: 0.00087
    # simulated time limit of one action [s]; 1.0..600.0
    action_timeout: 30.0
    # roll/pitch of the part that is a fault [rad]; 0.01..1.5
    tilt_limit: 0.17
    # 0: as fast as possible; 0.0..100.0
    real_time_factor: 0.0
    # pose/markers/joints [Hz]; 0.5..200.0; read-only
    publish_rate: 20.0
    # rate of /gripper/state [Hz]; 0.5..100.0; read-only
    state_rate: 10.0
    # reset service wait [s]; 1.0..600.0
    reset_timeout: 30.0
    # random placement of the initial part; 0..2147483647
    seed: 0
    # open the pybullet GUI; read-only
    gui: false
    # world frame; read-only
    frame_id: "world"
    # part JSON or file; '' 4-gon; read-only
    initial_part: ""
    # at start, configure and activate this node without waiting for a lifecycle manager; read-only
    autostart: true

# recorder (orient_planner_pkg recorder): every topic to MCAP
cell_recorder:
  ros__parameters:
    # bag file path (.mcap); empty: bags/<UTC timestamp>.mcap; read-only
    output: ""
    # chunk compression; one of: none, zstd, lz4; read-only
    compression: "none"
    # chunk size in bytes before a chunk is closed; 1024..67108864; read-only
    chunk_size: 786432
    # start a new file after this many bytes; 0: never; 0..1099511627776; read-only
    split_size_bytes: 0
    # start a new file after this many seconds; 0: never; 0.0..1000000.0; read-only
    split_duration_s: 0.0
    # seconds between graph scans for new topics; 0.01..60.0; read-only
    discovery_period_s: 0.2
    # messages the writer queue holds before dropping; 1..10000000; read-only
    queue_size: 100000
    # longest time (s) data stays in an unflushed chunk; 0.01..60.0; read-only
    flush_period_s: 0.5
    # history depth of each subscription; 1..100000; read-only
    depth: 1000
    # schema of service event types (rosbag2: raw .srv text); one of: decodable, rosbag2; read-only
    service_events: "decodable"
    # topics matching this regex are skipped; read-only
    exclude_regex: ""
    # single: Python executor, DDS source times as publish times (default); events: rclpy's C++ EventsExecutor, less CPU, publish time = receive time; one of: single, events; read-only
    executor: "single"
    # seconds between drop reports in the log; 0: off; 0.0..3600.0; read-only
    status_period_s: 5.0

# Foxglove live view (orient_planner_pkg live_view; orient-cell up --foxglove)
cell_live_view:
  ros__parameters:
    # TCP port of the Foxglove WebSocket server; 0 picks a free one; 0..65535; read-only
    port: 8765
    # address to listen on (keep the loopback address unless another machine must see it); read-only
    host: "127.0.0.1"
