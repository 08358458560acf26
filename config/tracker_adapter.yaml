# Parameters of the `tracker_adapter` node (region_tracking.nodes.tracker_adapter_node):
# detections -> team/targets (map frame) and odometry/filtered -> team/pose.
# Described in docs/localization.md. Floats must be written as floats.
/**:
  ros__parameters:
    broadcast_rate: 5.0               # Hz, team/pose and team/targets
    bounds: [0.0, 0.0, 50.0, 50.0]    # [xmin, ymin, xmax, ymax] m, map frame (the sim world)
    max_targets: 50                   # per team/targets message (the nearest are kept)
    sensor_offset: [0.0, 0.0, 0.0]    # [x m, y m, yaw rad] of the tracker's sensor on the robot
    history_duration: 5.0             # s of pose history for detection stamps
    max_pose_extrapolation: 0.25      # s a detection may be newer than the newest pose
    detection_timeout: 1.0            # s: older targets are no longer broadcast
    pose_timeout: 1.0                 # s: older odometry/filtered is not broadcast
