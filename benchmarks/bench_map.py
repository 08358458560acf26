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
Map-aware planning and batch navigation: what a known map and VFH+ in the batch loop cost.

- One RegionPlanner.plan (global_max, Gaussian models) with and without a map, and with the
  line-of-sight regions, on a 50 x 50 m world with five buildings (3 robots, 12 targets) and
  on a 200 x 200 m street grid (10 robots, 80 targets): the map adds a free-space path-length
  field per plan (scipy Dijkstra on a 16-connected grid). Budget: within the planner's
  (< 1 ms at 50 m is the open-space goal; with a map < 10 ms at 50 m, < 50 ms at 200 m).
- One batch run of the buildings scenario (4 robots, 60 s) driven by go-to-goal and by the
  VFH+ navigator core on simulated scans: how much slower the batch loop gets.

    python benchmarks/run_all.py --only map
"""

import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from bench_planner import make_team, timed  # noqa: E402, I100
from region_tracking.core.occupancy import OccupancyMap  # noqa: E402
from region_tracking.core.planner import PlannerConfig, RegionPlanner  # noqa: E402
from region_tracking.experiments.runner import run_once  # noqa: E402
from region_tracking.experiments.scenario import load  # noqa: E402
from region_tracking.sim.obstacles import ObstacleMap, rectangle  # noqa: E402


def _buildings(size: float) -> ObstacleMap:
    if size <= 60.0:
        rects = [(8, 8, 18, 16), (30, 6, 42, 14), (20, 24, 28, 32), (6, 34, 16, 44),
                 (32, 32, 42, 42)]
    else:   # a street grid: 20 m blocks, 10 m streets
        rects = [(x, y, x + 20, y + 20) for x in np.arange(10, size - 20, 30)
                 for y in np.arange(10, size - 20, 30)]
    return ObstacleMap(polygons=[rectangle(*map(float, r)) for r in rects])


def _free_team(size: float, robots: int, targets: int, obstacles: ObstacleMap):
    team = make_team(robots, targets, size, seed=3)
    for name, entry in team.entries.items():
        if obstacles.inside(np.array([entry.pose.x, entry.pose.y]), 0.5)[0]:
            entry.pose = type(entry.pose)(entry.pose.x, 5.0, 0.0)   # the street along y = 5
    return team


def run() -> list:
    """Return the benchmark rows."""
    rows = []
    for label, size, robots, targets, goal_ms, repeats in (('50m', 50.0, 3, 12, 10.0, 100),
                                                           ('200m', 200.0, 10, 80, 50.0, 20)):
        obstacles = _buildings(size)
        team = _free_team(size, robots, targets, obstacles)
        for variant, use_map, line_of_sight in (('open', False, False), ('map', True, False),
                                                ('map_los', True, True)):
            planner = RegionPlanner(PlannerConfig(bounds=(0.0, 0.0, size, size),
                                                  line_of_sight=line_of_sight))
            if use_map:
                planner.set_map(OccupancyMap(planner.grid, obstacles.occupancy(
                    planner.grid.bounds, planner.grid.resolution)))
            best, median, cpu = timed(lambda: planner.plan('robot000', team, 0.0), repeats)
            rows.append({'name': f'plan_{label}_{variant}', 'value': best, 'unit': 'ms',
                         'goal': f'< {goal_ms:g} ms' if use_map else '',
                         'met': best < goal_ms if use_map else None,
                         'note': f'{size:g} x {size:g} m, {len(obstacles.polygons)} buildings, '
                                 f'{robots} robots, {targets} targets, Gaussian models; best '
                                 f'of {repeats}, median {median:.3g} ms, CPU {cpu:.3g} ms, '
                                 f'load average {os.getloadavg()[0]:.1f}'})
    walls = {}
    for navigation in ('direct', 'vfh'):
        scenario = load('buildings', {'duration': 60.0, 'navigation': navigation,
                                      'planner_map': True})
        start = time.process_time()
        run_once(scenario, 'global_max', 16.0, scenario.seed)
        walls[navigation] = time.process_time() - start
        rows.append({'name': f'batch_buildings_60s_{navigation}', 'value': walls[navigation],
                     'unit': 's CPU', 'goal': '', 'met': None,
                     'note': f'one 60 s run of the buildings scenario (4 robots, 16 targets), '
                             f'{navigation} navigation, CPU time'})
    rows.append({'name': 'batch_vfh_slowdown', 'value': walls['vfh'] / walls['direct'],
                 'unit': 'x', 'goal': '', 'met': None,
                 'note': 'CPU time of a batch run driven by VFH+ over one driven by go-to-goal'})
    return rows


if __name__ == '__main__':
    for row in run():
        print(row)
