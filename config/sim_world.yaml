# sim_world: the simulated world (robots, targets, sensors, ground truth, Observation).
# Defaults reproduce the paper's Section 4.1 world: 50 x 50 m, empty, 3 robots, 12 targets,
# perfect omnidirectional 8 m target sensor. Speeds are the project's choice (robots 1.0 m/s,
# targets 0.5 m/s); the paper gives none.
/**:
  ros__parameters:
    robot_names: [robot1, robot2, robot3]
    robot_poses: [10.0, 10.0, 0.0, 25.0, 10.0, 1.5708, 40.0, 10.0, 3.1416]
    world_bounds: [0.0, 0.0, 50.0, 50.0]
    obstacle_circles: [0.0]        # flat [x, y, r, ...]; [0.0] = none
    obstacle_rectangles: [0.0]     # flat [x_min, y_min, x_max, y_max, ...]; [0.0] = none
    obstacle_polygons: ['']        # one string "x y x y x y ..." per polygon
    num_targets: 12
    target_model: random           # random | waypoints | groups
    target_speed: 0.5
    heading_change_rate: 0.1
    seed: 0
    step: 0.05
    real_time_factor: 1.0
    publish_clock: false
    robot_max_speed: 1.0
    robot_max_turn_rate: 1.5
    robot_max_accel: 2.0
    robot_radius: 0.35
    cmd_timeout: 0.5
    sensing_range: 8.0
    detection_noise_std: 0.0
    detection_miss_prob: 0.0
    detection_false_alarm_rate: 0.0
    detection_occlusion: false
    gps_datum: [34.0205, -118.2856, 0.0]
    gps_noise_std: 0.5
    gps_dropout_prob: 0.0
    imu_orientation_noise_std: 0.01
    imu_gyro_noise_std: 0.005
    imu_gyro_bias: 0.0
    imu_accel_noise_std: 0.05
    imu_accel_bias: 0.0
    odom_scale_error: 0.01
    odom_yaw_rate_bias: 0.002
    odom_noise_v: 0.01
    odom_noise_w: 0.005
    odom_origin: start             # start (REP 105) | map
    scan_beams: 360
    scan_range_max: 20.0
    scan_noise_std: 0.01
    odom_rate: 20.0
    imu_rate: 50.0
    gps_rate: 5.0
    scan_rate: 10.0
    detections_rate: 5.0
    truth_rate: 5.0
    frame_prefix: false
