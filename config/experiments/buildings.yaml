# Worlds with buildings: a 60 x 60 m block with five buildings, an occluding sensor (a robot
# sees no target behind a wall), 4 robots, 16 targets walking at random (a target that would
# enter a building turns away). The planner gets the map (goals only in reachable free
# cells, travel cost from the path length around the buildings) and robots drive with the
# VFH+ navigator on simulated scans, as over DDS.
name: buildings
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
strategies: [global_max, region_plus, horizon_cover, acmommt, cog_following]
navigation: vfh          # the VFH+ navigator core on simulated scans, as over DDS
planner_map: true        # planners know the buildings (map-aware utility)
comm_ranges: [inf, 32, 16, 8]
runs: 10
duration: 600.0
dt: 0.1
plan_rate: 1.0
seed: 7000
workers: 2
