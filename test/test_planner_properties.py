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

"""Property tests (hypothesis) of the Region-based planner core."""

import math

from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest

from region_tracking.core.geometry import Pose2D
from region_tracking.core.planner import PlannerConfig, RegionPlanner, STRATEGIES
from region_tracking.core.team import merge_targets, TeamState

#: The paper's strategies (this file tests these; others may add more to STRATEGIES).
PAPER_STRATEGIES = ('global_max', 'local_gradient', 'cog_following')
assert set(PAPER_STRATEGIES) <= set(STRATEGIES)

MODELS = [('gaussian', 'gaussian', 'gaussian'), ('delta', 'delta', 'binary'),
          ('gaussian', 'gaussian', 'binary'), ('delta', 'delta', 'gaussian'),
          ('delta', 'gaussian', 'binary'), ('gaussian', 'delta', 'gaussian')]
BOUNDS = (0.0, 0.0, 40.0, 30.0)
coord_x = st.floats(0.0, 40.0, allow_nan=False)
coord_y = st.floats(0.0, 30.0, allow_nan=False)
point = st.tuples(coord_x, coord_y)
points = st.lists(point, min_size=0, max_size=6)
model = st.sampled_from(MODELS)
SETTINGS = settings(max_examples=40, deadline=None)


def planner_for(models, strategy='global_max', **kw):
    """Return a planner over BOUNDS with the given (robot, target, region) models."""
    robot, target, region = models
    return RegionPlanner(PlannerConfig(strategy=strategy, robot_model=robot,
                                       target_model=target, region_model=region,
                                       bounds=BOUNDS, region_radius=6.0, region_sigma=3.0,
                                       **kw))


def team_of(robots, targets, stamp=0.0):
    """Return a TeamState: robots 'a', 'b', ... at the positions; 'a' reports all targets."""
    team = TeamState(bounds=BOUNDS)
    for index, (x, y) in enumerate(robots):
        name = chr(ord('a') + index)
        assert team.update_pose(name, Pose2D(x, y), np.diag([0.3, 0.2]), stamp)
        assert team.update_targets(name, np.array(targets if index == 0 else []).reshape(-1, 2),
                                   stamp)
    return team


def urgency_of(planner, team):
    """Return the urgency field of robot 'a'."""
    return planner.plan('a', team, 0.0).urgency


@SETTINGS
@given(models=model, robots=st.lists(point, min_size=1, max_size=4), targets=points,
       extra=point)
def test_more_targets_never_lower_urgency(models, robots, targets, extra):
    planner = planner_for(models)
    before = urgency_of(planner, team_of(robots, targets))
    after = urgency_of(planner, team_of(robots, targets + [extra]))
    assert (after >= before - 1e-6 * (1.0 + before)).all()
    assert after.sum() > before.sum()


@SETTINGS
@given(models=model, robots=st.lists(point, min_size=1, max_size=4), targets=points,
       extra=point)
def test_more_robots_never_raise_urgency(models, robots, targets, extra):
    planner = planner_for(models)
    before = urgency_of(planner, team_of(robots, targets))
    after = urgency_of(planner, team_of(robots + [extra], targets))
    assert (after <= before + 1e-6 * (1.0 + before)).all()


@SETTINGS
@given(models=model, strategy=st.sampled_from(PAPER_STRATEGIES),
       robots=st.lists(point, min_size=1, max_size=5),
       targets=st.lists(points, min_size=5, max_size=5),
       order=st.permutations(range(5)))
def test_result_does_not_depend_on_teammate_order(models, strategy, robots, targets, order):
    planner = planner_for(models, strategy)
    names = [f'robot{i}' for i in range(len(robots))]

    def build(sequence):
        team = TeamState()
        for index in sequence:
            if index < len(robots):
                team.update_targets(names[index], np.array(targets[index]).reshape(-1, 2), 1.0)
                team.update_pose(names[index], Pose2D(*robots[index]), None, 1.0)
        return team
    first = planner.plan('robot0', build(range(5)), 1.0)
    second = planner.plan('robot0', build(order), 1.0)
    assert first.goal == second.goal and first.reason == second.reason
    if first.urgency is not None:
        assert np.array_equal(first.urgency, second.urgency)
    groups = [np.array(t).reshape(-1, 2) for t in targets]
    assert np.array_equal(merge_targets(groups, 1.0),
                          merge_targets([groups[i] for i in order], 1.0))


@SETTINGS
@given(models=model, strategy=st.sampled_from(PAPER_STRATEGIES),
       robots=st.lists(point, min_size=1, max_size=4), targets=points)
def test_goal_always_finite_inside_bounds_and_deterministic(models, strategy, robots, targets):
    planner = planner_for(models, strategy)
    team = team_of(robots, targets)
    plan = planner.plan('a', team, 0.0)
    again = planner_for(models, strategy).plan('a', team_of(robots, targets), 0.0)
    assert plan.goal == again.goal
    goal = plan.goal
    assert goal.is_finite()
    assert BOUNDS[0] <= goal.x <= BOUNDS[2] and BOUNDS[1] <= goal.y <= BOUNDS[3]
    if plan.urgency is not None:
        assert np.isfinite(plan.urgency).all() and np.isfinite(plan.utility).all()
        assert (plan.urgency >= 0.0).all()
    assert plan.exploring == (len(targets) == 0)
    if plan.exploring:
        assert math.dist((goal.x, goal.y), robots[0]) > 0.0


bad = st.sampled_from([math.nan, math.inf, -math.inf])


@SETTINGS
@given(x=coord_x, y=coord_y, value=bad, where=st.integers(0, 2))
def test_non_finite_poses_rejected(x, y, value, where):
    team = TeamState(bounds=BOUNDS)
    fields = [x, y, 0.0]
    fields[where] = value
    assert not team.update_pose('a', Pose2D(*fields), None, 0.0)
    assert team.pose_of('a', 0.0) is None
    assert not team.update_pose('a', Pose2D(x, y), np.array([[value, 0.0], [0.0, 1.0]]), 0.0)
    assert not team.update_pose('a', Pose2D(x, y), None, value)
    assert 'a' not in team.entries


@SETTINGS
@given(targets=st.lists(point, min_size=1, max_size=5), value=bad,
       index=st.integers(0, 4), column=st.integers(0, 1))
def test_non_finite_targets_rejected_whole(targets, value, index, column):
    team = TeamState(bounds=BOUNDS)
    arr = np.array(targets, dtype=float)
    arr[index % len(arr), column] = value
    assert not team.update_targets('a', arr, 0.0)
    assert len(team.targets_of('a', 0.0)) == 0


@SETTINGS
@given(x=st.floats(-1e6, 1e6, allow_nan=False), y=st.floats(-1e6, 1e6, allow_nan=False))
def test_out_of_bounds_rejected(x, y):
    team = TeamState(bounds=BOUNDS)
    inside = BOUNDS[0] <= x <= BOUNDS[2] and BOUNDS[1] <= y <= BOUNDS[3]
    assert team.update_pose('a', Pose2D(x, y), None, 0.0) == inside
    assert team.update_targets('b', np.array([[x, y], [1.0, 1.0]]), 0.0)
    assert len(team.targets_of('b', 0.0)) == (2 if inside else 1)
    assert team.last_dropped == (0 if inside else 1)


def test_malformed_target_arrays_rejected():
    team = TeamState()
    assert not team.update_targets('a', np.zeros((3, 3)), 0.0)
    assert not team.update_targets('a', [[1.0, 'x']], 0.0)
    assert not team.update_targets('a', np.zeros(3), 0.0)
    assert team.update_targets('a', np.zeros((0, 2)), 0.0)
    with pytest.raises(ValueError):
        TeamState(comm_range=0.0)


group_lists = st.lists(st.lists(st.tuples(st.floats(0.0, 12.0), st.floats(0.0, 12.0)),
                                max_size=10), min_size=1, max_size=5)


@SETTINGS
@given(groups=group_lists, radius=st.floats(0.0, 4.0))
def test_dense_merge_equals_the_kd_tree_merge(groups, radius):
    """The dense distance-matrix merge and the k-d tree + sparse graph merge agree exactly."""
    from region_tracking.core import team as team_module
    arrays = [np.array(g, dtype=float).reshape(-1, 2) for g in groups]
    dense = merge_targets(arrays, radius)
    saved = team_module.DENSE_MERGE_MAX
    team_module.DENSE_MERGE_MAX = -1           # every point set takes the k-d tree path
    try:
        tree = merge_targets(arrays, radius)
    finally:
        team_module.DENSE_MERGE_MAX = saved
    assert dense.shape == tree.shape and np.array_equal(dense, tree)


@SETTINGS
@given(models=model, strategy=st.sampled_from(PAPER_STRATEGIES),
       robots=st.lists(point, min_size=2, max_size=4), targets=points, moved=point)
def test_kept_urgency_gives_the_fields_of_a_fresh_planner(models, strategy, robots, targets,
                                                          moved):
    """A planner that reuses the last urgency plans exactly as a fresh planner would."""
    planner = planner_for(models, strategy)
    names = [chr(ord('a') + i) for i in range(len(robots))]
    team = team_of(robots, targets)
    for stamp, name in enumerate(names + names[:1]):
        if stamp == len(names):     # a target moves: the kept fields must not be used
            team.update_targets('a', np.array([moved] + targets[1:]).reshape(-1, 2), 0.0)
        kept = planner.plan(name, team, 0.0)
        fresh = planner_for(models, strategy).plan(name, team, 0.0)
        assert kept.goal == fresh.goal and kept.reason == fresh.reason
        for field in ('urgency', 'robot_density', 'target_density'):
            a, b = getattr(kept, field), getattr(fresh, field)
            assert (a is None) == (b is None)
            assert a is None or np.array_equal(a, b)
