# The streets scenario with its sixteen blocks taken away: the same 78 x 78 m bounds, team
# (5 robots), targets (20), occluding 8 m sensor, planner and seeds, and - unlike
# buildings_open, which drives by go-to-goal - driven with VFH+ and planner_map: true like
# streets, so that the loss (open - streets) compares like with like. Without the blocks the
# targets walk anywhere in the 78 x 78 m square (not only along the streets).
# The reference for what the street blocks cost each strategy.
name: streets_open
description: "the streets scenario without its blocks, VFH+ driving as in streets (the loss the street grid costs)"
world:
  bounds: [0.0, 0.0, 78.0, 78.0]
  target_model: random
  target_speed: 0.5
  heading_change_rate: 0.1
  robot_max_speed: 1.0
  robot_max_turn_rate: 1.5
obstacles: {}
robots: 5
targets: 20
sensor:
  max_range: 8.0
  occlusion: true
planner:
  grid_resolution: 1.0
  bounds: [0.0, 0.0, 78.0, 78.0]
strategies: [global_max, region_plus, horizon_cover, acmommt, cog_following]
navigation: vfh          # the VFH+ navigator core on simulated scans, as in streets
planner_map: true        # as in streets (the map is empty here)
comm_ranges: [inf, 32, 16, 8]
runs: 10
duration: 600.0
dt: 0.1
plan_rate: 1.0
seed: 7100
workers: 2
