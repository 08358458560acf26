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
The RViz config and the Foxglove layout name only topics and frames the package publishes.

Statically: RViz topics are the README's per-robot topic contract under robot1..robot3 or the
sim's global topics, in frame map; layout topics are channels the live view serves
(tools/live_view.py), its frames map and the robots' base_link. test_live_view.py checks the
same names against a running team's graph and live view.
"""

import os
import re

import pytest
from region_tracking.tools.live_scene import MAP_FRAME, robot_frame
from region_tracking.tools.live_view import channel_topics
from view_configs import LAYOUT, layout_names, ROOT, RVIZ, rviz_names
import yaml

ROBOTS = ['robot1', 'robot2', 'robot3']


def readme_topics() -> tuple[set[str], set[str]]:
    """Return (per-robot relative topics, global topics) of the README's topic section."""
    with open(os.path.join(ROOT, 'README.md'), encoding='utf-8') as handle:
        text = handle.read()
    section = text.split('## Topics', 1)[1].split('\n## ', 1)[0]
    relative = set()
    for line in section.splitlines():
        if line.startswith('| `'):
            relative |= set(re.findall(r'`([a-z_/]+)`', line.split('|')[1]))
    globals_ = set(re.findall(r'`(/[a-z_/]+)`', section.split('Global (sim)', 1)[1]))
    return relative, globals_


def test_rviz_names_documented_topics_and_map():
    relative, globals_ = readme_topics()
    assert {'scan', 'goal_pose', 'planner/urgency', 'odometry/filtered'} <= relative
    allowed = globals_ | {f'/{ns}/{topic}' for ns in ROBOTS for topic in relative}
    topics, frames = rviz_names()
    assert topics and topics <= allowed, sorted(topics - allowed)
    assert frames == {MAP_FRAME}


def test_rviz_shows_tf_scans_poses_targets_goals_and_urgency():
    with open(RVIZ, encoding='utf-8') as handle:
        text = handle.read()
    config = yaml.safe_load(text)
    assert config['Visualization Manager']['Global Options']['Fixed Frame'] == 'map'
    for kind in ('TF', 'LaserScan', 'Odometry', 'PoseArray', 'Pose', 'Map', 'MarkerArray'):
        assert f'rviz_default_plugins/{kind}\n' in text, kind
    topics, _ = rviz_names()
    for ns in ROBOTS:
        assert {f'/{ns}/scan', f'/{ns}/goal_pose', f'/{ns}/planner/urgency'} <= topics


def test_layout_names_served_channels_and_frames():
    served = channel_topics(ROBOTS)
    topics, frames = layout_names()
    assert {'/live/scene', '/live/observation', '/robot1/planner/urgency'} <= topics
    assert topics <= set(served), sorted(topics - set(served))
    assert frames <= {MAP_FRAME} | {robot_frame(ns) for ns in ROBOTS}


def test_configs_are_installed():
    with open(os.path.join(ROOT, 'setup.py'), encoding='utf-8') as handle:
        setup = handle.read()
    for path, pattern in ((RVIZ, "glob('rviz/*.rviz')"), (LAYOUT, "glob('foxglove/*.json')")):
        assert os.path.isfile(path)
        assert pattern in setup


@pytest.mark.ros
def test_colcon_installs_the_configs(colcon_install):
    share = colcon_install / 'share' / 'region_tracking'
    for path in (RVIZ, LAYOUT):
        assert (share / os.path.relpath(path, ROOT)).is_file(), path
    assert (colcon_install / 'lib' / 'region_tracking' / 'live_view').is_file()
