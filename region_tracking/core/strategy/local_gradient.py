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

At most gradient_horizon metres; on a flat (zero) utility, a step of gradient_horizon towards
the utility peak; at a local maximum, stay. With nothing to track, a step of at most
gradient_horizon towards the explore goal.
"""

from __future__ import annotations

from region_tracking.core import strategies
from region_tracking.core.strategy.base import Context, Plan, Strategy
from region_tracking.core.strategy.paper_fields import utility_plan


class LocalGradient(Strategy):
    """Climb the utility from the robot's cell (Eq. 12)."""

    name = 'local_gradient'
    summary = 'hill climb on utility (Eq. 12)'
    label = 'Local Gradient'
    marker = 's'

    def plan(self, ctx: Context) -> Plan:
        """Return the end of the climb (see the module docstring)."""
        planner, me = ctx.planner, ctx.me
        plan, big_u, peak = utility_plan(ctx, self.name)
        horizon = planner.config.gradient_horizon
        if plan.exploring:
            goal = strategies.limit_step((me.x, me.y), (plan.goal.x, plan.goal.y), horizon)
            plan.goal = planner.goal_pose(me, goal)
            return plan
        grid = planner.grid
        start = grid.cell_of(me.x, me.y)
        steps = max(1, int(round(horizon / grid.resolution)))
        end = strategies.hill_climb(big_u, start, steps)
        if end != start:
            goal, plan.reason = grid.centre(*end), 'hill climb on utility'
        elif big_u[start] > 0.0:
            goal, plan.reason = grid.clamp(me.x, me.y), 'at a local maximum of utility: staying'
        else:
            goal = strategies.limit_step((me.x, me.y), grid.centre(*peak), horizon)
            goal = grid.clamp(*goal)
            plan.reason = 'no utility here: stepping towards the utility peak'
        plan.goal = planner.goal_pose(me, goal)
        return plan


STRATEGY = LocalGradient
