# Beyond the paper, report block B (2026-12-18): the scenario of beyond_fast_report.yaml on
# fresh seeds 9000..9019 (20 runs x 300 s), never run before this sweep.
# horizon_cover is the strategy with its defaults; horizon10 is it with the horizon of
# the defaults before (10 s; 6 s since the tuning block of hc_tuning*.yaml). Tuning:
# seeds 2000..2019, only.
name: beyond_fast_report_b
description: fig3 world, 5 robots, 20 targets at 0.8 m/s (report block B, seeds 9000-9019)
world:
  bounds: [0.0, 0.0, 50.0, 50.0]
  target_model: random
  target_speed: 0.8
  heading_change_rate: 0.2
  robot_max_speed: 1.0
  robot_max_turn_rate: 1.5
obstacles: {}
robots: 5
targets: 20
sensor: {max_range: 8.0, noise_std: 0.0, miss_prob: 0.0, false_alarm_rate: 0.0}
planner: {grid_resolution: 1.0, cover_plan_radius: -1.0}   # as run: before the plan radius existed
strategies: [upper_bound, horizon_cover, horizon10, global_max, acmommt]
comm_ranges: [inf, 24, 8]
runs: 20
duration: 300.0
dt: 0.1
plan_rate: 1.0
seed: 9000
workers: 2
variants:
  horizon10:
    strategy: horizon_cover
    planner: {cover_horizon: 10.0}
