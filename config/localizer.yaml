# Parameters of the `localizer` node (region_tracking.nodes.localizer_node): the EKF of
# GPS + IMU (+ wheel odometry) of one robot (docs/localization.md).
# Keys, order and comments are generated from the parameter declarations (python -m
# region_tracking.tools.param_reference --yaml); edit values only. Reference:
# docs/parameters.md. Whole numbers are fine for float parameters.
/**:
  ros__parameters:
    # Rate of odometry/filtered. (Hz, range [0.1, 1000])
    publish_rate: 20.0
    # true: the map frame is ENU at `datum` (a team must share one datum); false: at the
    #   first good GPS fix. (read-only)
    use_fixed_datum: true
    # Map-frame origin [latitude deg, longitude deg, ellipsoid altitude m], WGS84 (default:
    #   gps_datum of the sim world); latitude within +-90, longitude +-180. (range [-180,
    #   10000], 3 values, read-only)
    datum: [34.0205, -118.2856, 0.0]
    # GPS position stddev when the fix says COVARIANCE_TYPE_UNKNOWN. (m, range [0.001,
    #   1000])
    gps_default_stddev: 1.0
    # Use the IMU orientation (yaw).
    use_imu_orientation: true
    # Use the IMU angular velocity about z.
    use_imu_yaw_rate: true
    # IMU yaw stddev when its orientation covariance is all zeros (unknown). (rad, range
    #   [0.0001, 3.14159])
    imu_yaw_stddev: 0.05
    # IMU yaw-rate stddev when its angular velocity covariance is all zeros. (rad/s, range
    #   [1e-05, 10])
    imu_yaw_rate_stddev: 0.02
    # Added to the IMU yaw so that it reads 0 facing east. (rad, range [-6.28319, 6.28319])
    yaw_offset: 0.0
    # Magnetic declination (east positive) for an IMU referenced to magnetic north; map yaw
    #   = imu yaw + yaw_offset - magnetic_declination. (rad, range [-3.14159, 3.14159])
    magnetic_declination: 0.0
    # Use the speed of wheel odometry (odom twist.twist.linear.x). (read-only)
    use_odom: true
    # Odometry speed stddev when its twist covariance[0] is 0 (unknown). (m/s, range
    #   [0.0001, 10])
    odom_speed_stddev: 0.05
    # Measurements stamped more than this ahead of the clock are dropped. (s, range [0,
    #   60])
    max_future: 0.5
    # No odometry/filtered is published when no sensor has spoken for this long. (s, range
    #   [0.01, 3600])
    sensor_timeout: 2.0
    # Process noise: white forward acceleration. (m/s^2, range [0.0001, 100])
    accel_stddev: 0.25
    # Process noise: white yaw acceleration. (rad/s^2, range [0.0001, 100])
    yaw_accel_stddev: 6.0
    # Process noise: position random walk not explained by the unicycle. (m/sqrt(s), range
    #   [0, 10])
    slip_stddev: 0.05
    # Process noise: random walk of the gyro bias. (rad/s/sqrt(s), range [0, 1])
    gyro_bias_walk: 0.0001
    # Position [x forward, y left] of the GPS antenna on base_link. (m, range [-10, 10], 2
    #   values)
    gps_antenna: [0.0, 0.0]
    # Chi-square threshold on the squared Mahalanobis distance of a GPS innovation (2 dof;
    #   13.8 = 99.9 %); fixes beyond it are rejected as outliers; 0 = no gate. (range [0,
    #   1e+06])
    gps_gate: 13.8
    # After this long of nothing but rejected fixes the filter re-centres on GPS. (s, range
    #   [0.1, 3600])
    gps_reset_timeout: 10.0
    # Chi-square threshold (1 dof; 10.8 = 99.9 %) on an IMU yaw innovation (magnetic
    #   disturbances); 0 = no gate. The gyro is never gated. (range [0, 1e+06])
    imu_yaw_gate: 10.8
    # After this long of nothing but rejected IMU yaw the heading is set to it. (s, range
    #   [0.1, 3600])
    imu_reset_timeout: 5.0
    # Heading at the first fix when no IMU orientation has been seen. (rad, range
    #   [-3.14159, 3.14159])
    initial_yaw: 0.0
    # Stddev of initial_yaw. (rad, range (0, 10])
    initial_yaw_stddev: 3.14159
    # Out-of-order window: a measurement up to this much older than the newest is inserted
    #   in order (later ones replayed); older ones are dropped. (s, range [0, 30])
    max_lag: 1.0
    # A measurement this long after the previous one restarts the filter. (s, range [0.01,
    #   3600])
    max_gap: 10.0
    # The team's shared world frame (REP 105 map): goals, team topics, odometry/filtered.
    #   Never prefixed. (read-only)
    map_frame: map
    # The robot's continuous odometry frame (REP 105 odom); prefixed with the namespace
    #   ('robot1/odom') unless it holds a '/'. (read-only)
    odom_frame: odom
    # The robot's body frame (REP 105 base_link); prefixed like odom_frame. (read-only)
    base_frame: base_link
