# Development block (not a report): why Horizon Cover trails Global Max in `streets` at 8 m
# radio (report block 7600-7604: -6.2 +- 1.1 points with the current defaults). One
# Horizon Cover parameter off its default at a time, seeds 7100..7109 x 300 s (streets
# development seeds), 8 m radio only.
name: streets_hc_dev
description: Horizon Cover one-at-a-time at 8 m radio in the street grid, development seeds
world:
  bounds: [0.0, 0.0, 78.0, 78.0]
  target_model: random
  target_speed: 0.5
  heading_change_rate: 0.1
  robot_max_speed: 1.0
  robot_max_turn_rate: 1.5
obstacles:
  rectangles:
    - [6.0, 6.0, 20.0, 20.0]
    - [26.0, 6.0, 40.0, 20.0]
    - [46.0, 6.0, 60.0, 20.0]
    - [66.0, 6.0, 72.0, 20.0]
    - [6.0, 26.0, 20.0, 40.0]
    - [26.0, 26.0, 40.0, 40.0]
    - [46.0, 26.0, 60.0, 40.0]
    - [66.0, 26.0, 72.0, 40.0]
    - [6.0, 46.0, 20.0, 60.0]
    - [26.0, 46.0, 40.0, 60.0]
    - [46.0, 46.0, 60.0, 60.0]
    - [66.0, 46.0, 72.0, 60.0]
    - [6.0, 66.0, 20.0, 72.0]
    - [26.0, 66.0, 40.0, 72.0]
    - [46.0, 66.0, 60.0, 72.0]
    - [66.0, 66.0, 72.0, 72.0]
robots: 5
targets: 20
sensor:
  max_range: 8.0
  occlusion: true
planner:
  grid_resolution: 1.0
  bounds: [0.0, 0.0, 78.0, 78.0]
variants:
  global_max:
    strategy: global_max
  hc:
    strategy: horizon_cover
  mem0:
    strategy: horizon_cover
    planner: {cover_teammate_memory: 0.0}
  mem15:
    strategy: horizon_cover
    planner: {cover_teammate_memory: 15.0}
  noexplore:
    strategy: horizon_cover
    planner: {cover_explore: false}
  radius_off:
    strategy: horizon_cover
    planner: {cover_plan_radius: -1.0}
  horizon10:
    strategy: horizon_cover
    planner: {cover_horizon: 10.0}
  memory5:
    strategy: horizon_cover
    planner: {cover_memory: 5.0}
  noteammates:
    strategy: horizon_cover
    planner: {cover_teammates: false}
strategies: [global_max, hc, mem0, mem15, noexplore, radius_off, horizon10, memory5, noteammates]
navigation: vfh
planner_map: true
comm_ranges: [8]
runs: 10
duration: 300.0
dt: 0.1
plan_rate: 1.0
seed: 7100
workers: 2
