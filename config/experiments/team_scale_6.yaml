# The fig3 world scaled to keep the density: 6 robots, 24 targets in a
# 70.7 x 70.7 m world (side 50 m * sqrt(robots / 3): robots and targets per m2 as in fig3;
# perfect 8 m sensor, targets 0.5 m/s at random). Development (tuning) seeds 9300.. x 300 s;
# report seeds 9400.. (never tuned on), see docs/worlds.md.
name: team_scale_6
description: fig3 density, 6 robots, 24 targets, 70.7 m world
world:
  bounds: [0.0, 0.0, 70.7, 70.7]
  target_model: random
  target_speed: 0.5
  heading_change_rate: 0.1
  robot_max_speed: 1.0
  robot_max_turn_rate: 1.5
obstacles: {}
robots: 6
targets: 24
sensor: {max_range: 8.0}
planner: {grid_resolution: 1.0}
strategies: [upper_bound, horizon_cover, global_max, acmommt]
comm_ranges: [inf, 24, 8]
runs: 10
duration: 300.0
dt: 0.1
plan_rate: 1.0
seed: 9300
workers: 1
