# Tuning block of Horizon Cover, one parameter off its default at a time: fig3 world, perfect sensor,
# seeds 2000..2019 x 300 s (the tuning seeds; never used for a report table). Run when the
# default horizon was 10 s: every variant pins that horizon unless it varies it, and
# 'horizon10' is the reference (the default since is 6 s, chosen from this block).
name: hc_tuning
description: Horizon Cover one-at-a-time tuning, fig3 world, perfect sensor, seeds 2000-2019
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
  horizon10:
    strategy: horizon_cover
    planner: {cover_horizon: 10.0}
  horizon4:
    strategy: horizon_cover
    planner: {cover_horizon: 4.0}
  horizon8:
    strategy: horizon_cover
    planner: {cover_horizon: 8.0}
  commit0:
    strategy: horizon_cover
    planner: {cover_commitment: 0.0, cover_horizon: 10.0}
  commit15:
    strategy: horizon_cover
    planner: {cover_commitment: 0.15, cover_horizon: 10.0}
  horizon6:
    strategy: horizon_cover
    planner: {cover_horizon: 6.0}
  horizon15:
    strategy: horizon_cover
    planner: {cover_horizon: 15.0}
  disc085:
    strategy: horizon_cover
    planner: {cover_discount: 0.85, cover_horizon: 10.0}
  disc095:
    strategy: horizon_cover
    planner: {cover_discount: 0.95, cover_horizon: 10.0}
  margin0:
    strategy: horizon_cover
    planner: {cover_margin: 0.0, cover_horizon: 10.0}
  margin1:
    strategy: horizon_cover
    planner: {cover_margin: 1.0, cover_horizon: 10.0}
  explore2:
    strategy: horizon_cover
    planner: {cover_explore_weight: 2.0, cover_horizon: 10.0}
  explore10:
    strategy: horizon_cover
    planner: {cover_explore_weight: 10.0, cover_horizon: 10.0}
  tau30:
    strategy: horizon_cover
    planner: {cover_explore_tau: 30.0, cover_horizon: 10.0}
  tau120:
    strategy: horizon_cover
    planner: {cover_explore_tau: 120.0, cover_horizon: 10.0}
  memory10:
    strategy: horizon_cover
    planner: {cover_memory: 10.0, cover_horizon: 10.0}
  memory40:
    strategy: horizon_cover
    planner: {cover_memory: 40.0, cover_horizon: 10.0}
  grid3:
    strategy: horizon_cover
    planner: {cover_grid_step: 3.0, cover_horizon: 10.0}
  boundlike:
    strategy: horizon_cover
    planner: {cover_horizon: 12.0, cover_discount: 0.92, cover_margin: 0.0, cover_grid_step: 4.0}
strategies: [horizon10, global_max, horizon4, horizon8, commit0, commit15, horizon6, horizon15, disc085,
  disc095, margin0, margin1, explore2, explore10, tau30, tau120, memory10, memory40, grid3, boundlike]
comm_ranges: [inf, 8]
runs: 20
duration: 300.0
dt: 0.1
plan_rate: 1.0
seed: 2000
workers: 2
