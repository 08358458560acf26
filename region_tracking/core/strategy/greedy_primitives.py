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
Greedy assignment over motion primitives (a baseline).

Follows Sung, Budhiraja, Williams and Tokekar, "Distributed assignment with limited
communication for multi-robot multi-target tracking" (Autonomous Robots 44, 2020; their ROS 1
code: raaslab/multi-robot_task_allocation), the greedy algorithm: every robot has a few
motion primitives (stay, or drive ``greedy_duration`` s at ``greedy_robot_speed`` along one of
``greedy_headings`` headings), each primitive tracks the targets that will be within the
sensing range at its end (targets predicted at constant velocity), and the robots pick in
turn the robot-primitive pair that adds the most targets not yet tracked by the pairs picked
before (a maximum-coverage objective, submodular: within a factor 2 of the optimum).

Distributed as the paper's local variant runs it, without a message more: a robot runs the
greedy over the robots it hears (itself and its teammates in radio range, the same picture
they have of each other when all hear all) and drives to the end of its own primitive. Ties
between primitives (a target seen from several of them) go to the primitive whose end is
nearest the targets it tracks on average, then to the first one (stay first). A robot whose
every primitive adds nothing explores (the planner's patrol tour). With a map, a primitive
whose straight line crosses an occupied cell is not a choice.

Assumes: every robot has the same sensing range (``sensing_range``), speed and primitives.
Communicates: only team/pose and team/targets (velocities are estimated from consecutive
reports, core/tracks.py). Left out: the tracking-quality objective (the paper's second
objective, from each target's covariance; here the count of targets tracked), the
communication rounds themselves (each robot re-enacts the greedy instead of exchanging its
pick: the same result when all hear all, the paper's local algorithm's neighbourhoods
otherwise), and the max-min linear-program local algorithm.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import math
from typing import Optional

import numpy as np

from region_tracking.core.params import param
from region_tracking.core.sensing import sensing_range_field
from region_tracking.core.strategy.base import Context, Plan, Strategy
from region_tracking.core.tracks import match_velocities


@dataclass(frozen=True)
class GreedyConfig:
    """The parameters of greedy_primitives (flat names greedy_* and sensing_range)."""

    sensing_range: float = sensing_range_field()
    headings: int = param(8, 'greedy_primitives: headings of the drive primitives (and stay).',
                          low=1, high=64)
    duration: float = param(3.0, 'greedy_primitives: length of a primitive (targets are '
                            'counted at its end).', unit='s', low=0.1, high=60.0)
    robot_speed: float = param(1.0, 'greedy_primitives: top speed of every robot.',
                               unit='m/s', low=0.0, low_open=True, high=20.0)


@dataclass
class GreedyMemory:
    """The last reports one robot planned from (for the velocities)."""

    xy: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    v: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    stamp: np.ndarray = field(default_factory=lambda: np.zeros(0))


def primitives(robots_xy: np.ndarray, headings: int, length: float,
               bounds: tuple) -> np.ndarray:
    """Return (M, P, 2) primitive ends: stay, then ``headings`` drives of ``length`` m."""
    robots = np.asarray(robots_xy, dtype=float).reshape(-1, 2)
    angles = 2.0 * math.pi * np.arange(headings) / headings
    steps = np.concatenate([[[0.0, 0.0]],
                            length * np.column_stack([np.cos(angles), np.sin(angles)])])
    ends = robots[:, None, :] + steps[None, :, :]
    xmin, ymin, xmax, ymax = bounds
    ends[..., 0] = np.clip(ends[..., 0], xmin, xmax)
    ends[..., 1] = np.clip(ends[..., 1], ymin, ymax)
    return ends


def greedy_assign(ends: np.ndarray, allowed: np.ndarray, targets_xy: np.ndarray,
                  radius: float) -> np.ndarray:
    """
    Return each robot's primitive (M,) by the greedy: largest marginal gain first.

    ends (M, P, 2) and allowed (M, P) bool; a target counts once, for the first pair picked
    that covers it. Ties: the robot with the lower index; between primitives, the smaller
    mean distance to the targets it adds, then the lower index. A robot that can add
    nothing gets -1.
    """
    m_count, p_count = ends.shape[:2]
    pts = np.asarray(targets_xy, dtype=float).reshape(-1, 2)
    choice = np.full(m_count, -1)
    if len(pts) == 0:
        return choice
    d = np.hypot(ends[:, :, None, 0] - pts[None, None, :, 0],
                 ends[:, :, None, 1] - pts[None, None, :, 1])          # (M, P, N)
    covers = (d <= radius) & allowed[:, :, None]
    free = np.ones(len(pts), dtype=bool)
    todo = np.ones(m_count, dtype=bool)
    while todo.any():
        gain = (covers & free[None, None, :]).sum(axis=2)              # (M, P)
        gain[~todo] = -1
        best = int(gain.max())
        if best <= 0:
            break
        m = int(np.flatnonzero((gain == best).any(axis=1))[0])
        tied = np.flatnonzero(gain[m] == best)
        spread = [float(d[m, p][covers[m, p] & free].mean()) for p in tied]
        p = int(tied[int(np.argmin(spread))])
        choice[m] = p
        todo[m] = False
        free &= ~covers[m, p]
    return choice


class GreedyPrimitives(Strategy):
    """Greedy assignment of motion primitives over the robots in radio range (Sung 2020)."""

    name = 'greedy_primitives'
    summary = 'greedy assignment over motion primitives (Sung et al. 2020)'
    label = 'Greedy primitives'
    marker = 'v'
    Config = GreedyConfig
    prefix = 'greedy_'
    unprefixed = ('sensing_range',)

    def __init__(self, settings: GreedyConfig) -> None:
        """Start with no tracks per robot planned for."""
        super().__init__(settings)
        self.memory: dict[str, GreedyMemory] = {}

    def plan(self, ctx: Context) -> Plan:
        """Return the end of the robot's own primitive in the greedy (or explore)."""
        planner, view, me, now = ctx.planner, ctx.view, ctx.me, ctx.now
        s = self.settings
        mem = self.memory.setdefault(view.self_name, GreedyMemory())
        current = np.asarray(view.targets_xy, dtype=float).reshape(-1, 2)
        if len(mem.stamp) and now < float(mem.stamp.max()):
            mem.xy, mem.v, mem.stamp = np.zeros((0, 2)), np.zeros((0, 2)), np.zeros(0)
        velocity, _ = match_velocities(current, mem.xy, mem.v, mem.stamp, now)
        mem.xy, mem.v, mem.stamp = current, velocity, np.full(len(current), now)
        predicted = current + s.duration * velocity
        ends = primitives(view.positions, s.headings, s.robot_speed * s.duration,
                          planner.grid.bounds)
        allowed = np.ones(ends.shape[:2], dtype=bool)
        space = planner.free_space
        if space is not None:
            starts = np.repeat(view.positions[:, None, :], ends.shape[1], axis=1)
            allowed = space.clear(starts.reshape(-1, 2), ends.reshape(-1, 2)).reshape(
                allowed.shape)
            allowed[:, 0] = True                 # staying is always possible
        choice = greedy_assign(ends, allowed, predicted, s.sensing_range)
        own: Optional[int] = int(choice[view.self_index])
        plan = Plan(goal=me, strategy=self.name, reason='', robots=len(view.names),
                    targets=len(current))
        if own is None or own < 0:
            goal, plan.reason = planner.explore_goal(me, 'no primitive adds a target')
            plan.exploring = True
        else:
            goal = tuple(float(c) for c in ends[view.self_index, own])
            plan.reason = (f'primitive {own} of the greedy over {len(view.names)} robot(s), '
                           f'{len(current)} target(s)')
        plan.goal = planner.goal_pose(me, goal)
        return plan


STRATEGY = GreedyPrimitives
