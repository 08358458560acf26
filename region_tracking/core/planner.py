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
(Eq. 11), and applies the configured strategy, looked up in the strategy registry
(region_tracking/core/strategy/: one module per strategy, with its own parameters):

=================  ====================================================================
strategy           goal
=================  ====================================================================
global_max         peak of the utility (Eq. 13)
local_gradient     end of a hill climb on the utility from the robot's cell, at most
                   gradient_horizon metres; on a flat (zero) utility, a step of
                   gradient_horizon towards the utility peak; at a local maximum, stay
cog_following      centre of the targets this robot itself reports (no communication)
acmommt            A-CMOMMT force law (Parker 2002), see core/strategy/acmommt.py
region_plus        Global Max with teammates' goals, lost-target memory and an
                   exploration prior (each switchable), see core/strategy/region_plus.py
horizon_cover      own goal in this robot's plan of the whole team's coverage over the
                   next seconds, see core/strategy/horizon_cover.py
=================  ====================================================================

(The registry, region_tracking/core/strategy/__init__.py, is the list; this table is its
reading aid.)

Nothing to track (no target known to global_max / local_gradient, none in view for
cog_following): the robot explores along a closed patrol tour over the bounds (lattice of
explore_spacing metres, :func:`patrol_tour`): the goal is the tour waypoint after the one
nearest the robot (:func:`patrol_goal`; a step of at most gradient_horizon towards it for
local_gradient). As the robot moves the goal only ever advances along the tour, so an idle
robot sweeps the whole area and never stands still (nor dithers) for ever.
The goal is always finite and inside the bounds; the same inputs give the same goal.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace
import math
from typing import Optional

import numpy as np

from region_tracking.core import strategy as registry
from region_tracking.core.density import (density, load_signal, POINT_MODELS, Region,
                                          REGION_MODELS)
from region_tracking.core.geometry import Pose2D
from region_tracking.core.grid import FieldBuffers, Grid
from region_tracking.core.occupancy import FreeSpace, OccupancyMap
from region_tracking.core.params import param, validate as validate_params
from region_tracking.core.strategy import Context, Plan
from region_tracking.core.team import TeamState, TeamView
from region_tracking.core.urgency import travel_cost, urgency, utility

#: The planner's strategies, from the registry (region_tracking/core/strategy/__init__.py).
STRATEGIES = registry.NAMES
__all__ = ['MAX_CELLS', 'patrol_goal', 'patrol_tour', 'Plan', 'PlannerConfig', 'RegionPlanner',
           'STRATEGIES']
#: Largest grid the planner accepts (cells), so a typo in bounds cannot exhaust memory.
MAX_CELLS = 25_000_000


@dataclass
@registry.with_parameters
class PlannerConfig:
    """
    Every planner parameter, with its default (the node's parameters of the same name).

    The strategies' own parameters (acmommt_*, plus_*, ...) are added after these fields by
    @registry.with_parameters, from each strategy's Config (region_tracking/core/strategy/).
    """

    strategy: str = param(registry.DEFAULT, 'Motion strategy (the registry in '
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
    gaussian_cutoff: float = param(5.0, 'Gaussian stamps are truncated at this many sigmas.',
                                   low=2.0, high=10.0)
    explore_spacing: float = param(10.0, 'Lattice spacing of the patrol tour followed when '
                                   'there is nothing to track.', unit='m', low=0.5,
                                   high=1000.0)
    line_of_sight: bool = param(False, 'With a map (set_map; the node subscribes to map): the '
                                'robot and target regions count only the cells in line of '
                                'sight (the walls cut the disc or Gaussian of Eqs. 6-7). Off: '
                                "the paper's regions. Without a map it has no effect.")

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
        for strategy_class in registry.REGISTRY.values():
            strategy_class.validate_settings(self)

    def settings(self, strategy: Optional[str] = None):
        """Return the Config of strategy (default: the configured one) from the flat fields."""
        return registry.get(strategy or self.strategy).settings_from(self)

    def with_changes(self, **changes) -> 'PlannerConfig':
        """Return a validated copy with some fields changed."""
        known = {f.name for f in fields(self)}
        unknown = set(changes) - known
        if unknown:
            raise ValueError(f'unknown planner parameter(s): {sorted(unknown)}')
        config = replace(self, **changes)
        config.validate()
        return config


def patrol_tour(grid: Grid, spacing: float) -> np.ndarray:
    """
    Return the (N, 2) waypoints of a closed tour over the bounds, about spacing m apart.

    The lattice has an even number of rows (>= 2) and >= 2 columns; the tour runs the rows
    as a serpentine from the top row down over columns 1.., then back up column 0, and
    closes on its start: every lattice point once, consecutive points adjacent.
    """
    width, height = grid.xmax - grid.xmin, grid.ymax - grid.ymin
    cols = max(2, int(round(width / spacing)))
    rows = max(2, int(round(height / spacing)))
    rows += rows % 2
    xs = grid.xmin + (np.arange(cols) + 0.5) * width / cols
    ys = grid.ymin + (np.arange(rows) + 0.5) * height / rows
    tour: list[tuple[float, float]] = []
    for k, row in enumerate(range(rows - 1, -1, -1)):
        columns = range(1, cols) if k % 2 == 0 else range(cols - 1, 0, -1)
        tour.extend((xs[c], ys[row]) for c in columns)
    tour.extend((xs[0], ys[row]) for row in range(rows))
    return np.array(tour, dtype=float)


def patrol_goal(tour: np.ndarray, x: float, y: float) -> tuple[int, tuple[float, float]]:
    """Return (index, waypoint) of the tour waypoint after the one nearest (x, y)."""
    d2 = (tour[:, 0] - x) ** 2 + (tour[:, 1] - y) ** 2
    index = (int(np.argmin(d2)) + 1) % len(tour)
    return index, (float(tour[index, 0]), float(tour[index, 1]))


class RegionPlanner:
    """The Region-based Approach for one robot: densities, urgency, utility, strategy."""

    def __init__(self, config: PlannerConfig) -> None:
        """Validate config and prepare the grid and region model."""
        config.validate()
        self.config = config
        load_signal()       # its convolutions' import now, not in the first plan's time
        self.grid = Grid.from_bounds(config.bounds, config.grid_resolution)
        #: Reused field arrays (no page faults per plan on large grids).
        self.fields = FieldBuffers(self.grid.shape)
        self.region = Region(config.region_model, float(config.region_radius),
                             float(config.region_sigma))
        self.tour = patrol_tour(self.grid, float(config.explore_spacing))
        #: The known map on this grid (set_map), or None: plan in open space.
        self.free_space: Optional[FreeSpace] = None
        #: (inputs, (u, Dr, Dt)) of the last urgency (see urgency()).
        self._last_urgency: Optional[tuple] = None
        strategy_class = registry.get(config.strategy)
        #: The configured strategy (it may keep memory between plans, per robot name).
        self.strategy = strategy_class(strategy_class.settings_from(config))

    # The map -------------------------------------------------------------------------------
    def set_map(self, occupancy: Optional[OccupancyMap]) -> None:
        """
        Plan on a known map from now on (None, or a map without obstacles: open space).

        With a map, goals lie only in free cells a path reaches, the travel cost of Eq. 11
        uses the path length around occupied cells, and with line_of_sight the regions are
        cut by the walls.
        """
        occupied = None if occupancy is None else occupancy.on_grid(self.grid)
        self._last_urgency = None
        if occupied is None or not occupied.any():
            self.free_space = None        # an empty map is open space: plan as the paper
            return
        self.free_space = FreeSpace(self.grid, occupied)

    def _region_reach(self) -> float:
        """Return how far a line-of-sight region reaches (m): the disk, or 3 Gaussian sigmas."""
        if self.region.model == 'binary':
            return self.region.radius
        return min(self.config.gaussian_cutoff, 3.0) * self.region.sigma

    def _line_of_sight(self) -> Optional[FreeSpace]:
        """Return the map to cut the regions with (line_of_sight on and a map), else None."""
        return self.free_space if self.config.line_of_sight else None

    def utility(self, urgency_field: np.ndarray, me: Pose2D) -> np.ndarray:
        """
        Return this robot's utility U = u / c_r (Eq. 11).

        With a map, c_r uses the free-space path length, and cells no path reaches (occupied
        ones included) have utility 0, so no goal falls there.
        """
        if self.free_space is None:
            return utility(urgency_field, self.grid, me.x, me.y, self.config.cost_scale,
                           self.fields.take())
        distance = self.free_space.geodesic_distance(me.x, me.y)
        out = np.divide(urgency_field, travel_cost(distance, self.config.cost_scale))
        out[~np.isfinite(distance)] = 0.0
        return out

    # Fields --------------------------------------------------------------------------------
    def robot_density(self, view: TeamView) -> np.ndarray:
        """Return Dr for the robots of view (Eq. 2 or 3, convolved with R by Eq. 8)."""
        space = self._line_of_sight()
        if space is not None:
            return space.line_of_sight_density(view.positions, self.region,
                                               self._region_reach())
        covs = None
        if self.config.robot_model == 'gaussian':
            default = np.eye(2) * self.config.robot_sigma ** 2
            covs = np.array([default if c is None else c for c in view.covariances])
        return density(self.grid, view.positions, self.region, covs,
                       self.config.gaussian_cutoff, self.fields.take())

    def target_density(self, targets_xy: np.ndarray) -> np.ndarray:
        """Return Dt for targets (Eq. 4 or 5, convolved with R by Eq. 9)."""
        space = self._line_of_sight()
        if space is not None:
            return space.line_of_sight_density(targets_xy, self.region, self._region_reach())
        covs = None
        if self.config.target_model == 'gaussian':
            covs = np.eye(2) * self.config.target_sigma ** 2
        return density(self.grid, targets_xy, self.region, covs, self.config.gaussian_cutoff,
                       self.fields.take())

    def _urgency_key(self, view: TeamView) -> tuple:
        """Return what the urgency of view depends on: robots, covariances, targets, map."""
        covariances = tuple(b'' if c is None else np.asarray(c, dtype=float).tobytes()
                            for c in view.covariances)
        return (self.config, self.free_space, view.positions.shape,
                view.positions.tobytes(), covariances, view.targets_xy.shape,
                view.targets_xy.tobytes())

    def urgency(self, view: TeamView) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """
        Return (u, Dr, Dt) for view (the caller must not modify them).

        The fields depend only on the robots' positions and covariances, the targets and the
        map, not on whose view it is: the last result is kept and returned again for a view
        with exactly the same inputs (a batch run plans every robot of a team that sees the
        same picture once per robot; the fields are computed once).
        """
        key = self._urgency_key(view)
        if self._last_urgency is not None and self._last_urgency[0] == key:
            return self._last_urgency[1]
        d_r = self.robot_density(view)
        d_t = self.target_density(view.targets_xy)
        u = urgency(d_t, d_r, self.region.peak(), self.config.regularisation,
                    self.fields.take())
        self._last_urgency = (key, (u, d_r, d_t))
        return u, d_r, d_t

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
        assert me is not None          # view() found a fresh pose of self_name
        return self.strategy.plan(Context(self, scoped, view, me, now))

    # Shared by the strategies --------------------------------------------------------------
    def explore_goal(self, me: Pose2D, why: str) -> tuple:
        """Return (goal, reason) of the explore fall-back: the next patrol tour waypoint."""
        index, goal = patrol_goal(self.tour, me.x, me.y)
        return goal, f'{why}: exploring, patrol waypoint {index + 1} of {len(self.tour)}'

    def goal_pose(self, me: Pose2D, goal: tuple) -> Pose2D:
        """
        Return goal clamped into the bounds, facing away from me (me's yaw when there).

        With a map, a goal in an occupied cell moves to the nearest free cell.
        """
        x, y = self.grid.clamp(*goal)
        if self.free_space is not None:
            row, col = self.grid.cell_of(x, y)
            if self.free_space.occupied[row, col]:
                cell = self.free_space.nearest_free(x, y)
                if cell is not None:
                    x, y = self.grid.centre(*cell)
        dx, dy = x - me.x, y - me.y
        yaw = math.atan2(dy, dx) if math.hypot(dx, dy) > 1e-6 else me.yaw
        return Pose2D(x, y, yaw)
