# navigator: VFH+ point-to-point navigation (goal_pose + odometry/filtered + scan -> cmd_vel).
# Defaults suit a Segway RMP 200 (disc radius 0.4 m). Every VFH+ threshold and weight is here;
# docs/navigation.md explains them.
# Keys, order and comments are generated from the parameter declarations (python -m
# region_tracking.tools.param_reference --yaml); edit values only. Reference:
# docs/parameters.md. Whole numbers are fine for float parameters.
/**:
  ros__parameters:
    # cmd_vel publishing rate. (Hz, range [0.5, 100], read-only)
    control_rate: 10.0
    # A scan older than this gives zero velocity. (s, range [0.01, 60])
    scan_timeout: 0.5
    # A pose older than this gives zero velocity. (s, range [0.01, 60])
    pose_timeout: 0.5
    # Publish geometry_msgs/TwistStamped instead of Twist (as Nav2 on Jazzy allows). (read-
    #   only)
    use_stamped: false
    # Required frame_id of scan; '' = any frame but the global and odom frames (robot
    #   frames such as base_link, robot1/base_link).
    scan_frame: ''
    # Laser position ahead of the robot centre (no tf here). (m, range [-5, 5])
    laser_x: 0.0
    # Laser position left of the robot centre. (m, range [-5, 5])
    laser_y: 0.0
    # Laser mounting yaw relative to the robot heading. (rad, range [-3.14159, 3.14159])
    laser_yaw: 0.0
    # VFH+: robot disc radius. (m, range [0.01, 5])
    robot_radius: 0.4
    # VFH+: extra clearance added to the radius. (m, range [0, 5])
    safety_distance: 0.2
    # VFH+: top forward speed. (m/s, range [0, 5])
    max_speed: 0.8
    # VFH+: top turn rate. (rad/s, range [0.01, 10])
    max_turn_rate: 1.2
    # VFH+: certainty grid cell size. (m, range [0.01, 1])
    cell_size: 0.1
    # VFH+: active window width w_s (odd). (cells, range [11, 401])
    window_cells: 31
    # VFH+: largest certainty value c_max of a cell. (range [1, 1000])
    certainty_max: 15
    # VFH+: certainty added to a cell a beam ends in. (range [1, 1000])
    hit_increment: 15
    # VFH+: certainty removed from a cell a beam passes through. (range [0, 1000])
    miss_decrement: 3
    # VFH+: b of m = c^2 (a - b d^2), a = 1 + b d_max^2. (1/m^2, range [0, 1000])
    magnitude_b: 1.0
    # VFH+: sector width alpha; 360 / alpha must be whole. (deg, range [1, 45])
    sector_deg: 5.0
    # VFH+: binary histogram: a sector below this is free. (range [0, 1e+09])
    tau_low: 1500.0
    # VFH+: binary histogram: a sector above this is blocked. (range [0, 1e+09])
    tau_high: 3000.0
    # VFH+: cells with certainty >= this block the turning circles. (range [1, 1000])
    mask_certainty: 5
    # VFH+: s_max: valleys wider than this are wide. (sectors, range [2, 360])
    wide_valley_sectors: 16
    # VFH+: mu1: weight of the deviation from the target direction. (range [0, 1000])
    mu_target: 5.0
    # VFH+: mu2: weight of the deviation from the current heading. (range [0, 1000])
    mu_heading: 2.0
    # VFH+: mu3: weight of the deviation from the previous direction. (range [0, 1000])
    mu_previous: 2.0
    # VFH+: h_m: speed is zero at this polar density. (range [1, 1e+09])
    speed_density_max: 6000.0
    # VFH+: turn rate per rad of steering error. (1/s, range [0.01, 100])
    heading_gain: 2.5
    # VFH+: no forward motion beyond this steering error. (rad, range [0.05, 3.14159])
    turn_in_place_angle: 1.0
    # VFH+: no forward motion with an obstacle this close ahead of the robot edge. (m,
    #   range [0, 5])
    stop_distance: 0.15
    # VFH+: goal reached within this distance. (m, range [0.01, 100])
    goal_tolerance: 0.3
    # VFH+: speed falls linearly inside this distance of the goal. (m, range [0, 100])
    slow_radius: 1.0
    # VFH+: stuck when the best goal distance improved less than stuck_progress in this
    #   time. (s, range [0.5, 3600])
    stuck_timeout: 20.0
    # VFH+: progress that resets the stuck timer. (m, range [0.01, 100])
    stuck_progress: 0.5
    # VFH+: a new goal this close to the current one is a refresh: the stuck timer keeps
    #   running. (m, range [0, 100])
    goal_refresh_distance: 1.0
    # The team's shared world frame (REP 105 map): goals, team topics, odometry/filtered.
    #   Never prefixed. (read-only)
    map_frame: map
    # The robot's continuous odometry frame (REP 105 odom); prefixed with the namespace
    #   ('robot1/odom') unless it holds a '/'. (read-only)
    odom_frame: odom
    # The robot's body frame (REP 105 base_link); prefixed like odom_frame. (read-only)
    base_frame: base_link
