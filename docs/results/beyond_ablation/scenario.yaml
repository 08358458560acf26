name: beyond_ablation
description: Horizon Cover ablation, fig3 world, report seeds 5000-5003
world:
  bounds:
  - 0.0
  - 0.0
  - 50.0
  - 50.0
  target_model: random
  target_speed: 0.5
  heading_change_rate: 0.1
  robot_max_speed: 1.0
  robot_max_turn_rate: 1.5
obstacles: {}
robots: 3
targets: 12
sensor:
  max_range: 8.0
  noise_std: 0.0
  miss_prob: 0.0
  false_alarm_rate: 0.0
planner:
  grid_resolution: 1.0
strategies:
- horizon_cover
- no_velocity
- no_commitment
- no_memory
- no_teammates
- no_explore
- global_max
comm_ranges:
- inf
- 8
runs: 4
duration: 300.0
dt: 0.1
plan_rate: 1.0
seed: 5000
workers: 2
track_memory: 0.0
reuse_range_free: true
reuse_identical_ranges: true
variants:
  no_velocity:
    strategy: horizon_cover
    planner:
      cover_velocity: false
  no_commitment:
    strategy: horizon_cover
    planner:
      cover_commitment: 0.0
  no_memory:
    strategy: horizon_cover
    planner:
      cover_memory: 0.0
  no_teammates:
    strategy: horizon_cover
    planner:
      cover_teammates: false
  no_explore:
    strategy: horizon_cover
    planner:
      cover_explore: false
navigation: direct
planner_map: false
