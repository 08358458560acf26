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
Motion strategies over a utility field (paper Section 3.3) and the fall-backs they share.

- :func:`global_max`: the peak of the utility, Eq. 13 (first cell in row-major order on ties).
- :func:`hill_climb`: Eq. 12 read as the text means it (towards higher utility): from the
  robot's cell, step to the best of the 8 neighbours while that is strictly higher, at most
  `steps` times; the goal is where the climb ends.
- :func:`centre_of_targets`: the COG Following baseline, the mean of the robot's own targets.
- :func:`patrol_tour` + :func:`patrol_goal`: where to go when there is nothing to track: a
  closed tour over the bounds (a serpentine over a lattice of about `spacing` metres, closed
  by a return lane), and on it the waypoint after the one nearest the robot. As the robot
  moves the goal only ever advances along the tour, so an idle robot sweeps the whole area
  and never stands still (nor dithers) for ever; the planner's explore fall-back.
- :func:`limit_step`: cut a goal back to at most a given distance from the robot.

Everything is deterministic: ties are broken by array order, never at random.
"""

from __future__ import annotations

import math

import numpy as np

from region_tracking.core.grid import Grid

# Neighbour order of the hill climb (fixed, so ties always break the same way).
_NEIGHBOURS = ((0, 1), (1, 0), (0, -1), (-1, 0), (1, 1), (1, -1), (-1, -1), (-1, 1))


def global_max(utility_field: np.ndarray) -> tuple[int, int]:
    """Return the (row, col) of the utility's peak (Eq. 13)."""
    flat = int(np.argmax(utility_field))
    row, col = divmod(flat, utility_field.shape[1])
    return row, col


def hill_climb(utility_field: np.ndarray, start: tuple[int, int],
               steps: int) -> tuple[int, int]:
    """Climb from start to ever higher neighbours, at most steps cells; return the end cell."""
    ny, nx = utility_field.shape
    row, col = start
    for _ in range(max(0, int(steps))):
        best, best_value = None, utility_field[row, col]
        for d_row, d_col in _NEIGHBOURS:
            r, c = row + d_row, col + d_col
            if 0 <= r < ny and 0 <= c < nx and utility_field[r, c] > best_value:
                best, best_value = (r, c), utility_field[r, c]
        if best is None:
            break
        row, col = best
    return row, col


def centre_of_targets(targets_xy: np.ndarray) -> tuple[float, float]:
    """Return the mean of an (N >= 1, 2) array of targets."""
    pts = np.asarray(targets_xy, dtype=float).reshape(-1, 2)
    if len(pts) == 0:
        raise ValueError('no targets to take the centre of')
    return float(pts[:, 0].mean()), float(pts[:, 1].mean())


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


def limit_step(start: tuple[float, float], goal: tuple[float, float],
               max_distance: float) -> tuple[float, float]:
    """Return goal, or the point max_distance from start towards it if goal is farther."""
    dx, dy = goal[0] - start[0], goal[1] - start[1]
    dist = math.hypot(dx, dy)
    if dist <= max_distance or dist == 0.0:
        return float(goal[0]), float(goal[1])
    scale = max_distance / dist
    return float(start[0] + dx * scale), float(start[1] + dy * scale)
