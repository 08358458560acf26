# navigator: VFH+ point-to-point navigation (goal_pose + odometry/filtered + scan -> cmd_vel).
# Defaults suit a Segway RMP 200 (disc radius 0.4 m). Every VFH+ threshold and weight is here;
# docs/navigation.md explains them.
/**:
  ros__parameters:
    control_rate: 10.0
    scan_timeout: 0.5
    pose_timeout: 0.5
    use_stamped: false
    global_frame: map
    scan_frame: ''
    base_frame: base_link
    laser_x: 0.0
    laser_y: 0.0
    laser_yaw: 0.0
    robot_radius: 0.4
    safety_distance: 0.2
    max_speed: 0.8
    max_turn_rate: 1.2
    cell_size: 0.1
    window_cells: 31
    certainty_max: 15
    hit_increment: 15
    miss_decrement: 3
    magnitude_b: 1.0
    sector_deg: 5.0
    tau_low: 1500.0
    tau_high: 3000.0
    mask_certainty: 5
    wide_valley_sectors: 16
    mu_target: 5.0
    mu_heading: 2.0
    mu_previous: 2.0
    speed_density_max: 6000.0
    heading_gain: 2.5
    turn_in_place_angle: 1.0
    stop_distance: 0.15
    goal_tolerance: 0.3
    slow_radius: 1.0
    stuck_timeout: 20.0
    stuck_progress: 0.5
    goal_refresh_distance: 1.0
