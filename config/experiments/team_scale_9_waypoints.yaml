# The fig3 world scaled to keep the density: 9 robots, 36 targets in a
# 86.6 x 86.6 m world (side 50 m * sqrt(robots / 3): robots and targets per m2 as in fig3;
# perfect 8 m sensor, targets 0.5 m/s walking to waypoints). Development (tuning) seeds 9300.. x 300 s;
# report seeds 9400.. (never tuned on), see docs/worlds.md.
name: team_scale_9_waypoints
description: fig3 density, waypoints targets, 9 robots, 36 targets, 86.6 m world
world:
  bounds: [0.0, 0.0, 86.6, 86.6]
  target_model: waypoints
  target_speed: 0.5
  heading_change_rate: 0.1
  robot_max_speed: 1.0
  robot_max_turn_rate: 1.5
obstacles: {}
robots: 9
targets: 36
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
