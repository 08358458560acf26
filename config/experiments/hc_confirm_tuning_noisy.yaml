# Tuning block of cover_new_weight (worth of a target reported for the first time), on
# the defaults of 2026-12-18 (horizon 6 s): seeds 2000..2019 x 300 s (tuning seeds).
name: hc_confirm_tuning_noisy
description: Horizon Cover cover_new_weight tuning, fig3 world, 4 robots, noisy sensor, seeds 2000-2019
world:
  bounds: [0.0, 0.0, 50.0, 50.0]
  target_model: random
  target_speed: 0.5
  heading_change_rate: 0.1
  robot_max_speed: 1.0
  robot_max_turn_rate: 1.5
obstacles: {}
robots: 4
targets: 12
sensor: {max_range: 8.0, noise_std: 0.3, miss_prob: 0.1, false_alarm_rate: 0.2}
planner: {grid_resolution: 1.0}
variants:
  new000:
    strategy: horizon_cover
    planner: {cover_new_weight: 0.0}
  new030:
    strategy: horizon_cover
    planner: {cover_new_weight: 0.3}
  new060:
    strategy: horizon_cover
    planner: {cover_new_weight: 0.6}
strategies: [horizon_cover, new000, new030, new060]
comm_ranges: [12, 8]
runs: 20
duration: 300.0
dt: 0.1
plan_rate: 1.0
seed: 2000
workers: 2
