# The per-robot executable `robot` (region_tracking/nodes/robot.py): localizer,
# tracker_adapter, planner and navigator of one robot in one process. Each of those nodes
# reads its own config/<node>.yaml; this file only holds the process-level switches.
# Pass it as params_file to launch/robot.launch.py to start a robot with the defaults.
/**:
  ros__parameters:
    # Also run the Segway RMP driver in this process (a real robot). Simulation: false.
    with_driver: false
    # Team nodes to run in this process; drop navigator when Nav2 follows goal_pose.
    nodes: [localizer, tracker_adapter, planner, navigator]
    # Directory of the per-node defaults; '' = the package's config/ directory.
    config_dir: ''
