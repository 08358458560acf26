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

"""Core tests of the Region-based planner: grid, densities, urgency, strategies, team state."""

import math

import numpy as np
import pytest

from region_tracking.core.density import density, direct_density, rasterise, Region
from region_tracking.core.geometry import Pose2D
from region_tracking.core.grid import Grid
from region_tracking.core.planner import Plan, PlannerConfig, RegionPlanner, STRATEGIES
from region_tracking.core.team import merge_targets, TeamState
from region_tracking.core.urgency import travel_cost, urgency

MODELS = [('gaussian', 'gaussian', 'gaussian'), ('delta', 'delta', 'binary'),
          ('gaussian', 'gaussian', 'binary'), ('delta', 'delta', 'gaussian')]


def paper_team(lone_reporter='r2'):
    """Section 3.2: six targets near (30, 30), two near (80, 80), one alone at (75, 35)."""
    rng = np.random.default_rng(7)
    group1 = np.array([30.0, 30.0]) + rng.uniform(-3.0, 3.0, (6, 2))
    group2 = np.array([80.0, 80.0]) + rng.uniform(-3.0, 3.0, (2, 2))
    lone = np.array([[75.0, 35.0]])
    team = TeamState(peer_timeout=3.0, merge_radius=1.0, comm_range=-1.0)
    team.update_pose('r1', Pose2D(30.0, 30.0), np.eye(2) * 0.25, 10.0)
    team.update_pose('r2', Pose2D(80.0, 80.0), np.eye(2) * 0.25, 10.0)
    team.update_pose('r3', Pose2D(20.0, 80.0), np.eye(2) * 0.25, 10.0)
    reports = {'r1': group1, 'r2': group2, 'r3': np.zeros((0, 2))}
    reports[lone_reporter] = np.vstack([reports[lone_reporter], lone])
    for name, targets in reports.items():
        team.update_targets(name, targets, 10.0)
    return team


def test_paper_worked_example_gaussian():
    planner = RegionPlanner(PlannerConfig(bounds=(0.0, 0.0, 100.0, 100.0)))
    plan = planner.plan('r3', paper_team(), 10.5)
    assert isinstance(plan, Plan)
    u, grid = plan.urgency, planner.grid
    at = {name: u[grid.cell_of(x, y)] for name, (x, y) in
          {'group1': (30, 30), 'group2': (80, 80), 'lone': (75, 35)}.items()}
    # Low over the watched groups, highest at the lone target.
    assert at['lone'] > 2.0 * at['group1'] > 0.0
    assert at['lone'] > 2.0 * at['group2'] > 0.0
    peak = np.unravel_index(np.argmax(u), u.shape)
    assert math.dist(grid.centre(*peak), (75.0, 35.0)) <= 2.0
    # Global Max sends the robot at (20, 80) towards (75, 35).
    assert math.dist((plan.goal.x, plan.goal.y), (75.0, 35.0)) <= 2.0
    assert plan.reason == 'peak of utility'
    assert plan.robots == 3 and plan.targets == 9


def test_api_defaults_validate():
    PlannerConfig().validate()
    with pytest.raises(ValueError, match='strategy'):
        PlannerConfig(strategy='nope').validate()
    with pytest.raises(ValueError, match='regularisation'):
        PlannerConfig(regularisation=0.0).validate()
    for strategy in STRATEGIES:
        plan = RegionPlanner(PlannerConfig(strategy=strategy, bounds=(0, 0, 100, 100))).plan(
            'r1', paper_team(), 10.0)
        assert plan.goal.is_finite()


def test_density_matches_direct_convolution():
    grid = Grid(0.0, 0.0, 30.0, 30.0, 0.5)
    pts = np.array([[10.25, 12.25], [20.75, 8.25]])
    region = Region('gaussian', sigma=3.0)
    covs = np.array([np.eye(2) * 1.0, [[2.0, 0.5], [0.5, 1.0]]])
    fast = density(grid, pts, region, covs)
    slow = direct_density(grid, pts, region, covs)
    assert np.abs(fast - slow).max() <= 1e-3 * fast.max()
    assert rasterise(grid, pts).sum() == 2.0


def test_regularisation_and_cost():
    d_t = np.array([1.0, 0.0, 2.0])
    d_r = np.array([0.0, 0.0, 1.0])
    u = urgency(d_t, d_r, 1.0, 0.05)
    assert np.isfinite(u).all() and u[0] == pytest.approx(20.0) and u[1] == 0.0
    assert travel_cost(np.array([0.0, 10.0]), 10.0).tolist() == [1.0, 2.0]


def test_team_rejects_nan_and_merges():
    team = TeamState()
    assert not team.update_pose('a', Pose2D(math.nan, 0.0), None, 0.0)
    assert not team.update_targets('a', np.array([[0.0, math.inf]]), 0.0)
    merged = merge_targets([np.array([[1.0, 1.0]]), np.array([[1.5, 1.0]])], 1.0)
    assert merged.tolist() == [[1.25, 1.0]]
