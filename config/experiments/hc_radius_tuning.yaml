# Tuning block of cover_plan_radius on the fig3 world (3 robots), defaults of 2026-12-18,
# seeds 2000..2019 x 300 s (tuning seeds).
name: hc_radius_tuning
description: cover_plan_radius tuning, fig3 world, seeds 2000-2019
world:
  bounds: [0.0, 0.0, 50.0, 50.0]
  target_model: random
  target_speed: 0.5
  heading_change_rate: 0.1
  robot_max_speed: 1.0
  robot_max_turn_rate: 1.5
obstacles: {}
robots: 3
targets: 12
sensor: {max_range: 8.0, noise_std: 0.0, miss_prob: 0.0, false_alarm_rate: 0.0}
planner: {grid_resolution: 1.0}
variants:
  radius12:
    strategy: horizon_cover
    planner: {cover_plan_radius: 12.0}
  radius16:
    strategy: horizon_cover
    planner: {cover_plan_radius: 16.0}
  radius24:
    strategy: horizon_cover
    planner: {cover_plan_radius: 24.0}
strategies: [horizon_cover, radius12, radius16, radius24]
comm_ranges: [inf]
runs: 20
duration: 300.0
dt: 0.1
plan_rate: 1.0
seed: 2000
workers: 2
