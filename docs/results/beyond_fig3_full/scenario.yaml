name: beyond_fig3_full
description: 'fig3, paper ranges and runs: oracle, Region Plus, Global Max, A-CMOMMT'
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
- oracle
- region_plus
- global_max
- acmommt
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
seed: 1000
workers: 2
track_memory: 0.0
reuse_range_free: true
variants:
  plus_goals_only:
    strategy: region_plus
    planner:
      plus_memory: false
      plus_prior: false
  plus_memory_only:
    strategy: region_plus
    planner:
      plus_goals: false
      plus_prior: false
  plus_prior_only:
    strategy: region_plus
    planner:
      plus_goals: false
      plus_memory: false
