name: beyond_fig3_report
description: 'fig3 world, report seeds 5000-5009: upper bound, Horizon Cover, baselines'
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
- upper_bound
- oracle
- horizon_cover
- global_max
- acmommt
- cog_following
comm_ranges:
- inf
- 48
- 40
- 32
- 24
- 16
- 8
runs: 10
duration: 600.0
dt: 0.1
plan_rate: 1.0
seed: 5000
workers: 2
track_memory: 0.0
reuse_range_free: true
reuse_identical_ranges: true
variants: {}
navigation: direct
planner_map: false
