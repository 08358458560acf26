# Fast grouped targets (issue 33: Horizon Cover level with or behind A-CMOMMT at 8-16 m):
# 80 x 80 m, 6 robots, 24 targets walking in groups of 4 at 0.8 m/s (robots 1.0 m/s) that
# split about every minute and re-join, perfect 8 m sensor.
# Development seeds 20000.. (issue 33), report seeds 30000.. (never tuned on).
name: fast_groups
description: "80 x 80 m, 6 robots, 24 targets in groups of 4 at 0.8 m/s"
world:
  bounds: [0.0, 0.0, 80.0, 80.0]
  target_model: groups
  target_speed: 0.8
  group_size: 4
  group_spread: 2.0
  group_split_rate: 0.0167
  group_join_prob: 0.3
  group_merge_radius: 2.0
  robot_max_speed: 1.0
  robot_max_turn_rate: 1.5
obstacles: {}
robots: 6
targets: 24
sensor: {max_range: 8.0}
planner: {grid_resolution: 1.0}
strategies: [horizon_cover, global_max, acmommt, voronoi, greedy_primitives, kolling_carpin]
comm_ranges: [inf, 16, 8]
runs: 10
duration: 300.0
dt: 0.1
plan_rate: 1.0
seed: 30000
workers: 1
