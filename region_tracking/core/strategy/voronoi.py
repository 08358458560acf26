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
Density-weighted Voronoi coverage: Lloyd's algorithm on a target density (a baseline).

Follows Cortés, Martínez, Karataş and Bullo, "Coverage control for mobile sensing networks"
(IEEE Trans. Robotics and Automation 20(2), 2004), with the density of Dames, "Distributed
multi-target search and tracking using the PHD filter" (Autonomous Robots 44, 2020): every
plan, a robot takes the Voronoi cell of its own position among the robots it hears and
drives to the centroid of that cell weighted by its target density (the gradient step of
the locational cost sum_i int_{V_i} |q - p_i|^2 phi(q) dq, taken whole: goal = centroid),
with the limited-range cells of Cortés, Martínez and Bullo (ESAIM COCV 11, 2005): the cell
is cut to a disc of ``voronoi_reach`` sensing ranges around the robot, the whole cell only
when that disc holds no mass (so a robot without targets near still goes where the mass is).

The density phi is a grid of target mass per cell (cells of a quarter of the sensing range),
a light PHD filter kept by each robot from the reports it hears:

- prediction: unseen cells regain mass towards a prior of ``voronoi_prior_weight`` targets
  per sensing disc over ``voronoi_prior_tau`` s (the PHD's birth of undetected targets);
- update: a cell inside the sensing range of a robot it hears keeps ``1 - voronoi_detection``
  of its mass (a miss makes a target there less likely), then every reported target adds
  one target of mass to its cell (a detection).

So a watched target weighs about one target, a target lost from view keeps its mass where it
was last seen until a robot looks there again, and space nobody has looked at for a while
draws the robots whose cell holds no target. With a map the goal moves to the nearest free
cell (RegionPlanner.goal_pose); the cells stay Euclidean.

Assumes: every robot has the same sensing range (``sensing_range``) and the team reports of
the robots in radio range. Communicates: only team/pose (the Voronoi neighbours) and
team/targets (the detections); no message more. Left out: the PHD's exchange between Voronoi
neighbours (each robot updates its own PHD from all the reports it hears, the same thing when
all hear all), the PHD's motion model (mass does not move with the targets), clutter and
detection likelihoods (a report is a detection), geodesic (map-aware) cells, and a
controller gain (the goal is the centroid itself; the navigator drives there).
"""

from __future__ import annotations

from dataclasses import dataclass, field
import math
from typing import Optional

import numpy as np

from region_tracking.core.params import param
from region_tracking.core.sensing import sensing_range_field
from region_tracking.core.strategy.base import Context, Plan, Strategy


@dataclass(frozen=True)
class VoronoiConfig:
    """The parameters of voronoi (flat names voronoi_* and the shared sensing_range)."""

    sensing_range: float = sensing_range_field()
    detection: float = param(0.9, 'voronoi: detection probability: a watched cell keeps '
                             '1 - this of its mass each plan.', low=0.0, high=1.0)
    prior_weight: float = param(0.05, 'voronoi: mass of long-unseen space, targets per '
                                'sensing disc (the PHD birth).', low=0.0, high=100.0)
    prior_tau: float = param(60.0, 'voronoi: unseen space regains the prior mass over this '
                             'long.', unit='s', low=0.0, low_open=True, high=3600.0)
    reach: float = param(2.0, 'voronoi: limited-range cells: the centroid of the own cell '
                         'within this many sensing ranges (the whole cell when that part '
                         'holds no mass).', low=0.0, low_open=True, high=1000.0)


@dataclass
class PhdGrid:
    """One robot's target mass per cell, and when it was last updated."""

    mass: np.ndarray
    origin: tuple
    cell: float
    last_now: float = -math.inf
    centres: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))

    @classmethod
    def over(cls, bounds: tuple, cell: float) -> 'PhdGrid':
        """Return an empty grid of about cell m over bounds."""
        xmin, ymin, xmax, ymax = bounds
        nx = max(1, int(math.ceil((xmax - xmin) / cell)))
        ny = max(1, int(math.ceil((ymax - ymin) / cell)))
        xs = xmin + (np.arange(nx) + 0.5) * (xmax - xmin) / nx
        ys = ymin + (np.arange(ny) + 0.5) * (ymax - ymin) / ny
        gx, gy = np.meshgrid(xs, ys)
        return cls(np.zeros((ny, nx)), (xmin, ymin, (xmax - xmin) / nx, (ymax - ymin) / ny),
                   cell, centres=np.column_stack([gx.ravel(), gy.ravel()]))

    def index(self, xy: np.ndarray) -> np.ndarray:
        """Return the flat cell index of each point (clamped into the grid)."""
        xmin, ymin, wx, wy = self.origin
        ny, nx = self.mass.shape
        col = np.clip(((xy[:, 0] - xmin) / wx).astype(int), 0, nx - 1)
        row = np.clip(((xy[:, 1] - ymin) / wy).astype(int), 0, ny - 1)
        return row * nx + col


def update_phd(phd: PhdGrid, robots_xy: np.ndarray, targets_xy: np.ndarray, now: float,
               config: VoronoiConfig) -> None:
    """Predict (birth towards the prior) and update (misses, detections) phd at now."""
    cell_area = phd.origin[2] * phd.origin[3]
    prior = config.prior_weight * cell_area / (math.pi * config.sensing_range ** 2)
    flat = phd.mass.reshape(-1)
    if now < phd.last_now:                       # the clock went back: start again
        flat[:] = 0.0
    dt = 0.0 if not math.isfinite(phd.last_now) else max(0.0, now - phd.last_now)
    if not math.isfinite(phd.last_now):
        flat[:] = prior                          # nothing seen yet: the prior everywhere
    else:
        grow = min(1.0, dt / config.prior_tau) * prior
        flat[:] = np.where(flat < prior, np.minimum(prior, flat + grow), flat)
    phd.last_now = now
    robots = np.asarray(robots_xy, dtype=float).reshape(-1, 2)
    if len(robots):
        d2 = ((phd.centres[:, None, :] - robots[None, :, :]) ** 2).sum(axis=2)
        seen = d2.min(axis=1) <= config.sensing_range ** 2
        flat[seen] *= 1.0 - config.detection
    targets = np.asarray(targets_xy, dtype=float).reshape(-1, 2)
    if len(targets):
        np.add.at(flat, phd.index(targets), 1.0)


def voronoi_centroid(centres: np.ndarray, mass: np.ndarray, robots_xy: np.ndarray,
                     self_index: int, reach: float = math.inf) -> Optional[tuple[float, float]]:
    """
    Return the mass-weighted centroid of robot self_index's Voronoi cell, None if massless.

    centres (K, 2) and mass (K,) are the density's cells; each belongs to its nearest robot
    (ties: the lower index, i.e. the name first in order). reach: the cell is cut to the
    disc of this radius around the robot (Cortes et al. 2005) unless that part holds no
    mass, then the whole cell counts.
    """
    robots = np.asarray(robots_xy, dtype=float).reshape(-1, 2)
    d2 = ((centres[:, None, :] - robots[None, :, :]) ** 2).sum(axis=2)
    mine = np.argmin(d2, axis=1) == self_index
    near = mine & (d2[:, self_index] <= reach * reach)
    for cell in (near, mine):
        total = float(mass[cell].sum())
        if total > 1e-12:
            cx = float((mass[cell] * centres[cell, 0]).sum() / total)
            cy = float((mass[cell] * centres[cell, 1]).sum() / total)
            return cx, cy
    return None


class VoronoiCoverage(Strategy):
    """Drive to the target-density centroid of the own Voronoi cell (Lloyd's algorithm)."""

    name = 'voronoi'
    summary = 'density-weighted Voronoi coverage (Cortes et al. 2004, Dames 2020)'
    label = 'Voronoi coverage'
    marker = 'D'
    Config = VoronoiConfig
    prefix = 'voronoi_'
    unprefixed = ('sensing_range',)

    def __init__(self, settings: VoronoiConfig) -> None:
        """Start with no density per robot planned for."""
        super().__init__(settings)
        self.phd: dict[str, PhdGrid] = {}

    def plan(self, ctx: Context) -> Plan:
        """Update the robot's density, return its cell's centroid (or explore)."""
        planner, view, me, now = ctx.planner, ctx.view, ctx.me, ctx.now
        s = self.settings
        phd = self.phd.get(view.self_name)
        if phd is None:
            phd = self.phd[view.self_name] = PhdGrid.over(
                planner.grid.bounds, max(planner.grid.resolution, s.sensing_range / 4.0))
        update_phd(phd, view.positions, view.targets_xy, now, s)
        centroid = voronoi_centroid(phd.centres, phd.mass.reshape(-1), view.positions,
                                    view.self_index, s.reach * s.sensing_range)
        plan = Plan(goal=me, strategy=self.name, reason='', robots=len(view.names),
                    targets=len(view.targets_xy))
        if centroid is None:
            goal, plan.reason = planner.explore_goal(me, 'no mass in the own Voronoi cell')
            plan.exploring = True
        else:
            goal = centroid
            plan.exploring = len(view.targets_xy) == 0
            plan.reason = (f'centroid of the own Voronoi cell among {len(view.names)} '
                           f'robot(s)')
        plan.goal = planner.goal_pose(me, goal)
        return plan


STRATEGY = VoronoiCoverage
