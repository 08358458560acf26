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
The localizer node over real DDS, with a probe process standing in for the sensors.

The probe (test/processes/probe_localizer_scenario.py) drives a figure eight and publishes
gps/fix (1 m noise), imu/data and odom, plus garbage (NaN and NO_FIX fixes, NaN IMU and
odometry) when asked; odometry/filtered is compared with the closed-form truth at its stamps.
"""

import math
import os
import statistics
import time

from processes.probe_localizer_scenario import DATUM, truth
import pytest
from region_tracking.core.geometry import wrap_angle, yaw_from_quaternion

pytestmark = pytest.mark.ros

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENARIO = os.path.join(ROOT, 'test', 'processes', 'probe_localizer_scenario.py')
TOOL = 'region_tracking.tools.topic'
NS = '/robot1'
DATUM_ARG = f'datum:=[{DATUM.latitude}, {DATUM.longitude}, {DATUM.altitude}]'


def start_scenario(ros_env, *args):
    """Start the sensor stand-in in /robot1; return (process, its trajectory time 0)."""
    proc = ros_env.start([SCENARIO, *args, '--ros-args', '-r', f'__ns:={NS}'],
                         name='scenario', env={'PYTHONPATH': ROOT})
    t0 = float(proc.wait_for(r'START (\S+)', timeout=60).group(1))
    return proc, t0


def stamp_of(msg):
    return msg['header']['stamp']['sec'] + msg['header']['stamp']['nanosec'] * 1e-9


def json_lines(proc):
    return proc.messages()


def test_odometry_filtered_follows_the_truth_despite_garbage(ros_env):
    localizer = ros_env.start_module(
        'region_tracking.nodes.localizer_node', '--ros-args', '-r', f'__ns:={NS}',
        '--params-file', os.path.join(ROOT, 'config', 'localizer.yaml'), '-p', DATUM_ARG)
    echo = ros_env.start_module(TOOL, 'echo', f'{NS}/odometry/filtered',
                                'nav_msgs/msg/Odometry', '--count', '80')
    scenario, t0 = start_scenario(ros_env, '--bad')
    assert echo.wait_exit(timeout=120) == 0, echo.output + localizer.output
    messages = json_lines(echo)
    assert len(messages) == 80
    errors, yaw_errors = [], []
    for msg in messages:
        assert msg['header']['frame_id'] == 'map'
        assert msg['child_frame_id'] == 'robot1/base_link'  # the namespace as frame prefix
        flat = [msg['pose']['pose']['position'][k] for k in 'xyz'] + msg['pose']['covariance'] \
            + msg['twist']['covariance'] + [msg['twist']['twist']['linear']['x']]
        assert all(math.isfinite(v) for v in flat)
        cov = msg['pose']['covariance']
        assert cov[0] > 0.0 and cov[7] > 0.0 and cov[35] > 0.0
        assert cov[1] == cov[6] and cov[5] == cov[30]
        assert msg['twist']['covariance'][0] > 0.0 and msg['twist']['covariance'][35] > 0.0
        x, y, yaw, v, _ = truth(stamp_of(msg) - t0)
        pos = msg['pose']['pose']['position']
        q = msg['pose']['pose']['orientation']
        errors.append(math.hypot(pos['x'] - x, pos['y'] - y))
        yaw_errors.append(abs(wrap_angle(yaw_from_quaternion(q['x'], q['y'], q['z'], q['w'])
                                         - yaw)))
    late = errors[40:]
    print(f'odometry/filtered error: median {statistics.median(late):.2f} m, '
          f'max {max(late):.2f} m; yaw median {statistics.median(yaw_errors[40:]):.3f} rad')
    assert statistics.median(late) < 1.0      # raw fixes: 1 m per axis
    assert max(late) < 3.0
    assert statistics.median(yaw_errors[40:]) < 0.15
    assert localizer.alive() and scenario.alive()
    localizer.wait_for('NO_FIX', timeout=30)
    localizer.wait_for(r'non-finite|bad latitude|not a unit quaternion', timeout=30)
    # the sensors go quiet: the localizer stops publishing rather than guess
    scenario.stop()
    localizer.wait_for('no sensor data for .* not publishing', timeout=60)
    assert localizer.alive() and 'Traceback' not in localizer.output


def test_nothing_published_before_a_fix_and_datum_from_first_fix(ros_env):
    localizer = ros_env.start_module(
        'region_tracking.nodes.localizer_node', '--ros-args', '-r', f'__ns:={NS}',
        '-p', 'use_fixed_datum:=false', '-p', 'publish_rate:=10.0')
    localizer.wait_for('localizer up', timeout=60)
    echo = ros_env.start_module(TOOL, 'echo', f'{NS}/odometry/filtered',
                                'nav_msgs/msg/Odometry', '--count', '5')
    # IMU and odometry for 4 s, then GPS: no odometry/filtered may come before the fix
    scenario, t0 = start_scenario(ros_env, '--gps-delay', '4.0')
    first_fix = float(scenario.wait_for(r'FIRST FIX (\S+)', timeout=60).group(1))
    assert echo.wait_exit(timeout=120) == 0, echo.output + localizer.output
    messages = json_lines(echo)
    assert min(stamp_of(m) for m in messages) >= first_fix
    # the heading at the first fix came from the IMU seen before it
    start_yaw = float(localizer.wait_for(r'filter started at .* yaw (\S+) rad', 10).group(1))
    assert abs(wrap_angle(start_yaw - truth(first_fix - t0)[2])) < 0.15
    localizer.wait_for('datum set from the first fix', timeout=10)
    # the map origin is the first fix: positions are relative to where GPS first saw it
    last = messages[-1]
    x0, y0 = truth(first_fix - t0)[:2]
    x, y = truth(stamp_of(last) - t0)[:2]
    pos = last['pose']['pose']['position']
    assert math.hypot(pos['x'] - (x - x0), pos['y'] - (y - y0)) < 4.0


def test_bad_parameter_refused_with_reason(ros_env):
    localizer = ros_env.start_module('region_tracking.nodes.localizer_node', '--ros-args',
                                     '-p', 'publish_rate:=-5.0')
    assert localizer.wait_exit(timeout=60) == 2
    assert 'publish_rate' in localizer.output
    bad_datum = ros_env.start_module('region_tracking.nodes.localizer_node', '--ros-args',
                                     '-p', 'datum:=[95.0, 0.0, 0.0]')
    assert bad_datum.wait_exit(timeout=60) == 2
    assert 'latitude' in bad_datum.output


def wait_until(predicate, timeout, what):
    """Poll predicate() every 0.1 s until it is true; fail after timeout s."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return
        time.sleep(0.1)
    raise AssertionError(f'timed out after {timeout} s waiting for {what}')


def test_multipath_jump_outage_and_late_fixes(ros_env):
    localizer = ros_env.start_module(
        'region_tracking.nodes.localizer_node', '--ros-args', '-r', f'__ns:={NS}',
        '--params-file', os.path.join(ROOT, 'config', 'localizer.yaml'), '-p', DATUM_ARG)
    echo = ros_env.start_module(TOOL, 'echo', f'{NS}/odometry/filtered',
                                'nav_msgs/msg/Odometry')
    # every fix 0.3 s late; a 20 m multipath jump in [6, 9) s; no GPS in [11, 19) s
    _, t0 = start_scenario(ros_env, '--gps-latency', '0.3', '--jump', '6', '9', '20',
                           '--outage', '11', '19')

    def rel(msg):
        return stamp_of(msg) - t0

    wait_until(lambda: any(rel(m) > 23.0 for m in json_lines(echo)), 120,
               'odometry/filtered 23 s into the run')
    rows = []
    for msg in json_lines(echo):
        pos, cov = msg['pose']['pose']['position'], msg['pose']['covariance']
        assert all(math.isfinite(v) for v in [pos['x'], pos['y']] + cov)
        x, y = truth(rel(msg))[:2]
        rows.append((rel(msg), math.hypot(pos['x'] - x, pos['y'] - y),
                     math.sqrt(cov[0] + cov[7])))
    during_jump = [e for t, e, _ in rows if 6.5 <= t < 9.0]
    outage = [(t, e, s) for t, e, s in rows if 11.5 <= t < 19.0]
    after = [e for t, e, _ in rows if t >= 21.0]
    print(f'jump: worst {max(during_jump):.2f} m; outage: worst {max(e for _, e, _ in outage):.2f}'
          f' m, sigma {outage[0][2]:.3f} -> {outage[-1][2]:.3f} m; after: worst {max(after):.2f}')
    assert during_jump and max(during_jump) < 1.5       # the jump was not followed
    assert len(outage) > 40                               # dead reckoning kept publishing
    assert max(e for _, e, _ in outage) < 2.0
    assert outage[-1][2] > 1.1 * outage[0][2]             # and said it was less sure
    assert after and max(after) < 1.0
    localizer.wait_for('outside the Mahalanobis gate', timeout=10)
    assert 'gps/fix older than' not in localizer.output   # 0.3 s late is replayed, not lost
    assert 'Traceback' not in localizer.output


def test_imu_without_orientation_and_unknown_covariance(ros_env):
    # REP 145: orientation covariance[0] = -1 -> no orientation (its zero quaternion is not
    # an error); all-zero gyro covariance -> unknown -> imu_yaw_rate_stddev. The heading then
    # comes from GPS motion and the odometry's speed.
    localizer = ros_env.start_module(
        'region_tracking.nodes.localizer_node', '--ros-args', '-r', f'__ns:={NS}',
        '--params-file', os.path.join(ROOT, 'config', 'localizer.yaml'), '-p', DATUM_ARG)
    echo = ros_env.start_module(TOOL, 'echo', f'{NS}/odometry/filtered',
                                'nav_msgs/msg/Odometry')
    _, t0 = start_scenario(ros_env, '--imu-no-orientation')
    wait_until(lambda: any(stamp_of(m) - t0 > 30.0 for m in json_lines(echo)), 120,
               'odometry/filtered 30 s into the run')
    late = []
    for msg in json_lines(echo):
        if stamp_of(msg) - t0 >= 25.0:
            x, y, yaw = truth(stamp_of(msg) - t0)[:3]
            pos, q = msg['pose']['pose']['position'], msg['pose']['pose']['orientation']
            late.append((math.hypot(pos['x'] - x, pos['y'] - y),
                         abs(wrap_angle(yaw_from_quaternion(q['x'], q['y'], q['z'], q['w'])
                                        - yaw))))
    print(f'gyro-only heading: worst error {max(e for e, _ in late):.2f} m, '
          f'{max(a for _, a in late):.3f} rad')
    assert late and max(e for e, _ in late) < 1.5
    assert max(a for _, a in late) < 0.2
    assert 'unit quaternion' not in localizer.output
