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


"""Region Plus: Global Max with teammates' goals, lost-target memory and an exploration prior."""

from __future__ import annotations

from region_tracking.core import strategies, strategies_plus as plus
from region_tracking.core.strategy.base import Context, Plan, Strategy
from region_tracking.core.urgency import urgency


class RegionPlus(Strategy):
    """See core/strategies_plus.py; each idea switchable (plus_goals, plus_memory, plus_prior)."""

    name = 'region_plus'
    summary = ('Global Max with the teammates goals, lost-target memory, exploration prior')
    Config = plus.PlusConfig
    prefix = 'plus_'
    unprefixed = ('sensing_range', 'target_speed', 'memory_horizon', 'prior_weight',
                  'prior_tau')

    def __init__(self, settings: plus.PlusConfig) -> None:
        """Start with an empty memory per robot planned for."""
        super().__init__(settings)
        self.memory: dict[str, plus.PlusMemory] = {}

    def plan(self, ctx: Context) -> Plan:
        """Return the robot's place in the re-enacted team placement (or the utility peak)."""
        planner, view, me, now = ctx.planner, ctx.view, ctx.me, ctx.now
        cfg, settings, grid, region = planner.config, self.settings, planner.grid, planner.region
        memory = self.memory.setdefault(view.self_name, plus.PlusMemory())
        d_t = planner.target_density(view.targets_xy)
        lost = 0
        if settings.memory:
            lost_xy, lost_age = plus.update_memory(
                memory, view.targets_xy, view.positions, view.names, now, settings,
                max(cfg.merge_radius, grid.resolution))
            lost = len(lost_xy)
            d_t = d_t + plus.lost_density(grid, region, lost_xy, lost_age, settings,
                                          cfg.target_sigma, cfg.gaussian_cutoff)
        if settings.prior:
            d_t = d_t + plus.prior_density(memory, grid, region, view.positions, now, settings)
        d_r = planner.robot_density(view)
        u = urgency(d_t, d_r, region.peak(), cfg.regularisation)
        big_u = planner.utility(u, me)
        plan = Plan(goal=me, strategy=self.name, reason='', robots=len(view.names),
                    targets=len(view.targets_xy), robot_density=d_r, target_density=d_t)
        if not float(d_t.max()) > 0.0:
            goal, plan.reason = planner.explore_goal(me, 'no targets known')
            plan.exploring = True
        else:
            if settings.goals:
                fields_, at = plus.robot_fields(grid, region, view, cfg.robot_model,
                                                cfg.robot_sigma, cfg.gaussian_cutoff)
                distances = None
                if planner.free_space is not None:   # with a map: path lengths, one each
                    distances = [planner.free_space.geodesic_distance(float(x), float(y))
                                 for x, y in view.positions]
                goal, u, big_u = plus.place_team(
                    grid, d_t, fields_, at, view.positions, view.self_index,
                    region.peak(), cfg.regularisation, cfg.cost_scale, distances)
                plan.reason = f'own place in the team placement ({lost} lost target(s) kept)'
            else:
                goal = grid.centre(*strategies.global_max(big_u))
                plan.reason = f'peak of utility ({lost} lost target(s) kept)'
            if len(view.targets_xy) == 0 and lost == 0:
                plan.exploring = True
                plan.reason = 'no target known: exploring unseen space; ' + plan.reason
        plan.urgency, plan.utility = u, big_u
        plan.goal = planner.goal_pose(me, goal)
        return plan


STRATEGY = RegionPlus
