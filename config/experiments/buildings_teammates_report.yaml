# Report block for the out-of-range-teammates default (2026-12-18): buildings at 16 and 8 m,
# Horizon Cover with and without cover_teammates, and Global Max; seeds 7700.. never used
# before. The decision (teammates off) was taken on dev seeds (streets 7100-7102) first.
# Worlds with buildings: a 60 x 60 m block with five buildings, an occluding sensor (a robot
# sees no target behind a wall), 4 robots, 16 targets walking at random (a target that would
# enter a building turns away). The planner gets the map (goals only in reachable free
# cells, travel cost from the path length around the buildings) and robots drive with the
# VFH+ navigator on simulated scans, as over DDS.
name: buildings_teammates_report
description: "60 x 60 m, five buildings, occluding 8 m sensor, 4 robots, 16 targets"
world:
  bounds: [0.0, 0.0, 60.0, 60.0]
  target_model: random
  target_speed: 0.5
  heading_change_rate: 0.1
  robot_max_speed: 1.0
  robot_max_turn_rate: 1.5
obstacles:
  rectangles:
    - [8.0, 8.0, 20.0, 18.0]
    - [36.0, 6.0, 50.0, 16.0]
    - [24.0, 26.0, 34.0, 36.0]
    - [6.0, 40.0, 18.0, 52.0]
    - [40.0, 38.0, 52.0, 50.0]
robots: 4
targets: 16
sensor:
  max_range: 8.0
  occlusion: true
planner:
  grid_resolution: 1.0
  bounds: [0.0, 0.0, 60.0, 60.0]
variants:
  no_teammates: {strategy: horizon_cover, planner: {cover_teammates: false}}
strategies: [horizon_cover, no_teammates, global_max]
navigation: vfh          # the VFH+ navigator core on simulated scans, as over DDS
planner_map: true        # planners know the buildings (map-aware utility)
comm_ranges: [16, 8]
runs: 5
duration: 300.0
dt: 0.1
plan_rate: 1.0
seed: 7700
workers: 2
