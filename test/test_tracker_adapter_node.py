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
The tracker_adapter node over real DDS; and localizer + adapter together and apart.

Known poses first: a robot at (10, 0) facing north that sees a target 5 m ahead must
broadcast it at (10, 5). Then the whole chain, sensors -> localizer -> adapter -> team/*,
once with both nodes in one process (spin_nodes, as the per-robot `robot` runs them) and
once as two processes.
"""

import json
import math
import os
import time

from processes.probe_localizer_scenario import DATUM, TARGET, truth
import pytest

pytestmark = pytest.mark.ros

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENARIO = os.path.join(ROOT, 'test', 'processes', 'probe_localizer_scenario.py')
PAIR = os.path.join(ROOT, 'test', 'processes', 'probe_localizer_pair.py')
SET_PARAM = os.path.join(ROOT, 'test', 'processes', 'probe_set_param.py')
TOOL = 'region_tracking.tools.topic'
ADAPTER = 'region_tracking.nodes.tracker_adapter_node'
NS = '/robot1'
NORTH = {'z': math.sin(math.pi / 4), 'w': math.cos(math.pi / 4)}
ODOM = {'header': {'frame_id': 'map'}, 'child_frame_id': 'base_link',
        'pose': {'pose': {'position': {'x': 10.0, 'y': 0.0}, 'orientation': NORTH},
                 'covariance': [0.25 if i in (0, 7) else (0.01 if i == 35 else 0.0)
                                for i in range(36)]}}


def json_line(match):
    return json.loads(match.string)


def wait_new_line(proc, text, start, timeout, count=1):
    """Wait for the count-th line containing text that proc printed from index start on."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        found = [line for line in proc.lines[start:] if text in line]
        if len(found) >= count:
            return found[count - 1]
        time.sleep(0.1)
    raise AssertionError(f'{proc.name}: no {count} new lines with {text!r} in {timeout} s:\n'
                         + proc.output[-2000:])


def stamp_of(msg):
    return msg['header']['stamp']['sec'] + msg['header']['stamp']['nanosec'] * 1e-9


def pub(ros_env, topic, kind, values, rate='10', *extra):
    return ros_env.start_module(TOOL, 'pub', f'{NS}/{topic}', kind, json.dumps(values),
                                '--rate', rate, *extra, name=f'pub {topic}')


def echo(ros_env, topic, kind):
    return ros_env.start_module(TOOL, 'echo', f'{NS}/{topic}', kind, '--reliable',
                                name=f'echo {topic}')


def test_known_pose_transform_and_empty_broadcast(ros_env):
    adapter = ros_env.start_module(ADAPTER, '--ros-args', '-r', f'__ns:={NS}', '--params-file',
                                   os.path.join(ROOT, 'config', 'tracker_adapter.yaml'))
    targets = echo(ros_env, 'team/targets', 'geometry_msgs/msg/PoseArray')
    poses = echo(ros_env, 'team/pose', 'geometry_msgs/msg/PoseWithCovarianceStamped')
    # tracking nothing: an empty PoseArray in map, and no team/pose without odometry
    empty = json_line(targets.wait_for(r'"poses": \[\]', timeout=60))
    assert empty['header']['frame_id'] == 'map' and stamp_of(empty) > 0
    assert not [line for line in poses.lines if line.startswith('{')]
    odometry = pub(ros_env, 'odometry/filtered', 'nav_msgs/msg/Odometry', ODOM, '20')
    pose = json_line(poses.wait_for(r'^\{', timeout=60))
    assert pose['header']['frame_id'] == 'map'
    assert pose['pose']['pose']['position']['x'] == 10.0
    assert pose['pose']['covariance'][0] == 0.25 and pose['pose']['covariance'][35] == 0.01
    # a target 5 m ahead, plus garbage: NaN, and one 100 m ahead (outside the bounds)
    detections = {'header': {'frame_id': 'base_link'},
                  'poses': [{'position': {'x': 5.0, 'y': 0.0}},
                            {'position': {'x': float('nan'), 'y': 1.0}},
                            {'position': {'x': 100.0, 'y': 0.0}}]}
    pub(ros_env, 'detections', 'geometry_msgs/msg/PoseArray', detections, '5', '--best-effort')
    seen = json_line(targets.wait_for(r'"poses": \[\{', timeout=60))
    assert seen['header']['frame_id'] == 'map'
    assert len(seen['poses']) == 1
    target = seen['poses'][0]
    assert target['position']['x'] == pytest.approx(10.0, abs=1e-6)
    assert target['position']['y'] == pytest.approx(5.0, abs=1e-6)
    assert target['orientation']['z'] == pytest.approx(NORTH['z'], abs=1e-6)
    adapter.wait_for(r'dropped 1 non-finite and 1 out-of-bounds', timeout=30)
    # the localizer goes quiet: no stale pose is broadcast
    odometry.stop()
    adapter.wait_for(r'odometry/filtered is .* s old: team/pose not broadcast', timeout=60)
    assert adapter.alive() and 'Traceback' not in adapter.output


def test_map_frame_passes_old_detections_dropped_and_timeout(ros_env):
    adapter = ros_env.start_module(ADAPTER, '--ros-args', '-r', f'__ns:={NS}',
                                   '-p', 'detection_timeout:=0.5', '-p', 'max_targets:=2')
    targets = echo(ros_env, 'team/targets', 'geometry_msgs/msg/PoseArray')
    pub(ros_env, 'odometry/filtered', 'nav_msgs/msg/Odometry', ODOM, '20')
    # odometry in the wrong frame is refused
    wrong = dict(ODOM, header={'frame_id': 'odom'})
    pub(ros_env, 'odometry/filtered', 'nav_msgs/msg/Odometry', wrong, '5')
    adapter.wait_for(r"frame 'odom', not 'map': dropped", timeout=60)
    # robot-relative detections stamped long ago: older than the pose history
    old = {'header': {'frame_id': 'base_link', 'stamp': {'sec': 1, 'nanosec': 0}},
           'poses': [{'position': {'x': 1.0, 'y': 0.0}}]}
    old_sender = pub(ros_env, 'detections', 'geometry_msgs/msg/PoseArray', old, '5')
    adapter.wait_for(r'beyond the 5.0 s pose history: dropped', timeout=60)
    old_sender.stop()
    # map-frame detections are taken as they are; the cap keeps the 2 nearest the robot
    in_map = {'header': {'frame_id': 'map'},
              'poses': [{'position': {'x': 40.0, 'y': 40.0}}, {'position': {'x': 12.0, 'y': 1.0}},
                        {'position': {'x': 20.0, 'y': 20.0}}]}
    sender = pub(ros_env, 'detections', 'geometry_msgs/msg/PoseArray', in_map, '5')
    seen = json_line(targets.wait_for(r'"poses": \[\{', timeout=60))
    assert [(p['position']['x'], p['position']['y']) for p in seen['poses']] == [
        (12.0, 1.0), (20.0, 20.0)]
    adapter.wait_for('over max_targets dropped', timeout=30)
    # the tracker goes quiet: after detection_timeout the broadcast is empty again
    sender.stop()
    empty = wait_new_line(targets, '"poses": []', len(targets.lines), timeout=60)
    assert json.loads(empty)['header']['frame_id'] == 'map'


@pytest.mark.parametrize('layout', ['one_process', 'two_processes'])
def test_sensors_to_team_topics(ros_env, layout):
    datum = f'datum:=[{DATUM.latitude}, {DATUM.longitude}, {DATUM.altitude}]'
    common = ['--ros-args', '-r', f'__ns:={NS}',
              '--params-file', os.path.join(ROOT, 'config', 'localizer.yaml'),
              '--params-file', os.path.join(ROOT, 'config', 'tracker_adapter.yaml'),
              '-p', datum]
    if layout == 'one_process':
        pair = ros_env.start([PAIR] + common, name='pair', env={'PYTHONPATH': ROOT})
        pair.wait_for('PAIR UP /robot1/localizer /robot1/tracker_adapter rates 25.0 4.0',
                      timeout=60)
        processes = [pair]
    else:
        processes = [ros_env.start_module('region_tracking.nodes.localizer_node', *common),
                     ros_env.start_module(ADAPTER, *common)]
    targets = echo(ros_env, 'team/targets', 'geometry_msgs/msg/PoseArray')
    poses = echo(ros_env, 'team/pose', 'geometry_msgs/msg/PoseWithCovarianceStamped')
    scenario = ros_env.start([SCENARIO, '--ros-args', '-r', f'__ns:={NS}'], name='scenario',
                             env={'PYTHONPATH': ROOT})
    t0 = float(scenario.wait_for(r'START (\S+)', timeout=60).group(1))
    # let the filter settle for a few broadcasts, then take the latest ones
    seen = json.loads(wait_new_line(targets, '"poses": [{', 0, timeout=90, count=10))
    assert len(seen['poses']) == 1
    tx, ty = seen['poses'][0]['position']['x'], seen['poses'][0]['position']['y']
    print(f'{layout}: target at ({tx:.2f}, {ty:.2f}), truth {TARGET}')
    assert math.hypot(tx - TARGET[0], ty - TARGET[1]) < 1.5
    pose = json.loads(wait_new_line(poses, '{', len(poses.lines), timeout=60))
    x, y = truth(stamp_of(pose) - t0)[:2]
    position = pose['pose']['pose']['position']
    assert math.hypot(position['x'] - x, position['y'] - y) < 1.5
    assert pose['pose']['covariance'][0] > 0.0
    assert all(p.alive() for p in processes)


def set_param(ros_env, node, name, value):
    """Set a parameter of a running node through its parameter service; return the result."""
    probe = ros_env.start([SET_PARAM, node, name, json.dumps(value)], name='set_param',
                          env={'PYTHONPATH': ROOT})
    assert probe.wait_exit(timeout=90) == 0, probe.output
    return probe.wait_for(r'RESULT (.*)', timeout=5).group(1)


def test_parameters_change_at_run_time_and_bad_values_are_refused(ros_env):
    adapter = ros_env.start_module(ADAPTER, '--ros-args', '-r', f'__ns:={NS}')
    localizer = ros_env.start_module('region_tracking.nodes.localizer_node', '--ros-args',
                                     '-r', f'__ns:={NS}')
    targets = echo(ros_env, 'team/targets', 'geometry_msgs/msg/PoseArray')
    pub(ros_env, 'odometry/filtered', 'nav_msgs/msg/Odometry', ODOM, '20')
    in_map = {'header': {'frame_id': 'map'},
              'poses': [{'position': {'x': 40.0, 'y': 40.0}}, {'position': {'x': 12.0, 'y': 1.0}},
                        {'position': {'x': 20.0, 'y': 20.0}}]}
    pub(ros_env, 'detections', 'geometry_msgs/msg/PoseArray', in_map, '5')
    assert len(json.loads(wait_new_line(targets, '"poses": [{', 0, 60))['poses']) == 3
    result = set_param(ros_env, f'{NS}/tracker_adapter', 'max_targets', -1)
    assert result.startswith('refused') and 'max_targets' in result
    result = set_param(ros_env, f'{NS}/tracker_adapter', 'bounds', [0.0, 0.0, -5.0, 50.0])
    assert result.startswith('refused') and 'bounds' in result
    assert set_param(ros_env, f'{NS}/tracker_adapter', 'max_targets', 1) == 'ok'
    one = json.loads(wait_new_line(targets, '"poses": [{"position": {"x": 12.0', len(
        targets.lines), 60))
    assert len(one['poses']) == 1
    # shrinking the bounds drops the remaining target: the broadcast becomes empty
    assert set_param(ros_env, f'{NS}/tracker_adapter', 'bounds', [30.0, 30.0, 50.0, 50.0]) \
        == 'ok'
    assert set_param(ros_env, f'{NS}/tracker_adapter', 'max_targets', 5) == 'ok'
    only_far = json.loads(wait_new_line(targets, '"poses": [{"position": {"x": 40.0',
                                        len(targets.lines), 60))
    assert len(only_far['poses']) == 1
    # the localizer refuses nonsense too, and keeps read-only ones
    result = set_param(ros_env, f'{NS}/localizer', 'gps_gate', -3.0)
    assert result.startswith('refused') and 'gps_gate' in result
    assert set_param(ros_env, f'{NS}/localizer', 'gps_gate', 9.2) == 'ok'
    assert set_param(ros_env, f'{NS}/localizer', 'datum', [1.0, 2.0, 3.0]).startswith('refused')
    assert adapter.alive() and localizer.alive()
