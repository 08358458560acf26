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
from region_tracking.core.params import check
from region_tracking.nodes import robot
from region_tracking.tools.sim_team import (parse_args, robot_command, robot_names, sim_command,
                                            start_poses)
import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXAMPLES = sorted(glob.glob(os.path.join(ROOT, 'config', 'examples', 'two_robot_team',
                                         '*.yaml')))
MODULES = {exe: module for exe, module, _ in robot.TEAM_NODES + (robot.DRIVER_NODE,)}
MODULES['robot'] = 'region_tracking.nodes.robot'


def params_of(exe):
    """Return {name: ParamSpec} of a node executable."""
    return {p.name: p for p in importlib.import_module(MODULES[exe]).PARAMS}


def check_section(exe, values, where):
    """Assert every key of a ros__parameters dict is a valid parameter of exe."""
    table = params_of(exe)
    for name, value in values.items():
        if name == 'use_sim_time':
            continue
        assert name in table, f'{where}: {exe} has no parameter {name!r}'
        reason = check(table[name], value)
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


def test_sim_team_command_lines():
    sim = sim_command(['robot1', 'robot2'], 7, 5, 2.0, ['scan_rate:=0.0'])
    assert sim[:3] == ['-m', 'region_tracking.nodes.sim_world_node', '--ros-args']
    joined = ' '.join(sim)
    for item in ('publish_clock:=true', 'robot_names:=[robot1, robot2]', 'num_targets:=7',
                 'seed:=5', 'real_time_factor:=2.0', 'scan_rate:=0.0'):
        assert item in joined
    assert joined.index('publish_clock:=true') < joined.index('scan_rate:=0.0')
    robot_args = robot_command('robot2', 'cog_following', ['peer_timeout:=2.0'])
    assert '__ns:=/robot2' in robot_args and 'use_sim_time:=true' in robot_args
    assert 'map:=/map' in robot_args      # the sim's one map for the whole team
    assert 'strategy:=cog_following' in robot_args and 'peer_timeout:=2.0' in robot_args
    assert 'use_sim_time:=false' in robot_command('robot1', 'global_max', sim_time=False)


@pytest.mark.parametrize('bad', [['--robots', '0'], ['--duration', '0'],
                                 ['--real-time-factor', '500'], ['--sim-param', 'seed=1'],
                                 ['--strategy', 'teleport']])
def test_sim_team_refuses_bad_arguments(bad):
    with pytest.raises(SystemExit) as stop:
        parse_args(bad)
    assert stop.value.code == 2
