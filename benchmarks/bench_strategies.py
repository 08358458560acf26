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
Planning time of every strategy of the registry: one plan of one robot.

Two team sizes: the paper's (50 x 50 m at 1 m, 3 robots, 12 targets) and the grouped
scenario's (100 x 100 m at 1 m, 6 robots, 30 targets). Strategies with memory (tracks,
densities) are timed warm (a few plans first), so the numbers are the steady state; oracle is the
centralised placement of the whole team (sim only). Goal: every plan under 50 ms, so a
planner node at 2 Hz uses at most a tenth of a core.

    python benchmarks/run_all.py --only strategies
"""

import os
import statistics
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from region_tracking.core.geometry import Pose2D  # noqa: E402
from region_tracking.core.planner import PlannerConfig, RegionPlanner  # noqa: E402
from region_tracking.core.strategy import NAMES  # noqa: E402
from region_tracking.core.team import TeamState  # noqa: E402
from region_tracking.sim.oracle import greedy_cover  # noqa: E402

SIZES = [('3 robots, 12 targets, 50 m', 50.0, 3, 12),
         ('6 robots, 30 targets, 100 m', 100.0, 6, 30)]
STRATEGIES = list(NAMES)
GOAL_MS = 50.0


def make_team(size: float, robots: int, targets: int, stamp: float, seed: int = 2):
    """Return (team, robot positions, targets): robots report the targets within 8 m."""
    rng = np.random.default_rng(seed)
    robots_xy = rng.uniform(0.0, size, (robots, 2))
    targets_xy = rng.uniform(0.0, size, (targets, 2))
    team = TeamState(peer_timeout=1e9)
    for i, (x, y) in enumerate(robots_xy):
        near = np.hypot(*(targets_xy - (x, y)).T) <= 8.0
        team.update_pose(f'robot{i}', Pose2D(float(x), float(y)), None, stamp)
        team.update_targets(f'robot{i}', targets_xy[near], stamp)
    return team, robots_xy, targets_xy


def time_ms(fn, repeats: int) -> float:
    """Return the median wall time of fn() in ms."""
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        samples.append((time.perf_counter() - start) * 1e3)
    return statistics.median(samples)


def run() -> list[dict]:
    """Return one row per (size, strategy): median plan time, ms."""
    rows = []
    for label, size, robots, targets in SIZES:
        bounds = (0.0, 0.0, size, size)
        for strategy in STRATEGIES:
            planner = RegionPlanner(PlannerConfig(strategy=strategy, bounds=bounds))
            for step in range(5):
                team, _, _ = make_team(size, robots, targets, float(step), seed=step)
                planner.plan('robot0', team, float(step))
            team, _, _ = make_team(size, robots, targets, 5.0, seed=5)
            value = time_ms(lambda: planner.plan('robot0', team, 5.0), 30)
            rows.append({'name': f'{strategy} plan ({label})', 'value': round(value, 3),
                         'unit': 'ms', 'goal': f'< {GOAL_MS:g}', 'met': value < GOAL_MS,
                         'note': 'one robot, median of 30'})
        _, robots_xy, targets_xy = make_team(size, robots, targets, 0.0)
        value = time_ms(lambda: greedy_cover(robots_xy, targets_xy, bounds), 30)
        rows.append({'name': f'oracle placement of the team ({label})', 'value': round(value, 3),
                     'unit': 'ms', 'goal': f'< {GOAL_MS:g}', 'met': value < GOAL_MS,
                     'note': 'greedy max coverage, all robots, median of 30'})
    return rows


if __name__ == '__main__':
    for row in run():
        print(row)
