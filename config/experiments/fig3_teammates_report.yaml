# Report block for the out-of-range-teammates default (2026-12-18): fig3 at 16 and 8 m,
# Horizon Cover with and without cover_teammates, and Global Max; seeds 7700.. never used
# before. The decision (teammates off) was taken on dev seeds (streets 7100-7102) first.
# The paper's Section 4.1 study ("Effect of Communication Range", Figure 3).
# Paper: 50 x 50 m empty world, 1 m grid, 3 robots, 12 targets moving at random, perfect
# omnidirectional 8 m sensor, communication range from unlimited down to 8 m in steps of 8 m,
# COG Following / Local Gradient / Global Max, 10 runs of 10 minutes each.
# The paper gives no speeds, no initial placement and no target model details; these are the
# project's choices: robots 1.0 m/s (1.5 rad/s), targets 0.5 m/s with a new random heading
# on average every 10 s, reflecting at the walls; robots and targets start at random places.
name: fig3_teammates_report
description: "Paper Sec. 4.1 / Fig. 3: 3 robots, 12 targets, comm range inf..8 m"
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
sensor:
  max_range: 8.0
  noise_std: 0.0
  miss_prob: 0.0
  false_alarm_rate: 0.0
planner:                      # PlannerConfig fields; strategy and comm_range come from the sweep
  grid_resolution: 1.0
variants:
  no_teammates: {strategy: horizon_cover, planner: {cover_teammates: false}}
strategies: [horizon_cover, no_teammates, global_max]
comm_ranges: [16, 8]
runs: 10
duration: 300.0
dt: 0.1
plan_rate: 1.0
seed: 7700
workers: 2
