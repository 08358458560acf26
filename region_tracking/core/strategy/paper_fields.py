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
The paper's fields for a strategy: urgency (Eq. 10) and utility (Eq. 11) of a Context.

Shared by the strategies that choose their goal on the utility (Global Max, Local Gradient,
Region Plus), so none of them borrows from another. :func:`peak` is Eq. 13: the utility's
peak, the first cell in row-major order on ties (deterministic, never at random).
"""

from __future__ import annotations

import numpy as np

from region_tracking.core.strategy.base import Context, Plan


def peak(utility_field: np.ndarray) -> tuple[int, int]:
    """Return the (row, col) of the largest utility (Eq. 13), the first one on ties."""
    flat = int(np.argmax(utility_field))
    row, col = divmod(flat, utility_field.shape[1])
    return row, col


def utility_plan(ctx: Context, name: str) -> tuple[Plan, np.ndarray, tuple[int, int]]:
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
    top = peak(big_u)
    if len(view.targets_xy) == 0 or not big_u[top] > 0.0:
        goal, plan.reason = planner.explore_goal(me, 'no targets known')
        plan.exploring = True
        plan.goal = planner.goal_pose(me, goal)
    return plan, big_u, top
