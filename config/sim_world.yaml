# sim_world: the simulated world (robots, targets, sensors, ground truth, Observation).
# Defaults reproduce the paper's Section 4.1 world: 50 x 50 m, empty, 3 robots, 12 targets,
# perfect omnidirectional 8 m target sensor. Speeds are the project's choice (robots 1.0 m/s,
# targets 0.5 m/s); the paper gives none.
# Keys, order and comments are generated from the parameter declarations (python -m
# region_tracking.tools.param_reference --yaml); edit values only. Reference:
# docs/parameters.md. Whole numbers are fine for float parameters.
/**:
  ros__parameters:
    # Robots present at start (each gets <name>/... topics); names [A-Za-z][A-Za-z0-9_]*,
    #   no repeats. (read-only)
    robot_names: [robot1, robot2, robot3]
    # Initial poses, flat [x, y, yaw, ...] (map, m, rad), one triple per robot_names entry;
    #   [0.0] = random free poses. (range [-100000, 100000], read-only)
    robot_poses: [10.0, 10.0, 0.0, 25.0, 10.0, 1.5708, 40.0, 10.0, 3.1416]
    # World rectangle [x_min, y_min, x_max, y_max] (map). (m, range [-100000, 100000], 4
    #   values, read-only)
    world_bounds: [0.0, 0.0, 50.0, 50.0]
    # Static discs, flat [x, y, r, ...]; [0.0] = none. (m, range [-100000, 100000], read-
    #   only)
    obstacle_circles: [0.0]
    # Static boxes, flat [x_min, y_min, x_max, y_max, ...]; [0.0] = none. (m, range
    #   [-100000, 100000], read-only)
    obstacle_rectangles: [0.0]
    # Static polygons, one string "x y x y x y ..." each. (read-only)
    obstacle_polygons: ['']
    # Targets placed at random at start. (range [0, 10000], read-only)
    num_targets: 12
    # Target motion model. (one of [random, waypoints, groups], read-only)
    target_model: random
    # Target walking speed. (m/s, range [0, 50], read-only)
    target_speed: 0.5
    # Random heading changes per second ('random'). (1/s, range [0, 100], read-only)
    heading_change_rate: 0.1
    # Random seed: same seed, same world. (range [0, 2.14748e+09], read-only)
    seed: 0
    # World time step (simulated). (s, range [0.001, 0.5], read-only)
    step: 0.05
    # Simulated seconds per wall second (1x and faster). (range [0.1, 100])
    real_time_factor: 1.0
    # Publish /clock with the world time (for use_sim_time). (read-only)
    publish_clock: false
    # Robot speed limit. (m/s, range [0.01, 20], read-only)
    robot_max_speed: 1.0
    # Robot turn-rate limit. (rad/s, range [0.01, 20], read-only)
    robot_max_turn_rate: 1.5
    # Robot acceleration limit. (m/s^2, range [0.01, 100], read-only)
    robot_max_accel: 2.0
    # Robot disc radius for collisions and scans. (m, range [0.01, 10], read-only)
    robot_radius: 0.35
    # A robot stops when its cmd_vel is older than this (sim time). (s, range [0.01, 60],
    #   read-only)
    cmd_timeout: 0.5
    # Target sensor range; also the Observation range. (m, range [0.1, 1000], read-only)
    sensing_range: 8.0
    # Detection position noise (per axis). (m, range [0, 100], read-only)
    detection_noise_std: 0.0
    # Chance a target in range is missed. (range [0, 1], read-only)
    detection_miss_prob: 0.0
    # Expected clutter detections per message. (range [0, 1000], read-only)
    detection_false_alarm_rate: 0.0
    # Obstacles hide targets behind them. (read-only)
    detection_occlusion: false
    # Map origin [lat deg, lon deg, alt m] (WGS84); latitude within +-90, longitude +-180.
    #   (range [-180, 10000], 3 values, read-only)
    gps_datum: [34.0205, -118.2856, 0.0]
    # GPS horizontal noise. (m, range [0, 1000], read-only)
    gps_noise_std: 0.5
    # Chance a GPS fix is missing. (range [0, 1], read-only)
    gps_dropout_prob: 0.0
    # IMU yaw noise. (rad, range [0, 3.14159], read-only)
    imu_orientation_noise_std: 0.01
    # Gyro noise. (rad/s, range [0, 10], read-only)
    imu_gyro_noise_std: 0.005
    # Gyro z bias. (rad/s, range [-1, 1], read-only)
    imu_gyro_bias: 0.0
    # Accelerometer noise. (m/s^2, range [0, 100], read-only)
    imu_accel_noise_std: 0.05
    # Accelerometer forward bias. (m/s^2, range [-5, 5], read-only)
    imu_accel_bias: 0.0
    # Wheel odometry speed scale error (fraction). (range [-0.4, 0.4], read-only)
    odom_scale_error: 0.01
    # Wheel odometry turn-rate bias. (rad/s, range [-1, 1], read-only)
    odom_yaw_rate_bias: 0.002
    # Wheel odometry speed noise. (m/s, range [0, 10], read-only)
    odom_noise_v: 0.01
    # Wheel odometry turn-rate noise. (rad/s, range [0, 10], read-only)
    odom_noise_w: 0.005
    # Odom frame origin: 'start' (REP 105: the spawn pose) or 'map' (odom = map pose at
    #   spawn). (one of [start, map], read-only)
    odom_origin: start
    # Laser beams over 360 degrees. (range [1, 4096], read-only)
    scan_beams: 360
    # Laser maximum range. (m, range [0.1, 1000], read-only)
    scan_range_max: 20.0
    # Laser range noise. (m, range [0, 10], read-only)
    scan_noise_std: 0.01
    # odom rate (sim time; 0 = off). (Hz, range [0, 200], read-only)
    odom_rate: 20.0
    # imu/data rate (sim time; 0 = off). (Hz, range [0, 400], read-only)
    imu_rate: 50.0
    # gps/fix rate (sim time; 0 = off). (Hz, range [0, 50], read-only)
    gps_rate: 5.0
    # scan rate (sim time; 0 = off). (Hz, range [0, 50], read-only)
    scan_rate: 10.0
    # detections rate (sim time; 0 = off). (Hz, range [0, 50], read-only)
    detections_rate: 5.0
    # Ground truth, markers and Observation rate (sim time). (Hz, range [0, 50], read-only)
    truth_rate: 5.0
    # Prefix child frames with the robot name ('robot1/base_link') instead of plain
    #   'base_link' / 'odom'. (read-only)
    frame_prefix: false
    # Cell size of the obstacle map published once on /map (nav_msgs/OccupancyGrid,
    #   reliable, transient local, as map_server publishes it). (m, range [0.05, 10], read-
    #   only)
    map_resolution: 0.25
