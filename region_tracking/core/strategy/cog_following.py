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


"""COG Following (the paper's baseline): the centre of the targets this robot itself sees."""

from __future__ import annotations

import numpy as np

from region_tracking.core.strategy.base import Context, Plan, Strategy


def centre_of_targets(targets_xy: np.ndarray) -> tuple[float, float]:
    """Return the mean of an (N >= 1, 2) array of targets."""
    pts = np.asarray(targets_xy, dtype=float).reshape(-1, 2)
    if len(pts) == 0:
        raise ValueError('no targets to take the centre of')
    return float(pts[:, 0].mean()), float(pts[:, 1].mean())


class CogFollowing(Strategy):
    """Go to the centre of the own targets; no communication."""

    name = 'cog_following'
    summary = 'centre of own targets, no communication'
    label = 'COG Following'
    communicates = False
    marker = '^'

    def plan(self, ctx: Context) -> Plan:
        """Return the centre of own targets, or the explore goal when none is in view."""
        planner, view, me = ctx.planner, ctx.view, ctx.me
        own = view.own_targets_xy
        if len(own):
            goal = planner.grid.clamp(*centre_of_targets(own))
            return Plan(planner.goal_pose(me, goal), self.name,
                        f'centre of {len(own)} own target(s)', robots=1, targets=len(own))
        goal, reason = planner.explore_goal(me, 'no target in view')
        return Plan(planner.goal_pose(me, goal), self.name, reason, exploring=True,
                    robots=1, targets=0)


STRATEGY = CogFollowing
