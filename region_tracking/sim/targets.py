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
The targets of the simulated world and their motion models.

The paper gives no speeds; these defaults are ours:

- ``random`` (default): constant speed 0.5 m/s, a new uniformly random heading at random
  times (Poisson, ``heading_change_rate`` per second), mirror reflection at the walls; a
  target that would enter an obstacle turns to a new random heading instead.
- ``waypoints``: each target walks at its speed to a random free point, then picks another.
- ``groups``: pedestrians walking in groups (Section 4.2): a group's centre follows random
  waypoints, members keep a slot around it; a group splits at random times
  (``group_split_rate``); a group that reached its waypoint heads for another group with
  probability ``group_join_prob``, and two groups whose centres meet
  (``group_merge_radius``) merge.

:class:`Targets` holds their state (ids, positions, headings, waypoints, groups) and moves
them; the world (sim/world.py) owns one and gives it its bounds, obstacles, settings and two
random generators: one for the motion, one for placing new targets, so the same seed gives
the same target trajectories whatever the robots do. No rclpy.
"""

from __future__ import annotations

import math
from typing import Any, Sequence

import numpy as np

from region_tracking.sim.obstacles import ObstacleMap

TARGET_MODELS = ('random', 'waypoints', 'groups')


def disc_blocked(xy: np.ndarray, bounds: Sequence[float], obstacles: ObstacleMap,
                 radius: float) -> np.ndarray:
    """Return True where a disc of radius centred at xy leaves the bounds or hits an obstacle."""
    x0, y0, x1, y1 = bounds
    hit = ((xy[:, 0] < x0 + radius) | (xy[:, 0] > x1 - radius)
           | (xy[:, 1] < y0 + radius) | (xy[:, 1] > y1 - radius))
    if len(obstacles.circles) or len(obstacles.segments):
        hit |= obstacles.inside(xy, radius)
    return hit


class Targets:
    """
    The targets of a world and their motion (see the module docstring).

    config is the world's :class:`~region_tracking.sim.world.WorldConfig` (target_model,
    target_speed, target_radius, heading_change_rate and the group_* settings). Arrays are
    in insertion order; ``ids`` are the integer ids :meth:`add` returns.
    """

    def __init__(self, config: Any, bounds: Sequence[float], obstacles: ObstacleMap,
                 rng: np.random.Generator, place_rng: np.random.Generator) -> None:
        """Start without targets; rng moves them, place_rng places new ones."""
        self.config = config
        self.bounds = tuple(float(v) for v in bounds)
        self.obstacles = obstacles
        self.rng = rng
        self.place_rng = place_rng
        #: World time of the current step (s): groups time their splits and merges by it.
        self.now = 0.0
        self._next_id = 0
        self.ids = np.zeros(0, dtype=int)
        self.xy = np.zeros((0, 2))
        self.heading = np.zeros(0)
        self.waypoint = np.zeros((0, 2))
        self.group = np.zeros(0, dtype=int)
        self.offset = np.zeros((0, 2))
        # groups (model 'groups'): id -> [centre(2), waypoint(2), merge_after, follow_id]
        self.groups: dict[int, np.ndarray] = {}
        self._next_group_id = 0

    def add(self, xy=None, now: float = 0.0) -> int:
        """Add a target at now (at a random free point when xy is None); return its id."""
        self.now = now
        if xy is None:
            xy = self._random_free_point(self.place_rng, self.config.target_radius)
        xy = np.asarray(xy, dtype=float).reshape(2)
        if not np.all(np.isfinite(xy)) or self.blocked(xy[None, :])[0]:
            raise ValueError(f'target position {xy.tolist()} is outside the world or blocked')
        tid = self._next_id
        self._next_id += 1
        rng = self.place_rng
        self.ids = np.append(self.ids, tid)
        self.xy = np.vstack([self.xy, xy])
        self.heading = np.append(self.heading, rng.uniform(-math.pi, math.pi))
        self.waypoint = np.vstack(
            [self.waypoint, self._random_free_point(rng, self.config.target_radius)])
        self.offset = np.vstack([self.offset, [0.0, 0.0]])
        self.group = np.append(self.group, self._group_for_new_target(xy))
        return tid

    def remove(self, tid: int) -> bool:
        """Remove a target by id; return False when there is none."""
        idx = np.flatnonzero(self.ids == int(tid))
        if len(idx) == 0:
            return False
        i = int(idx[0])
        group = int(self.group[i])
        self.ids = np.delete(self.ids, i)
        self.xy = np.delete(self.xy, i, axis=0)
        self.heading = np.delete(self.heading, i)
        self.waypoint = np.delete(self.waypoint, i, axis=0)
        self.offset = np.delete(self.offset, i, axis=0)
        self.group = np.delete(self.group, i)
        if group in self.groups and not np.any(self.group == group):
            del self.groups[group]
        return True

    def step(self, dt: float, now: float) -> None:
        """Move every target by its model over dt s, from the world time now."""
        self.now = now
        if len(self.ids) == 0:
            return
        model = self.config.target_model
        if model == 'random':
            self._step_random(dt)
        elif model == 'waypoints':
            self._step_waypoints(dt)
        else:
            self._step_groups(dt)

    def _step_random(self, dt: float) -> None:
        cfg, rng = self.config, self.rng
        n = len(self.ids)
        change = np.flatnonzero(rng.random(n) < -math.expm1(-cfg.heading_change_rate * dt))
        if len(change):
            self.heading = self.heading.copy()
            self.heading[change] = rng.uniform(-math.pi, math.pi, len(change))
        step = cfg.target_speed * dt
        direction = np.empty_like(self.xy)
        np.cos(self.heading, out=direction[:, 0])
        np.sin(self.heading, out=direction[:, 1])
        new = self.xy + step * direction
        new, self.heading = self._reflect(new, self.heading)
        if len(self.obstacles.circles) or len(self.obstacles.segments):
            hit = self.obstacles.inside(new, cfg.target_radius)
            if np.any(hit):
                new[hit] = self.xy[hit]
                self.heading[hit] = rng.uniform(-math.pi, math.pi, int(hit.sum()))
        self.xy = new

    def _step_waypoints(self, dt: float) -> None:
        cfg = self.config
        self.xy, arrived = self._walk(self.xy, self.waypoint, cfg.target_speed * dt)
        for i in np.flatnonzero(arrived):
            self.waypoint[i] = self._random_free_point(self.rng, cfg.target_radius)
        delta = self.waypoint - self.xy
        self.heading = np.arctan2(delta[:, 1], delta[:, 0])

    def _step_groups(self, dt: float) -> None:
        cfg, rng = self.config, self.rng
        # group centres walk to their waypoints
        for gid in sorted(self.groups):
            g = self.groups[gid]
            leader = self.groups.get(int(g[5]))
            if leader is not None:
                g[2:4] = leader[0:2]
            centre, arrived = self._walk(g[None, 0:2], g[None, 2:4], cfg.target_speed * dt)
            g[0:2] = centre[0]
            if arrived[0]:
                g[2:4] = self._random_free_point(rng, cfg.target_radius)
                g[5] = -1.0
                others = [o for o in sorted(self.groups) if o != gid]
                if others and rng.random() < cfg.group_join_prob:
                    g[5] = float(others[int(rng.integers(len(others)))])
        self._split_groups(dt)
        self._merge_groups()
        # members walk (a little faster) to their slot around the centre
        slots = np.array([self.groups[g][0:2] for g in self.group]) + self.offset
        slots = self._clip_inside(slots, cfg.target_radius)
        old = self.xy
        self.xy, _ = self._walk(self.xy, slots, 1.5 * cfg.target_speed * dt)
        delta = self.xy - old
        moving = np.hypot(delta[:, 0], delta[:, 1]) > 1e-9
        self.heading = np.where(moving, np.arctan2(delta[:, 1], delta[:, 0]), self.heading)

    def _split_groups(self, dt: float) -> None:
        cfg, rng = self.config, self.rng
        p_split = -math.expm1(-cfg.group_split_rate * dt)
        for gid in sorted(self.groups):
            members = np.flatnonzero(self.group == gid)
            if len(members) < 2 or rng.random() >= p_split:
                continue
            count = int(rng.integers(1, len(members)))
            leaving = rng.choice(members, size=count, replace=False)
            new_gid = self._new_group(self.xy[leaving].mean(axis=0), rng)
            self.group[leaving] = new_gid
            self.groups[gid][4] = self.now + 30.0
            self._assign_offsets(leaving, rng)

    def _merge_groups(self) -> None:
        cfg = self.config
        ids = sorted(self.groups)
        for a_i, a in enumerate(ids):
            for b in ids[a_i + 1:]:
                if a not in self.groups or b not in self.groups:
                    continue
                ga, gb = self.groups[a], self.groups[b]
                if ga[4] > self.now or gb[4] > self.now:
                    continue
                if math.hypot(ga[0] - gb[0], ga[1] - gb[1]) > cfg.group_merge_radius:
                    continue
                members = np.flatnonzero((self.group == a) | (self.group == b))
                self.group[members] = a
                del self.groups[b]
                self._assign_offsets(members, self.rng)

    def _group_for_new_target(self, xy: np.ndarray) -> int:
        if self.config.target_model != 'groups':
            return -1
        rng = self.place_rng
        for gid in sorted(self.groups):
            if np.count_nonzero(self.group == gid) < self.config.group_size:
                self.offset[-1] = self._slot_offset(rng)
                return gid
        return self._new_group(xy, rng)

    def _new_group(self, centre: np.ndarray, rng: np.random.Generator) -> int:
        gid = self._next_group_id
        self._next_group_id += 1
        waypoint = self._random_free_point(rng, self.config.target_radius)
        self.groups[gid] = np.array([centre[0], centre[1], waypoint[0], waypoint[1],
                                     self.now + 30.0, -1.0])
        return gid

    def _slot_offset(self, rng: np.random.Generator) -> np.ndarray:
        spread = self.config.group_spread
        angle = rng.uniform(-math.pi, math.pi)
        radius = spread * math.sqrt(rng.random())
        return np.array([radius * math.cos(angle), radius * math.sin(angle)])

    def _assign_offsets(self, members: np.ndarray, rng: np.random.Generator) -> None:
        for i in members:
            self.offset[i] = self._slot_offset(rng)

    def _walk(self, xy: np.ndarray, goal: np.ndarray, step: float):
        """Move points towards goals by at most step; return (new_xy, arrived)."""
        delta = goal - xy
        dist = np.hypot(delta[:, 0], delta[:, 1])
        arrived = dist <= step
        scale = np.where(arrived, 1.0, step / np.maximum(dist, 1e-12))
        new = xy + delta * scale[:, None]
        if len(self.obstacles.circles) or len(self.obstacles.segments):
            hit = self.obstacles.inside(new, self.config.target_radius)
            new[hit] = xy[hit]
            arrived = arrived | hit  # blocked: pick another waypoint
        return new, arrived

    def _reflect(self, xy: np.ndarray, heading: np.ndarray):
        """Mirror points that crossed a wall back inside; mirror their headings too."""
        x0, y0, x1, y1 = self.bounds
        r = self.config.target_radius
        lo_x, hi_x, lo_y, hi_y = x0 + r, x1 - r, y0 + r, y1 - r
        (min_x, min_y), (max_x, max_y) = xy.min(axis=0), xy.max(axis=0)
        if min_x >= lo_x and max_x <= hi_x and min_y >= lo_y and max_y <= hi_y:
            return xy, heading
        x, y = xy[:, 0].copy(), xy[:, 1].copy()
        heading = heading.copy()
        over = x > hi_x
        x[over] = 2.0 * hi_x - x[over]
        under = x < lo_x
        x[under] = 2.0 * lo_x - x[under]
        heading[over | under] = math.pi - heading[over | under]
        over = y > hi_y
        y[over] = 2.0 * hi_y - y[over]
        under = y < lo_y
        y[under] = 2.0 * lo_y - y[under]
        heading[over | under] = -heading[over | under]
        heading = (heading + math.pi) % (2.0 * math.pi) - math.pi
        return np.column_stack([np.clip(x, lo_x, hi_x), np.clip(y, lo_y, hi_y)]), heading

    def _clip_inside(self, xy: np.ndarray, margin: float) -> np.ndarray:
        x0, y0, x1, y1 = self.bounds
        return np.column_stack([np.clip(xy[:, 0], x0 + margin, x1 - margin),
                                np.clip(xy[:, 1], y0 + margin, y1 - margin)])

    def blocked(self, xy: np.ndarray) -> np.ndarray:
        """Return True where a target disc centred at xy would be outside or in an obstacle."""
        return disc_blocked(xy, self.bounds, self.obstacles, self.config.target_radius)

    def _random_free_point(self, rng: np.random.Generator, margin: float) -> np.ndarray:
        x0, y0, x1, y1 = self.bounds
        for _ in range(1000):
            p = np.array([rng.uniform(x0 + margin, x1 - margin),
                          rng.uniform(y0 + margin, y1 - margin)])
            if not self.blocked(p[None, :])[0]:
                return p
        raise RuntimeError('no free point found in the world (obstacles fill it?)')
