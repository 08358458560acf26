# rmp_driver: Segway RMP base over serial (RS-232 / FTDI USB) or CAN. See docs/rmp_driver.md.
/**:
  ros__parameters:
    interface: serial            # serial | can
    port: /dev/ttyUSB0
    baud: 460800
    can_interface: socketcan     # python-can interface (udp_multicast / virtual to test)
    can_channel: can0
    can_bitrate: 500000
    can_port: 0                  # udp_multicast only (0 = python-can default)
    rmp_type: rmp200             # rmp50 | rmp100 | rmp200 | rmp400
    keepalive_rate: 20.0         # Hz; the RMP wants a command every 10-300 ms
    motor_timeout: 0.5           # s without cmd_vel -> zero command
    max_linear_velocity: 1.0     # m/s
    max_angular_velocity: 1.0    # rad/s
    max_linear_acceleration: 1.0   # m/s^2
    max_angular_acceleration: 2.0  # rad/s^2
    velocity_scale: 1.0          # RMP config 10, 0..1
    acceleration_scale: 1.0      # RMP config 11, 0..1
    turn_rate_scale: 1.0         # RMP config 12, 0..1
    gain_schedule: light         # RMP config 13: light | tall | heavy
    current_limit_scale: 1.0     # RMP config 14, 0..1
    balance_lockout: false       # RMP config 15
    operational_mode: keep       # RMP config 16: keep | tractor | balance | disabled
    config_param_layout: word    # word (libsegwayrmp) | duplicate (Player)
    commanded_yaw_divisor: 7.8   # status 0x0407 yaw-rate counts per deg/s
    status_timeout: 1.0          # s without a status cycle -> link lost, reconnect
    reconnect_initial: 0.5       # s, first back-off delay
    reconnect_max: 5.0           # s, largest back-off delay
    start_enabled: true
    odom_frame: odom
    base_frame: base_link
    publish_rate: 50.0           # Hz, odom and rmp/imu
    diagnostics_period: 1.0      # s, /diagnostics and battery
    battery_empty_voltage: 60.0  # V -> 0 %
    battery_full_voltage: 80.0   # V -> 100 %
