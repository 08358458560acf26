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
A known map for the planner: free space, path lengths around walls and line of sight.

An :class:`OccupancyMap` is a boolean grid of occupied cells (what a ``nav_msgs/OccupancyGrid``
from map_server carries, thresholded). On the planner's grid it gives

- :meth:`~FreeSpace.geodesic_distance`: the length of the shortest 16-connected path from the
  robot to every cell around the occupied ones (Dijkstra from ``scipy.sparse.csgraph``; the
  graph is built once per map), ``inf`` where no path exists. The travel cost of Eq. 11 then
  uses this path length instead of the straight line;
- :class:`PathTravel`: robots driving along those shortest paths (the travel times and the
  positions on the way that Horizon Cover's team plan needs, one Dijkstra per robot);
- :meth:`~FreeSpace.visible`: the cells a sensor at a point sees within a range, its rays cut
  by occupied cells (the line-of-sight region).
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Optional

import numpy as np
from region_tracking.core.density import Region
from region_tracking.core.grid import Grid
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

#: Occupancy values (0..100) at or above this are occupied; -1 (unknown) counts as free.
OCCUPIED_THRESHOLD = 50
#: How many shortest-path trees (by start point) a FreeSpace remembers.
TREE_CACHE = 32


@dataclass(frozen=True)
class OccupancyMap:
    """Occupied cells of a map: ``occupied[row, col]`` over ``grid`` (row = y, col = x)."""

    grid: Grid
    occupied: np.ndarray

    def __post_init__(self) -> None:
        """Refuse an array whose shape is not the grid's."""
        if self.occupied.shape != self.grid.shape:
            raise ValueError(f'occupancy shape {self.occupied.shape} is not the grid shape '
                             f'{self.grid.shape}')

    @classmethod
    def from_values(cls, grid: Grid, values: np.ndarray,
                    threshold: int = OCCUPIED_THRESHOLD) -> 'OccupancyMap':
        """Build from OccupancyGrid values (row-major, 0..100, -1 unknown = free)."""
        cells = np.asarray(values, dtype=np.int16).reshape(grid.shape)
        return cls(grid, cells >= threshold)

    def occupied_at(self, xy: np.ndarray) -> np.ndarray:
        """Return whether each (x, y) lies in an occupied cell (outside the map: free)."""
        pts = np.asarray(xy, dtype=float).reshape(-1, 2)
        g = self.grid
        cols = np.floor((pts[:, 0] - g.xmin) / g.resolution).astype(int)
        rows = np.floor((pts[:, 1] - g.ymin) / g.resolution).astype(int)
        inside = (cols >= 0) & (cols < g.nx) & (rows >= 0) & (rows < g.ny)
        out = np.zeros(len(pts), dtype=bool)
        out[inside] = self.occupied[rows[inside], cols[inside]]
        return out

    def on_grid(self, grid: Grid) -> np.ndarray:
        """
        Return the occupancy resampled onto another grid (boolean, grid.shape).

        A planner cell is occupied when it overlaps an occupied map cell: sample points over
        each planner cell catch map cells larger than it, and the corners of each occupied
        map cell mark the planner cells it covers, so thin walls survive a coarser grid.
        """
        offsets = np.array([-1 / 3, 0.0, 1 / 3]) * grid.resolution
        xs, ys = grid.xs(), grid.ys()
        out = np.zeros(grid.shape, dtype=bool)
        for oy in offsets:
            for ox in offsets:
                px, py = np.meshgrid(xs + ox, ys + oy)
                out |= self.occupied_at(np.stack([px.ravel(), py.ravel()], axis=1)
                                        ).reshape(grid.shape)
        rows, cols = np.nonzero(self.occupied)
        half = 0.499 * self.grid.resolution
        cx = self.grid.xmin + (cols + 0.5) * self.grid.resolution
        cy = self.grid.ymin + (rows + 0.5) * self.grid.resolution
        for sx in (-half, half):
            for sy in (-half, half):
                gc = np.floor((cx + sx - grid.xmin) / grid.resolution).astype(int)
                gr = np.floor((cy + sy - grid.ymin) / grid.resolution).astype(int)
                ok = (gc >= 0) & (gc < grid.nx) & (gr >= 0) & (gr < grid.ny)
                out[gr[ok], gc[ok]] = True
        return out


class FreeSpace:
    """Path lengths and line of sight on one planner grid with a fixed occupancy."""

    def __init__(self, grid: Grid, occupied: np.ndarray) -> None:
        """Build the 16-connected graph of the free cells of ``occupied`` (shape grid.shape)."""
        if occupied.shape != grid.shape:
            raise ValueError(f'occupancy shape {occupied.shape} is not the grid shape '
                             f'{grid.shape}')
        self.grid = grid
        self.occupied = np.asarray(occupied, dtype=bool)
        self.free = ~self.occupied
        self._graph = _grid_graph(self.free, grid.resolution)
        #: the last few shortest-path trees by start point (a batch run plans every robot
        #: with one planner, so each robot's tree is wanted once per robot and plan period)
        self._trees: dict = {}

    def nearest_free(self, x: float, y: float) -> Optional[tuple[int, int]]:
        """Return the free cell nearest (x, y) (its own cell when free), None on a full map."""
        row, col = self.grid.cell_of(x, y)
        if self.free[row, col]:
            return row, col
        rows, cols = np.nonzero(self.free)
        if len(rows) == 0:
            return None
        xs = self.grid.xs()[cols]
        ys = self.grid.ys()[rows]
        best = int(np.argmin((xs - x) ** 2 + (ys - y) ** 2))
        return int(rows[best]), int(cols[best])

    def geodesic_distance(self, x: float, y: float) -> np.ndarray:
        """
        Return the shortest free-space path length from (x, y) to every cell, shape grid.shape.

        The path starts at the free cell nearest (x, y) (plus the straight step to it); cells
        that no free path reaches, occupied ones included, are ``inf``.
        """
        return self.shortest_paths(x, y)[0]

    def shortest_paths(self, x: float, y: float,
                       limit: float = math.inf) -> tuple[np.ndarray, np.ndarray]:
        """
        Return (distance, predecessor) of the shortest free-space paths from (x, y).

        distance is :meth:`geodesic_distance` (shape grid.shape); predecessor (shape
        grid.shape, flat cell indices) is the previous cell on the path to each cell, -9999
        at the start cell and where no path exists (scipy's convention). One Dijkstra (the
        last TREE_CACHE start points are remembered); both arrays are read-only. limit (m):
        a bounded search: cells whose path from the start cell is longer are ``inf`` (the
        rest exactly as unbounded); far cheaper for short moves on a large map.
        """
        key = (float(x), float(y), float(limit))
        cached = self._trees.get(key)
        if cached is None:
            cached = self._trees[key] = self._shortest_paths(*key)
            while len(self._trees) > TREE_CACHE:
                del self._trees[next(iter(self._trees))]
        return cached

    def _shortest_paths(self, x: float, y: float,
                        limit: float = math.inf) -> tuple[np.ndarray, np.ndarray]:
        start = self.nearest_free(x, y)
        out = np.full(self.grid.shape, math.inf)
        if start is None:
            pred = np.full(self.grid.shape, -9999, dtype=np.int32)
            out.setflags(write=False)
            pred.setflags(write=False)
            return out, pred
        row, col = start
        cx, cy = self.grid.centre(row, col)
        source = row * self.grid.nx + col
        dist, pred = dijkstra(self._graph, directed=False, indices=source,
                              return_predecessors=True, limit=limit)
        out = dist.reshape(self.grid.shape) + math.hypot(cx - x, cy - y)
        out[self.occupied] = math.inf
        pred = pred.reshape(self.grid.shape)
        out.setflags(write=False)
        pred.setflags(write=False)
        return out, pred

    def visible(self, x: float, y: float, radius: float) -> np.ndarray:
        """
        Return the cells within radius of (x, y) that a sensor there sees (boolean, grid.shape).

        A cell is seen when the straight line from (x, y) to its centre crosses no occupied
        cell (sampled every 2/3 cell); occupied cells themselves are never seen.
        """
        out = np.zeros(self.grid.shape, dtype=bool)
        rows, cols, seen = self._visible_window(x, y, radius)
        out[np.ix_(rows, cols)] = seen
        return out

    def clear(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """
        Return whether each straight line a[i] -> b[i] crosses no occupied cell ((P,) bool).

        Sampled every 2/3 cell of the longest line, both ends included (an end in an occupied
        cell is not clear).
        """
        a = np.asarray(a, dtype=float).reshape(-1, 2)
        b = np.asarray(b, dtype=float).reshape(-1, 2)
        if len(a) == 0:
            return np.zeros(0, dtype=bool)
        g = self.grid
        longest = float(np.max(np.hypot(*(b - a).T)))
        steps = max(2, int(math.ceil(1.5 * longest / g.resolution)) + 1)
        t = np.linspace(0.0, 1.0, steps)[:, None]
        pc = np.clip(np.floor((a[:, 0] + t * (b[:, 0] - a[:, 0]) - g.xmin) / g.resolution)
                     .astype(int), 0, g.nx - 1)
        pr = np.clip(np.floor((a[:, 1] + t * (b[:, 1] - a[:, 1]) - g.ymin) / g.resolution)
                     .astype(int), 0, g.ny - 1)
        return ~self.occupied[pr, pc].any(axis=0)

    def line_of_sight_density(self, points: np.ndarray, region: Region,
                              reach: float) -> np.ndarray:
        """
        Return sum over points p of R(c - p), counted only where p sees cell c within reach.

        The line-of-sight version of the delta-model density (Eqs. 2/4 with 8/9): what a robot
        at p covers, cut by the walls. Line of sight is symmetric, so the same field of the
        targets is where a robot would see them from.
        """
        out = self.grid.zeros()
        xs, ys = self.grid.xs(), self.grid.ys()
        for x, y in np.asarray(points, dtype=float).reshape(-1, 2):
            if not (math.isfinite(x) and math.isfinite(y)):
                continue
            rows, cols, seen = self._visible_window(x, y, reach)
            if len(rows) == 0 or len(cols) == 0:
                continue
            values = region.evaluate((xs[cols] - x)[None, :], (ys[rows] - y)[:, None])
            out[np.ix_(rows, cols)] += np.where(seen, values, 0.0)
        return out

    def _visible_window(self, x: float, y: float,
                        radius: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return (rows, cols, seen) of the window around (x, y): seen[i, j] for each cell."""
        g = self.grid
        rr = int(math.ceil(radius / g.resolution)) + 1
        r0, c0 = g.cell_of(x, y)
        rows = np.arange(max(0, r0 - rr), min(g.ny, r0 + rr + 1))
        cols = np.arange(max(0, c0 - rr), min(g.nx, c0 + rr + 1))
        cx, cy = np.meshgrid(g.xs()[cols], g.ys()[rows])
        seen = (cx - x) ** 2 + (cy - y) ** 2 <= radius * radius
        tx, ty = cx[seen], cy[seen]
        if len(tx) == 0:
            return rows, cols, seen
        steps = max(2, int(math.ceil(1.5 * radius / g.resolution)) + 1)
        t = np.linspace(0.0, 1.0, steps)[:, None]
        pc = np.clip(np.floor((x + t * (tx - x)[None, :] - g.xmin) / g.resolution).astype(int),
                     0, g.nx - 1)
        pr = np.clip(np.floor((y + t * (ty - y)[None, :] - g.ymin) / g.resolution).astype(int),
                     0, g.ny - 1)
        seen[seen] = ~self.occupied[pr, pc].any(axis=0)
        return rows, cols, seen


class PathTravel:
    """
    Robots driving along their shortest free-space paths: path lengths and positions on the way.

    One Dijkstra per robot (:meth:`FreeSpace.shortest_paths`) when built; then, for any points
    (candidate goals), :meth:`distance` gives each robot's path length to each point (``inf``
    where the point's cell is occupied or no path reaches it) and :meth:`positions` where each
    robot is after driving a given length towards each point. A point at the robot itself
    (within 1 mm) is at distance 0: staying is always possible.

    line_of_sight: the sensors do not see through walls; :attr:`sees` (``FreeSpace.clear``)
    then tells which (robot position, target) pairs a wall hides (the team planner uses it);
    otherwise it is None and a robot is taken to see every target within range.

    limits (M,), optional: robot m is expected to be asked only for points whose paths are
    at most limits[m] m long (a teammate kept near where it is): its search is bounded there,
    and redone unbounded the first time a point beyond it is asked for, so the answers are
    always those of the unbounded search.
    """

    def __init__(self, space: FreeSpace, robots_xy: np.ndarray,
                 line_of_sight: bool = False, limits: Optional[np.ndarray] = None) -> None:
        """Keep the robots (robots_xy (M, 2)); each one's shortest paths on first use."""
        self.space = space
        self.sees = space.clear if line_of_sight else None
        self.robots = np.asarray(robots_xy, dtype=float).reshape(-1, 2)
        grid = space.grid
        self.limits = (np.full(len(self.robots), math.inf) if limits is None
                       else np.array(limits, dtype=float).reshape(len(self.robots)))
        self._trees: list = [None] * len(self.robots)
        self._chain: list = [None] * len(self.robots)
        self._cx = np.tile(grid.xs(), grid.ny)
        self._cy = np.repeat(grid.ys(), grid.nx)

    def _tree(self, m: int) -> tuple[np.ndarray, np.ndarray]:
        """Return robot m's (distance, predecessor), flat; one Dijkstra the first time."""
        if self._trees[m] is None:
            x, y = (float(c) for c in self.robots[m])
            dist, pred = self.space.shortest_paths(x, y, limit=float(self.limits[m]))
            self._trees[m] = (dist.ravel(), pred.ravel())
        return self._trees[m]

    def _unbounded_for(self, m: int, cells: np.ndarray) -> None:
        """Redo robot m's search unbounded when a bounded one does not reach some cell."""
        if math.isinf(self.limits[m]):
            return
        if not np.isfinite(self._tree(m)[0][cells]).all():
            self.limits[m] = math.inf
            self._trees[m] = None
            self._chain[m] = None

    def _chains(self, m: int) -> tuple:
        """
        Return robot m's tree with a sentinel cell (index = cell count) standing for itself.

        (up: each cell's predecessor, the start cell and the sentinel -> the sentinel; path
        length, x and y of each cell, the sentinel at the robot with length 0); kept.
        """
        if self._chain[m] is None:
            dist, pred = self._tree(m)
            size = len(self._cx)
            rx, ry = self.robots[m]
            self._chain[m] = (np.append(np.where(pred >= 0, pred, size), size),
                              np.append(dist, 0.0), np.append(self._cx, rx),
                              np.append(self._cy, ry))
        return self._chain[m]

    def _rows(self, rows: Optional[np.ndarray]) -> np.ndarray:
        return (np.arange(len(self.robots)) if rows is None
                else np.asarray(rows, dtype=int).reshape(-1))

    def _cells(self, points: np.ndarray) -> np.ndarray:
        g = self.space.grid
        cols = np.clip(np.floor((points[:, 0] - g.xmin) / g.resolution).astype(int), 0,
                       g.nx - 1)
        rows = np.clip(np.floor((points[:, 1] - g.ymin) / g.resolution).astype(int), 0,
                       g.ny - 1)
        return rows * g.nx + cols

    def _at_robot(self, points: np.ndarray, rows: np.ndarray) -> np.ndarray:
        """Return (len(rows), K): point k is robot rows[i]'s own position."""
        robots = self.robots[rows]
        return np.hypot(points[None, :, 0] - robots[:, None, 0],
                        points[None, :, 1] - robots[:, None, 1]) <= 1e-3

    def distance(self, points: np.ndarray, rows: Optional[np.ndarray] = None) -> np.ndarray:
        """
        Return (M, K) path lengths from each robot to each point (inf: unreachable).

        rows: only these robots (indices), (len(rows), K); None: every robot.
        """
        rows = self._rows(rows)
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        cells = self._cells(pts)
        for m in rows:
            self._unbounded_for(int(m), cells)
        last = np.hypot(pts[:, 0] - self._cx[cells], pts[:, 1] - self._cy[cells])
        out = np.array([self._tree(int(m))[0][cells] + last for m in rows]).reshape(
            len(rows), -1)
        out[self._at_robot(pts, rows)] = 0.0
        return out

    def positions(self, points: np.ndarray, reach: np.ndarray,
                  rows: Optional[np.ndarray] = None) -> np.ndarray:
        """
        Return (M, K, H, 2): robot m after driving reach[m, h] metres along its path to point k.

        The path runs robot -> its start cell -> cell centres -> the point's cell -> the point,
        straight between them; a robot that arrives stops at the point, one that cannot reach
        the point stays where it is. rows: only these robots (indices; reach then has a row
        per robot of rows); None: every robot.
        """
        rows = self._rows(rows)
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        reach = np.asarray(reach, dtype=float).reshape(len(rows), -1)
        cells = self._cells(pts)
        total = self.distance(pts, rows)
        size = len(self._cx)                    # the sentinel index: the robot itself
        k = np.arange(len(pts))[:, None]
        out = np.empty((len(rows), len(pts), reach.shape[1], 2))
        for i, m in enumerate(rows):
            up, cd_of, cx_of, cy_of = self._chains(int(m))
            ok = np.isfinite(total[i]) & (total[i] > 0.0)
            node = np.where(ok, cells, size)
            # the path backwards as cell indices: the point's cell, ..., the start cell
            chain: list[np.ndarray] = []
            while not (node == size).all() and len(chain) <= size:
                chain.append(node)
                node = up[node]
            chain.append(node)
            nodes = np.array(chain)                                           # (L, K)
            cx = np.vstack([pts[:, 0], cx_of[nodes]])                         # (L + 1, K)
            cy = np.vstack([pts[:, 1], cy_of[nodes]])
            cd = np.vstack([np.where(ok, total[i], 0.0), cd_of[nodes]])
            # first chain point (from the far end) no farther than the reach, and the one before
            r = reach[i][None, None, :]                                          # (1, 1, H)
            idx = np.argmax(cd[:, :, None] <= r + 1e-12, axis=0)                 # (K, H)
            before = np.maximum(idx - 1, 0)
            d0, d1 = cd[idx, k], cd[before, k]
            span = d1 - d0
            wide = span > 1e-12
            frac = np.clip(np.where(wide, (r[0] - d0) / np.where(wide, span, 1.0), 0.0),
                           0.0, 1.0)
            out[i, :, :, 0] = cx[idx, k] + frac * (cx[before, k] - cx[idx, k])
            out[i, :, :, 1] = cy[idx, k] + frac * (cy[before, k] - cy[idx, k])
            out[i, ~ok] = self.robots[m]
        return out


def _grid_graph(free: np.ndarray, resolution: float) -> coo_matrix:
    """
    Return the sparse 16-connected graph of free cells.

    Straight, diagonal and knight moves (path lengths within 3 % of the straight line, where
    8 neighbours give up to 8 %); a move is allowed only when every cell it passes is free,
    so a path never squeezes between two occupied cells that touch at a corner.
    """
    ny, nx = free.shape
    index = np.arange(ny * nx).reshape(ny, nx)
    heads, tails, weights = [], [], []
    # (drow, dcol, cells passed on the way besides the two ends)
    moves = ((0, 1, ()), (1, 0, ()), (1, 1, ((1, 0), (0, 1))), (1, -1, ((1, 0), (0, -1))),
             (1, 2, ((0, 1), (1, 1))), (2, 1, ((1, 0), (1, 1))),
             (1, -2, ((0, -1), (1, -1))), (2, -1, ((1, 0), (1, -1))))
    for dr, dc, passed in moves:
        rows = slice(0, ny - dr)
        c0, c1 = max(0, -dc), nx - max(0, dc)
        if rows.stop <= 0 or c1 <= c0:
            continue
        ok = free[rows, c0:c1] & free[dr:ny, c0 + dc:c1 + dc]
        for pr, pc in passed:
            ok &= free[pr:ny - dr + pr, c0 + pc:c1 + pc]
        heads.append(index[rows, c0:c1][ok])
        tails.append(index[dr:ny, c0 + dc:c1 + dc][ok])
        weights.append(np.full(int(ok.sum()), math.hypot(dr, dc) * resolution))
    size = ny * nx
    return coo_matrix((np.concatenate(weights), (np.concatenate(heads), np.concatenate(tails))),
                      shape=(size, size)).tocsr()
