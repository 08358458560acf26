# Tuning block of the tracks' velocity filter of Horizon Cover (cover_track_position_noise,
# cover_track_accel_noise): the noisy-sensor scenario of beyond_noisy_report.yaml (4 robots,
# 0.3 m noise, 10 % misses, 0.2 false alarms a scan), seeds 2000..2019 x 300 s at 12 and 8 m.
# Tuning seeds only; the report block is in track_filter_report*.yaml.
name: track_filter_tuning_noisy
description: "velocity filter tuning, fig3 world, 4 robots, noisy sensor, seeds 2000-2019"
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
  r01_q005: {strategy: horizon_cover, planner: {cover_track_position_noise: 0.1,
                                                cover_track_accel_noise: 0.05}}
  r03_q005: {strategy: horizon_cover, planner: {cover_track_position_noise: 0.3,
                                                cover_track_accel_noise: 0.05}}
  r01_q03: {strategy: horizon_cover, planner: {cover_track_position_noise: 0.1,
                                               cover_track_accel_noise: 0.3}}
  r03_q03: {strategy: horizon_cover, planner: {cover_track_position_noise: 0.3,
                                               cover_track_accel_noise: 0.3}}
  r01_q1: {strategy: horizon_cover, planner: {cover_track_position_noise: 0.1,
                                              cover_track_accel_noise: 1.0}}
strategies: [r01_q005, r03_q005, r01_q03, r03_q03, r01_q1]
comm_ranges: [12, 8]
runs: 20
duration: 300.0
dt: 0.1
plan_rate: 1.0
seed: 2000
workers: 2
