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

"""The field's baselines: Voronoi coverage, greedy motion primitives, Kolling-Carpin."""

import math

import numpy as np
import pytest

from region_tracking.core.geometry import Pose2D
from region_tracking.core.grid import Grid
from region_tracking.core.occupancy import OccupancyMap
from region_tracking.core.planner import PlannerConfig, RegionPlanner
from region_tracking.core.requests import help_requests
from region_tracking.core.strategy import greedy_primitives as greedy
from region_tracking.core.strategy import voronoi
from region_tracking.core.team import TeamState


def _team(robots, targets_of, stamp=0.0):
    team = TeamState(peer_timeout=3.0, merge_radius=1.0)
    for name, xy in robots.items():
        team.update_pose(name, Pose2D(*xy), None, stamp)
        team.update_targets(name, np.array(targets_of.get(name, []), dtype=float).reshape(-1, 2),
                            stamp)
    return team


# Voronoi coverage ---------------------------------------------------------------------------
def test_voronoi_centroid_of_each_cell_and_the_limited_reach():
    centres = np.array([[0.0, 0.0], [1.0, 0.0], [9.0, 0.0], [10.0, 0.0], [30.0, 0.0]])
    mass = np.array([1.0, 1.0, 2.0, 0.0, 3.0])
    robots = np.array([[0.5, 0.0], [10.0, 0.0]])
    assert voronoi.voronoi_centroid(centres, mass, robots, 0) == pytest.approx((0.5, 0.0))
    # robot 1's cell: 9 m (mass 2) and 30 m (mass 3); cut to 5 m only the 9 m cell counts
    assert voronoi.voronoi_centroid(centres, mass, robots, 1) == pytest.approx((21.6, 0.0))
    assert voronoi.voronoi_centroid(centres, mass, robots, 1, 5.0) == pytest.approx((9.0, 0.0))
    assert voronoi.voronoi_centroid(centres, np.zeros(5), robots, 0) is None


def test_voronoi_density_misses_detections_and_birth():
    cfg = voronoi.VoronoiConfig(sensing_range=4.0, detection=0.9, prior_weight=1.0,
                                prior_tau=10.0)
    phd = voronoi.PhdGrid.over((0.0, 0.0, 40.0, 40.0), 1.0)
    prior = 1.0 / (math.pi * 16.0)
    voronoi.update_phd(phd, np.array([[5.0, 5.0]]), np.array([[6.0, 5.0]]), 0.0, cfg)
    flat = phd.mass.reshape(-1)
    seen_empty = phd.index(np.array([[3.5, 5.5]]))[0]
    target = phd.index(np.array([[6.0, 5.0]]))[0]
    far = phd.index(np.array([[35.5, 35.5]]))[0]
    assert flat[far] == pytest.approx(prior)
    assert flat[seen_empty] == pytest.approx(0.1 * prior)
    assert flat[target] == pytest.approx(1.0 + 0.1 * prior)
    # the robot leaves: the empty cell regrows towards the prior, the lost target stays
    voronoi.update_phd(phd, np.array([[30.0, 30.0]]), np.zeros((0, 2)), 5.0, cfg)
    assert flat[seen_empty] == pytest.approx(0.6 * prior)
    assert flat[target] == pytest.approx(1.0 + 0.1 * prior)
    voronoi.update_phd(phd, np.array([[30.0, 30.0]]), np.zeros((0, 2)), 50.0, cfg)
    assert flat[seen_empty] == pytest.approx(prior)


def test_voronoi_robots_split_two_groups_and_a_lone_robot_stays_with_its_targets():
    team = _team({'r1': (10.0, 25.0), 'r2': (40.0, 25.0)},
                 {'r1': [(12.0, 25.0), (12.0, 26.0)], 'r2': [(38.0, 25.0)]})
    planner = RegionPlanner(PlannerConfig(strategy='voronoi'))
    goals = {n: planner.plan(n, team, 0.0).goal for n in ('r1', 'r2')}
    assert math.dist((goals['r1'].x, goals['r1'].y), (12.0, 25.5)) < 3.0
    assert math.dist((goals['r2'].x, goals['r2'].y), (38.0, 25.0)) < 3.0
    alone = RegionPlanner(PlannerConfig(strategy='voronoi', comm_range=8.0))
    goal = alone.plan('r1', team, 0.0).goal
    assert math.dist((goal.x, goal.y), (12.0, 25.5)) < 3.0


# Greedy over motion primitives --------------------------------------------------------------
def test_primitives_stay_first_then_headings_inside_the_bounds():
    ends = greedy.primitives(np.array([[1.0, 5.0]]), 4, 3.0, (0.0, 0.0, 10.0, 10.0))
    assert ends.shape == (1, 5, 2)
    assert np.allclose(ends[0], [[1.0, 5.0], [4.0, 5.0], [1.0, 8.0], [0.0, 5.0], [1.0, 2.0]])


def test_greedy_takes_the_largest_gain_first_and_counts_a_target_once():
    ends = greedy.primitives(np.array([[0.0, 0.0], [1.0, 0.0]]), 2, 5.0,
                             (-50.0, -50.0, 50.0, 50.0))       # stay, east, west
    targets = np.array([[7.0, 0.0], [8.0, 0.0], [-6.0, 0.0]])
    choice = greedy.greedy_assign(ends, np.ones((2, 3), dtype=bool), targets, 3.0)
    # going east adds two for either robot (a tie: the lower index, robot 0); then robot 1
    # going west adds the last one
    assert choice.tolist() == [1, 2]
    blocked = np.array([[True, True, True], [True, False, False]])
    choice = greedy.greedy_assign(ends, blocked, targets, 3.0)
    assert choice.tolist() == [1, -1]            # robot 1 can add nothing: -1 (explores)


def test_greedy_plan_avoids_primitives_through_walls_and_explores_without_gain():
    config = PlannerConfig(strategy='greedy_primitives', bounds=(0.0, 0.0, 30.0, 30.0))
    planner = RegionPlanner(config)
    occupied = np.zeros(planner.grid.shape, dtype=bool)
    occupied[10:20, 17:19] = True                     # a wall east of the robot
    planner.set_map(OccupancyMap(planner.grid, occupied))
    team = _team({'r1': (15.0, 15.0)}, {'r1': [(22.0, 15.0)]})
    plan = planner.plan('r1', team, 0.0)
    assert not plan.exploring and plan.goal.x <= 17.0     # not through the wall
    empty = RegionPlanner(config).plan('r1', _team({'r1': (15.0, 15.0)}, {}), 0.0)
    assert empty.exploring


# Kolling and Carpin --------------------------------------------------------------------------
def test_help_requests_only_for_escaping_targets_of_a_robot_with_several():
    assert help_requests((0.0, 0.0), np.array([[7.0, 0.0]]), 8.0, 0.75).shape == (0, 2)
    req = help_requests((0.0, 0.0), np.array([[7.0, 0.0], [1.0, 0.0]]), 8.0, 0.75)
    assert req.tolist() == [[7.0, 0.0]]


def test_a_free_robot_answers_a_request_unless_a_nearer_free_one_is_heard():
    targets = {'r1': [(27.0, 20.0), (13.5, 20.0)]}
    planner = RegionPlanner(PlannerConfig(strategy='kolling_carpin'))
    team = _team({'r1': (20.0, 20.0), 'r2': (40.0, 20.0)}, targets)
    plan = planner.plan('r2', team, 0.0)
    assert 'answering' in plan.reason and plan.goal.x == pytest.approx(27.0)
    team = _team({'r1': (20.0, 20.0), 'r2': (40.0, 20.0), 'r3': (30.0, 20.0)}, targets)
    assert 'answering' not in planner.plan('r2', team, 0.0).reason   # r3 is nearer and free


def test_a_target_a_nearer_teammate_holds_is_released_and_a_lost_one_searched():
    planner = RegionPlanner(PlannerConfig(strategy='kolling_carpin', kc_search=10.0))
    team = _team({'r1': (20.0, 20.0), 'r2': (24.0, 20.0)},
                 {'r1': [(25.0, 20.0)], 'r2': [(25.0, 20.0)]})
    assert 'tracking' not in planner.plan('r1', team, 0.0).reason
    assert 'tracking' in planner.plan('r2', team, 0.0).reason
    solo = _team({'r1': (20.0, 20.0)}, {'r1': [(25.0, 20.0)]})
    assert 'tracking' in planner.plan('r1', solo, 0.0).reason
    solo.update_targets('r1', np.zeros((0, 2)), 1.0)
    solo.update_pose('r1', Pose2D(20.0, 20.0), None, 1.0)
    plan = planner.plan('r1', solo, 1.0)
    assert 'searching' in plan.reason and plan.goal.x == pytest.approx(25.0)
    solo.update_pose('r1', Pose2D(20.0, 20.0), None, 20.0)
    solo.update_targets('r1', np.zeros((0, 2)), 20.0)
    assert planner.plan('r1', solo, 20.0).exploring


@pytest.mark.parametrize('name', ['voronoi', 'greedy_primitives', 'kolling_carpin'])
def test_goals_are_finite_inside_the_bounds_and_deterministic(name):
    rng = np.random.default_rng(7)
    grid = Grid.from_bounds((0.0, 0.0, 40.0, 30.0), 1.0)
    for trial in range(20):
        robots = {f'r{k}': tuple(rng.uniform((-5.0, -5.0), (45.0, 35.0))) for k in range(4)}
        targets = {n: rng.uniform((0.0, 0.0), (40.0, 30.0), (int(rng.integers(0, 4)), 2))
                   for n in robots}
        goals = []
        comm = 10.0 if trial % 2 else -1.0
        for _ in range(2):
            planner = RegionPlanner(PlannerConfig(strategy=name, bounds=grid.bounds,
                                                  comm_range=comm))
            team = _team(robots, targets)
            plan = planner.plan('r0', team, 0.0)
            goals.append((plan.goal.x, plan.goal.y))
            assert grid.contains(plan.goal.x, plan.goal.y) and math.isfinite(plan.goal.yaw)
        assert goals[0] == goals[1]
