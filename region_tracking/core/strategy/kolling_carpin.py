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
Behaviours with help requests, after Kolling and Carpin (a baseline).

Follows Kolling and Carpin, "Multirobot cooperation for surveillance of multiple moving
targets - a new behavioral approach" (ICRA 2006) and "Cooperative observation of multiple
moving targets: an algorithm and its formalization" (IJRR 26(9), 2007): each robot tracks
the targets it sees, asks for help when a tracked target is about to escape, and robots that
can spare themselves answer the nearest request; with nothing to track or answer, a robot
looks for a target it lost, then explores. Per plan, in this order:

- **track**: with targets in its own view, the goal is their centre weighted by how close each
  is to escaping (weight ``d / r``, d its distance, r the sensing range), so the robot holds
  the one about to leave; a target that a nearer teammate reports too is that teammate's
  (the workload is shared, no two robots hold the same target);
- **help request**: a robot asks for help with every target it tracks that lies farther than
  ``kc_escape`` x r while it tracks more than one (it cannot hold them all); the request is
  not a message: every teammate in radio range reads it off the requester's team/pose and
  team/targets, the same rule on the same report;
- **help**: a robot answers the request nearest to it (the target's reported position) when
  no teammate it hears that is free (tracks nothing) is nearer; a robot that tracks targets
  answers only a request that it can take on while keeping all of them (within r of each
  of its targets), and its goal is then the weighted centre of its targets and the request;
- **search**: a robot that lost its last target drives to where it saw it for ``kc_search``
  s;
- **explore**: otherwise the planner's patrol tour.

Assumes: every robot has the same sensing range (``sensing_range``). Communicates: only
team/pose and team/targets (the help requests are implicit in them, as above; a request
message would carry the same target position, so no new message pays). Left out: the
papers' numeric help values and workload thresholds (a request is answered by the nearest
free robot, or by a busy one that keeps its own targets), target motion prediction, and
the robot-robot repulsion term of their force variant.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Optional

import numpy as np

from region_tracking.core.params import param
from region_tracking.core.requests import help_requests
from region_tracking.core.sensing import sensing_range_field
from region_tracking.core.strategy.base import Context, Plan, Strategy


@dataclass(frozen=True)
class KollingCarpinConfig:
    """The parameters of kolling_carpin (flat names kc_* and sensing_range)."""

    sensing_range: float = sensing_range_field()
    escape: float = param(0.75, 'kolling_carpin: a tracked target farther than this fraction '
                          'of the sensing range is about to escape (a help request).',
                          low=0.0, low_open=True, high=1.0)
    search: float = param(10.0, 'kolling_carpin: a robot that lost its last target searches '
                          'where it saw it for this long (0 = off).', unit='s', low=0.0,
                          high=600.0)


def weighted_centre(robot_xy: np.ndarray, targets_xy: np.ndarray,
                    radius: float) -> tuple[float, float]:
    """Return the targets' centre weighted by d / radius (plus a little, so none is 0)."""
    pts = np.asarray(targets_xy, dtype=float).reshape(-1, 2)
    w = np.hypot(*(pts - np.asarray(robot_xy, dtype=float)).T) / radius + 1e-3
    return float((w * pts[:, 0]).sum() / w.sum()), float((w * pts[:, 1]).sum() / w.sum())


@dataclass
class LostTarget:
    """Where one robot last saw a target, and when."""

    xy: Optional[tuple] = None
    stamp: float = -math.inf


class KollingCarpin(Strategy):
    """Track, request help, help, search, explore (Kolling and Carpin 2006, 2007)."""

    name = 'kolling_carpin'
    summary = 'behaviours with help requests (Kolling and Carpin 2006, 2007)'
    label = 'Kolling-Carpin'
    marker = 'P'
    Config = KollingCarpinConfig
    prefix = 'kc_'
    unprefixed = ('sensing_range',)

    def __init__(self, settings: KollingCarpinConfig) -> None:
        """Start with no lost target per robot planned for."""
        super().__init__(settings)
        self.lost: dict[str, LostTarget] = {}

    def plan(self, ctx: Context) -> Plan:
        """Return the goal of the first behaviour that applies (see the module)."""
        planner, view, me, now, team = ctx.planner, ctx.view, ctx.me, ctx.now, ctx.team
        s, r = self.settings, self.settings.sensing_range
        here = np.array([me.x, me.y])
        own = np.asarray(view.own_targets_xy, dtype=float).reshape(-1, 2)
        others = np.delete(view.positions, view.self_index, axis=0)
        if len(own) and len(others):   # a target a nearer teammate also reports is its
            nearer = np.zeros(len(own), dtype=bool)
            mine = np.hypot(*(own - here).T)
            for k, name in enumerate(view.names):
                if name == view.self_name:
                    continue
                theirs = team.targets_of(name, now)
                if len(theirs):
                    seen = (np.hypot(own[:, None, 0] - theirs[None, :, 0],
                                     own[:, None, 1] - theirs[None, :, 1])
                            <= planner.config.merge_radius).any(axis=1)
                    nearer |= seen & (np.hypot(*(own - view.positions[k]).T) < mine)
            own = own[~nearer]
        lost = self.lost.setdefault(view.self_name, LostTarget())
        plan = Plan(goal=me, strategy=self.name, reason='', robots=len(view.names),
                    targets=len(view.targets_xy))
        # requests of the teammates in range, and who of them is free
        requests: list = []
        free: list = []
        for k, name in enumerate(view.names):
            if name == view.self_name:
                continue
            theirs = team.targets_of(name, now)
            if len(theirs) == 0:
                free.append(view.positions[k])
            requests.extend(help_requests(view.positions[k], theirs, r, s.escape))
        answer = None
        if requests:
            reqs = np.array(requests)
            if len(own):     # busy: only a request it can take on while keeping its own
                ok = np.array([bool((np.hypot(*(own - q).T) <= r).all()) for q in reqs])
                reqs = reqs[ok]
            free_xy = np.array(free).reshape(-1, 2)
            for q in sorted(reqs.tolist(), key=lambda q: math.hypot(q[0] - me.x, q[1] - me.y)):
                mine = math.hypot(q[0] - me.x, q[1] - me.y)
                if len(own) or not len(free_xy) or np.hypot(*(free_xy - q).T).min() >= mine:
                    answer = np.array(q)
                    break
        if len(own):
            lost.xy, lost.stamp = tuple(own.mean(axis=0)), now
            pts = own if answer is None else np.vstack([own, answer[None]])
            goal = weighted_centre(here, pts, r)
            plan.reason = (f'tracking {len(own)} own target(s)'
                           + (' and answering a help request' if answer is not None else ''))
        elif answer is not None:
            goal = (float(answer[0]), float(answer[1]))
            plan.reason = 'answering the nearest help request'
        elif lost.xy is not None and now - lost.stamp <= s.search:
            goal = lost.xy
            plan.reason = 'searching where the last target was lost'
        else:
            goal, plan.reason = planner.explore_goal(me, 'no target, no help request')
            plan.exploring = True
        plan.goal = planner.goal_pose(me, goal)
        return plan


STRATEGY = KollingCarpin
