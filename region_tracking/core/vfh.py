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
VFH+ local navigation (Ulrich & Borenstein, ICRA 1998) for a differential-drive robot.

The steps, each a function below, in the order :class:`VfhPlus` runs them:

1. :class:`CertaintyGrid`: a histogram grid of w_s x w_s cells, world-aligned and centred on
   the robot (the active window), updated from laser scans (hit cells gain certainty, cells a
   beam passes through lose it, HIMM style).
2. :func:`primary_histogram`: cell magnitude m = c^2 (a - b d^2) with a - b d_max^2 = 1,
   enlarged by gamma = asin(r_rs / d), r_rs = robot radius + safety distance, summed into
   n = 360 / alpha sectors.
3. :func:`binary_histogram`: thresholds tau_high / tau_low with hysteresis.
4. :func:`masked_histogram`: sectors the robot cannot reach on its turning circles
   (r = v / omega_max) are blocked beyond the limit angles phi_r, phi_l.
5. :func:`candidate_directions`: valleys of free sectors; narrow ones give their centre, wide
   ones k_r + s_max/2, k_l - s_max/2 and the target sector when it lies between.
6. :func:`select_direction`: g(c) = mu1 D(c, k_t) + mu2 D(c, theta / alpha) + mu3 D(c, k_prev).
7. :meth:`VfhPlus.compute`: speed reduced by the obstacle density in the direction of travel
   (V = V_max (1 - min(H^p, h_m) / h_m)) and by the heading error; a forward corridor check
   that never drives into a seen obstacle; no admissible direction -> stop and turn in place;
   goal within tolerance -> stop; no progress for stuck_timeout -> stop (stuck).

Angles follow REP 103 (map frame, yaw 0 = +x, counter-clockwise positive). Sector k covers
the direction k * alpha. No rclpy.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Optional

import numpy as np

from region_tracking.core.geometry import Pose2D, wrap_angle
from region_tracking.core.params import check, param, specs

TWO_PI = 2.0 * math.pi
#: Poses farther than this from the map origin (m) are refused as garbage.
MAX_COORDINATE = 1.0e6


def _pose_ok(pose: Pose2D) -> bool:
    """Return True for a finite pose within MAX_COORDINATE of the origin."""
    return pose.is_finite() and abs(pose.x) < MAX_COORDINATE and abs(pose.y) < MAX_COORDINATE


def _p(default, description: str, low: float, high: float, unit: str = ''):
    """Return a parameter field (region_tracking.core.params) with its [low, high] range."""
    return param(default, f'VFH+: {description}.', low=low, high=high, unit=unit)


@dataclass
class VfhParams:
    """
    Every threshold and weight of VFH+, with defaults for a Segway RMP 200 (radius ~0.4 m).

    Field metadata holds a description and the valid [low, high] range; the navigator node
    turns each field into a declared ROS parameter of the same name.
    """

    # robot
    robot_radius: float = _p(0.4, 'robot disc radius', 0.01, 5.0, 'm')
    safety_distance: float = _p(0.2, 'extra clearance added to the radius', 0.0, 5.0, 'm')
    max_speed: float = _p(0.8, 'top forward speed', 0.0, 5.0, 'm/s')
    max_turn_rate: float = _p(1.2, 'top turn rate', 0.01, 10.0, 'rad/s')
    # certainty grid / active window
    cell_size: float = _p(0.1, 'certainty grid cell size', 0.01, 1.0, 'm')
    window_cells: int = _p(31, 'active window width w_s (odd)', 11, 401, 'cells')
    certainty_max: int = _p(15, 'largest certainty value c_max of a cell', 1, 1000)
    hit_increment: int = _p(15, 'certainty added to a cell a beam ends in', 1, 1000)
    miss_decrement: int = _p(3, 'certainty removed from a cell a beam passes through', 0, 1000)
    magnitude_b: float = _p(1.0, 'b of m = c^2 (a - b d^2), a = 1 + b d_max^2',
                            0.0, 1000.0, '1/m^2')
    # histograms
    sector_deg: float = _p(5.0, 'sector width alpha; 360 / alpha must be whole',
                           1.0, 45.0, 'deg')
    tau_low: float = _p(1500.0, 'binary histogram: a sector below this is free', 0.0, 1e9)
    tau_high: float = _p(3000.0, 'binary histogram: a sector above this is blocked', 0.0, 1e9)
    mask_certainty: int = _p(5, 'cells with certainty >= this block the turning circles',
                             1, 1000)
    wide_valley_sectors: int = _p(16, 's_max: valleys wider than this are wide',
                                  2, 360, 'sectors')
    # cost
    mu_target: float = _p(5.0, 'mu1: weight of the deviation from the target direction',
                          0.0, 1000.0)
    mu_heading: float = _p(2.0, 'mu2: weight of the deviation from the current heading',
                           0.0, 1000.0)
    mu_previous: float = _p(2.0, 'mu3: weight of the deviation from the previous direction',
                            0.0, 1000.0)
    # speed
    speed_density_max: float = _p(6000.0, 'h_m: speed is zero at this polar density',
                                  1.0, 1e9)
    heading_gain: float = _p(2.5, 'turn rate per rad of steering error', 0.01, 100.0, '1/s')
    turn_in_place_angle: float = _p(1.0, 'no forward motion beyond this steering error',
                                    0.05, math.pi, 'rad')
    stop_distance: float = _p(0.15, 'no forward motion with an obstacle this close ahead of '
                              'the robot edge', 0.0, 5.0, 'm')
    # goal and stuck detection
    goal_tolerance: float = _p(0.3, 'goal reached within this distance', 0.01, 100.0, 'm')
    slow_radius: float = _p(1.0, 'speed falls linearly inside this distance of the goal',
                            0.0, 100.0, 'm')
    stuck_timeout: float = _p(20.0, 'stuck when the best goal distance improved less than '
                              'stuck_progress in this time', 0.5, 3600.0, 's')
    stuck_progress: float = _p(0.5, 'progress that resets the stuck timer', 0.01, 100.0, 'm')
    goal_refresh_distance: float = _p(1.0, 'a new goal this close to the current one is a '
                                      'refresh: the stuck timer keeps running', 0.0, 100.0, 'm')

    def __post_init__(self) -> None:
        """Refuse values out of range or inconsistent with each other."""
        for spec in specs(VfhParams):
            value = getattr(self, spec.name)
            if spec.kind is int and isinstance(value, float) and value.is_integer():
                value = int(value)
            reason = check(spec, value)
            if reason:
                raise ValueError(f'{spec.name} {reason}')
        if int(self.window_cells) % 2 != 1:
            raise ValueError(f'window_cells must be odd, got {self.window_cells}')
        if abs(360.0 / self.sector_deg - round(360.0 / self.sector_deg)) > 1e-9:
            raise ValueError(f'360 / sector_deg must be whole, got {self.sector_deg}')
        if self.tau_low > self.tau_high:
            raise ValueError('tau_low must not exceed tau_high')
        if self.speed_density_max <= self.tau_high:
            raise ValueError('speed_density_max (h_m) must exceed tau_high, or a free sector '
                             'could have zero speed')
        if self.hit_increment > self.certainty_max or self.mask_certainty > self.certainty_max:
            raise ValueError('hit_increment and mask_certainty must not exceed certainty_max')

    @property
    def sectors(self) -> int:
        """Return the number n of polar sectors."""
        return int(round(360.0 / self.sector_deg))

    @property
    def alpha(self) -> float:
        """Return the sector width in radians."""
        return math.radians(self.sector_deg)

    @property
    def enlarged_radius(self) -> float:
        """Return r_rs = robot radius + safety distance (m)."""
        return self.robot_radius + self.safety_distance

    @property
    def d_max(self) -> float:
        """Return the distance of the active window's corner, sqrt(2) (w_s - 1) / 2 cells (m)."""
        return math.sqrt(2.0) * (self.window_cells - 1) / 2.0 * self.cell_size

    @property
    def magnitude_a(self) -> float:
        """Return the constant a of m = c^2 (a - b d^2), from a - b d_max^2 = 1."""
        return 1.0 + self.magnitude_b * self.d_max ** 2


# -- step 1: certainty grid ---------------------------------------------------------------

class CertaintyGrid:
    """
    A w_s x w_s certainty grid, world-aligned, that scrolls to stay centred on the robot.

    Cell (i, j) of :attr:`values` is the world cell (ix0 - h + i, iy0 - h + j), h = (w_s - 1)
    / 2, where (ix0, iy0) = floor(robot / cell_size); its centre is ((ix + 0.5) cell, ...).
    """

    def __init__(self, params: VfhParams) -> None:
        """Start with an empty grid centred on the world origin."""
        self.params = params
        self.size = int(params.window_cells)
        self.half = (self.size - 1) // 2
        self.values = np.zeros((self.size, self.size), dtype=np.int32)
        self.centre = (0, 0)

    def clear(self) -> None:
        """Forget every cell."""
        self.values[:] = 0

    def recentre(self, x: float, y: float) -> None:
        """Scroll the grid so that the robot at (x, y) is in the centre cell."""
        cell = self.params.cell_size
        new = (int(math.floor(x / cell)), int(math.floor(y / cell)))
        dx, dy = new[0] - self.centre[0], new[1] - self.centre[1]
        if dx == 0 and dy == 0:
            return
        self.centre = new
        if abs(dx) >= self.size or abs(dy) >= self.size:
            self.values[:] = 0
            return
        shifted = np.zeros_like(self.values)
        src_x = slice(max(dx, 0), self.size + min(dx, 0))
        dst_x = slice(max(-dx, 0), self.size + min(-dx, 0))
        src_y = slice(max(dy, 0), self.size + min(dy, 0))
        dst_y = slice(max(-dy, 0), self.size + min(-dy, 0))
        shifted[dst_x, dst_y] = self.values[src_x, src_y]
        self.values = shifted

    def _index(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return grid indices (i, j) of world points (N, 2) and a mask of those in the window."""
        return self._index_grid(xy[:, 0], xy[:, 1])

    def _index_grid(self, x: np.ndarray,
                    y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return grid indices (i, j) of world points given as x and y arrays, and a mask."""
        cell = self.params.cell_size
        i = np.floor(x / cell).astype(np.int64) - self.centre[0] + self.half
        j = np.floor(y / cell).astype(np.int64) - self.centre[1] + self.half
        ok = (i >= 0) & (i < self.size) & (j >= 0) & (j < self.size)
        return i, j, ok

    def _cells(self, flat: np.ndarray) -> np.ndarray:
        """Return the distinct flat cell indices, sorted (np.unique by a mask: no sort)."""
        mask = np.zeros(self.size * self.size, dtype=bool)
        mask[flat] = True
        return np.flatnonzero(mask)

    def add_scan(self, sensor: Pose2D, angles: np.ndarray, ranges: np.ndarray,
                 range_min: float, range_max: float) -> int:
        """
        Fold one planar scan taken at sensor (map frame) into the grid; return beams used.

        A finite range in [range_min, range_max] is a hit: the cell it ends in gains
        hit_increment (up to certainty_max). Cells a beam passes through (up to one cell
        short of the hit, or to the window edge for a beam with no return, +inf or beyond
        range_max) lose miss_decrement. NaN and ranges below range_min are ignored.
        """
        p = self.params
        angles = np.asarray(angles, dtype=float).reshape(-1)
        ranges = np.asarray(ranges, dtype=float).reshape(-1)
        if len(angles) != len(ranges) or not _pose_ok(sensor):
            return 0
        self.recentre(sensor.x, sensor.y)
        with np.errstate(invalid='ignore'):
            hit = np.isfinite(ranges) & (ranges >= range_min) & (ranges <= range_max)
            no_return = (np.isposinf(ranges) | (np.isfinite(ranges) & (ranges > range_max))) \
                & (range_max > 0.0)
        used = hit | no_return
        if not np.any(used):
            return 0
        theta = sensor.yaw + angles[used]
        ux, uy = np.cos(theta), np.sin(theta)
        reach = p.d_max + p.cell_size
        length = np.where(hit[used], ranges[used] - p.cell_size, np.minimum(range_max, reach))
        length = np.clip(length, 0.0, reach)
        # A miss only lowers certainty that is there: over an all-zero window (open space)
        # tracing the beams' free cells would change nothing.
        if p.miss_decrement > 0 and self.values.any():
            step = 0.5 * p.cell_size
            t = np.arange(0.0, reach, step)
            along = t[None, :] < length[:, None]
            px = sensor.x + ux[:, None] * t[None, :]
            py = sensor.y + uy[:, None] * t[None, :]
            # the cells of every sample at once (as _index does per point), then the mask
            i, j, ok = self._index_grid(px, py)
            ok &= along
            if np.any(ok):
                flat = self._cells((i * self.size + j)[ok])
                view = self.values.reshape(-1)
                view[flat] = np.maximum(view[flat] - p.miss_decrement, 0)
        hits = hit[used]
        if np.any(hits):
            r = ranges[used][hits]
            end = np.column_stack([sensor.x + ux[hits] * r, sensor.y + uy[hits] * r])
            i, j, ok = self._index(end)
            flat = self._cells(i[ok] * self.size + j[ok])
            view = self.values.reshape(-1)
            view[flat] = np.minimum(view[flat] + p.hit_increment, p.certainty_max)
        return int(np.count_nonzero(used))

    def occupied(self, minimum: int = 1) -> tuple[np.ndarray, np.ndarray]:
        """Return centres (K, 2) of cells with certainty >= minimum and their values (K,)."""
        i, j = np.nonzero(self.values >= minimum)
        cell = self.params.cell_size
        xs = (i + self.centre[0] - self.half + 0.5) * cell
        ys = (j + self.centre[1] - self.half + 0.5) * cell
        return np.column_stack([xs, ys]), self.values[i, j].astype(float)


# -- steps 2-6: histograms and direction --------------------------------------------------

def sector_distance(c1, c2, n: int):
    """Circular distance D(c1, c2) = min(|c1 - c2|, |c1 - c2 - n|, |c1 - c2 + n|) in sectors."""
    d = np.abs(np.mod(np.asarray(c1, dtype=float) - np.asarray(c2, dtype=float), n))
    return np.minimum(d, n - d)


def primary_histogram(cells_xy: np.ndarray, certainty: np.ndarray, robot_xy,
                      params: VfhParams) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """
    Return the primary polar histogram H^p (n,) plus each cell's distance and direction.

    cells_xy (K, 2) and certainty (K,) are the occupied cells of the active window.
    H^p_k sums m = c^2 (a - b d^2) over cells whose enlarged span beta +- gamma,
    gamma = asin(r_rs / d), contains k alpha. A cell already inside r_rs (the robot is in its
    safety margin) is enlarged by the robot radius plus half a cell diagonal only, so that the
    directions that lead out of the margin stay open (the paper's gamma would block the
    whole half plane and, in a corner, everything); inside that hard radius gamma = pi / 2.
    """
    n = params.sectors
    cells_xy = np.asarray(cells_xy, dtype=float).reshape(-1, 2)
    rx, ry = float(robot_xy[0]), float(robot_xy[1])
    dx, dy = cells_xy[:, 0] - rx, cells_xy[:, 1] - ry
    d = np.hypot(dx, dy)
    beta = np.mod(np.arctan2(dy, dx), TWO_PI)
    if len(d) == 0:
        return np.zeros(n), d, beta
    m = np.asarray(certainty, dtype=float) ** 2 * np.maximum(
        params.magnitude_a - params.magnitude_b * d ** 2, 0.0)
    r_rs = params.enlarged_radius
    r_hard = params.robot_radius + math.sqrt(0.5) * params.cell_size
    with np.errstate(divide='ignore', invalid='ignore'):
        gamma = np.where(d > r_rs, np.arcsin(np.clip(r_rs / d, 0.0, 1.0)),
                         np.arcsin(np.clip(r_hard / d, 0.0, 1.0)))
    centres = np.arange(n) * params.alpha
    diff = np.abs(np.mod(centres[None, :] - beta[:, None] + math.pi, TWO_PI) - math.pi)
    covered = diff <= gamma[:, None] + 1e-12
    return m @ covered, d, beta


def binary_histogram(primary: np.ndarray, previous: Optional[np.ndarray],
                     tau_low: float, tau_high: float) -> np.ndarray:
    """Return H^b (bool, True = blocked): > tau_high blocked, < tau_low free, else previous."""
    blocked = primary > tau_high
    if previous is None:
        return blocked | (primary >= tau_low)
    keep = (primary >= tau_low) & (primary <= tau_high)
    return np.where(keep, previous, blocked)


def turning_limits(cells_xy: np.ndarray, beta: np.ndarray, pose: Pose2D, speed: float,
                   params: VfhParams) -> tuple[float, float]:
    """
    Return the limit angles (phi_r, phi_l), relative to the heading, of the masked histogram.

    The turning circles of radius r = |speed| / max_turn_rate are centred to the right and
    left of the robot; a cell closer than r + r_rs to one blocks that side beyond its
    direction. Both start at -pi / +pi (straight back: nothing blocked); a robot (nearly)
    standing still, r < cell_size / 2, turns on the spot and has no limits.
    """
    phi_r, phi_l = -math.pi, math.pi
    r = abs(speed) / params.max_turn_rate
    if len(beta) == 0 or r < 0.5 * params.cell_size:
        # standing (or nearly): a differential drive turns on the spot, nothing is masked
        return phi_r, phi_l
    s, c = math.sin(pose.yaw), math.cos(pose.yaw)
    right = (pose.x + r * s, pose.y - r * c)
    left = (pose.x - r * s, pose.y + r * c)
    rel = np.mod(beta - pose.yaw + math.pi, TWO_PI) - math.pi
    reach = r + params.enlarged_radius
    d_right = np.hypot(cells_xy[:, 0] - right[0], cells_xy[:, 1] - right[1])
    d_left = np.hypot(cells_xy[:, 0] - left[0], cells_xy[:, 1] - left[1])
    block_r = (rel < 0.0) & (d_right < reach)
    block_l = (rel > 0.0) & (d_left < reach)
    if np.any(block_r):
        phi_r = float(rel[block_r].max())
    if np.any(block_l):
        phi_l = float(rel[block_l].min())
    return phi_r, phi_l


def masked_histogram(binary: np.ndarray, heading: float, phi_r: float, phi_l: float,
                     params: VfhParams) -> np.ndarray:
    """Return H^m (bool, True = blocked): blocked in H^b or outside (phi_r, phi_l)."""
    centres = np.arange(params.sectors) * params.alpha
    rel = np.mod(centres - heading + math.pi, TWO_PI) - math.pi
    reachable = (rel > phi_r) & (rel < phi_l)
    if phi_r <= -math.pi and phi_l >= math.pi:
        reachable[:] = True
    return binary | ~reachable


def valleys(masked: np.ndarray) -> list[tuple[int, int]]:
    """
    Return the valleys of free sectors as (k_r, k_l) borders, counter-clockwise inclusive.

    A valley may wrap past sector 0 (k_l < k_r). All free gives [(0, n - 1)]; none, [].
    """
    n = len(masked)
    free = ~np.asarray(masked, dtype=bool)
    if not np.any(free):
        return []
    if np.all(free):
        return [(0, n - 1)]
    start = int(np.argmax(~free))          # a blocked sector: runs never straddle it
    out = []
    k = 0
    while k < n:
        idx = (start + k) % n
        if free[idx]:
            first = idx
            while k < n and free[(start + k) % n]:
                k += 1
            out.append((first, (start + k - 1) % n))
        else:
            k += 1
    return out


def candidate_directions(masked: np.ndarray, target_sector: float,
                         params: VfhParams) -> list[float]:
    """
    Return candidate directions (sector units, may be fractional) from the valleys.

    Narrow valley (width <= s_max): its centre. Wide valley: k_r + s_max / 2,
    k_l - s_max / 2, and the target sector when it lies between those two.
    """
    n = len(masked)
    s_max = params.wide_valley_sectors
    out: list[float] = []
    for k_r, k_l in valleys(masked):
        width = (k_l - k_r) % n + 1
        if width == n:
            out.append(float(np.mod(target_sector, n)))
            continue
        if width <= s_max:
            out.append(float(np.mod(k_r + (width - 1) / 2.0, n)))
            continue
        c_r = k_r + s_max / 2.0
        c_l = k_r + (width - 1) - s_max / 2.0
        out += [float(np.mod(c_r, n)), float(np.mod(c_l, n))]
        offset = np.mod(target_sector - c_r, n)
        if offset <= c_l - c_r:
            out.append(float(np.mod(target_sector, n)))
    return out


def select_direction(candidates: list[float], target_sector: float, heading_sector: float,
                     previous_sector: float, params: VfhParams) -> Optional[float]:
    """
    Return the candidate of least cost g(c) (sector units), or None without candidates.

    Ties (costs within 1e-6) go to the candidate furthest to the right of the heading, a
    keep-right rule: two robots meeting head-on then pass each other instead of both
    swerving to the same side of the map.
    """
    if not candidates:
        return None
    n = params.sectors
    c = np.asarray(candidates, dtype=float)
    cost = (params.mu_target * sector_distance(c, target_sector, n)
            + params.mu_heading * sector_distance(c, heading_sector, n)
            + params.mu_previous * sector_distance(c, previous_sector, n))
    tied = np.flatnonzero(cost <= cost.min() + 1e-6)
    rel = np.mod(c[tied] - heading_sector + n / 2.0, n) - n / 2.0     # > 0: left of heading
    return float(c[tied[int(np.argmin(rel))]])


# -- step 7: the navigator ----------------------------------------------------------------

IDLE = 'idle'
DRIVING = 'driving'
BLOCKED = 'blocked'
REACHED = 'reached'
STUCK = 'stuck'


@dataclass
class VfhCommand:
    """One control output: velocity, what the navigator is doing, and why."""

    linear: float
    angular: float
    status: str
    #: chosen steering direction (map frame, rad), None when there is none.
    direction: Optional[float] = None
    #: distance left to the goal (m), None without a goal.
    goal_distance: Optional[float] = None


class VfhPlus:
    """
    VFH+ point-to-point navigator: scans in, goal in, (v, omega) out.

    Call :meth:`add_scan` for every scan and :meth:`compute` at the control rate; times are
    in seconds of whatever clock the caller uses (sim time in the node).
    """

    def __init__(self, params: Optional[VfhParams] = None) -> None:
        """Start with no goal and an empty certainty grid."""
        self.params = params or VfhParams()
        self.grid = CertaintyGrid(self.params)
        self.goal: Optional[tuple[float, float]] = None
        self.status = IDLE
        self._binary: Optional[np.ndarray] = None
        self._previous: Optional[float] = None
        self._turn_sign = 1.0
        self._best_distance = math.inf
        self._best_time = 0.0
        self._last_xy: Optional[tuple[float, float]] = None
        #: last histograms, for inspection and plotting
        self.primary = np.zeros(self.params.sectors)
        self.masked = np.zeros(self.params.sectors, dtype=bool)

    def set_params(self, params: VfhParams) -> None:
        """Replace the parameters (a new grid size starts an empty grid)."""
        resize = (params.window_cells != self.params.window_cells
                  or params.cell_size != self.params.cell_size)
        self.params = params
        if resize:
            self.grid = CertaintyGrid(params)
        else:
            self.grid.params = params
        self._binary = None
        self._previous = None

    def set_goal(self, x: float, y: float, now: float) -> bool:
        """
        Drive to (x, y) from now on, replacing any goal; False for a non-finite goal.

        A goal within goal_refresh_distance of the current one is a refresh (planners
        re-send their goal at a rate): the stuck clock keeps running, with the progress
        reference shifted by the goal's move, and a stuck navigator stays stuck. Any other
        goal starts afresh.
        """
        if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(now)):
            return False
        new = (float(x), float(y))
        old = self.goal
        self.goal = new
        if old is not None and math.hypot(new[0] - old[0], new[1] - old[1]) \
                <= self.params.goal_refresh_distance:
            if self._last_xy is not None and math.isfinite(self._best_distance):
                px, py = self._last_xy
                self._best_distance += (math.hypot(new[0] - px, new[1] - py)
                                        - math.hypot(old[0] - px, old[1] - py))
            if self.status != STUCK:
                self.status = DRIVING
            return True
        self.status = DRIVING
        self._best_distance = math.inf
        self._best_time = now
        self._previous = None
        return True

    def restart_stuck_timer(self, now: float) -> None:
        """Start the stuck clock afresh at now (after a pause in which the robot stood)."""
        if math.isfinite(now):
            self._best_distance = math.inf
            self._best_time = now

    def clear_goal(self) -> None:
        """Forget the goal: zero velocity from now on."""
        self.goal = None
        self.status = IDLE

    def add_scan(self, sensor: Pose2D, angles, ranges, range_min: float,
                 range_max: float) -> int:
        """Fold a scan taken at sensor (map frame) into the certainty grid; see CertaintyGrid."""
        return self.grid.add_scan(sensor, angles, ranges, range_min, range_max)

    def compute(self, pose: Pose2D, speed: float, now: float) -> VfhCommand:
        """
        Return the command for the robot at pose (map frame) moving at speed (m/s) at now.

        Zero velocity without a goal, for a bad pose, at the goal and when stuck; turning in
        place (zero forward speed) when no direction is admissible.
        """
        p = self.params
        if self.goal is None:
            self.status = IDLE
            return VfhCommand(0.0, 0.0, IDLE)
        if not (_pose_ok(pose) and math.isfinite(speed) and math.isfinite(now)):
            return VfhCommand(0.0, 0.0, self.status)
        gx, gy = self.goal
        self._last_xy = (pose.x, pose.y)
        dist = math.hypot(gx - pose.x, gy - pose.y)
        if self.status in (REACHED, STUCK):
            return VfhCommand(0.0, 0.0, self.status, goal_distance=dist)
        if dist <= p.goal_tolerance:
            self.status = REACHED
            return VfhCommand(0.0, 0.0, REACHED, goal_distance=dist)
        if dist < self._best_distance - p.stuck_progress or self._best_distance == math.inf:
            self._best_distance = dist
            self._best_time = now
        elif now - self._best_time > p.stuck_timeout:
            self.status = STUCK
            return VfhCommand(0.0, 0.0, STUCK, goal_distance=dist)

        self.grid.recentre(pose.x, pose.y)
        n, alpha = p.sectors, p.alpha
        cells, certainty = self.grid.occupied(1)
        primary, d, beta = primary_histogram(cells, certainty, (pose.x, pose.y), p)
        self._binary = binary_histogram(primary, self._binary, p.tau_low, p.tau_high)
        strong = certainty >= p.mask_certainty
        phi_r, phi_l = turning_limits(cells[strong], beta[strong], pose, speed, p)
        masked = masked_histogram(self._binary, pose.yaw, phi_r, phi_l, p)
        self.primary, self.masked = primary, masked

        target = math.atan2(gy - pose.y, gx - pose.x)
        k_t = np.mod(target, TWO_PI) / alpha
        k_theta = np.mod(pose.yaw, TWO_PI) / alpha
        k_prev = self._previous if self._previous is not None else k_theta
        chosen = select_direction(candidate_directions(masked, k_t, p), k_t, k_theta, k_prev,
                                  p)
        if chosen is None:
            # no admissible direction: stop and turn in place (a disc robot may always turn)
            self.status = BLOCKED
            self._previous = None
            return VfhCommand(0.0, self._turn_sign * p.max_turn_rate, BLOCKED,
                              goal_distance=dist)
        self.status = DRIVING
        self._previous = chosen
        direction = wrap_angle(chosen * alpha)
        error = wrap_angle(direction - pose.yaw)
        if error != 0.0:
            self._turn_sign = math.copysign(1.0, error)
        angular = float(np.clip(p.heading_gain * error, -p.max_turn_rate, p.max_turn_rate))
        # speed: obstacle density in the chosen direction, steering error, goal distance
        h_c = float(primary[int(round(chosen)) % n])
        v = p.max_speed * (1.0 - min(h_c, p.speed_density_max) / p.speed_density_max)
        v *= max(0.0, 1.0 - abs(error) / p.turn_in_place_angle)
        if p.slow_radius > 0.0:
            v *= min(1.0, dist / p.slow_radius)
        if v > 0.0 and self._blocked_ahead(cells[strong], pose):
            v = 0.0
        return VfhCommand(float(v), angular, DRIVING, direction=direction, goal_distance=dist)

    def _blocked_ahead(self, cells: np.ndarray, pose: Pose2D) -> bool:
        """Return True when a certain cell lies in the corridor just ahead of the robot."""
        if len(cells) == 0:
            return False
        p = self.params
        c, s = math.cos(pose.yaw), math.sin(pose.yaw)
        dx, dy = cells[:, 0] - pose.x, cells[:, 1] - pose.y
        ahead = dx * c + dy * s
        side = -dx * s + dy * c
        reach = p.robot_radius + p.stop_distance + 0.5 * p.cell_size
        return bool(np.any((ahead > 0.0) & (ahead < reach)
                           & (np.abs(side) < p.robot_radius + 0.5 * p.cell_size)))
