# Parameters of the `planner` node (region_tracking.nodes.planner_node), one per robot
# namespace (docs/planner.md).
# Keys, order and comments are generated from the parameter declarations (python -m
# region_tracking.tools.param_reference --yaml); edit values only. Reference:
# docs/parameters.md. Whole numbers are fine for float parameters.
/**:
  ros__parameters:
    # Motion strategy (the registry in region_tracking/core/strategy/ lists and describes
    #   them). The sim-only oracle is refused. (one of [global_max, local_gradient,
    #   acmommt, region_plus, cog_following, horizon_cover, voronoi, greedy_primitives,
    #   kolling_carpin])
    strategy: global_max
    # Robot position model: delta (Eq. 2) or gaussian (Eq. 3, from the pose covariance).
    #   (one of [delta, gaussian])
    robot_model: gaussian
    # Target position model: delta (Eq. 4) or gaussian (Eq. 5, sigma = target_sigma). (one
    #   of [delta, gaussian])
    target_model: gaussian
    # Region boundary: binary disk of region_radius (Eq. 6) or gaussian N(0, region_sigma^2
    #   I) (Eq. 7). (one of [binary, gaussian])
    region_model: gaussian
    # Radius r of the binary region (>= grid_resolution). (m, range (0, 1000])
    region_radius: 8.0
    # Sigma of the Gaussian region. (m, range [0.1, 1000])
    region_sigma: 4.0
    # Position sigma of every target in the Gaussian target model. (m, range [0, 100])
    target_sigma: 0.5
    # Robot position sigma used when a pose carries no usable covariance. (m, range [0,
    #   100])
    robot_sigma: 0.5
    # Grid cell size. (m, range [0.01, 100])
    grid_resolution: 1.0
    # Environment bounds [xmin, ymin, xmax, ymax] in the map frame (floats; at most
    #   MAX_CELLS grid cells). (m, range [-1e+06, 1e+06], 4 values)
    bounds: [0.0, 0.0, 50.0, 50.0]
    # Radio range: teammates farther than this from the robot are ignored; -1 = unlimited.
    #   (m, range [1, 100000] or -1)
    comm_range: -1.0
    # A teammate (or own pose) not heard from for this long is forgotten. (s, range [0.1,
    #   600])
    peer_timeout: 3.0
    # Targets reported by different robots closer than this count once. (m, range [0, 50])
    merge_radius: 1.0
    # Travel cost scale: c_r(d) = 1 + d / cost_scale. (m, range [0.1, 10000])
    cost_scale: 10.0
    # Urgency regularisation: u = Dt / (Dr + regularisation * R(0)). (range [0.0001, 100])
    regularisation: 0.05
    # Gaussian stamps are truncated at this many sigmas. (range [2, 10])
    gaussian_cutoff: 5.0
    # Lattice spacing of the patrol tour followed when there is nothing to track. (m, range
    #   [0.5, 1000])
    explore_spacing: 10.0
    # With a map (set_map; the node subscribes to map): the robot and target regions count
    #   only the cells in line of sight (the walls cut the disc or Gaussian of Eqs. 6-7).
    #   Off: the paper's regions. Without a map it has no effect.
    line_of_sight: false
    # Longest local_gradient climb (and explore step) (>= grid_resolution). (m, range (0,
    #   1000])
    gradient_horizon: 5.0
    # acmommt: targets nearer than this repel the robot. (m, range [0, 1000])
    acmommt_do1: 1.0
    # acmommt: target attraction rises linearly from do1 to 1 at do2. (m, range (0, 1000])
    acmommt_do2: 4.0
    # acmommt: full attraction up to do3 (the sensing range). (m, range (0, 1000])
    acmommt_do3: 8.0
    # acmommt: attraction falls to 0 at do4 (the predictive range). (m, range (0, 1000])
    acmommt_do4: 16.0
    # acmommt: teammates nearer than this repel with full force. (m, range [0, 1000])
    acmommt_dr1: 4.0
    # acmommt: teammate repulsion falls to 0 at dr2. (m, range (0, 1000])
    acmommt_dr2: 12.0
    # acmommt: weight of the teammate repulsion. (range [0, 1000])
    acmommt_robot_weight: 1.0
    # acmommt: weight of a target teammates observe: inverse (1 / (1 + observers)), fixed
    #   (acmommt_observed_weight) or none. (one of [inverse, fixed, none])
    acmommt_weighting: inverse
    # acmommt: weight of an observed target with weighting fixed. (range [0, 1])
    acmommt_observed_weight: 0.5
    # acmommt: goal distance along the resultant force (scaled by min(1, |F|)). (m, range
    #   (0, 1000])
    acmommt_step: 5.0
    # region_plus: count the (re-enacted) goals of teammates in the robot density.
    plus_goals: true
    # region_plus: keep recently lost targets, with growing uncertainty.
    plus_memory: true
    # region_plus: weak target prior over space not seen lately (exploration).
    plus_prior: true
    # Target sensor range of every robot, for the strategies that model what a robot sees.
    #   (m, range (0, 1000])
    sensing_range: 8.0
    # region_plus: growth rate of the sigma of a lost target. (m/s, range [0, 50])
    plus_target_speed: 0.5
    # region_plus: a lost target is forgotten after this long. (s, range (0, 3600])
    plus_memory_horizon: 30.0
    # region_plus: prior density of long-unseen space, fraction of R(0). (range [0, 10])
    plus_prior_weight: 0.02
    # region_plus: time for seen space to regain the full prior. (s, range (0, 3600])
    plus_prior_tau: 30.0
    # horizon_cover: prediction horizon of the team plan. (s, range [1, 120])
    cover_horizon: 6.0
    # horizon_cover: beyond the horizon, targets count every 5 s for this long more (reach
    #   for far targets; 0 = off). (s, range [0, 600])
    cover_tail: 0.0
    # horizon_cover: worth of a target seen t s ahead is discount^t. (range (0, 1])
    cover_discount: 0.9
    # horizon_cover: cover radius = sensing_range - margin. (m, range [0, 10])
    cover_margin: 0.5
    # horizon_cover: lattice of candidate goals (0 = none). (m, range [0, 100])
    cover_grid_step: 5.0
    # horizon_cover: top speed of every robot, for travel times. (m/s, range (0, 20])
    cover_robot_speed: 1.0
    # horizon_cover: keep the previous goal unless another is better by this fraction of
    #   the horizon worth (0 = off). (range [0, 1])
    cover_commitment: 0.05
    # horizon_cover: predict targets along velocities estimated from consecutive reports.
    cover_velocity: true
    # horizon_cover: a lost target is kept (predicted, fading) this long (0 = off). (s,
    #   range [0, 600])
    cover_memory: 20.0
    # horizon_cover: keep teammates that left radio range at their last report, with their
    #   targets.
    cover_teammates: true
    # horizon_cover: teammates farther than this are not re-planned: kept where they are,
    #   with the targets they report counted as theirs, as if out of radio range; -1 =
    #   every teammate in range is planned. (m, range [1, 100000] or -1)
    cover_plan_radius: 16.0
    # horizon_cover: how long an out-of-range teammate is kept. (s, range [0, 3600])
    cover_teammate_memory: 60.0
    # horizon_cover: with a map, a target behind a wall does not count as seen from a
    #   position, and a lost track a wall hides is not dropped (no effect without a map;
    #   about doubles the plan time).
    cover_line_of_sight: false
    # horizon_cover: with a map, a lost track a wall hides from the robots near it is kept
    #   (remembered, fading) instead of dropped as missed, even without cover_line_of_sight
    #   (no effect without a map).
    cover_keep_hidden: false
    # horizon_cover: worth of space not seen lately.
    cover_explore: true
    # horizon_cover: worth of a long-unseen candidate, target-seconds. (range [0, 100])
    cover_explore_weight: 5.0
    # horizon_cover: unseen space reaches the full worth after this long. (s, range (0,
    #   3600])
    cover_explore_tau: 60.0
    # horizon_cover: when the plan keeps the robot near the targets its goal covers, drive
    #   to their centre weighted towards the one farthest away (the one about to escape)
    #   instead.
    cover_centre: false
    # horizon_cover: a robot whose goal covers no target answers the nearest implicit help
    #   request of a teammate (a target about to escape it, core/requests.py) before
    #   exploring.
    cover_support: false
    # horizon_cover: spread of a prediction t s ahead, per m/s of the target and s (0 =
    #   exact predictions); a target counts with the probability that it is within the
    #   cover radius. (range [0, 10])
    cover_uncertainty: 0.5
    # voronoi: detection probability: a watched cell keeps 1 - this of its mass each plan.
    #   (range [0, 1])
    voronoi_detection: 0.9
    # voronoi: mass of long-unseen space, targets per sensing disc (the PHD birth). (range
    #   [0, 100])
    voronoi_prior_weight: 0.05
    # voronoi: unseen space regains the prior mass over this long. (s, range (0, 3600])
    voronoi_prior_tau: 60.0
    # voronoi: limited-range cells: the centroid of the own cell within this many sensing
    #   ranges (the whole cell when that part holds no mass). (range (0, 1000])
    voronoi_reach: 2.0
    # greedy_primitives: headings of the drive primitives (and stay). (range [1, 64])
    greedy_headings: 8
    # greedy_primitives: length of a primitive (targets are counted at its end). (s, range
    #   [0.1, 60])
    greedy_duration: 3.0
    # greedy_primitives: top speed of every robot. (m/s, range (0, 20])
    greedy_robot_speed: 1.0
    # kolling_carpin: a tracked target farther than this fraction of the sensing range is
    #   about to escape (a help request). (range (0, 1])
    kc_escape: 0.75
    # kolling_carpin: a robot that lost its last target searches where it saw it for this
    #   long (0 = off). (s, range [0, 600])
    kc_search: 10.0
    # Least rate of planning and of goal_pose (it also plans when new team information
    #   arrives, up to max_replan_rate). (Hz, range [0.01, 100])
    update_rate: 2.0
    # Most plans per second started by new team information (a team/targets whose count
    #   changed or whose targets moved half a grid cell or more, own included): a token
    #   bucket with bursts of 2; news over it waits. 0 = plan only at update_rate. (Hz,
    #   range [0, 1000])
    max_replan_rate: 20.0
    # Rate of planner/urgency and planner/utility (0 = never). (Hz, range [0, 10])
    map_rate: 0.5
    # Period of the graph scan for teammates. (s, range [0.1, 60])
    discovery_period: 1.0
    # Simulation only: a radio model for the team/pose and team/targets this planner
    #   receives, e.g. "loss=0.3 delay=0.5 jitter=0.1
    #   partition=60:120:robot1|robot2,robot3" (loss probability, delay and jitter in s,
    #   partitions from..to s after the planner started, groups of robot names); empty =
    #   none (a real radio). (read-only)
    radio: ''
    # The team's shared world frame (REP 105 map): goals, team topics, odometry/filtered.
    #   Never prefixed. (read-only)
    map_frame: map
    # The robot's continuous odometry frame (REP 105 odom); prefixed with the namespace
    #   ('robot1/odom') unless it holds a '/'. (read-only)
    odom_frame: odom
    # The robot's body frame (REP 105 base_link); prefixed like odom_frame. (read-only)
    base_frame: base_link
