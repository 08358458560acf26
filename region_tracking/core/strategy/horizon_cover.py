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
Horizon Cover: each robot plans the whole team's coverage over the next seconds, alone.

Distributed and negotiation-free: a robot uses only the poses and targets its teammates
broadcast (the same messages as Global Max) plus its own memory of them, runs the team
planner of core/coverage.py on that picture (every robot it knows, every target it knows,
predicted over ``cover_horizon`` s with travel time) and drives to its own goal. Robots with
the same picture compute the same plan, so they split the targets without a message more.

Each idea is switchable (ablation):

- ``cover_velocity``: target velocities estimated from consecutive reports (tracks matched
  by nearest prediction); off: targets are predicted to stand still.
- ``cover_commitment`` (> 0): a robot keeps its previous goal (moved with its targets) unless
  another is better by this fraction of the horizon's worth (hysteresis against thrashing).
- ``cover_memory`` (s, 0 = off): a target that leaves the team's view stays, predicted along
  its velocity, with a worth fading to 0 over this time; dropped when a robot in view should
  see it and does not.
- ``cover_teammates``: a teammate that left radio range stays in the plan for
  ``cover_teammate_memory`` s at its last reported position, with the targets it reported
  last counted as covered by it, so the robot does not rush to targets a teammate out of
  range is probably still watching.
- ``cover_plan_radius`` (m, -1 = off): teammates in radio range but farther than this are
  not re-planned: kept where they are with the targets they report counted as theirs (as
  out-of-range ones), so a robot plans with its neighbours and does not reshuffle the whole
  team's far side every period.
- ``cover_explore``: space nobody has seen for a while (up to ``cover_explore_tau`` s) adds
  a worth of ``cover_explore_weight`` (in target-seconds) to the candidates in it, so
  robots with nothing to track go and look (1 since issue 33; 5 before, which sent robots
  that held nothing alone in the plan away from grouped targets, see
  docs/beyond_the_paper.md).
- ``cover_uncertainty`` (0.5 since issue 33; 0 = exact predictions): a target predicted t s
  ahead lies around its prediction with a spread of 0.25 m + this x its speed x t, and
  counts with the probability that it is within the cover radius; the team's worth is the
  expected count, so a robot holds its targets well inside its range rather than at the edge
  and a second robot near an uncertain target is worth something (core/coverage.py).
- ``cover_support`` (off): a robot whose goal covers nothing answers a teammate's implicit
  help request (core/requests.py) before exploring; ``cover_centre`` (off): a robot the plan
  keeps by its targets drives to their centre weighted towards the farthest. Both measured
  on the development seeds of issue 33 and left off (no gain beyond noise).

The paper's urgency (Dt / Dr of two convolutions with the same region) peaks past a watched
target, away from the robots; this strategy does not use it: its candidates are predicted
target positions, midpoints of close targets and a lattice, scored by the targets actually
seen on the way, so goals stay on the targets (docs/beyond_the_paper.md shows the field).

With a map (``RegionPlanner.set_map``), every robot of the plan drives along its shortest
free-space path (:class:`~region_tracking.core.occupancy.PathTravel`, one Dijkstra per robot
per plan): travel times, the positions on the way and the exploration discount use the path
length, and candidates in a wall or out of reach are never chosen; with ``cover_line_of_sight``
a target behind a wall does not count as seen (and a lost track a wall hides from the robots
is kept; ``cover_keep_hidden`` keeps such tracks without the line-of-sight coverage);
``cover_line_of_sight`` is on by default since issue 33 (streets and the container yard:
robots came closer to their targets, see docs/worlds.md).
Without a map, straight lines, as before.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import math
from typing import Optional

import numpy as np

from region_tracking.core.coverage import HorizonConfig, plan_team
from region_tracking.core.metrics import observed_mask
from region_tracking.core.occupancy import PathTravel
from region_tracking.core.params import param
from region_tracking.core.requests import help_requests, nearest_request
from region_tracking.core.sensing import sensing_range_field
from region_tracking.core.strategy.base import Context, Plan, Strategy
from region_tracking.core.tracks import GATE, match_velocities


@dataclass(frozen=True)
class HorizonCoverConfig:
    """The parameters of horizon_cover (flat names: cover_* and sensing_range)."""

    #: the shared planner parameter sensing_range (core/sensing.py)
    sensing_range: float = sensing_range_field()
    horizon: float = param(6.0, 'horizon_cover: prediction horizon of the team plan.',
                           unit='s', low=1.0, high=120.0)
    tail: float = param(0.0, 'horizon_cover: beyond the horizon, targets count every 5 s '
                        'for this long more (reach for far targets; 0 = off).', unit='s',
                        low=0.0, high=600.0)
    discount: float = param(0.9, 'horizon_cover: worth of a target seen t s ahead is '
                            'discount^t.', low=0.0, high=1.0, low_open=True)
    margin: float = param(0.5, 'horizon_cover: cover radius = sensing_range - margin.',
                          unit='m', low=0.0, high=10.0)
    grid_step: float = param(5.0, 'horizon_cover: lattice of candidate goals (0 = none).',
                             unit='m', low=0.0, high=100.0)
    robot_speed: float = param(1.0, 'horizon_cover: top speed of every robot, for travel '
                               'times.', unit='m/s', low=0.0, low_open=True, high=20.0)
    commitment: float = param(0.05, 'horizon_cover: keep the previous goal unless another is '
                              'better by this fraction of the horizon worth (0 = off).',
                              low=0.0, high=1.0)
    velocity: bool = param(True, 'horizon_cover: predict targets along velocities estimated '
                           'from consecutive reports.')
    memory: float = param(20.0, 'horizon_cover: a lost target is kept (predicted, fading) '
                          'this long (0 = off).', unit='s', low=0.0, high=600.0)
    teammates: bool = param(True, 'horizon_cover: keep teammates that left radio range at '
                            'their last report, with their targets.')
    plan_radius: float = param(16.0, 'horizon_cover: teammates farther than this are not '
                               're-planned: kept where they are, with the targets they '
                               'report counted as theirs, as if out of radio range; -1 = '
                               'every teammate in range is planned.', unit='m', low=1.0,
                               high=1e5, special=(-1.0,))
    teammate_memory: float = param(60.0, 'horizon_cover: how long an out-of-range teammate '
                                   'is kept.', unit='s', low=0.0, high=3600.0)
    line_of_sight: bool = param(True, 'horizon_cover: with a map, a target behind a wall '
                                'does not count as seen from a position, and a lost track a '
                                'wall hides is not dropped (no effect without a map; about '
                                'doubles the plan time).')
    keep_hidden: bool = param(False, 'horizon_cover: with a map, a lost track a wall hides '
                              'from the robots near it is kept (remembered, fading) instead '
                              'of dropped as missed, even without cover_line_of_sight (no '
                              'effect without a map).')
    explore: bool = param(True, 'horizon_cover: worth of space not seen lately.')
    explore_weight: float = param(1.0, 'horizon_cover: worth of a long-unseen candidate, '
                                  'target-seconds.', low=0.0, high=100.0)
    explore_tau: float = param(60.0, 'horizon_cover: unseen space reaches the full worth '
                               'after this long.', unit='s', low=0.0, low_open=True,
                               high=3600.0)
    centre: bool = param(False, 'horizon_cover: when the plan keeps the robot near the '
                         'targets its goal covers, drive to their centre weighted towards '
                         'the one farthest away (the one about to escape) instead.')
    support: bool = param(False, 'horizon_cover: a robot whose goal covers no target answers '
                          'the nearest implicit help request of a teammate (a target about '
                          'to escape it, core/requests.py) before exploring.')
    uncertainty: float = param(0.5, 'horizon_cover: spread of a prediction t s ahead, per '
                               'm/s of the target and s (0 = exact predictions); a target '
                               'counts with the probability that it is within the cover '
                               'radius.', low=0.0, high=10.0)

    def horizon_config(self) -> HorizonConfig:
        """Return the team planner's settings."""
        return HorizonConfig(cover_radius=max(0.1, self.sensing_range - self.margin),
                             horizon=self.horizon, step=1.0, discount=self.discount,
                             lead_times=(0.0, 0.5 * self.horizon, self.horizon),
                             grid_step=self.grid_step, rounds=2,
                             switch_margin=self.commitment, tail=self.tail,
                             uncertainty=self.uncertainty, sigma0=0.5 * self.margin)


#: A teammate's target farther than this fraction of the sensing range is about to escape it
#: (Kolling and Carpin's help request, core/requests.py).
HELP_ESCAPE = 0.75


@dataclass
class Memory:
    """What one robot remembers between plans."""

    xy: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    v: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    stamp: np.ndarray = field(default_factory=lambda: np.zeros(0))
    last_now: float = -math.inf
    mates: dict = field(default_factory=dict)      # name -> (time, xy, targets (K, 2))
    goals: dict = field(default_factory=dict)      # name -> last planned goal
    seen: Optional[np.ndarray] = None              # last time each lattice cell was seen
    seen_origin: tuple = (0.0, 0.0, 1.0)

    def predicted(self, now: float, velocity: bool = True) -> np.ndarray:
        """Return the tracks' positions at now (moved along their velocities if velocity)."""
        return self.xy + (self.v * (now - self.stamp)[:, None] if velocity else 0.0)


class HorizonCover(Strategy):
    """Plan the team's coverage over a horizon from this robot's picture; follow own part."""

    name = 'horizon_cover'
    summary = 'own team plan of predicted coverage over a horizon (ours)'
    label = 'Horizon Cover'
    Config = HorizonCoverConfig
    prefix = 'cover_'
    unprefixed = ('sensing_range',)

    def __init__(self, settings: HorizonCoverConfig) -> None:
        """Start with an empty memory per robot planned for."""
        super().__init__(settings)
        self.memory: dict[str, Memory] = {}

    # tracks -------------------------------------------------------------------------------
    def _tracks(self, mem: Memory, current: np.ndarray, robots_xy: np.ndarray,
                now: float, space=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """
        Update the tracks with the targets in view; return (xy, v, weight) to plan with.

        space (a FreeSpace, with line of sight on a map): a lost track a wall hides from the
        robots near it is kept (they could not have seen it).
        """
        s = self.settings
        if now < mem.last_now:
            mem.xy, mem.v, mem.stamp = np.zeros((0, 2)), np.zeros((0, 2)), np.zeros(0)
        dt_all = now - mem.stamp
        predicted = mem.predicted(now, s.velocity)
        new_v, used = match_velocities(current, mem.xy, mem.v, mem.stamp, now, s.velocity)
        keep = ~used
        age = dt_all
        if s.memory > 0.0:
            keep &= age <= s.memory
            if len(robots_xy):
                near = np.hypot(*(predicted[:, None, :] - robots_xy[None]).transpose(2, 0, 1))
                should_see = near < s.sensing_range - GATE
                if space is not None and should_see.any():
                    seen_i, seen_j = np.nonzero(should_see)
                    should_see[seen_i, seen_j] = space.clear(robots_xy[seen_j],
                                                             predicted[seen_i])
                keep &= ~should_see.any(axis=1)
        else:
            keep = np.zeros(len(predicted), dtype=bool)
        lost_xy, lost_v, lost_stamp = predicted[keep], mem.v[keep], mem.stamp[keep]
        # the tracks: current targets (stamp now) + the lost ones (their own stamps)
        mem.xy = np.vstack([current, mem.xy[keep]])
        mem.v = np.vstack([new_v, lost_v])
        mem.stamp = np.concatenate([np.full(len(current), now), lost_stamp])
        mem.last_now = now
        weights = np.concatenate([np.ones(len(current)),
                                  1.0 - (now - lost_stamp) / max(s.memory, 1e-9)])
        xy = np.vstack([current, lost_xy])
        v = np.vstack([new_v, lost_v]) if s.velocity else np.zeros_like(xy)
        return xy, v, weights

    # exploration ----------------------------------------------------------------------------
    def _bonus(self, mem: Memory, grid, robots_xy: np.ndarray, now: float,
               plan_xy: np.ndarray, travel: Optional[PathTravel] = None):
        s = self.settings
        cell = max(2.0, s.sensing_range / 2.0)
        xmin, ymin, xmax, ymax = grid.bounds
        nx = max(1, int(math.ceil((xmax - xmin) / cell)))
        ny = max(1, int(math.ceil((ymax - ymin) / cell)))
        if mem.seen is None or mem.seen.shape != (ny, nx):
            mem.seen = np.full((ny, nx), -math.inf)
        xs = xmin + (np.arange(nx) + 0.5) * cell
        ys = ymin + (np.arange(ny) + 0.5) * cell
        for x, y in robots_xy:
            mem.seen[(ys[:, None] - y) ** 2 + (xs[None, :] - x) ** 2 <= s.sensing_range ** 2] = now
        worth = s.explore_weight * np.clip((now - mem.seen) / s.explore_tau, 0.0, 1.0)

        def bonus(cand: np.ndarray, rows: np.ndarray) -> np.ndarray:
            """Worth (len(rows), K) of each candidate's cell, discounted by each robot's travel."""
            col = np.clip(((cand[:, 0] - xmin) / cell).astype(int), 0, nx - 1)
            row = np.clip(((cand[:, 1] - ymin) / cell).astype(int), 0, ny - 1)
            if travel is None:
                at = plan_xy[rows]
                distance = np.hypot(cand[None, :, 0] - at[:, None, 0],
                                    cand[None, :, 1] - at[:, None, 1])
            else:
                distance = travel.distance(cand, rows)    # inf (unreachable): worth 0
            return worth[row, col][None, :] * s.discount ** (distance / s.robot_speed)

        return bonus

    def _covers(self, goal: np.ndarray, xy: np.ndarray, v: np.ndarray) -> bool:
        """Return whether a robot at goal has some track within the cover radius soon."""
        cfg = self.settings.horizon_config()
        if not len(xy):
            return False
        t = np.concatenate([[0.0], cfg.times()])
        pred = xy[None, :, :] + t[:, None, None] * v[None, :, :]
        return bool((np.hypot(pred[..., 0] - goal[0], pred[..., 1] - goal[1])
                     <= cfg.cover_radius).any())

    def _help(self, ctx: Context, positions: np.ndarray) -> np.ndarray:
        """Return the help request this robot answers (empty: none), see core/requests.py."""
        view, r = ctx.view, self.settings.sensing_range
        requests: list = []
        free: list = []
        for k, name in enumerate(view.names):
            if name == view.self_name:
                continue
            theirs = ctx.team.targets_of(name, ctx.now)
            if len(theirs) == 0:
                free.append(positions[k])
            requests.extend(help_requests(positions[k], theirs, r, HELP_ESCAPE))
        if not requests:
            return np.zeros(0)
        return nearest_request(positions[view.self_index], np.array(requests),
                               np.array(free).reshape(-1, 2))

    def _centred(self, goal: np.ndarray, here: np.ndarray, xy: np.ndarray,
                 v: np.ndarray) -> np.ndarray:
        """Return the weighted centre of the targets goal covers, when goal is close by."""
        radius = self.settings.horizon_config().cover_radius
        if np.hypot(*(goal - here)) > radius:
            return goal                       # the plan moves the robot on: follow it
        covered = np.hypot(*(xy - goal).T) <= radius
        if not covered.any():
            return goal
        ahead = xy[covered] + v[covered]      # one plan period ahead
        w = np.hypot(*(ahead - here).T) / radius + 1e-3
        return (w[:, None] * ahead).sum(axis=0) / w.sum()

    @staticmethod
    def _watched(weights: np.ndarray, xy: np.ndarray, their: np.ndarray) -> np.ndarray:
        """Return weights with the tracks within 1 m of a teammate's own reports at 0."""
        return np.where(observed_mask(their, xy, 1.0), 0.0, weights)

    def tracks(self, now: float) -> np.ndarray:
        """Return the live tracks of every planned robot at now, seen or remembered, (K, 2)."""
        live = [mem.predicted(now, self.settings.velocity)[now - mem.stamp
                                                           <= max(self.settings.memory, 0.0)]
                for mem in self.memory.values()]
        return np.vstack(live) if live else np.zeros((0, 2))

    # plan ---------------------------------------------------------------------------------
    def plan(self, ctx: Context) -> Plan:
        """Return this robot's goal in its own plan of the team (see the module)."""
        planner, view, me, now = ctx.planner, ctx.view, ctx.me, ctx.now
        s = self.settings
        mem = self.memory.setdefault(view.self_name, Memory())
        names = list(view.names)
        positions = np.asarray(view.positions, dtype=float).reshape(-1, 2)
        current = np.asarray(view.targets_xy, dtype=float).reshape(-1, 2)
        # teammates in view: remember their last report (pose and own targets)
        for k, name in enumerate(names):
            if name != view.self_name:
                mem.mates[name] = (now, positions[k].copy(), ctx.team.targets_of(name, now))
        space = planner.free_space if (s.line_of_sight or s.keep_hidden) else None
        xy, v, weights = self._tracks(mem, current, positions, now, space)
        robots, active, plan_names = [positions], [np.ones(len(names), dtype=bool)], names[:]
        if s.plan_radius > 0.0 and len(names) > 1:
            far = np.hypot(*(positions - positions[view.self_index]).T) > s.plan_radius
            active[0] = ~far
            for k in np.flatnonzero(far).tolist():
                weights = self._watched(weights, xy, ctx.team.targets_of(names[k], now))
        if s.teammates:
            for name, (stamp, pos, their) in sorted(mem.mates.items()):
                if name in names or now - stamp > s.teammate_memory:
                    continue
                robots.append(pos[None])
                active.append(np.zeros(1, dtype=bool))
                plan_names.append(name)
                # what it reported last: counted as covered by it (its goal = where it was)
                weights = self._watched(weights, xy, their)
        for name in [n for n, (t, _, _) in mem.mates.items() if now - t > s.teammate_memory]:
            del mem.mates[name]
        robots_xy = np.vstack(robots)
        active_m = np.concatenate(active)
        previous = np.array([mem.goals.get(n, (math.nan, math.nan)) for n in plan_names],
                            dtype=float).reshape(-1, 2)
        if s.commitment <= 0.0:
            previous = np.where(active_m[:, None], math.nan, previous)
        previous = np.where(active_m[:, None], previous, robots_xy)
        if len(xy) and s.velocity:
            d = np.hypot(*(previous[:, None, :] - xy[None]).transpose(2, 0, 1))
            near = d <= s.sensing_range
            for m in range(len(previous)):
                if np.isfinite(previous[m]).all() and near[m].any():
                    previous[m] = previous[m] + v[near[m]].mean(axis=0)
        # with a map: every robot (itself and the teammates it re-enacts) drives along its
        # shortest free-space path (one Dijkstra each), and no goal falls in a wall
        travel = None
        if planner.free_space is not None:
            # a robot kept at its goal (not re-planned) is asked only for the path to that
            # goal, close by: a bounded search there (exact; redone unbounded if too short)
            hop = np.hypot(*(np.where(np.isfinite(previous), previous, robots_xy)
                             - robots_xy).T)
            limits = np.where(active_m, math.inf,
                              3.0 * hop + 4.0 * planner.grid.resolution)
            travel = PathTravel(planner.free_space, robots_xy, s.line_of_sight, limits)
        bonus = (self._bonus(mem, planner.grid, positions, now, robots_xy, travel)
                 if s.explore else None)
        live = weights > 0.0
        plan = Plan(goal=me, strategy=self.name, reason='', robots=len(names),
                    targets=int(live.sum()))
        if not live.any() and bonus is None:
            goal, plan.reason = planner.explore_goal(me, 'no targets known')
            plan.exploring = True
            plan.goal = planner.goal_pose(me, goal)
            return plan
        speeds = np.full(len(robots_xy), s.robot_speed)
        goals, scores = plan_team(robots_xy, speeds, xy[live], v[live], planner.grid.bounds,
                                  s.horizon_config(), previous, weights[live], bonus,
                                  active_m, travel)
        for name, goal in zip(plan_names, goals):
            if name in names:
                mem.goals[name] = tuple(goal)
        own = goals[view.self_index]
        if s.centre and live.any():
            own = self._centred(own, positions[view.self_index], xy[live], v[live])
        plan.exploring = not live.any()
        plan.reason = (f'own goal in the team plan ({int(live.sum())} target(s), '
                       f'{len(plan_names) - len(names)} teammate(s) out of range kept)')
        if s.support and not self._covers(own, xy[live], v[live]):
            answer = self._help(ctx, positions)
            if answer.size:
                own, plan.exploring = answer, False
                plan.reason = 'covering nothing: answering a help request'
        plan.goal = planner.goal_pose(me, (float(own[0]), float(own[1])))
        return plan


STRATEGY = HorizonCover
