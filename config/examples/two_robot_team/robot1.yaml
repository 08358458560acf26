# A real two-robot team (the paper's Section 4.2: two Segway RMPs, a 30 x 30 m open space,
# pedestrians as targets). This is robot1: an RMP 200 on CAN (SocketCAN can0).
#   ros2 launch region_tracking robot.launch.py namespace:=robot1 \
#       params_file:=$(ros2 pkg prefix region_tracking)/share/region_tracking/config/examples/two_robot_team/robot1.yaml
# or, in one process:  ros2 run region_tracking robot --with-driver --ros-args \
#       -r __ns:=/robot1 --params-file .../two_robot_team/robot1.yaml
# Both robots must share the map frame: same planner bounds, same localizer datum.
# Keys are node-specific (/**/<node>) so this one file serves every node of the robot.
/**/rmp_driver:
  ros__parameters:
    interface: can
    can_interface: socketcan
    can_channel: can0
    rmp_type: rmp200
    max_linear_velocity: 1.0       # m/s, walking pace of the tracked pedestrians
    max_angular_velocity: 1.0      # rad/s
/**/localizer:
  ros__parameters:
    # One map frame for the team: ENU at the same datum on both robots (the field's corner).
    use_fixed_datum: true
    datum: [34.0205, -118.2856, 0.0]
    gps_antenna: [0.3, 0.0]        # m, antenna 30 cm ahead of the axle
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
    bounds: [0.0, 0.0, 30.0, 30.0]  # the experiment's open space, map frame (m)
    comm_range: -1.0               # the team's wireless reaches everywhere
    peer_timeout: 3.0              # s: a robot silent this long is forgotten
