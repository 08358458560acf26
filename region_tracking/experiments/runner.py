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
One experiment run in-process: the world model and the very planner code the node runs.

No DDS: every plan period each robot "broadcasts" its true pose and the targets its sensor
sees (map frame), and every robot's own :class:`~region_tracking.core.team.TeamState`
receives every broadcast; the :class:`~region_tracking.core.planner.RegionPlanner` keeps only
the teammates within comm_range (and cog_following uses none), exactly as in the planner
node. Between plans each robot drives to its goal with
:func:`~region_tracking.core.motion.drive_towards`. The Observation (Eq. 1) is sampled at every
world step from the true positions.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
import time
from typing import Callable, Optional

import numpy as np
from region_tracking.core.geometry import Pose2D, to_global
from region_tracking.core.metrics import observed_mask
from region_tracking.core.motion import drive_towards_many
from region_tracking.core.occupancy import OccupancyMap
from region_tracking.core.planner import RegionPlanner
from region_tracking.core.team import TeamState
from region_tracking.experiments.scenario import planner_range, range_label, Scenario
from region_tracking.sim.batch_navigation import VfhFleet
from region_tracking.sim.central import CENTRAL
from region_tracking.sim.sensors import observed_in_sight
from region_tracking.sim.world import World


@dataclass
class RunResult:
    """The outcome of one run (one CSV row)."""

    scenario: str
    strategy: str
    comm_range: object     # 'inf' or metres
    run: int
    seed: int
    observation: float     # Eq. 1, percent
    sim_time: float        # s simulated
    wall_time: float       # s of wall clock
    plans: int             # planner calls
    exploring: float       # fraction of plans with nothing to track
    isolated: float        # fraction of (robot, plan period) with no teammate in comm range
    overlap: float         # mean fraction of targets seen by two robots or more
    #: m, largest distance between two robots at a plan period: the run at any comm range
    #: >= this is the same run (every teammate was in range at every plan)
    max_separation: float = 0.0

    def as_row(self) -> dict:
        """Return the result as a flat dict."""
        return dict(self.__dict__)


def build_world(scenario: Scenario, seed: int) -> World:
    """Return the scenario's world for seed: robots r1..rM and the targets at random."""
    world = World(scenario.world_config(), scenario.obstacle_map(), seed=seed)
    for i in range(scenario.robots):
        world.add_robot(f'robot{i + 1}')
    world.add_targets(scenario.targets)
    return world


def run_once(scenario: Scenario, strategy: str, comm_range: float, seed: int,
             run: int = 0, trace: Optional[list] = None, radio=None,
             probe: Optional[Callable] = None) -> RunResult:
    """
    Simulate one run of scenario with one strategy and one comm range (m, inf = unlimited).

    A strategy of region_tracking.sim.central.CENTRAL ('oracle', 'upper_bound') places the
    robots centrally from the true state (positions, and velocities from the last world step);
    the comm range does not apply to it.

    trace, when given, receives one dict per plan period (time, robot poses, goals, targets,
    n(t)) for plots and replays. radio, a :class:`region_tracking.sim.radio.Radio`, carries
    the team reports between robots (loss, delay, partitions; a report counts from its
    arrival, as the planner node stamps reports on receipt); None = every report at once.
    probe, when given, is called once per plan period after the plans as probe(now, robot
    poses (M, 3), true targets (N, 2), planner, plans), plans being this period's Plan of
    each robot in order (None for a centralised planner), for diagnostics that read the
    strategy's state (experiments/knowledge.py, experiments/diagnose.py).
    """
    start = time.perf_counter()
    world = build_world(scenario, seed)
    config = scenario.planner_config(strategy, comm_range)
    planner = RegionPlanner(config)
    obstacles = world.obstacles
    cluttered = bool(len(obstacles.circles) or len(obstacles.segments))
    if scenario.planner_map and cluttered:
        planner.set_map(OccupancyMap(planner.grid, obstacles.occupancy(
            planner.grid.bounds, planner.grid.resolution)))
    fleet = VfhFleet(world) if scenario.navigation == 'vfh' else None
    sensor = scenario.sensor_model()
    central = None
    if strategy in CENTRAL:
        central = CENTRAL[strategy](sensor.max_range, world.bounds,
                                    world.config.robot_max_speed)
    sense_rng = np.random.default_rng(np.random.SeedSequence(seed).spawn(4)[3])
    names = world.robot_names
    # Without a radio model every robot hears every report at once, so all robots hold the
    # same team picture: one TeamState serves them all (the planner scopes it by its own
    # comm_range per robot; no strategy writes to it). With a radio, each robot has its own.
    if radio is None:
        shared = TeamState(config.peer_timeout, config.merge_radius,
                           planner_range(comm_range), config.bounds)
        teams = {n: shared for n in names}
    else:
        teams = {n: TeamState(config.peer_timeout, config.merge_radius,
                              planner_range(comm_range), config.bounds) for n in names}
    wcfg = world.config
    dt = float(scenario.dt)
    steps = int(round(scenario.duration / dt))
    plan_every = max(1, int(round(1.0 / (scenario.plan_rate * dt))))
    goals = world.robot_poses()[:, :2]
    weighted = 0.0
    plans = exploring = 0
    isolated = overlap = 0.0
    periods = 0
    separation = 0.0
    sensing = sensor.max_range
    occluded = bool(sensor.occlusion and cluttered)
    memory = float(scenario.track_memory)
    # track_memory: target id -> (time, xy)
    last_seen: dict[str, dict[int, tuple[float, np.ndarray]]] = {n: {} for n in names}
    before = world.targets_xy()          # targets one world step ago (central velocities)
    for k in range(steps):
        if k % plan_every == 0:
            now = world.time
            poses = world.robot_poses()
            targets = world.targets_xy()
            reports = []
            for i, name in enumerate(names):
                pose = Pose2D(*poses[i])
                if memory > 0.0:
                    seen = _remembered(last_seen[name], world.target_ids, targets,
                                       poses[i, :2], sensing, now, memory)
                else:
                    local = sensor.detect(pose, targets, sense_rng, world.obstacles)
                    seen = to_global(pose, local)
                reports.append((name, pose, seen))
            for name in (names if radio is not None else names[:1]):
                team = teams[name]
                for other, pose, seen in reports:
                    if radio is None or other == name:
                        team.update_pose(other, pose, None, now)
                        team.update_targets(other, seen, now)
                    else:
                        radio.send(other, name, now, (pose, seen))
                for arrival, other, (pose, seen) in (radio.receive(name, now) if radio
                                                     else ()):
                    team.update_pose(other, pose, None, arrival)
                    team.update_targets(other, seen, arrival)
            periods += 1
            isolated += _isolated(poses[:, :2], comm_range)
            separation = max(separation, _max_separation(poses[:, :2]))
            overlap += _overlap(poses[:, :2], targets, sensing)
            if central is not None:
                velocity = (targets - before) / dt if before.shape == targets.shape else \
                    np.zeros_like(targets)
                goals = central.plan(poses[:, :2], targets, velocity, now)
                plans += len(names)
            period_plans: list = [None] * len(names)
            for i, name in enumerate(names if central is None else ()):
                plan = planner.plan(name, teams[name], now)
                goals[i] = (plan.goal.x, plan.goal.y)
                plans += 1
                exploring += plan.exploring
                period_plans[i] = plan
            if probe is not None:
                probe(now, poses, targets, planner, period_plans)
            if trace is not None:
                trace.append({'time': now, 'robots': poses.copy(), 'goals': goals.copy(),
                              'targets': targets.copy(),
                              'observed': int(observed_mask(poses[:, :2], targets,
                                                            sensing).sum())})
        if fleet is not None:
            if k % plan_every == 0:
                fleet.set_goals(goals)
            v, w = fleet.commands()
        else:
            v, w = drive_towards_many(world.robot_poses(), goals, wcfg.robot_max_speed,
                                      wcfg.robot_max_turn_rate)
        world.command_all(v, w)
        before = world.targets_xy()
        world.step(dt)
        targets = world.targets_xy()
        if len(targets):
            if occluded:
                seen = observed_in_sight(world.robot_poses()[:, :2], targets, sensing,
                                         obstacles)
            else:
                seen = observed_mask(world.robot_poses()[:, :2], targets, sensing)
            weighted += float(np.count_nonzero(seen)) / len(targets)
    return RunResult(scenario.name, strategy, range_label(comm_range), run, seed,
                     100.0 * weighted / steps if steps else 0.0, steps * dt,
                     time.perf_counter() - start, plans,
                     exploring / plans if plans else 0.0,
                     isolated / periods if periods else 0.0,
                     overlap / periods if periods else 0.0, separation)


def _isolated(robots_xy: np.ndarray, comm_range: float) -> float:
    """Return the fraction of robots with no teammate within comm_range."""
    if len(robots_xy) < 2 or math.isinf(comm_range):
        return 0.0 if len(robots_xy) >= 2 else 1.0
    d = np.hypot(*(robots_xy[:, None, :] - robots_xy[None, :, :]).transpose(2, 0, 1))
    np.fill_diagonal(d, np.inf)
    return float(np.mean(d.min(axis=1) > comm_range))


def _max_separation(robots_xy: np.ndarray) -> float:
    """Return the largest distance between two robots (0 for fewer than two)."""
    if len(robots_xy) < 2:
        return 0.0
    d = robots_xy[:, None, :] - robots_xy[None, :, :]
    return float(np.sqrt((d ** 2).sum(axis=2).max()))


def _overlap(robots_xy: np.ndarray, targets_xy: np.ndarray, sensing: float) -> float:
    """Return the fraction of targets within sensing range of two robots or more."""
    if len(targets_xy) == 0:
        return 0.0
    d = np.hypot(*(targets_xy[:, None, :] - robots_xy[None, :, :]).transpose(2, 0, 1))
    return float(np.mean((d <= sensing).sum(axis=1) >= 2))


def _remembered(memory: dict, ids: np.ndarray, targets: np.ndarray, robot_xy: np.ndarray,
                sensing: float, now: float, keep: float) -> np.ndarray:
    """Update one robot's coasting tracks; return what it reports (map frame, (K, 2))."""
    d = np.hypot(targets[:, 0] - robot_xy[0], targets[:, 1] - robot_xy[1])
    for tid, xy in zip(ids[d <= sensing], targets[d <= sensing]):
        memory[int(tid)] = (now, xy.copy())
    alive = {int(t) for t in ids}
    for tid in [t for t, (stamp, _) in memory.items() if now - stamp > keep or t not in alive]:
        del memory[tid]
    if not memory:
        return np.zeros((0, 2))
    return np.array([xy for _, xy in memory.values()])


def run_job(job: tuple) -> dict:
    """Run one (scenario, strategy, comm_range, run, seed) job; return its CSV row."""
    scenario, strategy, comm_range, run, seed = job
    return run_once(scenario, strategy, comm_range, seed, run).as_row()


def is_finite_row(row: dict) -> bool:
    """Return True when a result row holds a finite Observation in [0, 100]."""
    value = row.get('observation')
    return isinstance(value, float) and math.isfinite(value) and 0.0 <= value <= 100.0
