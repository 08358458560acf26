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

"""A-CMOMMT: Parker's force profiles, observer weighting, resultant, goal; planner dispatch."""

import math

from hypothesis import given, settings, strategies as st
import numpy as np
import pytest

from region_tracking.core.geometry import Pose2D
from region_tracking.core.planner import PlannerConfig, RegionPlanner
from region_tracking.core.strategy import acmommt
from region_tracking.core.strategy.acmommt import AcmommtConfig
from region_tracking.core.team import TeamState

CFG = AcmommtConfig(do1=1.0, do2=4.0, do3=8.0, do4=16.0, dr1=4.0, dr2=12.0)


def test_target_force_profile_is_parkers_piecewise_linear():
    d = np.array([0.0, 1.0, 2.5, 4.0, 6.0, 8.0, 12.0, 16.0, 16.1, 50.0])
    expected = [-1.0, -1.0, 0.5, 1.0, 1.0, 1.0, 0.5, 0.0, 0.0, 0.0]
    assert acmommt.target_force(d, CFG) == pytest.approx(expected)


def test_robot_force_profile_repels_below_dr2_only():
    d = np.array([0.0, 4.0, 8.0, 12.0, 13.0])
    assert acmommt.robot_force(d, CFG) == pytest.approx([-1.0, -1.0, -0.5, 0.0, 0.0])


def test_observer_counts_and_weightings():
    targets = np.array([[0.0, 0.0], [10.0, 0.0], [20.0, 0.0]])
    mates = [np.array([[0.2, 0.0], [10.0, 0.3]]), np.array([[0.0, 0.1]])]
    counts = acmommt.observer_counts(targets, mates, 1.0)
    assert counts.tolist() == [2, 1, 0]
    assert acmommt.target_weights(counts, CFG) == pytest.approx([1 / 3, 1 / 2, 1.0])
    fixed = AcmommtConfig(weighting='fixed', observed_weight=0.25)
    assert acmommt.target_weights(counts, fixed) == pytest.approx([0.25, 0.25, 1.0])
    none = AcmommtConfig(weighting='none')
    assert acmommt.target_weights(counts, none) == pytest.approx([1.0, 1.0, 1.0])


def test_resultant_and_goal_single_target():
    force, n = acmommt.resultant((10.0, 10.0), np.array([[16.0, 10.0]]), np.ones(1),
                                 np.zeros((0, 2)), CFG)
    assert n == 1 and force == pytest.approx([1.0, 0.0])
    assert acmommt.goal_from_force((10.0, 10.0), force, CFG) == pytest.approx((15.0, 10.0))
    # Too close: pushed back; a weak pull gives a shorter step.
    force, _ = acmommt.resultant((10.0, 10.0), np.array([[10.5, 10.0]]), np.ones(1),
                                 np.zeros((0, 2)), CFG)
    assert force == pytest.approx([-1.0, 0.0])
    weak = np.array([0.2, 0.0])
    assert acmommt.goal_from_force((10.0, 10.0), weak, CFG) == pytest.approx((11.0, 10.0))
    # Balanced forces: stay.
    force, n = acmommt.resultant((10.0, 10.0), np.array([[4.0, 10.0], [16.0, 10.0]]),
                                 np.ones(2), np.zeros((0, 2)), CFG)
    assert n == 2 and acmommt.goal_from_force((10.0, 10.0), force, CFG) == (10.0, 10.0)


def test_teammate_repulsion_and_bounds():
    force, n = acmommt.resultant((1.0, 25.0), np.zeros((0, 2)), np.zeros(0),
                                 np.array([[5.0, 25.0]]), CFG)
    assert n == 1 and force == pytest.approx([-1.0, 0.0])
    goal = acmommt.goal_from_force((1.0, 25.0), force, CFG, (0.0, 0.0, 50.0, 50.0))
    assert goal == (0.0, 25.0)


@pytest.mark.parametrize('bad', [{'do1': 5.0}, {'do3': 20.0}, {'dr1': 12.0},
                                 {'weighting': 'most'}, {'observed_weight': 1.5},
                                 {'step': 0.0}, {'robot_weight': math.nan}])
def test_bad_config_refused(bad):
    with pytest.raises(ValueError):
        AcmommtConfig(**bad).validate()
    with pytest.raises(ValueError):
        PlannerConfig(strategy='acmommt',
                      **{f'acmommt_{k}': v for k, v in bad.items()}).validate()


def test_planner_weights_down_targets_a_teammate_observes():
    team = TeamState()
    team.update_pose('me', Pose2D(25.0, 25.0), None, 0.0)
    team.update_pose('mate', Pose2D(25.0, 40.0), None, 0.0)
    west, east = [19.0, 25.0], [31.0, 25.0]
    team.update_targets('me', np.array([west, east]), 0.0)
    team.update_targets('mate', np.array([east]), 0.0)       # mate also reports east
    planner = RegionPlanner(PlannerConfig(strategy='acmommt', acmommt_robot_weight=0.0))
    plan = planner.plan('me', team, 0.0)
    assert plan.strategy == 'acmommt' and not plan.exploring
    assert plan.goal.x < 25.0 - 1.0                   # west wins: nobody else watches it
    assert abs(plan.goal.y - 25.0) < 1e-9
    unweighted = RegionPlanner(PlannerConfig(strategy='acmommt', acmommt_robot_weight=0.0,
                                             acmommt_weighting='none'))
    goal = unweighted.plan('me', team, 0.0).goal
    assert (goal.x, goal.y) == pytest.approx((25.0, 25.0))    # balanced


def test_planner_explores_with_nothing_near():
    team = TeamState()
    team.update_pose('me', Pose2D(5.0, 5.0), None, 0.0)
    team.update_targets('me', np.array([[45.0, 45.0]]), 0.0)   # beyond do4
    plan = RegionPlanner(PlannerConfig(strategy='acmommt')).plan('me', team, 0.0)
    assert plan.exploring and 'exploring' in plan.reason and plan.goal.is_finite()


coord = st.floats(0.0, 50.0, allow_nan=False)
point = st.tuples(coord, coord)


@settings(max_examples=60, deadline=None)
@given(me=point, mates=st.lists(point, max_size=4), targets=st.lists(point, max_size=8))
def test_goal_always_finite_inside_bounds_and_deterministic(me, mates, targets):
    def build():
        team = TeamState()
        team.update_pose('me', Pose2D(*me), None, 0.0)
        team.update_targets('me', np.array(targets).reshape(-1, 2), 0.0)
        for i, mate in enumerate(mates):
            team.update_pose(f'm{i}', Pose2D(*mate), None, 0.0)
        return team
    planner = RegionPlanner(PlannerConfig(strategy='acmommt'))
    goal = planner.plan('me', build(), 0.0).goal
    assert goal.is_finite() and 0.0 <= goal.x <= 50.0 and 0.0 <= goal.y <= 50.0
    assert RegionPlanner(PlannerConfig(strategy='acmommt')).plan('me', build(), 0.0).goal == goal
