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

"""Horizon Cover's picture: tracks, velocities, lost targets, far teammates."""

import math

import numpy as np

from region_tracking.core.geometry import Pose2D
from region_tracking.core.planner import PlannerConfig, RegionPlanner
from region_tracking.core.strategy.horizon_cover import (HorizonCover, HorizonCoverConfig,
                                                         Memory)
from region_tracking.core.team import TeamState

ROBOT = np.array([[0.0, 0.0]])


def _walk(strategy, mem, times, missing=()):
    """Report a target walking east at 0.5 m/s, 3 m from the robot, except at `missing`."""
    out = None
    for t in times:
        current = (np.zeros((0, 2)) if t in missing
                   else np.array([[2.0 + 0.5 * t, 1.0]]))
        out = strategy._tracks(mem, current, ROBOT, float(t))
    return out


def test_consecutive_reports_give_the_velocity():
    xy, v, weights = _walk(HorizonCover(HorizonCoverConfig()), Memory(), range(6))
    np.testing.assert_allclose(v, [[0.5, 0.0]], atol=0.05)
    np.testing.assert_allclose(weights, [1.0])


def test_a_target_a_robot_should_see_but_does_not_is_dropped():
    # the robot should see the target (3 m away) at t = 4 but the report misses it
    strategy = HorizonCover(HorizonCoverConfig())
    mem = Memory()
    xy, v, weights = _walk(strategy, mem, range(5), missing=(4,))
    assert len(xy) == 0
    xy, v, weights = _walk(strategy, mem, [5])
    np.testing.assert_allclose(v, [[0.0, 0.0]])           # a new track: velocity unknown


def test_a_lost_target_out_of_view_is_kept_fading_along_its_velocity():
    strategy = HorizonCover(HorizonCoverConfig())
    mem = Memory()
    _walk(strategy, mem, range(5))
    far = np.array([[40.0, 40.0]])                       # the robot is gone
    xy, v, weights = strategy._tracks(mem, np.zeros((0, 2)), far, 5.0)
    np.testing.assert_allclose(xy, [[4.5, 1.0]], atol=0.1)
    assert 0.0 < weights[0] < 1.0


def _far_teammate_goal(plan_radius):
    planner = RegionPlanner(PlannerConfig(strategy='horizon_cover', cover_explore=False,
                                          cover_plan_radius=plan_radius))
    team = TeamState(peer_timeout=3.0, merge_radius=1.0)
    team.update_pose('r0', Pose2D(10.0, 10.0, 0.0), None, 0.0)
    team.update_targets('r0', np.array([[12.0, 11.0]]), 0.0)
    team.update_pose('r1', Pose2D(40.0, 40.0, 0.0), None, 0.0)
    team.update_targets('r1', np.array([[45.0, 44.0], [46.0, 45.0]]), 0.0)
    planner.plan('r0', team, 0.0)
    return planner.strategy.memory['r0'].goals['r1']


def test_teammates_beyond_the_plan_radius_are_kept_where_they_are():
    # r1 is 42 m from r0: with every teammate planned, r0 sends r1 towards r1's targets;
    # beyond the plan radius r1 stays where it is in r0's plan (its targets are its own)
    assert math.dist(_far_teammate_goal(-1.0), (40.0, 40.0)) > 1.0
    assert _far_teammate_goal(16.0) == (40.0, 40.0)
