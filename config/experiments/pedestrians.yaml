# An example study in the spirit of the paper's Section 4.2 (two Segway RMPs, three
# pedestrians in a 30 x 30 m open space, walking in groups that split and merge).
# Run it with:  experiment run pedestrians
name: pedestrians
description: "Sec. 4.2-like: 2 robots, 3 pedestrians in groups that split/merge, 30 x 30 m"
world:
  bounds: [0.0, 0.0, 30.0, 30.0]
  target_model: groups
  target_speed: 0.5
  group_size: 3
  group_spread: 1.5
  group_split_rate: 0.0167     # a split per minute on average
  group_join_prob: 0.3
  group_merge_radius: 2.0
  robot_max_speed: 1.0
  robot_max_turn_rate: 1.5
robots: 2
targets: 3
sensor:
  max_range: 8.0
planner:
  grid_resolution: 1.0
strategies: [global_max, local_gradient, cog_following]
comm_ranges: [inf, 16, 8]
runs: 5
duration: 300.0
dt: 0.1
plan_rate: 1.0
seed: 2000
workers: 2
