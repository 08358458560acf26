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
A strategy is one file plus one registry line, and no strategy needs another.

Each test works on a copy of the package in a temporary directory (the tree under test is
never touched) and runs the copy in fresh interpreters: one test adds a throw-away strategy
(one new module, one line in ENTRIES) and finds it in the planner node's parameters and
config file, in ``experiment run`` and ``experiment report``, and in docs/parameters.md; the
other removes each strategy in turn (its module and its line) and plans with every other one.
"""

import csv
import os
import re
import shutil
import subprocess
import sys

import pytest
from region_tracking.core import strategy as registry

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

STAND_STILL = '''# Copyright 2026 The region_tracking Authors
"""Stand Still: a throw-away strategy of the tests; step towards the nearest own target."""

from __future__ import annotations

from dataclasses import dataclass
import math

from region_tracking.core.params import param
from region_tracking.core.strategy.base import Context, Plan, Strategy


@dataclass(frozen=True)
class StandStillConfig:
    """Its one parameter."""

    step: float = param(2.0, 'stand_still: longest step towards the nearest own target.',
                        unit='m', low=0.0, high=100.0, low_open=True)


class StandStill(Strategy):
    """Stay, or step towards the nearest target this robot sees itself."""

    name = 'stand_still'
    summary = 'a step towards the nearest own target'
    label = 'Stand Still'
    communicates = False
    marker = 'x'
    Config = StandStillConfig
    prefix = 'still_'

    def plan(self, ctx: Context) -> Plan:
        """Return the step."""
        me, own = ctx.me, ctx.view.own_targets_xy
        goal = (me.x, me.y)
        if len(own):
            x, y = min(own, key=lambda t: math.hypot(t[0] - me.x, t[1] - me.y))
            d = math.hypot(x - me.x, y - me.y)
            k = min(1.0, self.settings.step / d) if d > 0.0 else 0.0
            goal = (me.x + k * (x - me.x), me.y + k * (y - me.y))
        return Plan(ctx.planner.goal_pose(me, goal), self.name, 'a step', robots=1,
                    targets=len(own))


STRATEGY = StandStill
'''


def _copy_package(tmp_path) -> str:
    """Copy region_tracking/ and config/ into tmp_path; return the copy's root."""
    root = str(tmp_path / 'tree')
    ignore = shutil.ignore_patterns('__pycache__', '*.pyc')
    shutil.copytree(os.path.join(ROOT, 'region_tracking'), os.path.join(root, 'region_tracking'),
                    ignore=ignore)
    shutil.copytree(os.path.join(ROOT, 'config'), os.path.join(root, 'config'), ignore=ignore)
    os.makedirs(os.path.join(root, 'docs'))
    return root


def _set_entries(root: str, edit) -> None:
    """Rewrite the copy's ENTRIES tuple with edit(list of lines) (one line per strategy)."""
    path = os.path.join(root, 'region_tracking', 'core', 'strategy', '__init__.py')
    with open(path, encoding='utf-8') as handle:
        text = handle.read()
    match = re.search(r'ENTRIES = \(\n((?:    .*\n)+?)\)', text)
    assert match, 'ENTRIES is no longer one line per strategy'
    lines = edit(match.group(1).splitlines(keepends=True))
    with open(path, 'w', encoding='utf-8') as handle:
        handle.write(text[:match.start(1)] + ''.join(lines) + text[match.end(1):])


def _run(root: str, *args: str, timeout: float = 240.0) -> str:
    env = {**os.environ, 'PYTHONPATH': root, 'PYTHONDONTWRITEBYTECODE': '1'}
    proc = subprocess.run([sys.executable, *args], cwd=root, env=env, capture_output=True,
                          text=True, timeout=timeout)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return proc.stdout


def test_a_new_strategy_is_one_file_and_one_registry_line(tmp_path):
    root = _copy_package(tmp_path)
    with open(os.path.join(root, 'region_tracking', 'core', 'strategy', 'stand_still.py'), 'w',
              encoding='utf-8') as handle:
        handle.write(STAND_STILL)
    _set_entries(root, lambda lines: lines + ["    'stand_still',\n"])
    # the planner node's parameters (as the node declares them) and its config file
    specs = _run(root, '-c', 'from region_tracking.tools.param_reference import node_specs\n'
                 'for s in node_specs("region_tracking.nodes.planner_node"):\n'
                 '    print(s.name, s.default, s.choices)')
    names = {line.split()[0]: line for line in specs.splitlines()}
    assert 'still_step' in names and names['still_step'].split()[1] == '2.0'
    assert 'stand_still' in names['strategy']
    _run(root, '-m', 'region_tracking.tools.param_reference', '--yaml')
    with open(os.path.join(root, 'config', 'planner.yaml'), encoding='utf-8') as handle:
        assert '    still_step: 2.0\n' in handle.read()
    # docs/parameters.md: its row in the strategy table, its parameter in the planner's
    _run(root, '-m', 'region_tracking.tools.param_reference', '--out', 'docs/parameters.md')
    with open(os.path.join(root, 'docs', 'parameters.md'), encoding='utf-8') as handle:
        doc = handle.read()
    assert '| `stand_still` | Stand Still | none | a step towards the nearest own target | ' \
           '`still_step` |' in doc
    assert '| `still_step` | `2.0` | m | (0, 100] |' in doc
    # experiment run: it runs beside a paper strategy; it uses no communication, so it ran
    # once per seed and stands for the other range
    out = os.path.join(root, 'out')
    text = _run(root, '-m', 'region_tracking.experiments.cli', 'run', 'fig3', '--runs', '1',
                '--duration', '20', '--workers', '1', '--quiet', '--strategies',
                'stand_still', 'global_max', '--comm-ranges', 'inf', '8', '--out', out)
    assert '| Stand Still |' in text
    with open(os.path.join(out, 'runs.csv'), encoding='utf-8') as handle:
        rows = [r for r in csv.DictReader(handle) if r['strategy'] == 'stand_still']
    assert [r['reused_from'] for r in rows] == ['', 'inf']
    assert 0.0 <= float(rows[0]['observation']) <= 100.0
    # the report re-written from runs.csv
    report = _run(root, '-m', 'region_tracking.experiments.cli', 'report', out)
    assert '| Stand Still |' in report
    with open(os.path.join(out, 'summary.md'), encoding='utf-8') as handle:
        assert '| Stand Still |' in handle.read()


PLAN_WITH_EACH = """
import sys
import numpy as np
from region_tracking.core.geometry import Pose2D
from region_tracking.core.planner import PlannerConfig, RegionPlanner, STRATEGIES
from region_tracking.core.team import TeamState
from region_tracking.experiments import scenario as scen
from region_tracking.experiments.runner import run_once

removed = sys.argv[1]
assert removed not in STRATEGIES and len(STRATEGIES) >= 1, STRATEGIES
PlannerConfig().validate()
team = TeamState(peer_timeout=3.0, merge_radius=1.0)
for k, xy in enumerate([(10.0, 10.0), (30.0, 30.0)]):
    team.update_pose(f'r{k}', Pose2D(*xy), None, 0.0)
    team.update_targets(f'r{k}', np.array([[xy[0] + 3.0, xy[1]]]), 0.0)
for name in STRATEGIES:
    plan = RegionPlanner(PlannerConfig(strategy=name)).plan('r0', team, 0.0)
    assert plan.strategy == name and np.isfinite([plan.goal.x, plan.goal.y]).all(), name
    scenario = scen.Scenario(name='left', robots=2, targets=3, duration=5.0, runs=1,
                             strategies=[name], comm_ranges=['inf'])
    assert 0.0 <= run_once(scenario, name, float('inf'), 1).observation <= 100.0
print('planned with', ' '.join(STRATEGIES))
"""


@pytest.mark.parametrize('removed', registry.ENTRIES)
def test_removing_one_strategy_leaves_the_others_working(tmp_path, removed):
    root = _copy_package(tmp_path)
    os.remove(os.path.join(root, 'region_tracking', 'core', 'strategy', removed + '.py'))
    _set_entries(root, lambda lines: [line for line in lines if f"'{removed}'" not in line])
    out = _run(root, '-c', PLAN_WITH_EACH, removed)
    left = [name for name in registry.NAMES if name != removed]
    assert out.split() == ['planned', 'with'] + left
