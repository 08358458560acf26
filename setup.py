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

"""ament_python packaging for region_tracking."""

from glob import glob
import os

from setuptools import find_packages, setup

package_name = 'region_tracking'


def data_tree(folder, pattern):
    """List (install_dir, [files]) pairs for every file under folder matching pattern."""
    pairs = {}
    for path in sorted(glob(os.path.join(folder, '**', pattern), recursive=True)):
        target = os.path.join('share', package_name, os.path.dirname(path))
        pairs.setdefault(target, []).append(path)
    return sorted(pairs.items())


# One line per executable: `ros2 run region_tracking <name>`.
# Entries under region_tracking.nodes are ROS nodes (the packaging test starts each one).
console_scripts = [
    'navigator = region_tracking.nodes.navigator_node:main',
    'rmp_driver = region_tracking.nodes.rmp_driver_node:main',
    'rmp_emulator = region_tracking.tools.rmp_emulator:main',
    'planner = region_tracking.nodes.planner_node:main',
    'localizer = region_tracking.nodes.localizer_node:main',
    'tracker_adapter = region_tracking.nodes.tracker_adapter_node:main',
    'record = region_tracking.tools.record:main',
    'report = region_tracking.tools.report:main',
    'robot = region_tracking.nodes.robot:main',
    'team_link = region_tracking.nodes.team_link_node:main',
    'sim_team = region_tracking.tools.sim_team:main',
    'host_team = region_tracking.tools.host_team:main',
    'live_view = region_tracking.tools.live_view:main',
    'sim_world = region_tracking.nodes.sim_world_node:main',
    'experiment = region_tracking.experiments.cli:main',
]

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test', 'benchmarks']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/launch', sorted(glob('launch/*.launch.py'))),
        ('share/' + package_name + '/rviz', sorted(glob('rviz/*.rviz'))),
        ('share/' + package_name + '/foxglove', sorted(glob('foxglove/*.json'))),
    ] + data_tree('config', '*.yaml'),
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='The region_tracking Authors',
    maintainer_email='region-tracking@example.org',
    description='Cooperative multi-robot target tracking with the Region-based Approach.',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={'console_scripts': console_scripts},
)
