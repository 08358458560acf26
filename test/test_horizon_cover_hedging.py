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

"""The team plan under uncertain predictions, and Horizon Cover's free robots."""

import numpy as np
import pytest

from region_tracking.core.coverage import HorizonConfig, plan_team, seen_probability
from region_tracking.core.geometry import Pose2D
from region_tracking.core.planner import PlannerConfig, RegionPlanner
from region_tracking.core.team import TeamState

BOUNDS = (0.0, 0.0, 60.0, 60.0)


def test_seen_probability_is_the_step_without_spread_and_a_ramp_with_it():
    d = np.array([0.0, 7.0, 8.0, 9.0, 20.0])
    assert seen_probability(d, 8.0, np.zeros(5)).tolist() == [1.0, 1.0, 0.5, 0.0, 0.0]
    p = seen_probability(d, 8.0, np.full(5, 1.0))
    assert p[0] == 1.0 and p[-1] == 0.0 and 0.5 < p[1] < 1.0 and p[2] == 0.5 and p[3] < 0.5


def test_exact_predictions_keep_a_robot_anywhere_in_range_uncertain_ones_pull_it_closer():
    robot = np.array([[30.0, 30.0]])
    target, v = np.array([[36.5, 30.0]]), np.array([[0.0, 0.5]])     # walking north
    exact = HorizonConfig(cover_radius=7.5, horizon=6.0, grid_step=0.0)
    goals, _ = plan_team(robot, np.ones(1), target, v, BOUNDS, exact)
    assert goals[0].tolist() == [30.0, 30.0]              # a tie: it stays at the edge
    unsure = HorizonConfig(cover_radius=7.5, horizon=6.0, grid_step=0.0, uncertainty=0.5,
                           sigma0=0.25)
    goals, _ = plan_team(robot, np.ones(1), target, v, BOUNDS, unsure)
    assert goals[0][0] > 32.0                             # it moves towards the target


def test_a_second_robot_near_an_uncertain_target_is_worth_something():
    robots = np.array([[30.0, 30.0], [30.0, 45.0]])
    target, v = np.array([[36.0, 30.0]]), np.array([[0.5, 0.0]])
    for uncertainty, worth in ((0.0, False), (3.0, True)):
        config = HorizonConfig(cover_radius=7.5, horizon=6.0, grid_step=0.0,
                               uncertainty=uncertainty, sigma0=0.25)
        goals, scores = plan_team(robots, np.ones(2), target, v, BOUNDS, config,
                                  previous=np.full((2, 2), np.nan))
        near = np.hypot(*(goals[1] - target[0])) < 10.0
        assert bool(near) == worth


def _team(robots, targets):
    team = TeamState(peer_timeout=3.0, merge_radius=1.0)
    for name, xy in robots.items():
        team.update_pose(name, Pose2D(*xy), None, 0.0)
        team.update_targets(name, np.array(targets.get(name, []), dtype=float).reshape(-1, 2),
                            0.0)
    return team


@pytest.mark.parametrize('help_on', [False, True])
def test_a_robot_that_covers_nothing_answers_a_help_request(help_on):
    # r1 holds two targets, one 7 m away (about to escape); r2 is far and holds nothing
    team = _team({'r1': (20.0, 20.0), 'r2': (50.0, 50.0)},
                 {'r1': [(27.0, 20.0), (19.0, 20.0)]})
    planner = RegionPlanner(PlannerConfig(strategy='horizon_cover', cover_support=help_on,
                                          bounds=BOUNDS))
    plan = planner.plan('r2', team, 0.0)
    assert ('help request' in plan.reason) == help_on
    if help_on:
        assert (plan.goal.x, plan.goal.y) == pytest.approx((27.0, 20.0))
