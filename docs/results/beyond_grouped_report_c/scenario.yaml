name: beyond_grouped_report_c
description: grouped targets upper bound, Horizon Cover, baselines (report block C,
  seeds 9100-9109)
world:
  bounds:
  - 0.0
  - 0.0
  - 100.0
  - 100.0
  target_model: groups
  target_speed: 0.5
  group_size: 5
  group_spread: 2.0
  group_split_rate: 0.0083
  group_join_prob: 0.3
  group_merge_radius: 2.0
  robot_max_speed: 1.0
  robot_max_turn_rate: 1.5
obstacles: {}
robots: 6
targets: 30
sensor:
  max_range: 8.0
  noise_std: 0.0
  miss_prob: 0.0
  false_alarm_rate: 0.0
planner:
  grid_resolution: 1.0
  bounds:
  - 0.0
  - 0.0
  - 100.0
  - 100.0
strategies:
- upper_bound
- horizon_cover
- no_plan_radius
- global_max
- acmommt
comm_ranges:
- inf
- 16
- 8
runs: 10
duration: 300.0
dt: 0.1
plan_rate: 1.0
seed: 9100
workers: 2
track_memory: 0.0
reuse_range_free: true
reuse_identical_ranges: true
variants:
  no_plan_radius:
    strategy: horizon_cover
    planner:
      cover_plan_radius: -1.0
navigation: direct
planner_map: false
