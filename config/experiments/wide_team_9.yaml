# Stand-in for the issue's 9-robot world (issue 33: Horizon Cover 1.01-1.04x Global Max
# there): 9 robots, 24 targets in a 110 x 110 m world (a third fewer targets per m2 than
# fig3), a 10 m sensor that misses 10 % of the detections, targets at 0.5 m/s at random.
# Development seeds 20000.. (issue 33), report seeds 30000.. (never tuned on).
name: wide_team_9
description: "110 x 110 m, 9 robots, 24 targets, 10 m sensor with 10 % misses"
world:
  bounds: [0.0, 0.0, 110.0, 110.0]
  target_model: random
  target_speed: 0.5
  heading_change_rate: 0.1
  robot_max_speed: 1.0
  robot_max_turn_rate: 1.5
obstacles: {}
robots: 9
targets: 24
sensor: {max_range: 10.0, miss_prob: 0.1}
planner: {grid_resolution: 1.0, sensing_range: 10.0}
strategies: [horizon_cover, global_max, acmommt, voronoi, greedy_primitives, kolling_carpin]
comm_ranges: [inf, 24, 10]
runs: 10
duration: 300.0
dt: 0.1
plan_rate: 1.0
seed: 30000
workers: 1
