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
The oracle: a centralised planner that sees every target (simulation only, an upper bound).

At every planning step :func:`greedy_cover` takes the true positions of all robots and all
targets and places the robots by greedy maximum coverage: it repeatedly picks the candidate
position that covers the most targets not covered yet (within ``sensing_range - margin``, the
margin leaving room for the targets to move while the robot gets there) and sends the nearest
free robot there; ties between candidates go to the one nearest a free robot. Candidates are
the targets themselves, the midpoints of target pairs closer than twice the cover radius and
the points of a regular grid (``grid_step`` m; 0 = none), all inside the bounds. Robots left
when every target is covered stay where they are.

Greedy maximum coverage is within (1 - 1/e) of the best placement for the current instant; it
is the practical upper bound of the tables, not a deployable strategy (no robot knows every
target, and the placement is centralised). Pure numpy, no rclpy.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Sequence

import numpy as np

from region_tracking.core import coverage
from region_tracking.core.coverage import HorizonConfig


@dataclass(frozen=True)
class OracleConfig:
    """Sensor range, cover margin and candidate grid spacing (m)."""

    sensing_range: float = 8.0
    margin: float = 1.0
    grid_step: float = 2.0

    def __post_init__(self) -> None:
        """Refuse a cover radius <= 0 or a negative grid step."""
        for name in ('sensing_range', 'margin', 'grid_step'):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0.0):
                raise ValueError(f'{name} must be a finite number >= 0, got {value!r}')
        if self.sensing_range - self.margin <= 0.0:
            raise ValueError(f'sensing_range - margin must be > 0, got '
                             f'{self.sensing_range} - {self.margin}')

    @property
    def cover_radius(self) -> float:
        """Return the radius within which a candidate counts a target as covered."""
        return self.sensing_range - self.margin


@dataclass
class OracleResult:
    """Goals (M, 2) in the robots' order, targets covered by them, and each robot's gain."""

    goals: np.ndarray
    covered: int
    gains: np.ndarray


def candidates(targets_xy: np.ndarray, bounds: Sequence[float], config: OracleConfig
               ) -> np.ndarray:
    """
    Return the candidate positions (C, 2): targets, close pairs' midpoints, grid points.

    They are the team planner's (core/coverage.py) for targets of the instant: no robots,
    no motion (one lead time, 0 s), midpoints of pairs within twice the cover radius, the
    lattice of grid_step, all clamped into the bounds.
    """
    pts = np.asarray(targets_xy, dtype=float).reshape(-1, 2)
    instant = HorizonConfig(cover_radius=config.cover_radius, lead_times=(0.0,),
                            grid_step=config.grid_step)
    return coverage.candidates(np.zeros((0, 2)), pts, np.zeros_like(pts), bounds, instant)


def greedy_cover(robots_xy: np.ndarray, targets_xy: np.ndarray, bounds: Sequence[float],
                 config: OracleConfig = OracleConfig()) -> OracleResult:
    """Place every robot by greedy maximum coverage of the targets (see the module)."""
    robots = np.asarray(robots_xy, dtype=float).reshape(-1, 2)
    targets = np.asarray(targets_xy, dtype=float).reshape(-1, 2)
    goals = robots.copy()
    gains = np.zeros(len(robots), dtype=int)
    keep = np.isfinite(targets).all(axis=1)
    targets = targets[keep]
    if len(robots) == 0 or len(targets) == 0:
        return OracleResult(goals, 0, gains)
    cand = candidates(targets, bounds, config)
    d2 = ((cand[:, None, :] - targets[None, :, :]) ** 2).sum(axis=2)
    covers = d2 <= config.cover_radius ** 2                        # (C, N)
    travel = np.hypot(cand[:, None, 0] - robots[None, :, 0],
                      cand[:, None, 1] - robots[None, :, 1])       # (C, M)
    free = np.isfinite(robots).all(axis=1)
    covered = np.zeros(len(targets), dtype=bool)
    while free.any():
        gain = covers[:, ~covered].sum(axis=1)
        best = int(gain.max())
        if best == 0:
            break
        rows = np.flatnonzero(gain == best)
        sub = np.where(free[None, :], travel[rows], np.inf)
        flat = int(np.argmin(sub))
        row, robot = rows[flat // sub.shape[1]], flat % sub.shape[1]
        goals[robot] = cand[row]
        gains[robot] = best
        covered |= covers[row]
        free[robot] = False
    return OracleResult(goals, int(covered.sum()), gains)
