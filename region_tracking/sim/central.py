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
Centralised planners for the experiments only: they see the true state of the world.

No node can run these (the planner's strategies are in region_tracking/core/strategy/); the
experiment runner calls :meth:`CentralPlanner.plan` once per plan period with the true robot
positions, target positions and target velocities, and gets every robot's goal.

- ``oracle``: greedy maximum coverage of the targets of the instant (sim/oracle.py); it
  ignores travel time and motion, so it is not an upper bound (a distributed strategy beat it
  on fast grouped targets).
- ``upper_bound``: receding-horizon team coverage (core/coverage.py) with the true target
  velocities and the robots' top speed: every plan period the team's goals maximise the
  targets seen over the next ``horizon`` s given travel time, with commitment (a robot keeps
  its goal, moved with its targets, unless another is clearly better). The bound the tables
  compare against; it must score at or above every strategy in every cell (checked in the
  docs' tables).

Registry: :data:`CENTRAL` maps a name to its class (one line each).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional, Sequence

import numpy as np

from region_tracking.core.coverage import HorizonConfig, plan_team
from region_tracking.sim.oracle import greedy_cover, OracleConfig


class CentralPlanner:
    """Base class: plan(robots_xy, targets_xy, targets_v, now) -> goals (M, 2)."""

    name = ''
    #: Its name in tables and plots.
    label = ''

    def __init__(self, sensing_range: float, bounds: Sequence[float],
                 robot_speed: float) -> None:
        """Keep the sensor range (m), the bounds and the robots' top speed (m/s)."""
        self.sensing_range = float(sensing_range)
        self.bounds = tuple(float(b) for b in bounds)
        self.robot_speed = float(robot_speed)

    def plan(self, robots_xy: np.ndarray, targets_xy: np.ndarray, targets_v: np.ndarray,
             now: float) -> np.ndarray:
        """Return every robot's goal."""
        raise NotImplementedError


class GreedyOracle(CentralPlanner):
    """Greedy maximum coverage of the instant (the former 'oracle')."""

    name = 'oracle'
    label = 'Greedy oracle'

    def plan(self, robots_xy, targets_xy, targets_v, now):
        """Return the greedy cover placement."""
        config = OracleConfig(sensing_range=self.sensing_range)
        return greedy_cover(robots_xy, targets_xy, self.bounds, config).goals


@dataclass(frozen=True)
class BoundSettings:
    """Settings of the upper bound (tuned on seeds 2000.. so that it bounds; see docs)."""

    margin: float = 0.0          # m: cover radius = sensing range - margin
    horizon: float = 12.0        # s
    step: float = 1.0            # s
    discount: float = 0.92       # per s
    grid_step: float = 4.0       # m
    switch_margin: float = 0.0   # fraction of the horizon total worth (0: keep on ties)
    tail: float = 0.0            # s beyond the horizon, every 5 s


class UpperBound(CentralPlanner):
    """Receding-horizon coverage with the true target velocities (see the module)."""

    name = 'upper_bound'
    label = 'Upper bound'
    settings = BoundSettings()

    def __init__(self, sensing_range, bounds, robot_speed) -> None:
        """Prepare the horizon settings; no previous goals yet."""
        super().__init__(sensing_range, bounds, robot_speed)
        s = self.settings
        self.config = HorizonConfig(cover_radius=self.sensing_range - s.margin,
                                    horizon=s.horizon, step=s.step, discount=s.discount,
                                    lead_times=(0.0, 0.5 * s.horizon, s.horizon),
                                    grid_step=s.grid_step, switch_margin=s.switch_margin,
                                    tail=s.tail)
        self.previous: Optional[np.ndarray] = None
        self.last_now: Optional[float] = None

    def plan(self, robots_xy, targets_xy, targets_v, now):
        """Return the team's goals for the next horizon (previous goals moved, committed)."""
        robots = np.asarray(robots_xy, dtype=float).reshape(-1, 2)
        xy = np.asarray(targets_xy, dtype=float).reshape(-1, 2)
        vel = np.asarray(targets_v, dtype=float).reshape(-1, 2)
        previous = None
        if self.previous is not None and len(self.previous) == len(robots):
            elapsed = 0.0 if self.last_now is None else max(0.0, now - self.last_now)
            previous = self.previous.copy()
            if len(xy):
                d = np.hypot(*(previous[:, None, :] - xy[None, :, :]).transpose(2, 0, 1))
                near = d <= self.config.cover_radius
                for m in range(len(previous)):
                    if near[m].any():
                        previous[m] += elapsed * vel[near[m]].mean(axis=0)
        speeds = np.full(len(robots), self.robot_speed)
        goals, _ = plan_team(robots, speeds, xy, vel, self.bounds, self.config, previous)
        self.previous, self.last_now = goals.copy(), now
        return goals


#: name -> class of every centralised (simulation-only) planner.
CENTRAL = {cls.name: cls for cls in (GreedyOracle, UpperBound)}
