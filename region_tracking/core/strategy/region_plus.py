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
Region Plus: the Region-based Approach with three additions, each switchable (ablation).

Still distributed, without negotiation, and densities only: a robot uses exactly what Global
Max uses (teammates' poses and targets in radio range) plus its own memory of them.

``plus_goals`` (teammates' goals in the robot density). Global Max robots with the same
picture all see the same urgency peak and converge on it (in fig3 two of the three goals are
within 5 m of each other 60 % of the time). Goals are not broadcast, but a robot can
re-enact its teammates' choices, since they run the same rule on (nearly) the same picture:
in rounds, every robot not yet placed takes the peak of its own utility (Eq. 11) under the
robot density of all current positions plus the goals of the robots already placed; the
robot with the highest peak is placed there and its goal joins the robot density. The robot
stops at its own round and drives to its goal. Robots with the same picture compute the same
placement and stop converging on one peak, without a message more. (Moving a placed robot's
density from its position to its goal, and leaving a robot's own density out while it
chooses, were measured too and were worse: the robot then settles on its own targets like
COG Following.)

``plus_memory`` (recently lost targets). A target that drops out of the team's view (it
walked out of sensing range, or the teammate that saw it went out of radio range) stays in
the target density for ``plus_memory_horizon`` s, at its last position, as a Gaussian whose
sigma grows as ``plus_target_speed * age`` and whose mass fades linearly to 0 at the
horizon. It is forgotten when a target is seen again within its uncertainty (it was re-
found) or when the whole of its uncertainty disk lies inside the sensing range of a known
robot (the place is watched and it is not there), or when the robot that saw it last is no
longer in view (a teammate that left radio range is probably still watching it).

``plus_prior`` (exploration). A weak target density over space not seen lately: every cell
gets ``plus_prior_weight * R(0) * min(1, (now - last_seen) / plus_prior_tau)``, where
last_seen is the last time a known robot had the cell within ``sensing_range`` (never seen:
the full prior). With the default 0.02 a long unseen cell far from every robot is 50 times
less urgent than an unwatched target, and less urgent than a target the robot itself watches
(u ~ 1): it steers the robots that have nothing better to do towards space nobody has looked
at lately.

With all three off, Region Plus is Global Max exactly (same goal). Its parameters are the
fields of :class:`PlusConfig`, flat planner parameters ``plus_<field>`` (``sensing_range``
is the shared one of core/sensing.py). Pure numpy.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import math
from typing import Optional

import numpy as np

from region_tracking.core.density import density, Region
from region_tracking.core.grid import Grid
from region_tracking.core.params import param
from region_tracking.core.sensing import sensing_range_field
from region_tracking.core.strategy.base import Context, Plan, Strategy
from region_tracking.core.strategy.paper_fields import peak
from region_tracking.core.team import TeamView
from region_tracking.core.urgency import travel_cost, urgency, utility


@dataclass(frozen=True)
class PlusConfig:
    """Switches and parameters of Region Plus (see the module docstring; ranges in param())."""

    goals: bool = param(True, 'region_plus: count the (re-enacted) goals of teammates in the '
                        'robot density.')
    memory: bool = param(True, 'region_plus: keep recently lost targets, with growing '
                         'uncertainty.')
    prior: bool = param(True, 'region_plus: weak target prior over space not seen lately '
                        '(exploration).')
    sensing_range: float = sensing_range_field()
    target_speed: float = param(0.5, 'region_plus: growth rate of the sigma of a lost target.',
                                unit='m/s', low=0.0, high=50.0)
    memory_horizon: float = param(30.0, 'region_plus: a lost target is forgotten after this '
                                  'long.', unit='s', low=0.0, high=3600.0, low_open=True)
    prior_weight: float = param(0.02, 'region_plus: prior density of long-unseen space, '
                                'fraction of R(0).', low=0.0, high=10.0)
    prior_tau: float = param(30.0, 'region_plus: time for seen space to regain the full '
                             'prior.', unit='s', low=0.0, high=3600.0, low_open=True)


@dataclass
class PlusMemory:
    """What one robot remembers between plans: lost targets and when cells were last seen."""

    targets_xy: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    stamps: np.ndarray = field(default_factory=lambda: np.zeros(0))
    owners: list = field(default_factory=list)
    last_seen: Optional[np.ndarray] = None
    last_now: float = -math.inf


def _min_distance(points: np.ndarray, others: np.ndarray) -> np.ndarray:
    if len(others) == 0:
        return np.full(len(points), np.inf)
    d2 = ((points[:, None, :] - others[None, :, :]) ** 2).sum(axis=2)
    return np.sqrt(d2.min(axis=1))


def update_memory(memory: PlusMemory, targets_xy: np.ndarray, robots_xy: np.ndarray,
                  names: list, now: float, config: PlusConfig,
                  gate: float) -> tuple[np.ndarray, np.ndarray]:
    """
    Fold the targets in view now into memory; return the lost targets kept (xy, age).

    robots_xy and names are the robots in view. A target's observer is taken to be the robot
    in view nearest to it when last seen; a lost target is kept only while its observer is
    still in view (a teammate that left radio range is probably still watching its targets).
    gate (m) is added to the uncertainty radius when matching a remembered target with a
    target in view. Time going backwards (a clock reset) clears the memory.
    """
    if now < memory.last_now:
        memory.targets_xy, memory.stamps, memory.owners = np.zeros((0, 2)), np.zeros(0), []
        memory.last_seen = None
    memory.last_now = now
    current = np.asarray(targets_xy, dtype=float).reshape(-1, 2)
    robots = np.asarray(robots_xy, dtype=float).reshape(-1, 2)
    old, stamps = memory.targets_xy, memory.stamps
    age = now - stamps
    spread = config.target_speed * age
    keep = age <= config.memory_horizon
    keep &= _min_distance(old, current) > spread + gate
    keep &= ~(_min_distance(old, robots) + spread < config.sensing_range - gate)
    keep &= np.array([owner in names for owner in memory.owners], dtype=bool)
    lost_xy, lost_age = old[keep], age[keep]
    if len(current) and len(robots):
        d2 = ((current[:, None, :] - robots[None, :, :]) ** 2).sum(axis=2)
        owners = [names[i] for i in np.argmin(d2, axis=1)]
    else:
        owners = [''] * len(current)
    memory.owners = [o for o, k in zip(memory.owners, keep) if k] + owners
    memory.targets_xy = np.vstack([lost_xy, current])
    memory.stamps = np.concatenate([stamps[keep], np.full(len(current), float(now))])
    return lost_xy, lost_age


def lost_density(grid: Grid, region: Region, lost_xy: np.ndarray, lost_age: np.ndarray,
                 config: PlusConfig, target_sigma: float, cutoff: float) -> np.ndarray:
    """Return the density of remembered targets (growing sigma, fading mass)."""
    field_ = grid.zeros()
    for (x, y), age in zip(lost_xy, lost_age):
        weight = max(0.0, 1.0 - age / config.memory_horizon)
        if weight <= 0.0:
            continue
        sigma2 = target_sigma ** 2 + (config.target_speed * age) ** 2
        field_ += weight * density(grid, np.array([[x, y]]), region, np.eye(2) * sigma2, cutoff)
    return field_


def prior_density(memory: PlusMemory, grid: Grid, region: Region, robots_xy: np.ndarray,
                  now: float, config: PlusConfig) -> np.ndarray:
    """Mark the cells the known robots see now; return the prior over unseen space."""
    if memory.last_seen is None or memory.last_seen.shape != grid.shape:
        memory.last_seen = np.full(grid.shape, -math.inf)
    xs, ys = grid.xs(), grid.ys()
    r2 = config.sensing_range ** 2
    for x, y in np.asarray(robots_xy, dtype=float).reshape(-1, 2):
        seen = (ys[:, None] - y) ** 2 + (xs[None, :] - x) ** 2 <= r2
        memory.last_seen[seen] = now
    age = np.clip((now - memory.last_seen) / config.prior_tau, 0.0, 1.0)
    return config.prior_weight * region.peak() * age


def place_team(grid: Grid, target_field: np.ndarray, robot_fields: list, goal_fields,
               positions: np.ndarray, self_index: int, region_peak: float,
               regularisation: float, cost_scale: float,
               distances: Optional[list] = None):
    """
    Re-enact the team's placement (see ``goals``); return (goal, u, U) of robot self_index.

    robot_fields[k] is robot k's density at its position; goal_fields(k, xy) returns its
    density at xy. Ties between robots go to the lower index (the names are sorted).
    distances (optional, with a map): distances[k] is robot k's free-space path length to
    every cell (FreeSpace.geodesic_distance, inf where unreachable); its travel cost then uses
    it and unreachable cells have utility 0. Without: the straight line (Eq. 11).
    """
    placed = grid.zeros()
    unplaced = list(range(len(positions)))
    base = np.sum(robot_fields, axis=0)
    while True:
        best: Optional[tuple] = None
        u = urgency(target_field, base + placed, region_peak, regularisation)
        for k in unplaced:
            if distances is None:
                big_u = utility(u, grid, positions[k, 0], positions[k, 1], cost_scale)
            else:
                big_u = np.divide(u, travel_cost(distances[k], cost_scale))
                big_u[~np.isfinite(distances[k])] = 0.0
            cell = peak(big_u)
            value = float(big_u[cell])
            if best is None or value > best[2]:
                best = (k, cell, value, u, big_u)
        assert best is not None           # self_index is still unplaced
        k, cell, _, u, big_u = best
        goal = grid.centre(*cell)
        if k == self_index:
            return goal, u, big_u
        unplaced.remove(k)
        placed = placed + goal_fields(k, goal)


def robot_fields(grid: Grid, region: Region, view: TeamView, robot_model: str,
                 robot_sigma: float, cutoff: float):
    """Return (per-robot density fields at the positions, goal_fields(k, xy) function)."""
    covs: list[Optional[np.ndarray]] = []
    for cov in view.covariances:
        if robot_model != 'gaussian':
            covs.append(None)
        else:
            covs.append(np.eye(2) * robot_sigma ** 2 if cov is None else cov)

    def at(k: int, xy) -> np.ndarray:
        cov = covs[k]
        return density(grid, np.asarray(xy, dtype=float).reshape(1, 2), region,
                       None if cov is None else cov[None], cutoff)

    return [at(k, view.positions[k]) for k in range(len(view.positions))], at


class RegionPlus(Strategy):
    """See the module docstring; each idea switchable (plus_goals, plus_memory, plus_prior)."""

    name = 'region_plus'
    summary = ('Global Max with the teammates goals, lost-target memory, exploration prior')
    label = 'Region Plus'
    Config = PlusConfig
    prefix = 'plus_'
    unprefixed = ('sensing_range',)

    def __init__(self, settings: PlusConfig) -> None:
        """Start with an empty memory per robot planned for."""
        super().__init__(settings)
        self.memory: dict[str, PlusMemory] = {}

    def plan(self, ctx: Context) -> Plan:
        """Return the robot's place in the re-enacted team placement (or the utility peak)."""
        planner, view, me, now = ctx.planner, ctx.view, ctx.me, ctx.now
        cfg, settings, grid, region = planner.config, self.settings, planner.grid, planner.region
        memory = self.memory.setdefault(view.self_name, PlusMemory())
        d_t = planner.target_density(view.targets_xy)
        lost = 0
        if settings.memory:
            lost_xy, lost_age = update_memory(
                memory, view.targets_xy, view.positions, view.names, now, settings,
                max(cfg.merge_radius, grid.resolution))
            lost = len(lost_xy)
            d_t = d_t + lost_density(grid, region, lost_xy, lost_age, settings,
                                     cfg.target_sigma, cfg.gaussian_cutoff)
        if settings.prior:
            d_t = d_t + prior_density(memory, grid, region, view.positions, now, settings)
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
                fields_, at = robot_fields(grid, region, view, cfg.robot_model,
                                           cfg.robot_sigma, cfg.gaussian_cutoff)
                distances = None
                if planner.free_space is not None:   # with a map: path lengths, one each
                    distances = [planner.free_space.geodesic_distance(float(x), float(y))
                                 for x, y in view.positions]
                goal, u, big_u = place_team(
                    grid, d_t, fields_, at, view.positions, view.self_index,
                    region.peak(), cfg.regularisation, cfg.cost_scale, distances)
                plan.reason = f'own place in the team placement ({lost} lost target(s) kept)'
            else:
                goal = grid.centre(*peak(big_u))
                plan.reason = f'peak of utility ({lost} lost target(s) kept)'
            if len(view.targets_xy) == 0 and lost == 0:
                plan.exploring = True
                plan.reason = 'no target known: exploring unseen space; ' + plan.reason
        plan.urgency, plan.utility = u, big_u
        plan.goal = planner.goal_pose(me, goal)
        return plan


STRATEGY = RegionPlus
