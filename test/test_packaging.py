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
The package builds with colcon against the venv and every node executable starts.

For each console script under region_tracking.nodes: the installed
lib/region_tracking/<exe> starts with `--ros-args -r __ns:=/robot1 --params-file
config/<exe>.yaml` (when that file exists), shows up in the ROS graph under /robot1, and exits
cleanly (code 0) on SIGINT.
"""

import ast
import glob
import os
import signal
import subprocess
import sys

import pytest

pytestmark = pytest.mark.ros

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
VENV = os.path.dirname(os.path.dirname(sys.executable))
SOURCES = ['package.xml', 'setup.py', 'setup.cfg', 'resource', 'region_tracking', 'config',
           'launch', 'LICENSE', 'README.md']


def console_scripts():
    """Return [(exe, module)] parsed from setup.py's console_scripts list."""
    tree = ast.parse(open(os.path.join(ROOT, 'setup.py'), encoding='utf-8').read())
    for node in ast.walk(tree):
        if isinstance(node, ast.Assign) and getattr(node.targets[0], 'id', '') == \
                'console_scripts':
            entries = ast.literal_eval(node.value)
            return [(e.split('=')[0].strip(), e.split('=')[1].split(':')[0].strip())
                    for e in entries]
    raise AssertionError('setup.py has no console_scripts list')


def test_share_files_installed(colcon_install):
    share = colcon_install / 'share' / 'region_tracking'
    assert (share / 'package.xml').is_file()
    marker = colcon_install / 'share' / 'ament_index' / 'resource_index' / 'packages'
    assert (marker / 'region_tracking').is_file()
    for path in glob.glob(os.path.join(ROOT, 'config', '**', '*.yaml'), recursive=True):
        assert (share / os.path.relpath(path, ROOT)).is_file(), path
    for path in glob.glob(os.path.join(ROOT, 'launch', '*.launch.py')):
        assert (share / 'launch' / os.path.basename(path)).is_file(), path


def test_every_console_script_installed(colcon_install):
    for exe, _ in console_scripts():
        assert (colcon_install / 'lib' / 'region_tracking' / exe).is_file(), exe


NODES = [exe for exe, module in console_scripts() if module.startswith('region_tracking.nodes')]


@pytest.mark.both_rmws
@pytest.mark.parametrize('exe', NODES)
def test_node_starts_and_stops_cleanly(exe, colcon_install, ros_env):
    site = glob.glob(str(colcon_install / 'lib' / 'python3*' / 'site-packages'))
    assert site, 'no site-packages in the colcon install'
    args = [str(colcon_install / 'lib' / 'region_tracking' / exe),
            '--ros-args', '-r', '__ns:=/robot1']
    config = os.path.join(ROOT, 'config', exe + '.yaml')
    if os.path.exists(config):
        args += ['--params-file', config]
    env = dict(ros_env.env, PYTHONPATH=site[0] + os.pathsep + ros_env.env.get('PYTHONPATH', ''))
    node = subprocess.Popen(args, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True, cwd=str(colcon_install))
    try:
        names = '\n'.join(ros_env.list_graph(
            ['--nodes'], lambda lines: node.poll() is not None or '/robot1/' in '\n'.join(lines),
            timeout=60))
        assert node.poll() is None, f'{exe} exited early:\n{node.stdout.read()}'
        assert '/robot1/' in names, f'{exe} never appeared in the graph; nodes seen:\n{names}'
        node.send_signal(signal.SIGINT)
        code = node.wait(timeout=20)
        output = node.stdout.read()
        assert code == 0, f'{exe} exited with {code} on SIGINT:\n{output}'
        assert 'Traceback' not in output, output
    finally:
        if node.poll() is None:
            node.kill()
            node.wait()
