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

"""Region Plus: each idea on its own (goals, memory, prior), all off = Global Max, safety."""

import math
import re

from hypothesis import given, settings, strategies as st
import numpy as np
import pytest

from region_tracking.core.geometry import Pose2D
from region_tracking.core.planner import PlannerConfig, RegionPlanner
from region_tracking.core.team import TeamState

OFF = {'plus_goals': False, 'plus_memory': False, 'plus_prior': False}


def plus(**changes):
    """Return a region_plus planner with changes."""
    return RegionPlanner(PlannerConfig(strategy='region_plus', **changes))


def lost(plan):
    """Return how many lost targets the plan kept (none when it had nothing to track)."""
    match = re.search(r'(\d+) lost target', plan.reason)
    return int(match.group(1)) if match else 0


def random_team(seed, robots=3, targets=6, stamp=0.0):
    """Return a TeamState of random robots (r0..) each reporting random targets."""
    rng = np.random.default_rng(seed)
    team = TeamState()
    for i in range(robots):
        team.update_pose(f'r{i}', Pose2D(*rng.uniform(0.0, 50.0, 2)), None, stamp)
        team.update_targets(f'r{i}', rng.uniform(0.0, 50.0, (targets // robots, 2)), stamp)
    return team


def test_all_ideas_off_is_global_max():
    gmax = RegionPlanner(PlannerConfig(strategy='global_max'))
    for seed in range(15):
        team = random_team(seed)
        for name in ('r0', 'r1', 'r2'):
            assert plus(**OFF).plan(name, team, 0.5).goal == gmax.plan(name, team, 0.5).goal


def test_goals_stop_two_robots_converging_on_one_peak():
    team = TeamState()
    team.update_pose('a', Pose2D(20.0, 10.0), None, 0.0)
    team.update_pose('b', Pose2D(20.5, 10.0), None, 0.0)
    team.update_pose('c', Pose2D(45.0, 45.0), None, 0.0)
    team.update_targets('a', np.zeros((0, 2)), 0.0)
    # c reports its own target, a pair 20 m north of a and b and a lone one 15 m west.
    pair, lone = [[20.0, 30.0], [21.5, 30.0]], [[5.0, 10.0]]
    team.update_targets('c', np.array([[45.0, 45.0]] + pair + lone), 0.0)
    gmax = RegionPlanner(PlannerConfig(strategy='global_max'))
    ga, gb = (gmax.plan(n, team, 0.0).goal for n in ('a', 'b'))
    assert math.dist((ga.x, ga.y), (gb.x, gb.y)) < 2.0          # Global Max: the same peak
    planner = plus(plus_memory=False, plus_prior=False)
    pa, pb = (planner.plan(n, team, 0.0) for n in ('a', 'b'))
    assert 'team placement' in pa.reason
    # b (nearer the pair) takes the pair; a, seeing b's goal in the density, the lone one.
    assert math.dist((pb.goal.x, pb.goal.y), (20.75, 30.0)) < 2.0
    assert math.dist((pa.goal.x, pa.goal.y), (5.0, 10.0)) < 2.0
    pc = planner.plan('c', team, 0.0).goal                    # c stays with its own target
    assert math.dist((pc.x, pc.y), (45.0, 45.0)) < 3.0


def test_memory_keeps_a_lost_target_until_seen_empty_or_too_old():
    planner = plus(plus_goals=False, plus_prior=False, plus_memory_horizon=30.0)
    team = TeamState(peer_timeout=100.0)
    team.update_pose('me', Pose2D(25.0, 25.0), None, 0.0)
    team.update_targets('me', np.array([[20.0, 25.0]]), 0.0)
    assert lost(planner.plan('me', team, 0.0)) == 0
    # The robot drives away: the target is out of its range and no longer reported.
    team.update_pose('me', Pose2D(40.0, 25.0), None, 4.0)
    team.update_targets('me', np.zeros((0, 2)), 4.0)
    plan = planner.plan('me', team, 4.0)
    assert lost(plan) == 1 and not plan.exploring
    grid = planner.grid
    assert plan.target_density[grid.cell_of(20.0, 25.0)] > 0.0
    assert math.dist((plan.goal.x, plan.goal.y), (20.0, 25.0)) < 4.0
    # Too old: forgotten.
    team.update_pose('me', Pose2D(40.0, 25.0), None, 40.0)
    team.update_targets('me', np.zeros((0, 2)), 40.0)
    assert lost(planner.plan('me', team, 40.0)) == 0


def test_memory_forgets_a_target_whose_place_is_watched_or_whose_observer_left():
    planner = plus(plus_goals=False, plus_prior=False)
    team = TeamState(peer_timeout=100.0)
    team.update_pose('me', Pose2D(40.0, 25.0), None, 0.0)
    team.update_targets('me', np.array([[46.0, 25.0]]), 0.0)
    planner.plan('me', team, 0.0)
    team.update_pose('me', Pose2D(45.0, 25.0), None, 1.0)   # right there, target gone
    team.update_targets('me', np.zeros((0, 2)), 1.0)
    assert lost(planner.plan('me', team, 1.0)) == 0
    # A teammate's target, then the teammate leaves radio range: not kept.
    planner = plus(plus_goals=False, plus_prior=False, comm_range=20.0)
    team = TeamState(peer_timeout=100.0)
    team.update_pose('me', Pose2D(5.0, 5.0), None, 0.0)
    team.update_pose('mate', Pose2D(15.0, 5.0), None, 0.0)
    team.update_targets('mate', np.array([[18.0, 5.0]]), 0.0)
    assert lost(planner.plan('me', team, 0.0)) == 0
    team.update_pose('mate', Pose2D(45.0, 5.0), None, 2.0)  # out of range now
    team.update_targets('mate', np.zeros((0, 2)), 2.0)
    team.update_pose('me', Pose2D(5.0, 5.0), None, 2.0)
    assert lost(planner.plan('me', team, 2.0)) == 0


def test_memory_cleared_when_time_goes_back():
    planner = plus(plus_goals=False, plus_prior=False)
    team = TeamState(peer_timeout=1000.0)
    team.update_pose('me', Pose2D(25.0, 25.0), None, 100.0)
    team.update_targets('me', np.array([[20.0, 25.0]]), 100.0)
    planner.plan('me', team, 100.0)
    team.update_pose('me', Pose2D(45.0, 45.0), None, 5.0)
    team.update_targets('me', np.zeros((0, 2)), 5.0)
    assert lost(planner.plan('me', team, 5.0)) == 0


def test_prior_sends_an_idle_robot_to_unseen_space():
    planner = plus(plus_goals=False, plus_memory=False)
    team = TeamState(peer_timeout=1000.0)
    position = (10.0, 10.0)
    for step in range(20):
        team.update_pose('me', Pose2D(*position), None, float(step))
        team.update_targets('me', np.zeros((0, 2)), float(step))
        plan = planner.plan('me', team, float(step))
        assert plan.exploring and 'no target' in plan.reason and plan.goal.is_finite()
        assert math.dist((plan.goal.x, plan.goal.y), position) > 8.0
        field = plan.target_density
        assert field[planner.grid.cell_of(*position)] == 0.0     # watched now: no prior
        position = (position[0] + 2.0, position[1] + 1.0)
    # A real target beats any amount of prior.
    team.update_targets('me', np.array([[45.0, 45.0]]), 20.0)
    team.update_pose('me', Pose2D(*position), None, 20.0)
    plan = planner.plan('me', team, 20.0)
    assert not plan.exploring and math.dist((plan.goal.x, plan.goal.y), (45.0, 45.0)) < 3.0


@pytest.mark.parametrize('bad', [{'sensing_range': 0.0}, {'plus_memory_horizon': -1.0},
                                 {'plus_prior_weight': math.nan}, {'plus_goals': 'yes'},
                                 {'plus_target_speed': -0.1}, {'plus_prior_tau': math.inf}])
def test_bad_config_refused(bad):
    with pytest.raises(ValueError):
        PlannerConfig(strategy='region_plus', **bad).validate()


coord = st.floats(0.0, 50.0, allow_nan=False)
point = st.tuples(coord, coord)


@settings(max_examples=40, deadline=None)
@given(robots=st.lists(point, min_size=1, max_size=4), targets=st.lists(point, max_size=6),
       later=st.lists(point, max_size=6))
def test_goal_always_finite_inside_bounds_and_deterministic(robots, targets, later):
    def team_at(stamp, pts):
        team = TeamState(peer_timeout=10.0)
        for i, xy in enumerate(robots):
            team.update_pose(f'r{i}', Pose2D(*xy), None, stamp)
        team.update_targets('r0', np.array(pts).reshape(-1, 2), stamp)
        return team
    goals = []
    for _ in range(2):
        planner = plus()
        planner.plan('r0', team_at(0.0, targets), 0.0)
        plan = planner.plan('r0', team_at(2.0, later), 2.0)
        goal = plan.goal
        assert goal.is_finite() and 0.0 <= goal.x <= 50.0 and 0.0 <= goal.y <= 50.0
        assert np.isfinite(plan.urgency).all() and np.isfinite(plan.utility).all()
        goals.append(goal)
    assert goals[0] == goals[1]
