# A street grid: 78 x 78 m, sixteen 14 x 14 m blocks with 6 m streets between them (and
# around them), an occluding sensor (a robot sees along the streets, not through blocks),
# 5 robots, 20 targets walking the streets at random.
name: streets_tm_dev
description: "78 x 78 m street grid (16 blocks, 6 m streets), occluding 8 m sensor, 5 robots, 20 targets"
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
  no_teammates: {strategy: horizon_cover, planner: {cover_teammates: false}}
  tm15: {strategy: horizon_cover, planner: {cover_teammate_memory: 15.0}}
strategies: [horizon_cover, no_teammates, tm15]
navigation: vfh          # the VFH+ navigator core on simulated scans, as over DDS
planner_map: true        # planners know the buildings (map-aware utility)
comm_ranges: [inf, 32, 16, 8]
runs: 10
duration: 600.0
dt: 0.1
plan_rate: 1.0
seed: 7100
workers: 2
