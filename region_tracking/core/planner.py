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
The Region-based planner (paper Section 3): team picture in, one goal out.

:class:`RegionPlanner.plan` takes what a robot knows about its team (a
:class:`~region_tracking.core.team.TeamState` holding the robot itself under its own name),
keeps the robots in radio range with a fresh pose and their merged targets, builds the robot
and target densities (Eqs. 2-9), the urgency (Eq. 10, regularised) and this robot's utility
(Eq. 11), and applies the configured strategy:

=================  ====================================================================
strategy           goal
=================  ====================================================================
global_max         peak of the utility (Eq. 13)
local_gradient     end of a hill climb on the utility from the robot's cell, at most
                   gradient_horizon metres; on a flat (zero) utility, a step of
                   gradient_horizon towards the utility peak; at a local maximum, stay
cog_following      centre of the targets this robot itself reports (no communication)
acmommt            A-CMOMMT force law (Parker 2002), see core/acmommt.py
region_plus        Global Max with teammates' goals, lost-target memory and an
                   exploration prior (each switchable), see core/strategies_plus.py
=================  ====================================================================

Nothing to track (no target known to global_max / local_gradient, none in view for
cog_following): the robot explores along a closed patrol tour over the bounds (lattice of
explore_spacing metres): the goal is the tour waypoint after the one nearest the robot (a
step of at most gradient_horizon towards it for local_gradient), so it keeps sweeping.
The goal is always finite and inside the bounds; the same inputs give the same goal.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields, replace
import math
from typing import Optional

import numpy as np

from region_tracking.core import acmommt, strategies, strategies_plus
from region_tracking.core.density import density, POINT_MODELS, Region, REGION_MODELS
from region_tracking.core.geometry import Pose2D
from region_tracking.core.grid import Grid
from region_tracking.core.params import param, validate as validate_params
from region_tracking.core.team import TeamState, TeamView
from region_tracking.core.urgency import urgency, utility

STRATEGIES = ('global_max', 'local_gradient', 'acmommt', 'region_plus', 'cog_following')
#: Largest grid the planner accepts (cells), so a typo in bounds cannot exhaust memory.
MAX_CELLS = 25_000_000


@dataclass
class PlannerConfig:
    """Every planner parameter, with its default (the node's parameters of the same name)."""

    strategy: str = param('global_max', 'Motion strategy (the registry in '
                          'region_tracking/core/strategy/ lists and describes them). The '
                          'sim-only oracle is refused.', choices=STRATEGIES)
    robot_model: str = param('gaussian', 'Robot position model: delta (Eq. 2) or gaussian '
                             '(Eq. 3, from the pose covariance).', choices=POINT_MODELS)
    target_model: str = param('gaussian', 'Target position model: delta (Eq. 4) or gaussian '
                              '(Eq. 5, sigma = target_sigma).', choices=POINT_MODELS)
    region_model: str = param('gaussian', 'Region boundary: binary disk of region_radius '
                              '(Eq. 6) or gaussian N(0, region_sigma^2 I) (Eq. 7).',
                              choices=REGION_MODELS)
    region_radius: float = param(8.0, 'Radius r of the binary region (>= grid_resolution).',
                                 unit='m', low=0.0, high=1000.0, low_open=True)
    region_sigma: float = param(4.0, 'Sigma of the Gaussian region.', unit='m', low=0.1,
                                high=1000.0)
    target_sigma: float = param(0.5, 'Position sigma of every target in the Gaussian target '
                                'model.', unit='m', low=0.0, high=100.0)
    robot_sigma: float = param(0.5, 'Robot position sigma used when a pose carries no usable '
                               'covariance.', unit='m', low=0.0, high=100.0)
    grid_resolution: float = param(1.0, 'Grid cell size.', unit='m', low=0.01, high=100.0)
    bounds: tuple = param((0.0, 0.0, 50.0, 50.0), 'Environment bounds [xmin, ymin, xmax, ymax] '
                          'in the map frame (floats; at most MAX_CELLS grid cells).', unit='m',
                          low=-1e6, high=1e6, length=4)
    comm_range: float = param(-1.0, 'Radio range: teammates farther than this from the robot '
                              'are ignored; -1 = unlimited.', unit='m', low=1.0, high=1e5,
                              special=(-1.0,))
    peer_timeout: float = param(3.0, 'A teammate (or own pose) not heard from for this long is '
                                'forgotten.', unit='s', low=0.1, high=600.0)
    merge_radius: float = param(1.0, 'Targets reported by different robots closer than this '
                                'count once.', unit='m', low=0.0, high=50.0)
    cost_scale: float = param(10.0, 'Travel cost scale: c_r(d) = 1 + d / cost_scale.', unit='m',
                              low=0.1, high=1e4)
    regularisation: float = param(0.05, 'Urgency regularisation: u = Dt / (Dr + regularisation '
                                  '* R(0)).', low=1e-4, high=100.0)
    gradient_horizon: float = param(5.0, 'Longest local_gradient climb (and explore step) '
                                    '(>= grid_resolution).', unit='m', low=0.0, high=1000.0,
                                    low_open=True)
    gaussian_cutoff: float = param(5.0, 'Gaussian stamps are truncated at this many sigmas.',
                                   low=2.0, high=10.0)
    explore_spacing: float = param(10.0, 'Lattice spacing of the patrol tour followed when '
                                   'there is nothing to track.', unit='m', low=0.5,
                                   high=1000.0)
    # acmommt (core/acmommt.py): Parker's ranges (m), weights and goal step.
    acmommt_do1: float = 1.0
    acmommt_do2: float = 4.0
    acmommt_do3: float = 8.0
    acmommt_do4: float = 16.0
    acmommt_dr1: float = 4.0
    acmommt_dr2: float = 12.0
    acmommt_robot_weight: float = 1.0
    acmommt_weighting: str = 'inverse'    # inverse | fixed | none
    acmommt_observed_weight: float = 0.5
    acmommt_step: float = 5.0
    # region_plus (core/strategies_plus.py): ablation switches and their parameters.
    plus_goals: bool = True
    plus_memory: bool = True
    plus_prior: bool = True
    sensing_range: float = 8.0            # m
    target_speed: float = 0.5             # m/s
    memory_horizon: float = 30.0          # s
    prior_weight: float = 0.02            # fraction of R(0)
    prior_tau: float = 30.0               # s

    def validate(self) -> None:
        """Raise ValueError with a clear reason when a value is unusable."""
        validate_params(self)      # each field's own range or choices (its param(...))
        grid = Grid.from_bounds(self.bounds, self.grid_resolution)
        if grid.nx * grid.ny > MAX_CELLS:
            raise ValueError(f'bounds {list(self.bounds)} at {self.grid_resolution} m make '
                             f'{grid.nx * grid.ny} cells, more than {MAX_CELLS}')
        if self.region_radius < self.grid_resolution:
            raise ValueError(f'region_radius ({self.region_radius} m) must be at least '
                             f'grid_resolution ({self.grid_resolution} m)')
        if self.gradient_horizon < self.grid_resolution:
            raise ValueError(f'gradient_horizon ({self.gradient_horizon} m) must be at least '
                             f'grid_resolution ({self.grid_resolution} m)')
        self.acmommt_config().validate()
        self.plus_config().validate()

    def acmommt_config(self) -> acmommt.AcmommtConfig:
        """Return the acmommt_* fields as an AcmommtConfig."""
        return acmommt.AcmommtConfig(
            self.acmommt_do1, self.acmommt_do2, self.acmommt_do3, self.acmommt_do4,
            self.acmommt_dr1, self.acmommt_dr2, self.acmommt_robot_weight,
            self.acmommt_weighting, self.acmommt_observed_weight, self.acmommt_step)

    def plus_config(self) -> strategies_plus.PlusConfig:
        """Return the region_plus fields as a PlusConfig."""
        return strategies_plus.PlusConfig(
            self.plus_goals, self.plus_memory, self.plus_prior, self.sensing_range,
            self.target_speed, self.memory_horizon, self.prior_weight, self.prior_tau)

    def with_changes(self, **changes) -> 'PlannerConfig':
        """Return a validated copy with some fields changed."""
        known = {f.name for f in fields(self)}
        unknown = set(changes) - known
        if unknown:
            raise ValueError(f'unknown planner parameter(s): {sorted(unknown)}')
        config = replace(self, **changes)
        config.validate()
        return config


@dataclass
class Plan:
    """One planning result: the goal and why, plus the fields it came from."""

    goal: Pose2D                          # always finite, inside bounds
    strategy: str
    reason: str                           # why this goal
    urgency: Optional[np.ndarray] = None  # (ny, nx), None for cog_following
    utility: Optional[np.ndarray] = None  # (ny, nx), None for cog_following
    exploring: bool = False               # True when there was nothing to track
    robots: int = 0                       # robots taken into account (self included)
    targets: int = 0                      # targets taken into account (after merging)
    robot_density: Optional[np.ndarray] = field(default=None, repr=False)
    target_density: Optional[np.ndarray] = field(default=None, repr=False)


class RegionPlanner:
    """The Region-based Approach for one robot: densities, urgency, utility, strategy."""

    def __init__(self, config: PlannerConfig) -> None:
        """Validate config and prepare the grid and region model."""
        config.validate()
        self.config = config
        self.grid = Grid.from_bounds(config.bounds, config.grid_resolution)
        self.region = Region(config.region_model, float(config.region_radius),
                             float(config.region_sigma))
        self.tour = strategies.patrol_tour(self.grid, float(config.explore_spacing))
        #: region_plus memory, one per robot planned for (a planner may serve several).
        self.plus_memory: dict[str, strategies_plus.PlusMemory] = {}

    # Fields --------------------------------------------------------------------------------
    def robot_density(self, view: TeamView) -> np.ndarray:
        """Return Dr for the robots of view (Eq. 2 or 3, convolved with R by Eq. 8)."""
        covs = None
        if self.config.robot_model == 'gaussian':
            default = np.eye(2) * self.config.robot_sigma ** 2
            covs = np.array([default if c is None else c for c in view.covariances])
        return density(self.grid, view.positions, self.region, covs,
                       self.config.gaussian_cutoff)

    def target_density(self, targets_xy: np.ndarray) -> np.ndarray:
        """Return Dt for targets (Eq. 4 or 5, convolved with R by Eq. 9)."""
        covs = None
        if self.config.target_model == 'gaussian':
            covs = np.eye(2) * self.config.target_sigma ** 2
        return density(self.grid, targets_xy, self.region, covs, self.config.gaussian_cutoff)

    def urgency(self, view: TeamView) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return (u, Dr, Dt) for view."""
        d_r = self.robot_density(view)
        d_t = self.target_density(view.targets_xy)
        return urgency(d_t, d_r, self.region.peak(), self.config.regularisation), d_r, d_t

    # Planning ------------------------------------------------------------------------------
    def plan(self, self_name: str, team: TeamState, now: float) -> Plan:
        """
        Return the goal of robot self_name at time now.

        comm_range, peer_timeout, merge_radius and bounds are those of this planner's config,
        applied relative to self_name's pose at now (team is not modified): teammates and
        targets outside the bounds are left out; self_name may be outside (its goal is
        clamped into the bounds). Raises LookupError when self_name has no fresh pose in
        team: there is nothing to plan from.
        """
        scoped = TeamState(self.config.peer_timeout, self.config.merge_radius,
                           self.config.comm_range, bounds=self.config.bounds)
        scoped.entries = team.entries
        view = scoped.view(self_name, now)
        me = team.entries[self_name].pose
        strategy = self.config.strategy
        if strategy == 'cog_following':
            return self._cog(view, me)
        if strategy == 'acmommt':
            return self._acmommt(scoped, view, me, now)
        if strategy == 'region_plus':
            return self._region_plus(view, me, now)
        u, d_r, d_t = self.urgency(view)
        big_u = utility(u, self.grid, me.x, me.y, self.config.cost_scale)
        plan = Plan(goal=me, strategy=strategy, reason='', urgency=u, utility=big_u,
                    robots=len(view.names), targets=len(view.targets_xy),
                    robot_density=d_r, target_density=d_t)
        peak = strategies.global_max(big_u)
        if len(view.targets_xy) == 0 or not big_u[peak] > 0.0:
            goal, plan.reason = self._explore(me, 'no targets known')
            plan.exploring = True
            if strategy == 'local_gradient':
                goal = strategies.limit_step((me.x, me.y), goal, self.config.gradient_horizon)
        elif strategy == 'global_max':
            goal = self.grid.centre(*peak)
            plan.reason = 'peak of utility'
        else:
            goal, plan.reason = self._local_gradient(big_u, me, peak)
        plan.goal = self._pose(me, goal)
        return plan

    def _local_gradient(self, big_u: np.ndarray, me: Pose2D, peak: tuple) -> tuple:
        start = self.grid.cell_of(me.x, me.y)
        steps = max(1, int(round(self.config.gradient_horizon / self.grid.resolution)))
        end = strategies.hill_climb(big_u, start, steps)
        if end != start:
            return self.grid.centre(*end), 'hill climb on utility'
        if big_u[start] > 0.0:
            return self.grid.clamp(me.x, me.y), 'at a local maximum of utility: staying'
        goal = strategies.limit_step((me.x, me.y), self.grid.centre(*peak),
                                     self.config.gradient_horizon)
        return self.grid.clamp(*goal), 'no utility here: stepping towards the utility peak'

    def _cog(self, view: TeamView, me: Pose2D) -> Plan:
        own = view.own_targets_xy
        if len(own):
            goal = self.grid.clamp(*strategies.centre_of_targets(own))
            return Plan(self._pose(me, goal), 'cog_following',
                        f'centre of {len(own)} own target(s)', robots=1, targets=len(own))
        goal, reason = self._explore(me, 'no target in view')
        return Plan(self._pose(me, goal), 'cog_following', reason, exploring=True,
                    robots=1, targets=0)

    def _explore(self, me: Pose2D, why: str) -> tuple:
        index, goal = strategies.patrol_goal(self.tour, me.x, me.y)
        return goal, f'{why}: exploring, patrol waypoint {index + 1} of {len(self.tour)}'

    def _acmommt(self, scoped: TeamState, view: TeamView, me: Pose2D, now: float) -> Plan:
        cfg = self.config.acmommt_config()
        others = [n for n in view.names if n != view.self_name]
        counts = acmommt.observer_counts(view.targets_xy,
                                         [scoped.targets_of(n, now) for n in others],
                                         max(self.config.merge_radius, 1e-3))
        weights = acmommt.target_weights(counts, cfg)
        others_xy = np.delete(view.positions, view.self_index, axis=0)
        force, contributors = acmommt.resultant((me.x, me.y), view.targets_xy, weights,
                                                others_xy, cfg)
        plan = Plan(goal=me, strategy='acmommt', reason='', robots=len(view.names),
                    targets=len(view.targets_xy))
        if contributors == 0:
            goal, plan.reason = self._explore(me, 'no target within do4, no teammate within dr2')
            plan.exploring = True
        else:
            goal = acmommt.goal_from_force((me.x, me.y), force, cfg, self.grid.bounds)
            plan.reason = (f'resultant |F| = {float(np.hypot(*force)):.2f} of '
                           f'{contributors} bodies')
        plan.goal = self._pose(me, goal)
        return plan

    def _region_plus(self, view: TeamView, me: Pose2D, now: float) -> Plan:
        cfg, plus = self.config, self.config.plus_config()
        memory = self.plus_memory.setdefault(view.self_name, strategies_plus.PlusMemory())
        d_t = self.target_density(view.targets_xy)
        lost = 0
        if plus.memory:
            lost_xy, lost_age = strategies_plus.update_memory(
                memory, view.targets_xy, view.positions, view.names, now, plus,
                max(cfg.merge_radius, self.grid.resolution))
            lost = len(lost_xy)
            d_t = d_t + strategies_plus.lost_density(self.grid, self.region, lost_xy, lost_age,
                                                     plus, cfg.target_sigma,
                                                     cfg.gaussian_cutoff)
        if plus.prior:
            d_t = d_t + strategies_plus.prior_density(memory, self.grid, self.region,
                                                      view.positions, now, plus)
        d_r = self.robot_density(view)
        u = urgency(d_t, d_r, self.region.peak(), cfg.regularisation)
        big_u = utility(u, self.grid, me.x, me.y, cfg.cost_scale)
        plan = Plan(goal=me, strategy='region_plus', reason='', robots=len(view.names),
                    targets=len(view.targets_xy), robot_density=d_r, target_density=d_t)
        if not float(d_t.max()) > 0.0:
            goal, plan.reason = self._explore(me, 'no targets known')
            plan.exploring = True
        else:
            if plus.goals:
                fields_, at = strategies_plus.robot_fields(self.grid, self.region, view,
                                                           cfg.robot_model, cfg.robot_sigma,
                                                           cfg.gaussian_cutoff)
                goal, u, big_u = strategies_plus.place_team(
                    self.grid, d_t, fields_, at, view.positions, view.self_index,
                    self.region.peak(), cfg.regularisation, cfg.cost_scale)
                plan.reason = f'own place in the team placement ({lost} lost target(s) kept)'
            else:
                goal = self.grid.centre(*strategies.global_max(big_u))
                plan.reason = f'peak of utility ({lost} lost target(s) kept)'
            if len(view.targets_xy) == 0 and lost == 0:
                plan.exploring = True
                plan.reason = 'no target known: exploring unseen space; ' + plan.reason
        plan.urgency, plan.utility = u, big_u
        plan.goal = self._pose(me, goal)
        return plan

    def _pose(self, me: Pose2D, goal: tuple) -> Pose2D:
        x, y = self.grid.clamp(*goal)
        dx, dy = x - me.x, y - me.y
        yaw = math.atan2(dy, dx) if math.hypot(dx, dy) > 1e-6 else me.yaw
        return Pose2D(x, y, yaw)
