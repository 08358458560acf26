# The per-robot executable `robot` (region_tracking/nodes/robot.py): localizer,
# tracker_adapter, planner and navigator of one robot in one process. Each of those nodes
# reads its own config/<node>.yaml; this file only holds the process-level switches.
# Pass it as params_file to launch/robot.launch.py to start a robot with the defaults.
# Keys, order and comments are generated from the parameter declarations (python -m
# region_tracking.tools.param_reference --yaml); edit values only. Reference:
# docs/parameters.md. Whole numbers are fine for float parameters.
/**:
  ros__parameters:
    # Also run the Segway RMP driver (real robot), see driver_process. (read-only)
    with_driver: false
    # Team nodes to run here (e.g. without navigator when Nav2 drives the robot from
    #   goal_pose); a non-empty list without repeats of these. (read-only)
    nodes: [localizer, tracker_adapter, planner, navigator]
    # Directory of the per-node defaults <executable>.yaml; '' = the package's config/
    #   directory. (read-only)
    config_dir: ''
    # With the driver: run it as a child process of its own (the rmp_driver executable with
    #   this process's ROS arguments), so planning never delays its keep-alive, odometry
    #   and services; false: in this process, on the executor of every node. (read-only)
    driver_process: true
