# Parameters of the `localizer` node (region_tracking.nodes.localizer_node): the EKF of
# GPS + IMU (+ wheel odometry) of one robot. Described in docs/localization.md.
# Floats must be written as floats.
/**:
  ros__parameters:
    publish_rate: 20.0            # Hz, odometry/filtered
    base_frame: base_link         # child_frame_id of odometry/filtered
    # Map frame = ENU at this datum. Every robot of a team must use the same one; the
    # default is the sim world's gps_datum. false: ENU at the robot's first good fix.
    use_fixed_datum: true
    datum: [34.0205, -118.2856, 0.0]   # [latitude deg, longitude deg, altitude m], WGS84
    gps_default_stddev: 1.0       # m, for fixes with COVARIANCE_TYPE_UNKNOWN
    gps_antenna: [0.0, 0.0]       # m, [x forward, y left] of the GPS antenna on base_link
    gps_gate: 13.8                # chi-square (2 dof) on the Mahalanobis distance; 0 = off
    gps_reset_timeout: 10.0       # s of only-rejected fixes before re-centring on GPS
    use_imu_orientation: true
    imu_yaw_gate: 10.8            # chi-square (1 dof) on an IMU yaw innovation; 0 = off
    imu_reset_timeout: 5.0        # s of only-rejected IMU yaw before taking it anyway
    use_imu_yaw_rate: true
    imu_yaw_stddev: 0.05          # rad, when the IMU orientation covariance is all zeros
    imu_yaw_rate_stddev: 0.02     # rad/s, when the angular velocity covariance is all zeros
    yaw_offset: 0.0               # rad, added so the IMU reads 0 facing east
    magnetic_declination: 0.0     # rad, east positive (yaw = imu + offset - declination)
    use_odom: true                # speed from odom twist.twist.linear.x
    odom_speed_stddev: 0.05       # m/s, when the odom twist covariance[0] is 0
    accel_stddev: 0.5             # m/s^2, process noise
    yaw_accel_stddev: 0.5         # rad/s^2, process noise
    slip_stddev: 0.05             # m/sqrt(s), process noise on the position
    gyro_bias_walk: 0.0001        # rad/s/sqrt(s), process noise on the gyro bias
    initial_yaw: 0.0              # rad, when no IMU orientation was seen before the 1st fix
    initial_yaw_stddev: 3.14159   # rad
    max_lag: 1.0                  # s, out-of-order window (later measurements replayed)
    max_future: 0.5               # s, stamps further ahead of the clock are dropped
    sensor_timeout: 2.0           # s without any sensor: odometry/filtered stops
    max_gap: 10.0                 # s between measurements that restarts the filter
