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
Urgency and utility fields, the paper's Eqs. 10 and 11.

Urgency u = Dt / Dr (Eq. 10) is regularised where no robot is near: Dr is zero or tiny
there (exactly zero with the binary region, or below a truncated Gaussian tail), so

    u = Dt / (Dr + regularisation * R(0))

where R(0) is the region kernel's peak, the robot density one lone robot with an exact
position (delta model) puts on its own cell. regularisation is dimensionless: with 0.05 a
target nobody watches is 1 / 0.05 = 20 times as urgent as a target watched by one robot, and
a cell with no target has urgency 0, whatever its robot density. It must be > 0.

Utility U = u / c_r (Eq. 11) with the travel cost c_r(d) = 1 + d / cost_scale of the
straight-line distance d from the robot: 1 (finite) at the robot, growing linearly with a
scale of cost_scale metres (at d = cost_scale the utility is halved).
"""

from __future__ import annotations

import math
from typing import Optional

import numpy as np

from region_tracking.core.grid import Grid


def urgency(target_density: np.ndarray, robot_density: np.ndarray, region_peak: float,
            regularisation: float, out: Optional[np.ndarray] = None) -> np.ndarray:
    """
    Return u = Dt / (Dr + regularisation * region_peak) (regularised Eq. 10).

    out (float64, the fields' shape, none of the inputs) receives the result if given.
    """
    if not (math.isfinite(regularisation) and regularisation > 0.0):
        raise ValueError(f'regularisation must be finite and > 0, got {regularisation}')
    if not (math.isfinite(region_peak) and region_peak > 0.0):
        raise ValueError(f'region peak must be finite and > 0, got {region_peak}')
    out = np.add(robot_density, regularisation * region_peak, out=out)
    return np.divide(target_density, out, out=out)


def distance_field(grid: Grid, x: float, y: float,
                   out: Optional[np.ndarray] = None) -> np.ndarray:
    """Return the straight-line distance from (x, y) to every cell centre, shape grid.shape."""
    dx = grid.centres_x - x
    dy = grid.centres_y - y
    out = np.add((dy * dy)[:, None], (dx * dx)[None, :], out=out)
    return np.sqrt(out, out=out)


def travel_cost(distance: np.ndarray, cost_scale: float) -> np.ndarray:
    """Return c_r(d) = 1 + d / cost_scale (1 at the robot, never zero)."""
    if not (math.isfinite(cost_scale) and cost_scale > 0.0):
        raise ValueError(f'cost_scale must be finite and > 0, got {cost_scale}')
    return 1.0 + np.asarray(distance, dtype=float) / cost_scale


def utility(urgency_field: np.ndarray, grid: Grid, x: float, y: float,
            cost_scale: float, out: Optional[np.ndarray] = None) -> np.ndarray:
    """
    Return U = u / c_r for the robot at (x, y) (Eq. 11).

    out (float64, grid.shape, not urgency_field) receives the result if given.
    """
    if not (math.isfinite(cost_scale) and cost_scale > 0.0):
        raise ValueError(f'cost_scale must be finite and > 0, got {cost_scale}')
    cost = distance_field(grid, x, y, out)
    cost *= 1.0 / cost_scale
    cost += 1.0
    return np.divide(urgency_field, cost, out=cost)
