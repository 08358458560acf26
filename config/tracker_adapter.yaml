# Parameters of the `tracker_adapter` node (region_tracking.nodes.tracker_adapter_node):
# detections -> team/targets (map frame) and odometry/filtered -> team/pose.
# Keys, order and comments are generated from the parameter declarations (python -m
# region_tracking.tools.param_reference --yaml); edit values only. Reference:
# docs/parameters.md. Whole numbers are fine for float parameters.
/**:
  ros__parameters:
    # Rate of team/pose and team/targets while no detections arrive (each detections
    #   message is broadcast at once). (Hz, range [0.1, 100])
    broadcast_rate: 2.5
    # Environment [xmin, ymin, xmax, ymax] in the map frame; targets outside are dropped
    #   (default: the sim world); xmin < xmax, ymin < ymax, each side at most 100000 m. (m,
    #   range [-1e+06, 1e+06], 4 values)
    bounds: [0.0, 0.0, 50.0, 50.0]
    # At most this many targets per team/targets (the nearest). (range [0, 10000])
    max_targets: 50
    # Pose [x m, y m, yaw rad] of the sensor frame of the tracker on the robot. (range
    #   [-100, 100], 3 values)
    sensor_offset: [0.0, 0.0, 0.0]
    # Pose history kept to place detections at their stamp; older ones are dropped. (s,
    #   range [0.1, 600])
    history_duration: 5.0
    # A detection stamped up to this long after the newest pose uses that pose. (s, range
    #   [0, 10])
    max_pose_extrapolation: 0.25
    # Targets older than this (by their stamp) are no longer broadcast. (s, range [0.01,
    #   3600])
    detection_timeout: 1.0
    # team/pose is not broadcast while odometry/filtered is older than this. (s, range
    #   [0.01, 3600])
    pose_timeout: 1.0
    # The team's shared world frame (REP 105 map): goals, team topics, odometry/filtered.
    #   Never prefixed. (read-only)
    map_frame: map
    # The robot's continuous odometry frame (REP 105 odom); prefixed with the namespace
    #   ('robot1/odom') unless it holds a '/'. (read-only)
    odom_frame: odom
    # The robot's body frame (REP 105 base_link); prefixed like odom_frame. (read-only)
    base_frame: base_link
