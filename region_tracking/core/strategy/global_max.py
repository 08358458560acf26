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


"""Global Max (paper Eq. 13): the peak of the robot's utility."""

from __future__ import annotations

from region_tracking.core.strategy.base import Context, Plan, Strategy
from region_tracking.core.strategy.paper_fields import utility_plan


class GlobalMax(Strategy):
    """Go to the peak of the utility (Eq. 13)."""

    name = 'global_max'
    summary = 'peak of utility (Eq. 13)'
    label = 'Global Max'
    marker = 'o'

    def plan(self, ctx: Context) -> Plan:
        """Return the utility peak, or the explore goal with nothing to track."""
        plan, _, peak = utility_plan(ctx, self.name)
        if not plan.exploring:
            plan.reason = 'peak of utility'
            plan.goal = ctx.planner.goal_pose(ctx.me, ctx.planner.grid.centre(*peak))
        return plan


STRATEGY = GlobalMax
