# A container yard (issue 33: Horizon Cover 0.88x Global Max in a cluttered world with the
# map at 8 m): 80 x 60 m, rows of 12 x 2.5 m containers (pairs end to end, 5 m gaps), 5 m
# aisles, occluding 8 m sensor, 6 robots, 18 targets at random, VFH+ driving, the map in
# every planner. Development seeds 20000.. (issue 33), report seeds 30000.. (never tuned on).
name: container_yard
description: "80 x 60 m container yard (5 m aisles), occluding 8 m sensor, 6 robots, 18 targets"
world:
  bounds: [0.0, 0.0, 80.0, 60.0]
  target_model: random
  target_speed: 0.5
  heading_change_rate: 0.1
  robot_max_speed: 1.0
  robot_max_turn_rate: 1.5
obstacles:
  rectangles:
    - [6.0, 6.0, 18.0, 8.5]
    - [18.0, 6.0, 30.0, 8.5]
    - [35.0, 6.0, 47.0, 8.5]
    - [47.0, 6.0, 59.0, 8.5]
    - [6.0, 13.5, 18.0, 16.0]
    - [18.0, 13.5, 30.0, 16.0]
    - [35.0, 13.5, 47.0, 16.0]
    - [47.0, 13.5, 59.0, 16.0]
    - [6.0, 21.0, 18.0, 23.5]
    - [18.0, 21.0, 30.0, 23.5]
    - [35.0, 21.0, 47.0, 23.5]
    - [47.0, 21.0, 59.0, 23.5]
    - [6.0, 28.5, 18.0, 31.0]
    - [18.0, 28.5, 30.0, 31.0]
    - [35.0, 28.5, 47.0, 31.0]
    - [47.0, 28.5, 59.0, 31.0]
    - [6.0, 36.0, 18.0, 38.5]
    - [18.0, 36.0, 30.0, 38.5]
    - [35.0, 36.0, 47.0, 38.5]
    - [47.0, 36.0, 59.0, 38.5]
    - [6.0, 43.5, 18.0, 46.0]
    - [18.0, 43.5, 30.0, 46.0]
    - [35.0, 43.5, 47.0, 46.0]
    - [47.0, 43.5, 59.0, 46.0]
    - [6.0, 51.0, 18.0, 53.5]
    - [18.0, 51.0, 30.0, 53.5]
    - [35.0, 51.0, 47.0, 53.5]
    - [47.0, 51.0, 59.0, 53.5]
robots: 6
targets: 18
sensor:
  max_range: 8.0
  occlusion: true
planner:
  grid_resolution: 1.0
  bounds: [0.0, 0.0, 80.0, 60.0]
strategies: [horizon_cover, global_max, acmommt, voronoi, greedy_primitives, kolling_carpin]
navigation: vfh
planner_map: true
comm_ranges: [inf, 16, 8]
runs: 10
duration: 300.0
dt: 0.1
plan_rate: 1.0
seed: 30000
workers: 1
