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
Receding-horizon team coverage: where should each robot go so the team sees most targets soon.

One algorithm, two users: the simulation-only upper bound (region_tracking/sim/central.py)
feeds it the true state (every target's position and velocity, every robot), and the
distributed ``horizon_cover`` strategy feeds it what one robot knows (its teammates' last
reports, targets tracked from consecutive reports) and takes only its own goal.

:func:`plan_team` predicts every target at constant velocity for ``horizon`` seconds (steps
of ``step``), drives every robot in a straight line at its top speed towards a candidate goal
(and stops there; with a map, along its shortest free-space path, see ``travel``), and
scores a joint choice of goals by the weighted count of (target, time step) pairs within
``cover_radius`` of some robot, later steps discounted by ``discount`` per second.
Candidates: the targets predicted at each of ``lead_times``, midpoints of close pairs, a
lattice of ``grid_step`` m, the robots' own positions and their previous goals moved with the
targets they covered. The choice: greedy (largest gain first, over every robot and
candidate), then ``rounds`` of coordinate ascent (each robot in turn takes its best candidate
given the others). Commitment: a robot keeps its previous goal unless another candidate is
better by ``switch_margin`` (fraction of the best score). An optional ``bonus`` per candidate
(e.g. the value of space nobody has seen lately) breaks ties for robots that cover nothing.
Pure numpy, deterministic.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Optional, Sequence

import numpy as np


@dataclass(frozen=True)
class HorizonConfig:
    """Prediction, candidates and commitment of :func:`plan_team` (m, s, m/s)."""

    cover_radius: float = 7.5
    horizon: float = 10.0
    step: float = 1.0
    discount: float = 0.9
    lead_times: tuple = (0.0, 3.0, 6.0)
    grid_step: float = 5.0
    rounds: int = 2
    switch_margin: float = 0.05
    tail: float = 0.0          # s beyond the horizon, in steps of tail_step (far targets)
    tail_step: float = 5.0
    #: Prediction uncertainty (0 = exact predictions: a target is seen or not). > 0: a
    #: target predicted t s ahead is somewhere around its prediction with a spread of
    #: sigma0 + uncertainty * speed * t (m; speed: its own, at least the mean of the
    #: targets'), and counts as seen with the probability that it lies within
    #: cover_radius; the team's worth is then the expected count (a target two robots may
    #: see counts 1 - (1 - p1) (1 - p2)).
    uncertainty: float = 0.0
    sigma0: float = 0.0

    def times(self) -> np.ndarray:
        """Return the prediction instants (s from now): step .. horizon, then the tail."""
        count = max(1, int(round(self.horizon / self.step)))
        near = self.step * np.arange(1, count + 1)
        if self.tail <= 0.0:
            return near
        far = near[-1] + self.tail_step * np.arange(1, int(round(self.tail / self.tail_step)) + 1)
        return np.concatenate([near, far])

    def durations(self) -> np.ndarray:
        """Return the time each prediction instant stands for (s)."""
        times = self.times()
        return np.diff(np.concatenate([[0.0], times]))


def predict(targets_xy: np.ndarray, targets_v: np.ndarray, times: np.ndarray,
            bounds: Sequence[float]) -> np.ndarray:
    """Return (H, N, 2) constant-velocity predictions, clamped into the bounds."""
    xy = np.asarray(targets_xy, dtype=float).reshape(-1, 2)
    v = np.asarray(targets_v, dtype=float).reshape(-1, 2)
    pred = xy[None, :, :] + times[:, None, None] * v[None, :, :]
    xmin, ymin, xmax, ymax = (float(b) for b in bounds)
    pred[..., 0] = np.clip(pred[..., 0], xmin, xmax)
    pred[..., 1] = np.clip(pred[..., 1], ymin, ymax)
    return pred


def candidates(robots_xy: np.ndarray, targets_xy: np.ndarray, targets_v: np.ndarray,
               bounds: Sequence[float], config: HorizonConfig,
               extra: Optional[np.ndarray] = None) -> np.ndarray:
    """Return the candidate goals (K, 2) (see the module), inside the bounds."""
    parts = [np.asarray(robots_xy, dtype=float).reshape(-1, 2)]
    if extra is not None:
        parts.append(np.asarray(extra, dtype=float).reshape(-1, 2))
    xy = np.asarray(targets_xy, dtype=float).reshape(-1, 2)
    lead = np.asarray(config.lead_times, dtype=float)
    if len(xy):
        pred = predict(xy, targets_v, lead, bounds)
        parts.append(pred.reshape(-1, 2))
        if len(xy) > 1:
            now = pred[len(lead) // 2]
            i, j = np.triu_indices(len(xy), k=1)
            close = np.hypot(*(now[i] - now[j]).T) <= 2.0 * config.cover_radius
            parts.append(0.5 * (now[i[close]] + now[j[close]]))
    xmin, ymin, xmax, ymax = (float(b) for b in bounds)
    if config.grid_step > 0.0:
        xs = np.arange(xmin + 0.5 * config.grid_step, xmax, config.grid_step)
        ys = np.arange(ymin + 0.5 * config.grid_step, ymax, config.grid_step)
        gx, gy = np.meshgrid(xs, ys)
        parts.append(np.column_stack([gx.ravel(), gy.ravel()]))
    cand = np.concatenate(parts)
    cand[:, 0] = np.clip(cand[:, 0], xmin, xmax)
    cand[:, 1] = np.clip(cand[:, 1], ymin, ymax)
    return cand


def coverage(robots_xy: np.ndarray, speeds: np.ndarray, cand: np.ndarray, pred: np.ndarray,
             times: np.ndarray, radius: float, travel=None,
             rows: Optional[np.ndarray] = None,
             sigma: Optional[np.ndarray] = None) -> np.ndarray:
    """
    Return cov (M, K, H, N): robot m driving to candidate k sees target n at step h.

    sigma (H, N), optional: the spread of each prediction (m); cov is then the probability
    (float) that the target is within radius (see :func:`seen_probability`), else a bool.

    Without travel, robots drive in a straight line; travel (e.g. a
    :class:`~region_tracking.core.occupancy.PathTravel` from these robots) gives their
    positions on the way instead: ``travel.positions(cand, reach (M, H), rows)`` ->
    (M, K, H, 2), and when its ``sees(a, b)`` is not None a target counts only if the line to
    it is clear. rows: which of travel's robots robots_xy are (indices; None: all of them).
    """
    if travel is not None:
        reach = np.asarray(speeds, dtype=float).reshape(-1, 1) * times[None, :]
        pos = travel.positions(cand, reach, rows)
        cov = _within(pos, pred, radius, sigma)
        sees = getattr(travel, 'sees', None)
        if sees is not None:                  # walls hide targets: keep the pairs in sight
            m, k, h, n = np.nonzero(cov)
            cov[m, k, h, n] = cov[m, k, h, n] * sees(pos[m, k, h], pred[h, n])
        return cov
    robots = np.asarray(robots_xy, dtype=float).reshape(-1, 1, 1, 2)
    delta = cand[None, :, None, :] - robots                       # (M, K, 1, 2)
    dist = np.hypot(delta[..., 0], delta[..., 1])[..., None]      # (M, K, 1, 1)
    reach = np.asarray(speeds, dtype=float).reshape(-1, 1, 1, 1) * times[None, None, :, None]
    frac = np.minimum(1.0, reach / np.maximum(dist, 1e-9))        # (M, K, H, 1)
    pos = robots + frac * delta                                   # (M, K, H, 2)
    return _within(pos, pred, radius, sigma)


def seen_probability(distance: np.ndarray, radius: float, sigma: np.ndarray) -> np.ndarray:
    """
    Return the probability that a target predicted distance m away is within radius.

    The target lies around its prediction with a spread sigma (m); the probability falls
    linearly from 1 at radius - 1.25 sigma to 0 at radius + 1.25 sigma (the slope of a
    Gaussian's edge at radius), and is exactly the step d <= radius for sigma 0.
    """
    width = 1.25 * np.maximum(sigma, 1e-9)
    return np.clip(0.5 + (radius - distance) / (2.0 * width), 0.0, 1.0)


def _within(pos: np.ndarray, pred: np.ndarray, radius: float,
            sigma: Optional[np.ndarray] = None) -> np.ndarray:
    """Return (M, K, H, N): pos[m, k, h] within radius of target n at step h (see sigma)."""
    dx = pos[:, :, :, None, 0] - pred[None, None, :, :, 0]
    dy = pos[:, :, :, None, 1] - pred[None, None, :, :, 1]
    if sigma is None:
        return dx * dx + dy * dy <= radius * radius
    return seen_probability(np.sqrt(dx * dx + dy * dy), radius, sigma[None, None, :, :])


def plan_team(robots_xy: np.ndarray, speeds: np.ndarray, targets_xy: np.ndarray,
              targets_v: np.ndarray, bounds: Sequence[float], config: HorizonConfig,
              previous: Optional[np.ndarray] = None, weights: Optional[np.ndarray] = None,
              bonus=None, active: Optional[np.ndarray] = None,
              travel=None) -> tuple[np.ndarray, np.ndarray]:
    """
    Return (goals (M, 2), score (M,)) of the team (see the module).

    travel (optional, e.g. :class:`~region_tracking.core.occupancy.PathTravel` built from
    robots_xy on a map): robots drive along its paths instead of straight lines
    (``travel.positions``), and a robot never picks a candidate ``travel.distance`` gives as
    unreachable (inf: in a wall, or no path), so no goal falls inside a building.

    previous (M, 2) are last goals (NaN rows: none); weights (N,) the worth of each target
    (e.g. lower for a stale one); bonus(cand, rows) -> (K,) an extra worth per candidate, or
    (len(rows), K) a worth per candidate for each robot of rows (the indices of the movable
    robots); active (M,) False for robots whose goal is fixed to their previous goal (they
    are only predicted, e.g. teammates heard of long ago, and their coverage is computed at
    that goal only). Robots with nothing to gain stay on their previous goal (or where they
    are) unless the bonus moves them.
    """
    robots = np.asarray(robots_xy, dtype=float).reshape(-1, 2)
    m_count = len(robots)
    xy = np.asarray(targets_xy, dtype=float).reshape(-1, 2)
    vel = np.asarray(targets_v, dtype=float).reshape(-1, 2)
    times = config.times()
    prev = None if previous is None else np.asarray(previous, dtype=float).reshape(-1, 2)
    extra = None
    if prev is not None:
        extra = prev[np.isfinite(prev).all(axis=1)]
    cand = candidates(robots, xy, vel, bounds, config, extra)
    k_count = len(cand)
    goals = robots.copy() if prev is None else np.where(np.isfinite(prev), prev, robots)
    if m_count == 0:
        return goals, np.zeros(0)
    pred = predict(xy, vel, times, bounds)
    w_t = np.ones(len(xy)) if weights is None else np.asarray(weights, dtype=float)
    worth = (config.durations() * config.discount ** times)[:, None] * w_t[None, :]
    movable = np.ones(m_count, dtype=bool) if active is None else np.asarray(active, bool)
    moving = np.flatnonzero(movable)
    # index of each robot's previous goal (and own position) among the candidates
    keep = np.arange(m_count)                                     # own position: stay
    if prev is not None:
        finite = np.flatnonzero(np.isfinite(prev).all(axis=1))
        keep[finite] = m_count + np.arange(len(finite))
    # what each robot would see: every candidate for the movable robots, only the goal they
    # keep for the fixed ones (they never choose)
    sigma = None
    if config.uncertainty > 0.0 and len(xy):
        speed = np.hypot(vel[:, 0], vel[:, 1])
        floor = np.maximum(speed, float(speed.mean()))
        sigma = config.sigma0 + config.uncertainty * times[:, None] * floor[None, :]
    cov = coverage(robots[moving], np.asarray(speeds, dtype=float)[moving], cand, pred, times,
                   config.cover_radius, travel, moving, sigma)
    fixed_cov = {int(j): coverage(robots[j:j + 1], np.asarray(speeds, dtype=float)[j:j + 1],
                                  cand[keep[j]:keep[j] + 1], pred, times, config.cover_radius,
                                  travel, np.array([j]), sigma)[0, 0]
                 for j in np.flatnonzero(~movable)}
    row_of = {int(m): r for r, m in enumerate(moving)}
    extra_worth = np.zeros((len(moving), k_count))
    if bonus is not None:
        extra_worth = np.broadcast_to(np.asarray(bonus(cand, moving), dtype=float),
                                      (len(moving), k_count))
    if travel is not None and len(moving):
        # a candidate a robot cannot reach is never its choice (staying is always reachable)
        blocked = ~np.isfinite(travel.distance(cand, moving))
        extra_worth = np.where(blocked, -math.inf, extra_worth)
    choice = keep.copy()
    total = float(worth.sum()) or 1.0

    flat = cov.reshape(len(moving), k_count, len(times) * len(xy)).astype(np.float64)
    worth_flat = worth.ravel()

    def score_with(m: int, others: np.ndarray) -> np.ndarray:
        # worth of the union = worth of the others + worth of what only m would add
        r = row_of[m]
        if sigma is not None:           # others: the probability nobody else sees each
            missed = others.ravel()
            base = float(worth_flat @ (1.0 - missed))
            return base + flat[r] @ (worth_flat * missed) + extra_worth[r]
        seen = others.ravel()
        base = float(worth_flat[seen].sum())
        return base + flat[r] @ np.where(seen, 0.0, worth_flat) + extra_worth[r]

    def sees(j: int, k: int) -> np.ndarray:
        return fixed_cov[j] if j in fixed_cov else cov[row_of[j], k]

    def others_of(m: int, picks: np.ndarray, placed: np.ndarray) -> np.ndarray:
        if sigma is not None:
            missed = np.ones((len(times), len(xy)))
            for j in np.flatnonzero(placed):
                if j != m:
                    missed *= 1.0 - sees(int(j), picks[j])
            return missed
        seen = np.zeros((len(times), len(xy)), dtype=bool)
        for j in np.flatnonzero(placed):
            if j != m:
                seen |= sees(int(j), picks[j])
        return seen

    # greedy start: fixed robots first, then the biggest gain
    placed = ~movable.copy()
    while not placed.all():
        best: Optional[tuple[int, int, float]] = None
        for m in np.flatnonzero(~placed).tolist():
            values = score_with(m, others_of(m, choice, placed))
            k = int(np.argmax(values))
            if best is None or values[k] > best[2] + 1e-12:
                best = (m, k, float(values[k]))
        assert best is not None              # some robot was still unplaced
        m, k, _ = best
        choice[m] = k
        placed[m] = True
    everyone = np.ones(m_count, dtype=bool)
    scores = np.zeros(m_count)
    has_previous = np.zeros(m_count, dtype=bool)
    if prev is not None:
        has_previous = np.isfinite(prev).all(axis=1)
    for _ in range(max(1, int(config.rounds))):
        for m in moving.tolist():
            values = score_with(m, others_of(m, choice, everyone))
            k = int(np.argmax(values))
            margin = config.switch_margin * total if has_previous[m] else 0.0
            committed = values[k] <= values[keep[m]] + margin
            choice[m] = keep[m] if committed else k
            scores[m] = values[choice[m]]
    goals = cand[choice]
    if not math.isfinite(float(goals.sum())):
        goals = np.where(np.isfinite(goals), goals, robots)
    return goals, scores
