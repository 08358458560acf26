name: beyond_noisy_report_c
description: fig3 world, 4 robots, noisy sensor (0.3 m, 10 % misses, clutter) (report
  block C, seeds 9100-9119)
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
robots: 4
targets: 12
sensor:
  max_range: 8.0
  noise_std: 0.3
  miss_prob: 0.1
  false_alarm_rate: 0.2
planner:
  grid_resolution: 1.0
strategies:
- upper_bound
- horizon_cover
- no_plan_radius
- global_max
- acmommt
comm_ranges:
- inf
- 24
- 12
- 8
runs: 20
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
