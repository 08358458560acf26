# The buildings scenario with its five buildings taken away: the same 60 x 60 m bounds,
# team (4 robots), targets (16), 8 m sensor and seeds, driven by go-to-goal in open space.
# The reference for what a world with buildings costs each strategy.
name: buildings_open
description: "the buildings scenario without its buildings (the loss a world with buildings costs)"
world:
  bounds: [0.0, 0.0, 60.0, 60.0]
  target_model: random
  target_speed: 0.5
  heading_change_rate: 0.1
  robot_max_speed: 1.0
  robot_max_turn_rate: 1.5
obstacles: {}
robots: 4
targets: 16
sensor:
  max_range: 8.0
  occlusion: true
planner:
  grid_resolution: 1.0
  bounds: [0.0, 0.0, 60.0, 60.0]
strategies: [global_max, region_plus, horizon_cover, acmommt, cog_following]
comm_ranges: [inf, 32, 16, 8]
runs: 10
duration: 600.0
dt: 0.1
plan_rate: 1.0
seed: 7000
workers: 2
