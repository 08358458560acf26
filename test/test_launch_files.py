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
The launch files (for full ROS installs; `launch` is not installed here) name real things.

Parsed with ast: every executable they start is a console script of setup.py whose module
exists and has main(); every parameter file and included launch file exists; every launch
argument they read is declared; and they start the same nodes as the Python launchers
(nodes/robot.py and tools/sim_team.py).
"""

import ast
import glob
import importlib.util
import os

import pytest
from region_tracking.nodes import robot
from region_tracking.tools import sim_team

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LAUNCH = os.path.join(ROOT, 'launch')


def console_scripts():
    """Return {exe: module} from setup.py's console_scripts list."""
    tree = ast.parse(open(os.path.join(ROOT, 'setup.py'), encoding='utf-8').read())
    for node in ast.walk(tree):
        if isinstance(node, ast.Assign) and getattr(node.targets[0], 'id', '') == \
                'console_scripts':
            entries = ast.literal_eval(node.value)
            return {e.split('=')[0].strip(): e.split('=')[1].split(':')[0].strip()
                    for e in entries}
    raise AssertionError('setup.py has no console_scripts list')


def parse(name):
    """Return the ast of launch/<name>."""
    with open(os.path.join(LAUNCH, name), encoding='utf-8') as handle:
        return ast.parse(handle.read(), filename=name)


def calls(tree, func_name):
    """Yield every call of a function (or class) named func_name."""
    for node in ast.walk(tree):
        if isinstance(node, ast.Call):
            func = node.func
            name = func.id if isinstance(func, ast.Name) else getattr(func, 'attr', None)
            if name == func_name:
                yield node


def literal_arg(call, position, keyword):
    """Return the str literal passed at position or as keyword, else None."""
    for kw in call.keywords:
        if kw.arg == keyword and isinstance(kw.value, ast.Constant):
            return kw.value.value
    if len(call.args) > position and isinstance(call.args[position], ast.Constant):
        return call.args[position].value
    return None


def executables(tree):
    """Return the executables a launch file starts (Node(executable=...) and _node(...))."""
    found = [literal_arg(c, 0, 'executable') for c in calls(tree, '_node')]
    found += [literal_arg(c, 99, 'executable') for c in calls(tree, 'Node')]
    return [e for e in found if e is not None]


def yaml_literals(tree):
    """Return every str literal ending in .yaml."""
    return [n.value for n in ast.walk(tree)
            if isinstance(n, ast.Constant) and isinstance(n.value, str) and
            n.value.endswith('.yaml') and ' ' not in n.value and not n.value.startswith('.')]


def declared(tree):
    """Return the launch argument names a file declares."""
    return {literal_arg(c, 0, 'name') for c in calls(tree, 'DeclareLaunchArgument')}


def used(tree):
    """Return the launch argument names a file reads."""
    return {literal_arg(c, 0, 'variable_name') for c in calls(tree, 'LaunchConfiguration')}


LAUNCH_FILES = sorted(
    os.path.basename(p) for p in glob.glob(os.path.join(LAUNCH, '*.launch.py')))


def test_both_launch_files_exist():
    assert {'robot.launch.py', 'sim_team.launch.py'} <= set(LAUNCH_FILES)


@pytest.mark.parametrize('name', LAUNCH_FILES)
def test_executables_exist(name):
    scripts = console_scripts()
    tree = parse(name)
    exes = executables(tree)
    assert exes, f'{name} starts nothing'
    for exe in exes:
        assert exe in scripts, f'{name}: {exe} is not a console script in setup.py'
        spec = importlib.util.find_spec(scripts[exe])
        assert spec is not None, f'{name}: module {scripts[exe]} of {exe} not found'
        source = open(spec.origin, encoding='utf-8').read()
        assert 'def main(' in source, f'{scripts[exe]} has no main()'


@pytest.mark.parametrize('name', LAUNCH_FILES)
def test_parameter_files_exist(name):
    tree = parse(name)
    names = yaml_literals(tree) + [e + '.yaml' for e in
                                   (literal_arg(c, 0, 'executable')
                                    for c in calls(tree, '_node')) if e]
    assert names, f'{name} names no parameter file'
    for yaml_name in names:
        assert os.path.isfile(os.path.join(ROOT, 'config', yaml_name)), \
            f'{name}: config/{yaml_name} does not exist'


@pytest.mark.parametrize('name', LAUNCH_FILES)
def test_launch_arguments_declared(name):
    tree = parse(name)
    assert any(isinstance(n, ast.FunctionDef) and n.name == 'generate_launch_description'
               for n in tree.body)
    missing = used(tree) - declared(tree) - {None}
    assert not missing, f'{name} reads undeclared launch arguments {missing}'


def test_included_launch_files_and_arguments():
    tree = parse('sim_team.launch.py')
    robot_args = declared(parse('robot.launch.py'))
    literals = [n.value for n in ast.walk(tree) if isinstance(n, ast.Constant) and
                isinstance(n.value, str) and n.value.endswith('.launch.py')]
    assert literals == ['robot.launch.py']
    assert os.path.isfile(os.path.join(LAUNCH, 'robot.launch.py'))
    includes = list(calls(tree, 'IncludeLaunchDescription'))
    assert len(includes) == 1
    keys = set()
    for node in ast.walk(includes[0]):
        if isinstance(node, ast.Dict):
            keys |= {k.value for k in node.keys if isinstance(k, ast.Constant)}
    assert keys and keys <= robot_args, f'robot.launch.py does not declare {keys - robot_args}'


def test_launch_files_mirror_python_launchers():
    scripts = console_scripts()
    robot_exes = set(executables(parse('robot.launch.py')))
    python_robot = {exe for exe, _, _ in robot.TEAM_NODES + (robot.DRIVER_NODE,)}
    # radio:=true adds team_link, as robot --radio adds its node
    assert robot_exes == python_robot | {'team_link'}
    assert scripts['team_link'] == 'region_tracking.nodes.team_link_node'
    for exe, module, _ in robot.TEAM_NODES + (robot.DRIVER_NODE,):
        assert scripts[exe] == module, f'{exe}: setup.py says {scripts[exe]}, robot.py {module}'
    sim_exes = executables(parse('sim_team.launch.py'))
    assert sim_exes == ['sim_world'] and scripts['sim_world'] == sim_team.SIM_MODULE
    assert scripts['robot'] == robot.__name__ and scripts['sim_team'] == sim_team.__name__
