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
The team_link node as its own process (``robot.launch.py radio:=true`` runs it so).

On this host, two domains held by the test: the team's (the process's ROS_DOMAIN_ID) and
the robot's own (``--local-domain``). Other processes stand in for the rest: a robot's
tracker_adapter publishing its team/pose and team/targets on the robot's own graph, a
teammate's report on /team/reports, garbage on /team/reports, and echoes on both domains.
"""

import json
import math

import numpy as np
import pytest
from region_tracking.core import team_report
from ros_harness import RosEnv

pytestmark = pytest.mark.ros

POSE = {'header': {'frame_id': 'map'},
        'pose': {'pose': {'position': {'x': 3.0, 'y': 4.0, 'z': 0.0},
                          'orientation': {'x': 0.0, 'y': 0.0, 'z': 0.0, 'w': 1.0}},
                 'covariance': [0.04] + [0.0] * 6 + [0.05] + [0.0] * 28}}
TARGETS = {'header': {'frame_id': 'map'},
           'poses': [{'position': {'x': 10.0, 'y': 10.0, 'z': 0.0}},
                     {'position': {'x': 4.0, 'y': 4.5, 'z': 0.0}}]}


@pytest.fixture
def local_env():
    """Yield a second isolated environment: the robot's own domain."""
    env = RosEnv()
    try:
        yield env
    finally:
        env.close()


def test_reports_out_and_in_garbage_dropped(ros_env, local_env):
    # reliable:=true: the endpoints made with the team participant (best effort) give way to
    # reliable ones, which the reliable echo of the reports proves (it matches no other)
    link = ros_env.start_module('region_tracking.nodes.team_link_node', '--local-domain',
                                str(local_env.domain_id), '--ros-args', '-r', '__ns:=/robot1',
                                '-p', 'reliable:=true', name='team_link')
    link.wait_for('team link of /robot1: team domain', timeout=60.0)
    # the team side: robot1's reports, and its named topic for base stations
    reports = ros_env.start_module('region_tracking.tools.topic', 'echo', '/team/reports',
                                   'std_msgs/msg/UInt8MultiArray', '--reliable',
                                   name='reports')
    named = ros_env.start_module('region_tracking.tools.topic', 'echo', '/robot1/team/pose',
                                 'geometry_msgs/msg/PoseWithCovarianceStamped', '--reliable',
                                 name='named')
    # the robot side: its tracker_adapter's topics (plain DDS: another process here)
    for topic, kind, values in (
            ('/robot1/team/pose', 'geometry_msgs/msg/PoseWithCovarianceStamped', POSE),
            ('/robot1/team/targets', 'geometry_msgs/msg/PoseArray', TARGETS)):
        local_env.start_module('region_tracking.tools.topic', 'pub', topic, kind,
                               json.dumps(values), '--rate', '5', name=f'pub {topic}')
    # a teammate's report and garbage on the team's shared topic
    mate = team_report.encode(team_report.Report(
        '/robot2', 0, 0, (12.5, -3.0, 0.5, 0.1, 0.0, 0.1, 0.01), np.array([[7.0, 8.0]])))
    ros_env.start_module('region_tracking.tools.topic', 'pub', '/team/reports',
                         'std_msgs/msg/UInt8MultiArray', json.dumps({'data': list(mate)}),
                         '--rate', '4', name='mate')
    ros_env.start_module('region_tracking.tools.topic', 'pub', '/team/reports',
                         'std_msgs/msg/UInt8MultiArray', json.dumps({'data': [1, 1, 250]}),
                         '--rate', '10', name='garbage')
    mirrored = local_env.start_module('region_tracking.tools.topic', 'echo',
                                      '/robot2/team/pose',
                                      'geometry_msgs/msg/PoseWithCovarianceStamped',
                                      '--reliable', name='mirrored')
    mirrored_targets = local_env.start_module('region_tracking.tools.topic', 'echo',
                                              '/robot2/team/targets',
                                              'geometry_msgs/msg/PoseArray', '--reliable',
                                              name='mirrored_targets')

    def robot1_report(msgs):
        for msg in msgs:
            try:
                report = team_report.decode(bytes(msg['data']))
            except ValueError:
                continue
            if report.name == '/robot1' and report.pose is not None:
                return report
        return None

    msgs = reports.wait_message(lambda m: robot1_report(m) is not None, timeout=60.0)
    report = robot1_report(msgs)
    assert report.pose[:2] == pytest.approx((3.0, 4.0)) and report.pose[3] == \
        pytest.approx(0.04)
    # nearest target first (the order a full link would cut in)
    np.testing.assert_allclose(report.targets, [[4.0, 4.5], [10.0, 10.0]])
    named.wait_message(lambda m: any(x['pose']['pose']['position']['x'] == 3.0 for x in m),
                       timeout=30.0)
    got = mirrored.wait_message(lambda m: len(m) > 0, timeout=60.0)[-1]
    assert got['header']['frame_id'] == 'map'
    assert got['pose']['pose']['position']['x'] == pytest.approx(12.5)
    assert got['pose']['covariance'][0] == pytest.approx(0.1)
    assert math.isclose(got['pose']['covariance'][35], 0.01, rel_tol=1e-6)
    targets = mirrored_targets.wait_message(lambda m: len(m) > 0, timeout=30.0)[-1]
    assert [(p['position']['x'], p['position']['y']) for p in targets['poses']] == \
        [(7.0, 8.0)]
    # the garbage (10 a second) is dropped, with a warning at most every 5 s
    link.wait_for('not a team report', timeout=30.0)
    warnings = sum('not a team report' in line for line in link.lines)
    assert 1 <= warnings <= 3, link.output
    assert link.alive()
    assert link.stop() == 0, link.output
