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


"""A-CMOMMT (Parker 2002) as a planner strategy: the force law of core/acmommt.py."""

from __future__ import annotations

import numpy as np

from region_tracking.core import acmommt as force_law
from region_tracking.core.strategy.base import Context, Plan, Strategy


class Acmommt(Strategy):
    """Drive along the resultant of target attraction and teammate repulsion."""

    name = 'acmommt'
    summary = 'A-CMOMMT force law (Parker 2002)'
    Config = force_law.AcmommtConfig
    prefix = 'acmommt_'

    def plan(self, ctx: Context) -> Plan:
        """Return the robot's position plus a step along the resultant force (or explore)."""
        planner, scoped, view, me, now = ctx.planner, ctx.team, ctx.view, ctx.me, ctx.now
        cfg = self.settings
        others = [n for n in view.names if n != view.self_name]
        counts = force_law.observer_counts(view.targets_xy,
                                           [scoped.targets_of(n, now) for n in others],
                                           max(planner.config.merge_radius, 1e-3))
        weights = force_law.target_weights(counts, cfg)
        others_xy = np.delete(view.positions, view.self_index, axis=0)
        force, contributors = force_law.resultant((me.x, me.y), view.targets_xy, weights,
                                                  others_xy, cfg)
        plan = Plan(goal=me, strategy=self.name, reason='', robots=len(view.names),
                    targets=len(view.targets_xy))
        if contributors == 0:
            goal, plan.reason = planner.explore_goal(
                me, 'no target within do4, no teammate within dr2')
            plan.exploring = True
        else:
            goal = force_law.goal_from_force((me.x, me.y), force, cfg, planner.grid.bounds)
            plan.reason = (f'resultant |F| = {float(np.hypot(*force)):.2f} of '
                           f'{contributors} bodies')
        plan.goal = planner.goal_pose(me, goal)
        return plan


STRATEGY = Acmommt
