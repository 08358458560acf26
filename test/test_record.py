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
`record` writes a rosbag2/MCAP directory that an independent reader (rosbags) reads back.

Publishers are separate processes over real DDS; the bag is checked for the right topics,
types, message counts and contents, and that topics outside the selection stay out.
"""

import json
import os

import pytest
from region_tracking.tools.record import DEFAULT_PATTERNS, select_topics
from rosbags.rosbag2 import Reader
from rosbags.typesys import get_typestore, Stores
import yaml

pytestmark = pytest.mark.ros

HERE = os.path.dirname(os.path.abspath(__file__))
PROBE = os.path.join(HERE, 'processes', 'probe_publish.py')
RECORD = 'region_tracking.tools.record'


def test_select_topics_default_patterns():
    graph = [('/robot1/goal_pose', ['geometry_msgs/msg/PoseStamped']),
             ('/robot12/team/pose', ['geometry_msgs/msg/PoseWithCovarianceStamped']),
             ('/robot1/scan', ['sensor_msgs/msg/LaserScan']),
             ('/sim/observation', ['std_msgs/msg/Float64']),
             ('/rosout', ['rcl_interfaces/msg/Log']),
             ('/robot1/planner/parameter_events', ['rcl_interfaces/msg/ParameterEvent']),
             ('/chatter', ['std_msgs/msg/String'])]
    assert select_topics(graph, DEFAULT_PATTERNS) == {
        '/robot1/goal_pose': 'geometry_msgs/msg/PoseStamped',
        '/robot12/team/pose': 'geometry_msgs/msg/PoseWithCovarianceStamped',
        '/sim/observation': 'std_msgs/msg/Float64'}
    everything = select_topics(graph, DEFAULT_PATTERNS, record_all=True)
    assert '/chatter' in everything and '/robot1/scan' in everything
    assert '/rosout' not in everything


def read_bag(path):
    """Return ({topic: type}, {topic: [deserialised messages]}) read with rosbags."""
    store = get_typestore(Stores.ROS2_JAZZY)
    messages = {}
    with Reader(path) as reader:
        types = {c.topic: c.msgtype for c in reader.connections}
        for connection, _, raw in reader.messages():
            messages.setdefault(connection.topic, []).append(
                store.deserialize_cdr(raw, connection.msgtype))
    return types, messages


def test_record_counts_and_types(ros_env, tmp_path):
    bag = str(tmp_path / 'bag')
    recorder = ros_env.start_module(RECORD, '-o', bag)
    goal = json.dumps({'header': {'frame_id': 'map'}, 'pose': {'position': {'y': 2.5}}})
    probes = [
        ros_env.start([PROBE, '/robot1/goal_pose', 'geometry_msgs/msg/PoseStamped', goal, '25',
                       '--index-field', 'pose.position.x'], name='goal'),
        ros_env.start([PROBE, '/robot2/team/targets', 'geometry_msgs/msg/PoseArray',
                       json.dumps({'header': {'frame_id': 'map'},
                                   'poses': [{'position': {'x': 1.0}}, {}]}), '15'],
                      name='targets'),
        ros_env.start([PROBE, '/robot2/detections', 'geometry_msgs/msg/PoseArray',
                       json.dumps({'header': {'frame_id': 'base_link'}}), '20',
                       '--best-effort'], name='detections'),
    ]
    # Not a team topic: the recorder must leave it out (it never subscribes, so no wait).
    ros_env.start_module('region_tracking.tools.topic', 'pub', '/chatter',
                         'std_msgs/msg/String', '{"data": "x"}', '--rate', '20')
    for probe in probes:
        assert probe.wait_exit(timeout=90) == 0, probe.output
    recorder.wait_for('recording /robot2/detections', timeout=10)
    recorder.stop()
    assert recorder.popen.returncode == 0, recorder.output
    assert 'Traceback' not in recorder.output, recorder.output

    with open(os.path.join(bag, 'metadata.yaml'), encoding='utf-8') as handle:
        info = yaml.safe_load(handle)['rosbag2_bagfile_information']
    assert info['storage_identifier'] == 'mcap'
    assert info['version'] == 9
    assert all(f['path'].endswith('.mcap') for f in info['files'])

    types, messages = read_bag(bag)
    assert types == {'/robot1/goal_pose': 'geometry_msgs/msg/PoseStamped',
                     '/robot2/team/targets': 'geometry_msgs/msg/PoseArray',
                     '/robot2/detections': 'geometry_msgs/msg/PoseArray'}
    goals = messages['/robot1/goal_pose']
    assert [m.pose.position.x for m in goals] == [float(i) for i in range(25)]
    assert all(m.header.frame_id == 'map' and m.pose.position.y == 2.5 for m in goals)
    targets = messages['/robot2/team/targets']
    assert len(targets) == 15
    assert [p.position.x for p in targets[0].poses] == [1.0, 0.0]
    # Best effort over localhost shared memory: nearly all arrive, none invented.
    detections = messages['/robot2/detections']
    assert 15 <= len(detections) <= 20
    assert all(m.header.frame_id == 'base_link' for m in detections)
    assert sum(c['message_count'] for c in info['topics_with_message_count']) == \
        len(goals) + len(targets) + len(detections)


def test_record_refuses_existing_directory(ros_env, tmp_path):
    recorder = ros_env.start_module(RECORD, '-o', str(tmp_path))
    assert recorder.wait_exit(timeout=60) == 2
    assert 'exists' in recorder.output


def test_record_matches_late_and_mixed_qos_publishers(ros_env, tmp_path):
    """A topic first seen through a subscriber, and a best-effort publisher joining late."""
    bag = str(tmp_path / 'bag')
    # /sim/targets exists in the graph before its (best-effort) publisher does.
    ros_env.start_module('region_tracking.tools.topic', 'echo', '/sim/targets',
                         'geometry_msgs/msg/PoseArray')
    recorder = ros_env.start_module(RECORD, '-o', bag)
    recorder.wait_for('/sim/targets: waiting for a publisher', timeout=60)
    targets = json.dumps({'header': {'frame_id': 'map'}, 'poses': [{}]})
    late = ros_env.start([PROBE, '/sim/targets', 'geometry_msgs/msg/PoseArray', targets, '20',
                          '--best-effort', '--subscribers', '2'], name='late')
    # /robot3/cmd_vel: a reliable publisher first, then a best-effort one.
    twist = json.dumps({'angular': {'z': 0.5}})
    first = ros_env.start([PROBE, '/robot3/cmd_vel', 'geometry_msgs/msg/Twist', twist, '10',
                           '--index-field', 'linear.x'], name='reliable')
    assert first.wait_exit(timeout=90) == 0, first.output
    second = ros_env.start([PROBE, '/robot3/cmd_vel', 'geometry_msgs/msg/Twist',
                            json.dumps({'linear': {'z': 1.0}}), '10', '--best-effort',
                            '--index-field', 'linear.y'], name='best_effort')
    for probe in (late, second):
        assert probe.wait_exit(timeout=90) == 0, probe.output + recorder.output
    recorder.stop()
    assert recorder.popen.returncode == 0, recorder.output
    assert 'now best effort' in recorder.output, recorder.output
    _, messages = read_bag(bag)
    assert 15 <= len(messages['/sim/targets']) <= 20
    cmds = messages['/robot3/cmd_vel']
    assert [m.linear.x for m in cmds if m.linear.z == 0.0] == [float(i) for i in range(10)]
    late_ones = [m.linear.y for m in cmds if m.linear.z == 1.0]
    assert 8 <= len(late_ones) <= 10 and late_ones == sorted(late_ones)
