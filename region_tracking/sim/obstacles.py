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
Static obstacles of the simulated world: circles and polygons, distances and a 2-D laser.

The whole API is :class:`ObstacleMap` (plus :class:`Circle`, :class:`Polygon`, the
:func:`rectangle` / :func:`wall` builders and :func:`random_circle_field`):

- ``distance(xy)``: signed distance (m) from each point to the nearest obstacle surface,
  negative inside an obstacle;
- ``inside(xy, inflation)``: True where a point lies in an obstacle grown by ``inflation``
  (the "inflated footprint": a robot of radius r collides exactly when its centre is inside
  the footprint inflated by r);
- ``raycast(origin_xy, heading, angles, max_range, extra_circles=...)``: ranges of a planar
  laser at origin_xy, beams at heading + angles (radians, REP 103), first hit on any obstacle
  or extra circle (other robots), ``no_hit`` (default +inf, as REP 117) beyond max_range.

Every method also takes ``extra_circles``, an (K, 3) array-like of moving circles
[x, y, radius] (other robots, targets), so the caller never rebuilds the map for them.
Everything is vectorised with numpy; no rclpy.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Iterable, Optional, Sequence

import numpy as np

ArrayLike = np.ndarray | Sequence


@dataclass(frozen=True)
class Circle:
    """A disc obstacle: centre (x, y) and radius (m)."""

    x: float
    y: float
    radius: float


@dataclass(frozen=True)
class Polygon:
    """A simple polygon obstacle: vertices ((x, y), ...) in order; it closes itself."""

    vertices: tuple

    def __post_init__(self) -> None:
        """Check the polygon has at least three finite vertices."""
        pts = np.asarray(self.vertices, dtype=float)
        if pts.ndim != 2 or pts.shape[1] != 2 or len(pts) < 3 or not np.all(np.isfinite(pts)):
            raise ValueError(f'a polygon needs >= 3 finite (x, y) vertices, got {self.vertices}')
        object.__setattr__(self, 'vertices', tuple(map(tuple, pts.tolist())))


def rectangle(x_min: float, y_min: float, x_max: float, y_max: float) -> Polygon:
    """Return the axis-aligned rectangle [x_min, x_max] x [y_min, y_max] as a Polygon."""
    if not (x_max > x_min and y_max > y_min):
        raise ValueError('rectangle needs x_max > x_min and y_max > y_min')
    return Polygon(((x_min, y_min), (x_max, y_min), (x_max, y_max), (x_min, y_max)))


def wall(x0: float, y0: float, x1: float, y1: float, thickness: float = 0.2) -> Polygon:
    """Return a straight wall from (x0, y0) to (x1, y1) of the given thickness as a Polygon."""
    dx, dy = x1 - x0, y1 - y0
    length = math.hypot(dx, dy)
    if length <= 0.0 or thickness <= 0.0:
        raise ValueError('a wall needs two distinct end points and a positive thickness')
    nx, ny = -dy / length * thickness / 2.0, dx / length * thickness / 2.0
    return Polygon(((x0 + nx, y0 + ny), (x0 - nx, y0 - ny), (x1 - nx, y1 - ny),
                    (x1 + nx, y1 + ny)))


def _as_circles(circles: Optional[ArrayLike]) -> np.ndarray:
    """Return circles as a float (K, 3) array [x, y, r] (empty when None)."""
    if circles is None:
        return np.zeros((0, 3))
    items = []
    for c in circles:
        if isinstance(c, Circle):
            items.append((c.x, c.y, c.radius))
        else:
            items.append(tuple(c))
    arr = np.asarray(items, dtype=float).reshape(-1, 3)
    if not np.all(np.isfinite(arr)) or np.any(arr[:, 2] < 0.0):
        raise ValueError('circles must be finite [x, y, radius] with radius >= 0')
    return arr


def _cross(ax, ay, bx, by):
    return ax * by - ay * bx


class ObstacleMap:
    """
    The static obstacles of a world: discs and polygons, with distance and ray queries.

    circles: iterable of :class:`Circle` or [x, y, r]; polygons: iterable of
    :class:`Polygon` or vertex lists. The map is immutable after construction.
    """

    def __init__(self, circles: Iterable = (), polygons: Iterable = ()) -> None:
        """Build the map from circles and polygons (see the class docstring)."""
        self.circles = _as_circles(list(circles))
        self.polygons = tuple(p if isinstance(p, Polygon) else Polygon(tuple(p))
                              for p in polygons)
        segments = []
        for poly in self.polygons:
            pts = np.asarray(poly.vertices, dtype=float)
            segments.append(np.hstack([pts, np.roll(pts, -1, axis=0)]))
        #: (M, 4) polygon edges [x0, y0, x1, y1].
        self.segments = np.vstack(segments) if segments else np.zeros((0, 4))
        self._poly_index = np.concatenate(
            [np.full(len(p.vertices), i) for i, p in enumerate(self.polygons)]) \
            if self.polygons else np.zeros(0, dtype=int)

    # -- construction helpers -------------------------------------------------------------

    @classmethod
    def from_dict(cls, data: dict) -> 'ObstacleMap':
        """
        Build a map from plain data (YAML): keys 'circles', 'polygons', 'rectangles'.

        circles: [[x, y, r], ...] or a flat [x, y, r, x, y, r, ...] list (ROS parameters
        cannot nest); polygons: [[[x, y], ...], ...]; rectangles: [[x_min, y_min, x_max,
        y_max], ...] or flat, multiples of 4.
        """
        circles = np.asarray(data.get('circles', []) or [], dtype=float)
        if circles.size % 3:
            raise ValueError('circles need 3 numbers each (x, y, r)')
        rects = np.asarray(data.get('rectangles', []) or [], dtype=float)
        if rects.size % 4:
            raise ValueError('rectangles need 4 numbers each (x_min, y_min, x_max, y_max)')
        polygons = [Polygon(tuple(map(tuple, p))) for p in data.get('polygons', []) or []]
        polygons += [rectangle(*r) for r in rects.reshape(-1, 4)]
        return cls(circles.reshape(-1, 3), polygons)

    def to_dict(self) -> dict:
        """Return the map as plain data that :meth:`from_dict` reads back."""
        return {'circles': self.circles.tolist(),
                'polygons': [[list(v) for v in p.vertices] for p in self.polygons]}

    def bounds(self) -> tuple[float, float, float, float]:
        """Return (x_min, y_min, x_max, y_max) of every obstacle (zeros when empty)."""
        xs, ys = [], []
        if len(self.circles):
            c = self.circles
            xs += [np.min(c[:, 0] - c[:, 2]), np.max(c[:, 0] + c[:, 2])]
            ys += [np.min(c[:, 1] - c[:, 2]), np.max(c[:, 1] + c[:, 2])]
        if len(self.segments):
            xs += [self.segments[:, 0].min(), self.segments[:, 0].max()]
            ys += [self.segments[:, 1].min(), self.segments[:, 1].max()]
        if not xs:
            return 0.0, 0.0, 0.0, 0.0
        return float(min(xs)), float(min(ys)), float(max(xs)), float(max(ys))

    def occupancy(self, bounds: Sequence[float], resolution: float) -> np.ndarray:
        """
        Return the occupied cells over bounds at resolution (bool, (ny, nx), row = y).

        A cell is occupied when an obstacle comes within half a cell of its centre, so every
        obstacle (a thin wall too) occupies the cells it touches. This is what the sim
        publishes on ``map`` as a nav_msgs/OccupancyGrid (100 occupied, 0 free).
        """
        xmin, ymin, xmax, ymax = (float(v) for v in bounds)
        nx = max(1, int(math.ceil((xmax - xmin) / resolution - 1e-9)))
        ny = max(1, int(math.ceil((ymax - ymin) / resolution - 1e-9)))
        xs = xmin + (np.arange(nx) + 0.5) * resolution
        ys = ymin + (np.arange(ny) + 0.5) * resolution
        px, py = np.meshgrid(xs, ys)
        pts = np.stack([px.ravel(), py.ravel()], axis=1)
        if not (len(self.circles) or len(self.segments)):
            return np.zeros((ny, nx), dtype=bool)
        return (self.distance(pts) < 0.5 * resolution).reshape(ny, nx)

    # -- queries --------------------------------------------------------------------------

    def distance(self, xy: ArrayLike, extra_circles: Optional[ArrayLike] = None) -> np.ndarray:
        """
        Return the signed distance in metres from each point to the nearest obstacle surface.

        xy is one point (2,) or an (N, 2) array; returns (N,) (a float for one point is
        ``distance(p)[0]``). Negative inside an obstacle; +inf when there is none.
        """
        pts = np.asarray(xy, dtype=float).reshape(-1, 2)
        best = np.full(len(pts), np.inf)
        circles = self.circles
        extra = _as_circles(extra_circles)
        if len(extra):
            circles = np.vstack([circles, extra])
        if len(circles):
            d = np.hypot(pts[:, None, 0] - circles[None, :, 0],
                         pts[:, None, 1] - circles[None, :, 1]) - circles[None, :, 2]
            best = np.minimum(best, d.min(axis=1))
        if len(self.segments):
            best = np.minimum(best, self._polygon_signed_distance(pts))
        return best

    def inside(self, xy: ArrayLike, inflation: float = 0.0,
               extra_circles: Optional[ArrayLike] = None) -> np.ndarray:
        """
        Return True for each point strictly inside an obstacle inflated by ``inflation`` (m).

        A disc robot of radius r at xy collides exactly when ``inside(xy, r)``.
        """
        return self.distance(xy, extra_circles) < inflation

    def raycast(self, origin_xy: ArrayLike, heading: float, angles: ArrayLike,
                max_range: float, extra_circles: Optional[ArrayLike] = None,
                no_hit: float = math.inf) -> np.ndarray:
        """
        Return the ranges (m) of a planar laser at origin_xy with beams at heading + angles.

        angles are relative to heading (e.g. angle_min + i * angle_increment of a LaserScan).
        A beam reports the first obstacle or extra circle it meets within max_range, else
        ``no_hit``. A sensor inside an obstacle reads 0 on every beam. Do not pass the
        sensing robot's own disc in extra_circles.
        """
        origin = np.asarray(origin_xy, dtype=float).reshape(2)
        rel = np.asarray(angles, dtype=float).reshape(-1)
        theta = heading + rel
        dx, dy = np.cos(theta), np.sin(theta)
        ranges = np.full(len(rel), np.inf)
        ox, oy = origin
        circles = self.circles
        extra = _as_circles(extra_circles)
        if len(extra):
            circles = np.vstack([circles, extra])
        if len(circles):
            cx = ox - circles[:, 0]
            cy = oy - circles[:, 1]
            c_term = cx * cx + cy * cy - circles[:, 2] ** 2          # (K,)
            b = dx[:, None] * cx[None, :] + dy[:, None] * cy[None, :]  # (B, K)
            disc = b * b - c_term[None, :]
            with np.errstate(invalid='ignore'):
                t = -b - np.sqrt(disc)
            t = np.where((disc >= 0.0) & (t >= 0.0), t, np.inf)
            ranges = np.minimum(ranges, t.min(axis=1))
        if len(self.segments):
            s = self.segments
            ex, ey = s[:, 2] - s[:, 0], s[:, 3] - s[:, 1]             # (M,)
            px, py = s[:, 0] - ox, s[:, 1] - oy
            denom = _cross(dx[:, None], dy[:, None], ex[None, :], ey[None, :])  # (B, M)
            with np.errstate(divide='ignore', invalid='ignore', over='ignore'):
                t = _cross(px[None, :], py[None, :], ex[None, :], ey[None, :]) / denom
                u = _cross(px[None, :], py[None, :], dx[:, None], dy[:, None]) / denom
            ok = (np.abs(denom) > 1e-12) & (t >= 0.0) & (u >= 0.0) & (u <= 1.0)
            t = np.where(ok, t, np.inf)
            ranges = np.minimum(ranges, t.min(axis=1))
        if self.distance(origin, extra)[0] < 0.0:
            ranges[:] = 0.0
        return np.where(ranges <= max_range, ranges, no_hit)

    # -- internals ------------------------------------------------------------------------

    def _polygon_signed_distance(self, pts: np.ndarray) -> np.ndarray:
        """Signed distance to the nearest polygon (negative inside any polygon)."""
        s = self.segments
        ax, ay = s[None, :, 0], s[None, :, 1]
        ex, ey = s[None, :, 2] - ax, s[None, :, 3] - ay
        qx, qy = pts[:, None, 0] - ax, pts[:, None, 1] - ay
        length2 = np.maximum(ex * ex + ey * ey, 1e-18)
        u = np.clip((qx * ex + qy * ey) / length2, 0.0, 1.0)
        d = np.hypot(qx - u * ex, qy - u * ey)                        # (N, M)
        # even-odd crossing count per polygon for points inside
        y0, y1 = s[None, :, 1], s[None, :, 3]
        straddle = (y0 > pts[:, None, 1]) != (y1 > pts[:, None, 1])
        with np.errstate(divide='ignore', invalid='ignore', over='ignore'):
            x_cross = ax + (pts[:, None, 1] - y0) * ex / (y1 - y0)
        crossing = straddle & (pts[:, None, 0] < x_cross)
        n_poly = len(self.polygons)
        counts = np.zeros((len(pts), n_poly), dtype=int)
        for i in range(n_poly):
            counts[:, i] = crossing[:, self._poly_index == i].sum(axis=1)
        inside_any = np.any(counts % 2 == 1, axis=1)
        dist = d.min(axis=1)
        return np.where(inside_any, -dist, dist)


def random_circle_field(rng: np.random.Generator, count: int,
                        area: tuple[float, float, float, float],
                        radius_range: tuple[float, float] = (0.3, 1.0),
                        keep_clear: Sequence[tuple[float, float, float]] = (),
                        min_gap: float = 0.0, max_tries: int = 10000) -> ObstacleMap:
    """
    Return a map of up to count random discs inside area = (x_min, y_min, x_max, y_max).

    Discs keep at least keep_clear[i][2] metres of free space around each (x, y) of
    keep_clear (start and goal, say) and at least min_gap metres between each other.
    Deterministic for a seeded rng.
    """
    x_min, y_min, x_max, y_max = area
    placed: list[tuple[float, float, float]] = []
    tries = 0
    while len(placed) < count and tries < max_tries:
        tries += 1
        r = float(rng.uniform(*radius_range))
        x = float(rng.uniform(x_min + r, x_max - r))
        y = float(rng.uniform(y_min + r, y_max - r))
        if any(math.hypot(x - kx, y - ky) < r + clear for kx, ky, clear in keep_clear):
            continue
        if any(math.hypot(x - px, y - py) < r + pr + min_gap for px, py, pr in placed):
            continue
        placed.append((x, y, r))
    return ObstacleMap(placed)
