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
A-CMOMMT (Parker, Autonomous Robots 12, 2002): local force vectors, a classic baseline.

A robot is pulled by the targets it knows within the predictive range do4 and pushed by the
teammates it hears within dr2; it moves along the resultant. Force magnitudes (positive =
attraction, negative = repulsion) are Parker's piecewise-linear profiles:

target at distance d::

    f(d) = -1                          d <= do1     (too close: back off)
           (d - do1) / (do2 - do1)     do1 < d <= do2
           1                           do2 < d <= do3  (do3 = sensing range)
           (do4 - d) / (do4 - do3)     do3 < d <= do4  (do4 = predictive range)
           0                           d > do4

teammate at distance d::

    g(d) = -1                          d <= dr1
           (d - dr2) / (dr2 - dr1)     dr1 < d <= dr2  (from -1 up to 0)
           0                           d > dr2

Targets that teammates already observe are weighted down. Published variants differ here;
ours (``weighting``):

- ``inverse`` (default): w = 1 / (1 + n), n = how many *other* robots in radio range report
  the target (Parker's "weight down by the number of other robots observing it");
- ``fixed``: w = ``observed_weight`` (0..1) as soon as n >= 1, else 1 (Parker's binary
  variant);
- ``none``: w = 1 for every target (no cooperation through the targets, only the robot
  repulsion).

The resultant F = sum_k w_k f(d_k) e_k + robot_weight * sum_j g(d_j) e_j (e = unit vector
from the robot to the target / teammate). The goal is the robot's position plus
``step * min(1, |F|)`` metres along F, clamped into the bounds: a full step when the pull is
at least one target's worth, shorter near a balance. No force at all (nothing within do4 or
dr2) is reported as such, and the strategy (:class:`Acmommt`) falls back to exploration.
Its parameters are the fields of :class:`AcmommtConfig`, flat planner parameters
``acmommt_<field>``. Pure numpy.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Optional, Sequence

import numpy as np

from region_tracking.core.params import param
from region_tracking.core.strategy.base import Context, Plan, Strategy

WEIGHTINGS = ('inverse', 'fixed', 'none')
#: Below this resultant magnitude the robot is at a balance of forces and stays.
BALANCE = 1e-3


@dataclass(frozen=True)
class AcmommtConfig:
    """Ranges (m), weights and the goal step of A-CMOMMT (defaults for an 8 m sensor)."""

    do1: float = param(1.0, 'acmommt: targets nearer than this repel the robot.', unit='m',
                       low=0.0, high=1000.0)
    do2: float = param(4.0, 'acmommt: target attraction rises linearly from do1 to 1 at do2.',
                       unit='m', low=0.0, high=1000.0, low_open=True)
    do3: float = param(8.0, 'acmommt: full attraction up to do3 (the sensing range).',
                       unit='m', low=0.0, high=1000.0, low_open=True)
    do4: float = param(16.0, 'acmommt: attraction falls to 0 at do4 (the predictive range).',
                       unit='m', low=0.0, high=1000.0, low_open=True)
    dr1: float = param(4.0, 'acmommt: teammates nearer than this repel with full force.',
                       unit='m', low=0.0, high=1000.0)
    dr2: float = param(12.0, 'acmommt: teammate repulsion falls to 0 at dr2.', unit='m',
                       low=0.0, high=1000.0, low_open=True)
    robot_weight: float = param(1.0, 'acmommt: weight of the teammate repulsion.', low=0.0,
                                high=1000.0)
    weighting: str = param('inverse', 'acmommt: weight of a target teammates observe: inverse '
                           '(1 / (1 + observers)), fixed (acmommt_observed_weight) or none.',
                           choices=WEIGHTINGS)
    observed_weight: float = param(0.5, 'acmommt: weight of an observed target with weighting '
                                   'fixed.', low=0.0, high=1.0)
    step: float = param(5.0, 'acmommt: goal distance along the resultant force (scaled by '
                        'min(1, |F|)).', unit='m', low=0.0, high=1000.0, low_open=True)

    def validate(self) -> None:
        """Raise ValueError unless 0 <= do1 < do2 <= do3 < do4, 0 <= dr1 < dr2, weights ok."""
        values = (self.do1, self.do2, self.do3, self.do4, self.dr1, self.dr2,
                  self.robot_weight, self.observed_weight, self.step)
        if not all(isinstance(v, (int, float)) and math.isfinite(v) for v in values):
            raise ValueError(f'A-CMOMMT ranges and weights must be finite numbers, got {values}')
        if not 0.0 <= self.do1 < self.do2 <= self.do3 < self.do4:
            raise ValueError('A-CMOMMT target ranges must satisfy 0 <= do1 < do2 <= do3 < do4, '
                             f'got {self.do1}, {self.do2}, {self.do3}, {self.do4}')
        if not 0.0 <= self.dr1 < self.dr2:
            raise ValueError(f'A-CMOMMT robot ranges must satisfy 0 <= dr1 < dr2, '
                             f'got {self.dr1}, {self.dr2}')
        if self.robot_weight < 0.0:
            raise ValueError(f'robot_weight must be >= 0, got {self.robot_weight}')
        if not 0.0 <= self.observed_weight <= 1.0:
            raise ValueError(f'observed_weight must be in [0, 1], got {self.observed_weight}')
        if self.weighting not in WEIGHTINGS:
            raise ValueError(f'weighting must be one of {list(WEIGHTINGS)}, '
                             f'got {self.weighting!r}')
        if self.step <= 0.0:
            raise ValueError(f'step must be > 0, got {self.step}')


def target_force(distance: np.ndarray, config: AcmommtConfig) -> np.ndarray:
    """Return Parker's target force magnitude f(d) (positive = towards the target)."""
    d = np.asarray(distance, dtype=float)
    c = config
    rising = (d - c.do1) / (c.do2 - c.do1)
    falling = (c.do4 - d) / (c.do4 - c.do3)
    return np.select([d <= c.do1, d <= c.do2, d <= c.do3, d <= c.do4],
                     [-1.0, rising, 1.0, falling], 0.0)


def robot_force(distance: np.ndarray, config: AcmommtConfig) -> np.ndarray:
    """Return Parker's robot force magnitude g(d) (negative = away from the teammate)."""
    d = np.asarray(distance, dtype=float)
    c = config
    return np.select([d <= c.dr1, d <= c.dr2], [-1.0, (d - c.dr2) / (c.dr2 - c.dr1)], 0.0)


def observer_counts(targets_xy: np.ndarray, teammates_targets: Sequence[np.ndarray],
                    radius: float) -> np.ndarray:
    """
    Return, for each target, how many teammates report a target within radius of it.

    teammates_targets holds one (N_j, 2) array per *other* robot (never this robot's own).
    """
    pts = np.asarray(targets_xy, dtype=float).reshape(-1, 2)
    counts = np.zeros(len(pts), dtype=int)
    r2 = max(float(radius), 1e-6) ** 2
    for reported in teammates_targets:
        rep = np.asarray(reported, dtype=float).reshape(-1, 2)
        if len(rep) == 0 or len(pts) == 0:
            continue
        d2 = ((pts[:, None, :] - rep[None, :, :]) ** 2).sum(axis=2)
        counts += (d2 <= r2).any(axis=1)
    return counts


def target_weights(counts: np.ndarray, config: AcmommtConfig) -> np.ndarray:
    """Return the weight of each target from its count of other observers (see module)."""
    n = np.asarray(counts, dtype=float)
    if config.weighting == 'inverse':
        return 1.0 / (1.0 + n)
    if config.weighting == 'fixed':
        return np.where(n >= 1.0, config.observed_weight, 1.0)
    return np.ones_like(n)


def resultant(robot_xy: Sequence[float], targets_xy: np.ndarray, weights: np.ndarray,
              others_xy: np.ndarray, config: AcmommtConfig) -> tuple[np.ndarray, int]:
    """
    Return (F, contributors): the resultant force on the robot and how many bodies exerted it.

    targets_xy (N, 2) with weights (N,); others_xy (K, 2) are the teammates' positions (not
    this robot). A body exactly at the robot's position has no direction and is skipped.
    """
    me = np.asarray(robot_xy, dtype=float).reshape(2)
    force = np.zeros(2)
    contributors = 0
    pts = np.asarray(targets_xy, dtype=float).reshape(-1, 2)
    if len(pts):
        delta = pts - me
        dist = np.hypot(delta[:, 0], delta[:, 1])
        near = (dist <= config.do4) & (dist > 1e-9)
        if near.any():
            mag = np.asarray(weights, dtype=float).reshape(-1)[near] * target_force(
                dist[near], config)
            force += (mag[:, None] * delta[near] / dist[near][:, None]).sum(axis=0)
            contributors += int(near.sum())
    others = np.asarray(others_xy, dtype=float).reshape(-1, 2)
    if len(others) and config.robot_weight > 0.0:
        delta = others - me
        dist = np.hypot(delta[:, 0], delta[:, 1])
        near = (dist <= config.dr2) & (dist > 1e-9)
        if near.any():
            mag = config.robot_weight * robot_force(dist[near], config)
            force += (mag[:, None] * delta[near] / dist[near][:, None]).sum(axis=0)
            contributors += int(near.sum())
    return force, contributors


def goal_from_force(robot_xy: Sequence[float], force: np.ndarray, config: AcmommtConfig,
                    bounds: Optional[Sequence[float]] = None) -> tuple[float, float]:
    """Return robot + step * min(1, |F|) along F, clamped into bounds; F ~ 0 gives robot."""
    x, y = (float(v) for v in robot_xy)
    magnitude = float(np.hypot(force[0], force[1]))
    if magnitude > BALANCE and math.isfinite(magnitude):
        length = config.step * min(1.0, magnitude)
        x += length * float(force[0]) / magnitude
        y += length * float(force[1]) / magnitude
    if bounds is not None:
        xmin, ymin, xmax, ymax = bounds
        x, y = min(max(x, xmin), xmax), min(max(y, ymin), ymax)
    return x, y


class Acmommt(Strategy):
    """Drive along the resultant of target attraction and teammate repulsion."""

    name = 'acmommt'
    summary = 'A-CMOMMT force law (Parker 2002)'
    label = 'A-CMOMMT'
    Config = AcmommtConfig
    prefix = 'acmommt_'

    def plan(self, ctx: Context) -> Plan:
        """Return the robot's position plus a step along the resultant force (or explore)."""
        planner, scoped, view, me, now = ctx.planner, ctx.team, ctx.view, ctx.me, ctx.now
        cfg = self.settings
        others = [n for n in view.names if n != view.self_name]
        counts = observer_counts(view.targets_xy, [scoped.targets_of(n, now) for n in others],
                                 max(planner.config.merge_radius, 1e-3))
        weights = target_weights(counts, cfg)
        others_xy = np.delete(view.positions, view.self_index, axis=0)
        force, contributors = resultant((me.x, me.y), view.targets_xy, weights, others_xy,
                                        cfg)
        plan = Plan(goal=me, strategy=self.name, reason='', robots=len(view.names),
                    targets=len(view.targets_xy))
        if contributors == 0:
            goal, plan.reason = planner.explore_goal(
                me, 'no target within do4, no teammate within dr2')
            plan.exploring = True
        else:
            goal = goal_from_force((me.x, me.y), force, cfg, planner.grid.bounds)
            plan.reason = (f'resultant |F| = {float(np.hypot(*force)):.2f} of '
                           f'{contributors} bodies')
        plan.goal = planner.goal_pose(me, goal)
        return plan


STRATEGY = Acmommt
