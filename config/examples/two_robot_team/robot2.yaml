# A real two-robot team, robot2: an RMP 100 on its serial port (FTDI USB adapter).
#   ros2 launch region_tracking robot.launch.py namespace:=robot2 \
#       params_file:=$(ros2 pkg prefix region_tracking)/share/region_tracking/config/examples/two_robot_team/robot2.yaml
# Same planner bounds and localizer datum as robot1: one shared map frame.
/**/rmp_driver:
  ros__parameters:
    interface: serial
    port: /dev/ttyUSB0
    baud: 460800
    rmp_type: rmp100
    max_linear_velocity: 1.0
    max_angular_velocity: 1.0
/**/localizer:
  ros__parameters:
    # One map frame for the team: ENU at the same datum on both robots (the field's corner).
    use_fixed_datum: true
    datum: [34.0205, -118.2856, 0.0]
    gps_antenna: [0.0, 0.0]
    yaw_offset: 0.0                # rad: calibrate so the IMU reads 0 facing east
/**/tracker_adapter:
  ros__parameters:
    bounds: [0.0, 0.0, 30.0, 30.0]  # same field as the planner
    sensor_offset: [0.2, 0.0, 0.0]  # laser-based people tracker 20 cm ahead of the axle
/**/navigator:
  ros__parameters:
    max_speed: 0.8                 # m/s
    robot_radius: 0.4              # m, RMP footprint
/**/planner:
  ros__parameters:
    strategy: global_max
    bounds: [0.0, 0.0, 30.0, 30.0]
    comm_range: -1.0
    peer_timeout: 3.0
