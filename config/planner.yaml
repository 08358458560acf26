# Parameters of the `planner` node (region_tracking.nodes.planner_node), one per robot
# namespace. Every key is described in docs/planner.md; floats must be written as floats.
/**:
  ros__parameters:
    strategy: global_max        # global_max | local_gradient | cog_following
    robot_model: gaussian       # delta (Eq. 2) | gaussian (Eq. 3)
    target_model: gaussian      # delta (Eq. 4) | gaussian (Eq. 5)
    region_model: gaussian      # binary (Eq. 6) | gaussian (Eq. 7)
    region_radius: 8.0          # m, binary region radius
    region_sigma: 4.0           # m, Gaussian region sigma
    target_sigma: 0.5           # m, Gaussian target sigma
    robot_sigma: 0.5            # m, robot sigma when a pose has no covariance
    grid_resolution: 1.0        # m
    bounds: [0.0, 0.0, 50.0, 50.0]   # xmin, ymin, xmax, ymax (map frame, m)
    comm_range: -1.0            # m, -1 = unlimited
    peer_timeout: 3.0           # s
    merge_radius: 1.0           # m
    cost_scale: 10.0            # m, c_r(d) = 1 + d / cost_scale
    regularisation: 0.05        # u = Dt / (Dr + regularisation * R(0))
    gradient_horizon: 5.0       # m
    gaussian_cutoff: 5.0        # sigmas
    explore_spacing: 10.0       # m, patrol tour lattice when nothing is tracked
    update_rate: 2.0            # Hz, goal_pose
    map_rate: 0.5               # Hz, planner/urgency and planner/utility
    discovery_period: 1.0       # s
    # strategy acmommt (Parker's A-CMOMMT force law; docs/beyond_the_paper.md)
    acmommt_do1: 1.0            # m, targets nearer than this repel
    acmommt_do2: 4.0            # m, attraction rises to 1 at do2
    acmommt_do3: 8.0            # m, full attraction up to do3 (the sensing range)
    acmommt_do4: 16.0           # m, attraction falls to 0 at do4 (predictive range)
    acmommt_dr1: 4.0            # m, teammates nearer than this repel fully
    acmommt_dr2: 12.0           # m, teammate repulsion falls to 0 at dr2
    acmommt_robot_weight: 1.0
    acmommt_weighting: inverse  # inverse | fixed | none: weight of targets teammates see
    acmommt_observed_weight: 0.5
    acmommt_step: 5.0           # m, goal distance along the resultant force
    # strategy region_plus (Global Max + the three ideas, each switchable)
    plus_goals: true            # teammates' goals counted in the robot density
    plus_memory: true           # recently lost targets kept with growing uncertainty
    plus_prior: true            # weak prior over space not seen lately
    sensing_range: 8.0          # m, every robot's target sensor range
    target_speed: 0.5           # m/s, growth of a lost target's uncertainty
    memory_horizon: 30.0        # s
    prior_weight: 0.02          # of R(0)
    prior_tau: 30.0             # s
