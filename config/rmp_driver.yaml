# rmp_driver: Segway RMP base over serial (RS-232 / FTDI USB) or CAN. (docs/rmp_driver.md).
# Keys, order and comments are generated from the parameter declarations (python -m
# region_tracking.tools.param_reference --yaml); edit values only. Reference:
# docs/parameters.md. Whole numbers are fine for float parameters.
/**:
  ros__parameters:
    # Transport to the base: serial (RS-232 or FTDI USB) or can. (one of [serial, can],
    #   read-only)
    interface: serial
    # Serial device path (or pyserial URL). (read-only)
    port: /dev/ttyUSB0
    # Serial baud rate. (bit/s, range [1200, 4e+06], read-only)
    baud: 460800
    # python-can interface (socketcan on robots; udp_multicast or virtual to test). (read-
    #   only)
    can_interface: socketcan
    # python-can channel (e.g. can0; a multicast group for udp_multicast). (read-only)
    can_channel: can0
    # CAN bit rate (the RMP uses 500 kbit/s). (bit/s, range [10000, 1e+06], read-only)
    can_bitrate: 500000
    # udp_multicast only: UDP port (0 = python-can default). (range [0, 65535], read-only)
    can_port: 0
    # RMP model for the scale factors. (one of [rmp100, rmp200, rmp400, rmp50], read-only)
    rmp_type: rmp200
    # Command re-send rate (the RMP wants one every 10-300 ms). (Hz, range [3.4, 100],
    #   read-only)
    keepalive_rate: 20.0
    # Command zero when no cmd_vel came for this long. (s, range [0.05, 10])
    motor_timeout: 0.5
    # Clamp of cmd_vel linear.x (also limited by the model, 3.54 m/s on an RMP 200). (m/s,
    #   range [0, 4])
    max_linear_velocity: 1.0
    # Clamp of cmd_vel angular.z (protocol limit 2.29 rad/s). (rad/s, range [0, 2.3])
    max_angular_velocity: 1.0
    # Acceleration limit of the commanded velocity. (m/s^2, range [0.01, 20])
    max_linear_acceleration: 1.0
    # Acceleration limit of the commanded yaw rate. (rad/s^2, range [0.01, 50])
    max_angular_acceleration: 2.0
    # RMP max velocity scale (config command 10). (range [0, 1])
    velocity_scale: 1.0
    # RMP max acceleration scale (config command 11). (range [0, 1])
    acceleration_scale: 1.0
    # RMP max turn-rate scale (config command 12). (range [0, 1])
    turn_rate_scale: 1.0
    # RMP gain schedule (config command 13). (one of [light, tall, heavy])
    gain_schedule: light
    # RMP current limit scale (config command 14). (range [0, 1])
    current_limit_scale: 1.0
    # Lock out balance mode (config command 15).
    balance_lockout: false
    # Operational mode to set (config command 16): keep (send nothing), tractor, balance,
    #   disabled. (one of [keep, tractor, balance, disabled])
    operational_mode: keep
    # Config parameter bytes: 'word' (uint16 in bytes 6-7, libsegwayrmp) or 'duplicate'
    #   (byte in 6 and 7, Player). (one of [word, duplicate], read-only)
    config_param_layout: word
    # Counts per deg/s of the commanded yaw rate in status 0x0407 (sources disagree: 7.8 or
    #   1024). (range [0.1, 10000], read-only)
    commanded_yaw_divisor: 7.8
    # Link counts as lost after this long without a valid status cycle. (s, range [0.1,
    #   30], read-only)
    status_timeout: 1.0
    # First reconnect back-off delay (<= reconnect_max). (s, range [0.05, 60], read-only)
    reconnect_initial: 0.5
    # Largest reconnect back-off delay. (s, range [0.05, 300], read-only)
    reconnect_max: 5.0
    # Accept cmd_vel from start (else call ~/enable first). (read-only)
    start_enabled: true
    # odom and rmp/imu publish rate (the RMP streams 100 Hz). (Hz, range [1, 100], read-
    #   only)
    publish_rate: 50.0
    # Period of /diagnostics and battery. (s, range [0.1, 60], read-only)
    diagnostics_period: 1.0
    # Powerbase voltage reported as 0 % charge. (V, range [0, 200])
    battery_empty_voltage: 60.0
    # Powerbase voltage reported as 100 % charge. (V, range [0, 200])
    battery_full_voltage: 80.0
    # Diagonal of the odom pose covariance (x, y, z, roll, pitch, yaw); 1e6 = not measured
    #   (z, roll, pitch of a planar odometry). (m^2 | rad^2, range [0, 1e+09], 6 values)
    odom_pose_variances: [0.001, 0.001, 1000000.0, 1000000.0, 1000000.0, 0.01]
    # Diagonal of the odom twist covariance (vx, vy, vz, wx, wy, wz); 1e6 = not measured.
    #   ((m/s)^2 | (rad/s)^2, range [0, 1e+09], 6 values)
    odom_twist_variances: [0.001, 0.001, 1000000.0, 1000000.0, 1000000.0, 0.001]
    # Stddev of the rmp/imu roll and pitch (its yaw is not measured: variance 1e6). (rad,
    #   range (0, 1])
    imu_tilt_stddev: 0.008726646259971648
    # Stddev of each rmp/imu angular velocity. (rad/s, range (0, 10])
    imu_rate_stddev: 0.017453292519943295
    # The team's shared world frame (REP 105 map): goals, team topics, odometry/filtered.
    #   Never prefixed. (read-only)
    map_frame: map
    # The robot's continuous odometry frame (REP 105 odom); prefixed with the namespace
    #   ('robot1/odom') unless it holds a '/'. (read-only)
    odom_frame: odom
    # The robot's body frame (REP 105 base_link); prefixed like odom_frame. (read-only)
    base_frame: base_link
