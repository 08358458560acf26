# Copyright 2026 The region_tracking Authors
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.

"""
Horizon Cover's plan cost at scale: one robot's plan with 12 robots, 48 targets, 120 m.

The fig3 density grown to 12 robots (team_scale_12's density, in a 120 x 120 m world), in
open space and on a street grid the planners know (6 x 6 blocks of 14 m, 6 m streets, the
streets scenario's layout; each robot of the plan drives along its free-space path, one
Dijkstra per planned robot). The numbers come from a batch run's own loop: every plan period
every robot reports the targets its 8 m sensor sees and every robot plans; each robot's
plan is timed (CPU time of the process, so other load on a shared machine does not count)
after a warm-up, so memories, tracks, velocities and goals are in their steady state. Two
set-ups: one planner for the team, as the batch experiments run (the shortest-path trees of
a period are computed once), and one planner per robot, as planner nodes run. Goal: median
<= 5 ms in open space, <= 20 ms with the map (the planner node plans once a second; at 12
robots a robot's plan must not take a core). Unlimited radio (every teammate in view, the
costliest picture) and 8 m.

    python benchmarks/run_all.py --only horizon_cover
"""

import math
import os
import statistics
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from region_tracking.core.geometry import Pose2D, to_global  # noqa: E402
from region_tracking.core.motion import drive_towards_many  # noqa: E402
from region_tracking.core.occupancy import OccupancyMap  # noqa: E402
from region_tracking.core.planner import RegionPlanner  # noqa: E402
from region_tracking.core.team import TeamState  # noqa: E402
from region_tracking.experiments import scenario as scen  # noqa: E402
from region_tracking.experiments.runner import build_world  # noqa: E402
from region_tracking.sim.batch_navigation import VfhFleet  # noqa: E402

SIZE = 120.0
ROBOTS = 12
TARGETS = 48
WARMUP = 10          # plan periods before timing
TIMED = 20           # plan periods timed (x ROBOTS plans)
GOAL_MS = {False: 5.0, True: 20.0}


def streets(size: float = SIZE) -> dict:
    """Return the street grid's obstacles (scenario YAML form): 14 m blocks, 6 m streets."""
    edges = [(lo, min(lo + 14.0, size - 6.0)) for lo in np.arange(6.0, size - 6.0, 20.0)]
    return {'rectangles': [[float(x0), float(y0), float(x1), float(y1)]
                           for x0, x1 in edges for y0, y1 in edges]}


def scenario(with_map: bool) -> scen.Scenario:
    """Return the benchmark world: team_scale_12's fig3 density at 120 m, open or streets."""
    base = scen.load('team_scale_12')
    world = dict(base.world)
    world['bounds'] = [0.0, 0.0, SIZE, SIZE]
    overrides = {'world': world, 'robots': ROBOTS, 'targets': TARGETS,
                 'planner': {'grid_resolution': 1.0, 'bounds': [0.0, 0.0, SIZE, SIZE]},
                 'obstacles': streets() if with_map else {}, 'planner_map': with_map,
                 'navigation': 'vfh' if with_map else 'direct'}
    return scen.load('team_scale_12', overrides)


def plan_times(with_map: bool, comm_range: float, own: bool, seed: int = 9500) -> list:
    """
    Return the CPU time (ms) of every timed plan of one robot, in a batch run's loop.

    own: every robot plans with its own planner, as planner nodes do (nothing shared);
    otherwise one planner plans for the whole team, as batch runs do (the shortest-path
    trees of a plan period are then computed once for the team).
    """
    s = scenario(with_map)
    world = build_world(s, seed)
    config = s.planner_config('horizon_cover', comm_range)
    occupancy = None
    planners = {}
    for name in world.robot_names:
        if planners and not own:
            planners[name] = next(iter(planners.values()))
            continue
        planners[name] = RegionPlanner(config)
        if with_map:
            if occupancy is None:
                occupancy = OccupancyMap(planners[name].grid, world.obstacles.occupancy(
                    config.bounds, config.grid_resolution))
            planners[name].set_map(occupancy)
    fleet = VfhFleet(world) if with_map else None
    sensor = s.sensor_model()
    rng = np.random.default_rng(seed)
    team = TeamState(config.peer_timeout, config.merge_radius, scen.planner_range(comm_range),
                     config.bounds)
    names = world.robot_names
    goals = world.robot_poses()[:, :2]
    per_period = int(round(1.0 / (s.plan_rate * s.dt)))
    samples = []
    for period in range(WARMUP + TIMED):
        now = world.time
        poses = world.robot_poses()
        targets = world.targets_xy()
        for i, name in enumerate(names):
            pose = Pose2D(*poses[i])
            team.update_pose(name, pose, None, now)
            team.update_targets(name, to_global(pose, sensor.detect(
                pose, targets, rng, world.obstacles)), now)
        for i, name in enumerate(names):
            start = time.process_time()
            plan = planners[name].plan(name, team, now)
            if period >= WARMUP:
                samples.append((time.process_time() - start) * 1e3)
            goals[i] = (plan.goal.x, plan.goal.y)
        if fleet is not None:
            fleet.set_goals(goals)
        for _ in range(per_period):
            if fleet is not None:
                v, w = fleet.commands()
            else:
                v, w = drive_towards_many(world.robot_poses(), goals,
                                          world.config.robot_max_speed,
                                          world.config.robot_max_turn_rate)
            world.command_all(v, w)
            world.step(s.dt)
    return samples


def run() -> list[dict]:
    """Return the median plan time per robot, open and on the map, shared and own planners."""
    rows = []
    for with_map in (False, True):
        for comm_range in (math.inf, 8.0):
            for own in (False, True):
                samples = plan_times(with_map, comm_range, own)
                median = statistics.median(samples)
                p90 = float(np.percentile(samples, 90))
                goal = GOAL_MS[with_map]
                where = 'street grid, map known' if with_map else 'open'
                radio = 'unlimited' if math.isinf(comm_range) else f'{comm_range:g} m'
                who = 'own planner per robot (nodes)' if own else 'one planner (batch)'
                rows.append({'name': f'horizon_cover plan per robot ({ROBOTS} robots, '
                                     f'{TARGETS} targets, {SIZE:g} m, {where}, radio '
                                     f'{radio}, {who})',
                             'value': round(median, 3), 'unit': 'ms CPU',
                             'goal': f'<= {goal:g}', 'met': median <= goal,
                             'note': f'median of {len(samples)} plans; 90th percentile '
                                     f'{p90:.1f} ms'})
    return rows


if __name__ == '__main__':
    for row in run():
        print(row)
