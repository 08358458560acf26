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


"""The strategy registry, the centralised planners, Horizon Cover and the sweep's reuse."""

from dataclasses import fields
import math

import numpy as np
import pytest
from region_tracking.core import params, strategy as registry
from region_tracking.core.coverage import HorizonConfig, plan_team
from region_tracking.core.geometry import Pose2D
from region_tracking.core.planner import PlannerConfig, RegionPlanner, STRATEGIES
from region_tracking.core.team import TeamState
from region_tracking.experiments import scenario as scen
from region_tracking.experiments.sweep import run_sweep
from region_tracking.sim.central import CENTRAL


def test_registry_is_the_planners_strategy_list():
    assert STRATEGIES == registry.NAMES == tuple(registry.REGISTRY)
    assert len(registry.ENTRIES) == len(registry.REGISTRY)
    assert not set(CENTRAL) & set(STRATEGIES)          # sim-only planners are not strategies
    with pytest.raises(ValueError, match='strategy must be one of'):
        PlannerConfig(strategy='oracle').validate()
    with pytest.raises(ValueError):
        registry.get('bogus')


def test_every_strategy_parameter_is_one_planner_parameter():
    planner_fields = {f.name for f in fields(PlannerConfig)}
    planner_specs = {s.name: s for s in params.specs(PlannerConfig)}
    for name, cls in registry.REGISTRY.items():
        settings = cls.settings_from(PlannerConfig())
        assert isinstance(settings, cls.Config)
        for flat, f, spec in cls.flat_fields():
            assert flat in planner_fields, (name, flat)
            assert planner_specs[flat].default == spec.default
            assert getattr(settings, f.name) == getattr(PlannerConfig(), flat)
    assert PlannerConfig().acmommt_do4 == 16.0 and PlannerConfig().plus_goals is True


def test_strategy_parameters_are_validated_by_name():
    with pytest.raises(ValueError, match='acmommt_step'):
        PlannerConfig(acmommt_step=-1.0).validate()
    with pytest.raises(ValueError, match='cover_horizon'):
        PlannerConfig(cover_horizon=0.0).validate()
    with pytest.raises(ValueError, match='do1'):       # the Config's own cross-field check
        PlannerConfig(acmommt_do1=5.0, acmommt_do2=4.0).validate()


def _team(robots, targets, stamp=0.0):
    team = TeamState(peer_timeout=3.0, merge_radius=1.0)
    for i, xy in enumerate(robots):
        team.update_pose(f'r{i}', Pose2D(*xy), None, stamp)
        team.update_targets(f'r{i}', np.array([t for t in targets if math.dist(t, xy) <= 8.0]
                                              ).reshape(-1, 2), stamp)
    return team


@pytest.mark.parametrize('strategy', STRATEGIES)
def test_every_strategy_gives_a_finite_goal_in_bounds(strategy):
    planner = RegionPlanner(PlannerConfig(strategy=strategy))
    team = _team([(10.0, 10.0), (40.0, 40.0)], [(12.0, 14.0), (20.0, 10.0), (41.0, 35.0)])
    for name in ('r0', 'r1'):
        plan = planner.plan(name, team, 0.0)
        assert plan.strategy == strategy
        assert 0.0 <= plan.goal.x <= 50.0 and 0.0 <= plan.goal.y <= 50.0
    empty = _team([(25.0, 25.0)], [])
    assert np.isfinite([planner.plan('r0', empty, 1.0).goal.x])


def test_horizon_cover_splits_two_robots_between_two_groups():
    planner = RegionPlanner(PlannerConfig(strategy='horizon_cover', cover_tail=20.0))
    targets = [(10.0, 10.0), (11.0, 12.0), (40.0, 40.0), (41.0, 38.0)]
    team = _team([(24.0, 24.0), (26.0, 26.0)], targets)
    team.update_targets('r0', np.array(targets), 0.0)       # r0 has seen everything
    goals = [planner.plan(n, team, 0.0).goal for n in ('r0', 'r1')]
    assert math.dist((goals[0].x, goals[0].y), (goals[1].x, goals[1].y)) > 20.0


def test_horizon_cover_predicts_a_moving_target_from_consecutive_reports():
    planner = RegionPlanner(PlannerConfig(strategy='horizon_cover', cover_explore=False,
                                          cover_horizon=10.0))
    for k in range(4):      # a target walking east at 1 m/s, 10 m north of the robot
        team = _team([(10.0, 10.0)], [(10.0 + k, 17.0)], float(k))
        plan = planner.plan('r0', team, float(k))
    assert plan.goal.x > 13.0 + 1.0   # aims ahead of where the target is now


def test_plan_team_accounts_for_travel_time():
    config = HorizonConfig(cover_radius=5.0, horizon=10.0, grid_step=0.0)
    # a lone target far away and a pair near: the robot takes the pair it can reach
    goals, _ = plan_team(np.array([[0.0, 0.0]]), np.array([1.0]),
                         np.array([[8.0, 0.0], [9.0, 1.0], [45.0, 45.0]]), np.zeros((3, 2)),
                         (0.0, 0.0, 50.0, 50.0), config)
    assert math.dist(goals[0], (8.5, 0.5)) < 5.0


def test_central_planners_place_every_robot():
    for name, cls in CENTRAL.items():
        planner = cls(8.0, (0.0, 0.0, 50.0, 50.0), 1.0)
        goals = planner.plan(np.array([[5.0, 5.0], [45.0, 45.0]]),
                             np.array([[10.0, 10.0], [40.0, 40.0]]), np.zeros((2, 2)), 0.0)
        assert goals.shape == (2, 2) and np.isfinite(goals).all(), name
        assert min(math.dist(g, (10.0, 10.0)) for g in goals) < 8.0, name


def test_reusing_identical_ranges_changes_no_number():
    base = {'name': 'reuse', 'runs': 2, 'duration': 40.0, 'comm_ranges': ['inf', 60, 8],
            'strategies': ['global_max'], 'workers': 1}
    fast, _ = run_sweep(scen.Scenario(**base), progress=False)
    slow, _ = run_sweep(scen.Scenario(**base, reuse_identical_ranges=False), progress=False)
    assert [r['observation'] for r in fast] == [r['observation'] for r in slow]
    assert any(r['reused_from'] for r in fast)       # 60 m reused the unlimited run


def test_docs_name_every_registered_strategy():
    import os
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    with open(os.path.join(root, 'docs', 'planner.md'), encoding='utf-8') as handle:
        text = handle.read()
    for name in STRATEGIES:
        assert f'| `{name}` |' in text, name
