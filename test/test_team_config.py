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
The team's parameter files hold only real parameters with acceptable values.

config/robot.yaml and every file of config/examples/two_robot_team/: each `/**` or
`/**/<node>` section names parameters the node declares (its PARAMS list), with values its
validators accept, so a typo never silently falls back to a default on a real robot.
"""

import glob
import importlib
import os

import pytest
from region_tracking.nodes import robot
from region_tracking.tools.sim_team import robot_names, start_poses
import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXAMPLES = sorted(glob.glob(os.path.join(ROOT, 'config', 'examples', 'two_robot_team',
                                         '*.yaml')))
MODULES = {exe: module for exe, module, _ in robot.TEAM_NODES + (robot.DRIVER_NODE,)}
MODULES['robot'] = 'region_tracking.nodes.robot'


def params_of(exe):
    """Return {name: Param} of a node executable."""
    return {p.name: p for p in importlib.import_module(MODULES[exe]).PARAMS}


def check_section(exe, values, where):
    """Assert every key of a ros__parameters dict is a valid parameter of exe."""
    table = params_of(exe)
    for name, value in values.items():
        if name == 'use_sim_time':
            continue
        assert name in table, f'{where}: {exe} has no parameter {name!r}'
        param = table[name]
        if isinstance(param.default, float) and isinstance(value, int):
            value = float(value)
        reason = param.validator(value) if param.validator else None
        assert reason is None, f'{where}: {exe}.{name} {reason}'


def test_robot_yaml_is_valid():
    data = yaml.safe_load(open(os.path.join(ROOT, 'config', 'robot.yaml'), encoding='utf-8'))
    assert list(data) == ['/**']
    check_section('robot', data['/**']['ros__parameters'], 'config/robot.yaml')


def test_example_team_has_two_robots():
    assert [os.path.basename(p) for p in EXAMPLES] == ['robot1.yaml', 'robot2.yaml']


@pytest.mark.parametrize('path', EXAMPLES, ids=os.path.basename)
def test_example_sections_are_real_parameters(path):
    data = yaml.safe_load(open(path, encoding='utf-8'))
    nodes = set()
    for key, section in data.items():
        assert key.startswith('/**/'), f'{path}: key {key!r} is not /**/<node>'
        exe = key[len('/**/'):]
        assert exe in MODULES, f'{path}: {exe!r} is not a node of a robot'
        check_section(exe, section['ros__parameters'], os.path.basename(path))
        nodes.add(exe)
    assert {'rmp_driver', 'planner'} <= nodes


def test_examples_agree_on_the_shared_frame():
    files = [yaml.safe_load(open(p, encoding='utf-8')) for p in EXAMPLES]
    planners = [f['/**/planner']['ros__parameters'] for f in files]
    localizers = [f['/**/localizer']['ros__parameters'] for f in files]
    adapters = [f['/**/tracker_adapter']['ros__parameters'] for f in files]
    assert planners[0]['bounds'] == planners[1]['bounds']
    assert planners[0]['strategy'] == planners[1]['strategy']
    assert localizers[0]['datum'] == localizers[1]['datum']
    assert all(lo['use_fixed_datum'] for lo in localizers)
    assert all(a['bounds'] == p['bounds'] for a, p in zip(adapters, planners))


def test_start_poses_spread_the_team():
    poses = start_poses(3)
    assert len(poses) == 9
    xs = poses[0::3]
    assert xs == sorted(xs) and len(set(xs)) == 3 and all(0 < x < 50 for x in xs)
    assert robot_names(2, first=4) == ['robot4', 'robot5']
