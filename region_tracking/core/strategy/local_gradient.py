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
Local Gradient (paper Eq. 12): a hill climb on the utility from the robot's cell.

Eq. 12 read as the text means it (towards higher utility): from the robot's cell, step to the
best of the 8 neighbours while that is strictly higher, at most ``gradient_horizon`` metres;
on a flat (zero) utility, a step of gradient_horizon towards the utility peak; at a local
maximum, stay. With nothing to track, a step of at most gradient_horizon towards the explore
goal. Its one parameter, ``gradient_horizon``, is the field ``horizon`` of
:class:`LocalGradientConfig`. Deterministic: ties break by the fixed neighbour order.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Any

import numpy as np

from region_tracking.core.params import param
from region_tracking.core.strategy.base import Context, Plan, Strategy
from region_tracking.core.strategy.paper_fields import utility_plan

# Neighbour order of the hill climb (fixed, so ties always break the same way).
_NEIGHBOURS = ((0, 1), (1, 0), (0, -1), (-1, 0), (1, 1), (1, -1), (-1, -1), (-1, 1))


@dataclass(frozen=True)
class LocalGradientConfig:
    """The parameter of local_gradient (flat name gradient_horizon)."""

    horizon: float = param(5.0, 'Longest local_gradient climb (and explore step) '
                           '(>= grid_resolution).', unit='m', low=0.0, high=1000.0,
                           low_open=True)


def hill_climb(utility_field: np.ndarray, start: tuple[int, int],
               steps: int) -> tuple[int, int]:
    """Climb from start to ever higher neighbours, at most steps cells; return the end cell."""
    ny, nx = utility_field.shape
    row, col = start
    for _ in range(max(0, int(steps))):
        best, best_value = None, utility_field[row, col]
        for d_row, d_col in _NEIGHBOURS:
            r, c = row + d_row, col + d_col
            if 0 <= r < ny and 0 <= c < nx and utility_field[r, c] > best_value:
                best, best_value = (r, c), utility_field[r, c]
        if best is None:
            break
        row, col = best
    return row, col


def limit_step(start: tuple[float, float], goal: tuple[float, float],
               max_distance: float) -> tuple[float, float]:
    """Return goal, or the point max_distance from start towards it if goal is farther."""
    dx, dy = goal[0] - start[0], goal[1] - start[1]
    dist = math.hypot(dx, dy)
    if dist <= max_distance or dist == 0.0:
        return float(goal[0]), float(goal[1])
    scale = max_distance / dist
    return float(start[0] + dx * scale), float(start[1] + dy * scale)


class LocalGradient(Strategy):
    """Climb the utility from the robot's cell (Eq. 12)."""

    name = 'local_gradient'
    summary = 'hill climb on utility (Eq. 12)'
    label = 'Local Gradient'
    marker = 's'
    Config = LocalGradientConfig
    prefix = 'gradient_'

    @classmethod
    def validate_settings(cls, config: Any) -> None:
        """Check the range, and that the horizon is at least one grid cell."""
        super().validate_settings(config)
        if config.gradient_horizon < config.grid_resolution:
            raise ValueError(f'gradient_horizon ({config.gradient_horizon} m) must be at least '
                             f'grid_resolution ({config.grid_resolution} m)')

    def plan(self, ctx: Context) -> Plan:
        """Return the end of the climb (see the module docstring)."""
        planner, me = ctx.planner, ctx.me
        plan, big_u, peak = utility_plan(ctx, self.name)
        horizon = self.settings.horizon
        if plan.exploring:
            goal = limit_step((me.x, me.y), (plan.goal.x, plan.goal.y), horizon)
            plan.goal = planner.goal_pose(me, goal)
            return plan
        grid = planner.grid
        start = grid.cell_of(me.x, me.y)
        steps = max(1, int(round(horizon / grid.resolution)))
        end = hill_climb(big_u, start, steps)
        if end != start:
            goal, plan.reason = grid.centre(*end), 'hill climb on utility'
        elif big_u[start] > 0.0:
            goal, plan.reason = grid.clamp(me.x, me.y), 'at a local maximum of utility: staying'
        else:
            goal = limit_step((me.x, me.y), grid.centre(*peak), horizon)
            goal = grid.clamp(*goal)
            plan.reason = 'no utility here: stepping towards the utility peak'
        plan.goal = planner.goal_pose(me, goal)
        return plan


STRATEGY = LocalGradient
