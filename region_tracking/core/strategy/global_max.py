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

from region_tracking.core import strategies
from region_tracking.core.strategy.base import Context, Plan, Strategy


def utility_plan(ctx: Context, name: str) -> tuple[Plan, object, tuple]:
    """
    Return (plan, U, peak) of the paper's fields for ctx: urgency (Eq. 10), utility (Eq. 11).

    When there is nothing to track (no target, or a utility without a positive peak) the plan
    is already the explore goal (plan.exploring is True); else plan.goal is still the robot's
    pose and the caller chooses the goal.
    """
    planner, view, me = ctx.planner, ctx.view, ctx.me
    u, d_r, d_t = planner.urgency(view)
    big_u = planner.utility(u, me)
    plan = Plan(goal=me, strategy=name, reason='', urgency=u, utility=big_u,
                robots=len(view.names), targets=len(view.targets_xy),
                robot_density=d_r, target_density=d_t)
    peak = strategies.global_max(big_u)
    if len(view.targets_xy) == 0 or not big_u[peak] > 0.0:
        goal, plan.reason = planner.explore_goal(me, 'no targets known')
        plan.exploring = True
        plan.goal = planner.goal_pose(me, goal)
    return plan, big_u, peak


class GlobalMax(Strategy):
    """Go to the peak of the utility (Eq. 13)."""

    name = 'global_max'
    summary = 'peak of utility (Eq. 13)'

    def plan(self, ctx: Context) -> Plan:
        """Return the utility peak, or the explore goal with nothing to track."""
        plan, _, peak = utility_plan(ctx, self.name)
        if not plan.exploring:
            plan.reason = 'peak of utility'
            plan.goal = ctx.planner.goal_pose(ctx.me, ctx.planner.grid.centre(*peak))
        return plan


STRATEGY = GlobalMax
