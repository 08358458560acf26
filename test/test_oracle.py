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

"""The sim-only oracle: greedy max coverage, its use in the experiment runner, and refusal."""

import math

import numpy as np
import pytest

from region_tracking.experiments import scenario as scen
from region_tracking.experiments.runner import run_once
from region_tracking.sim.oracle import candidates, greedy_cover, OracleConfig

BOUNDS = (0.0, 0.0, 50.0, 50.0)


def cluster(centre, count, spread=1.0, seed=0):
    """Return count points within spread of centre."""
    rng = np.random.default_rng(seed)
    return np.asarray(centre) + rng.uniform(-spread, spread, (count, 2))


def test_two_robots_take_the_two_biggest_groups_nearest_first():
    big, small, lone = cluster((10, 10), 4), cluster((40, 40), 3, seed=1), [[40.0, 5.0]]
    targets = np.vstack([big, small, lone])
    robots = np.array([[35.0, 35.0], [15.0, 15.0]])
    result = greedy_cover(robots, targets, BOUNDS)
    assert result.covered == 7 and result.gains.tolist() == [3, 4]
    cover = OracleConfig().cover_radius
    assert (np.hypot(*(big - result.goals[1]).T) <= cover).all()
    assert (np.hypot(*(small - result.goals[0]).T) <= cover).all()


def test_one_robot_prefers_the_group_over_a_nearer_lone_target():
    targets = np.vstack([cluster((40, 40), 3), [[6.0, 5.0]]])
    result = greedy_cover(np.array([[5.0, 5.0]]), targets, BOUNDS)
    assert result.covered == 3 and math.dist(result.goals[0], (40.0, 40.0)) < 7.0


def test_spare_robots_stay_and_nothing_gives_no_motion():
    robots = np.array([[5.0, 5.0], [45.0, 45.0], [25.0, 5.0]])
    result = greedy_cover(robots, np.array([[30.0, 30.0]]), BOUNDS)
    assert result.covered == 1 and sorted(result.gains.tolist()) == [0, 0, 1]
    moved = np.hypot(*(result.goals - robots).T) > 0.0
    assert moved.sum() == 1 and moved[1]          # the nearest robot goes, the others stay
    assert np.array_equal(greedy_cover(robots, np.zeros((0, 2)), BOUNDS).goals, robots)
    nan = greedy_cover(robots, np.array([[math.nan, 1.0]]), BOUNDS)
    assert nan.covered == 0 and np.array_equal(nan.goals, robots)


def test_candidates_inside_bounds_include_pair_midpoints():
    targets = np.array([[0.0, 0.0], [10.0, 0.0], [49.0, 49.0]])
    cand = candidates(targets, BOUNDS, OracleConfig(grid_step=0.0))
    assert any(np.allclose(c, (5.0, 0.0)) for c in cand)
    assert len(cand) == 4                       # 3 targets + the one close pair
    cand = candidates(targets, BOUNDS, OracleConfig(grid_step=5.0))
    assert len(cand) == 4 + 100
    assert (cand >= 0.0).all() and (cand <= 50.0).all()


def test_bad_config_refused():
    with pytest.raises(ValueError):
        OracleConfig(sensing_range=1.0, margin=1.0)
    with pytest.raises(ValueError):
        OracleConfig(grid_step=-1.0)


def test_oracle_in_the_runner_beats_global_max_on_the_same_seeds():
    sc = scen.load('fig3', {'duration': 150.0, 'strategies': ['oracle', 'global_max']})
    oracle = [run_once(sc, 'oracle', math.inf, seed).observation for seed in (1000, 1001)]
    gmax = [run_once(sc, 'global_max', math.inf, seed).observation for seed in (1000, 1001)]
    assert all(0.0 <= v <= 100.0 for v in oracle + gmax)
    assert np.mean(oracle) > np.mean(gmax)


def test_scenario_takes_oracle_and_variants_and_refuses_unknown():
    sc = scen.load('fig3', {'strategies': ['oracle', 'mine'], 'variants': {
        'mine': {'strategy': 'region_plus', 'planner': {'plus_prior': False}}}})
    config = sc.planner_config('mine', 16.0)
    assert config.strategy == 'region_plus' and not config.plus_prior and config.plus_goals
    with pytest.raises(ValueError):
        scen.load('fig3', {'strategies': ['nope']})
    with pytest.raises(ValueError):
        scen.load('fig3', {'strategies': ['bad'], 'variants': {'bad': {'strategy': 'oracle'}}})
