# The per-robot executable `robot` (region_tracking/nodes/robot.py): localizer,
# tracker_adapter, planner and navigator of one robot in one process. Each of those nodes
# reads its own config/<node>.yaml; this file only holds the process-level switches.
# Pass it as params_file to launch/robot.launch.py to start a robot with the defaults.
# Keys, order and comments are generated from the parameter declarations (python -m
# region_tracking.tools.param_reference --yaml); edit values only. Reference:
# docs/parameters.md. Whole numbers are fine for float parameters.
/**:
  ros__parameters:
    # Also run the Segway RMP driver in this process (real robot). (read-only)
    with_driver: false
    # Team nodes to run here (e.g. without navigator when Nav2 drives the robot from
    #   goal_pose); a non-empty list without repeats of these. (read-only)
    nodes: [localizer, tracker_adapter, planner, navigator]
    # Directory of the per-node defaults <executable>.yaml; '' = the package's config/
    #   directory. (read-only)
    config_dir: ''
    # With the driver: spin it on its own executor thread, so planning never delays its
    #   odometry and services (false: one executor for every node; the keep-alive has a
    #   thread of its own either way). (read-only)
    driver_thread: true
