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
The navigator node over real DDS, in its own process.

With probe publishers (region_tracking.tools.topic): zero velocity without a goal, a goal in
the wrong frame is dropped, a good goal drives, a stale scan stops, a wall ahead never gets
a forward command, TwistStamped output, refused parameters. With the sim world publishing
scan and pose: the robot reaches a goal behind an obstacle without touching it.
"""

import json
import math
import os

import pytest

pytestmark = pytest.mark.ros

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CONFIG = os.path.join(ROOT, 'config', 'navigator.yaml')
NODE = 'region_tracking.nodes.navigator_node'
SIM = 'region_tracking.nodes.sim_world_node'
TOOL = 'region_tracking.tools.topic'
NS = ['--ros-args', '-r', '__ns:=/robot1', '--params-file', CONFIG]

ODOM = json.dumps({'header': {'frame_id': 'map'},
                   'pose': {'pose': {'position': {'x': 0.0, 'y': 0.0},
                                     'orientation': {'w': 1.0}}}})


def scan_json(ranges):
    """Return a 360-beam LaserScan (frame base_link) with the given ranges as JSON."""
    return json.dumps({'header': {'frame_id': 'base_link'}, 'angle_min': -math.pi,
                       'angle_max': math.pi - math.radians(1.0),
                       'angle_increment': math.radians(1.0), 'range_min': 0.05,
                       'range_max': 20.0, 'ranges': [float(r) for r in ranges]})


def goal_json(x, y, frame='map'):
    """Return a PoseStamped goal as JSON."""
    return json.dumps({'header': {'frame_id': frame},
                       'pose': {'position': {'x': x, 'y': y}, 'orientation': {'w': 1.0}}})


def messages(proc):
    """Return the JSON messages an echo process printed so far."""
    return proc.messages()


def wait_message(proc, predicate, timeout=60.0, start=0):
    """Wait for a message (index >= start) that satisfies predicate; return its index."""
    return proc.first_message(predicate, timeout, start)[0]


def echo(ros_env, topic, msg_type, name):
    """Start an echo of topic (reliable QoS)."""
    return ros_env.start_module(TOOL, 'echo', topic, msg_type, '--reliable', name=name)


def pub(ros_env, topic, msg_type, values, rate, best_effort=False, name=None):
    """Start a publisher of one message repeated at rate Hz."""
    extra = ['--best-effort'] if best_effort else []
    return ros_env.start_module(TOOL, 'pub', topic, msg_type, values, '--rate', str(rate),
                                *extra, name=name)


def moving(msg):
    """Return True for a Twist with forward speed."""
    return msg['linear']['x'] > 0.05


def still(msg):
    """Return True for an all-zero Twist."""
    return msg['linear']['x'] == 0.0 and msg['angular']['z'] == 0.0


def test_goal_drives_wrong_frame_dropped_stale_scan_stops(ros_env):
    nav = ros_env.start_module(NODE, *NS)
    cmd = echo(ros_env, '/robot1/cmd_vel', 'geometry_msgs/msg/Twist', 'cmd')
    status = echo(ros_env, '/robot1/navigator/status', 'std_msgs/msg/String', 'status')
    pub(ros_env, '/robot1/odometry/filtered', 'nav_msgs/msg/Odometry', ODOM, 20)
    scan = pub(ros_env, '/robot1/scan', 'sensor_msgs/msg/LaserScan', scan_json([30.0] * 360),
               10, best_effort=True, name='scan')
    # no goal: zero velocity at the control rate
    wait_message(cmd, still)
    bad = pub(ros_env, '/robot1/goal_pose', 'geometry_msgs/msg/PoseStamped',
              goal_json(5.0, 0.0, frame='odom'), 2, name='bad_goal')
    nav.wait_for(r"goal_pose in frame 'odom'", timeout=60)
    bad.stop()
    n = len(messages(cmd))
    wait_message(cmd, still, start=n + 5)
    assert all(still(m) for m in messages(cmd)), 'moved without a valid goal'
    # a good goal straight ahead in free space: forward, no turn
    pub(ros_env, '/robot1/goal_pose', 'geometry_msgs/msg/PoseStamped', goal_json(5.0, 0.0), 1)
    i = wait_message(cmd, moving)
    assert abs(messages(cmd)[i]['angular']['z']) < 0.05
    wait_message(status, lambda m: m['data'] == 'driving')
    # the scan goes silent: zero velocity, status stale
    scan.stop()
    n = len(messages(cmd))
    wait_message(cmd, still, start=n)
    wait_message(status, lambda m: m['data'] == 'stale')
    assert nav.alive(), nav.output


@pytest.mark.parametrize('mount', ['front', 'backwards'])
def test_wall_ahead_never_gets_a_forward_command(ros_env, mount):
    if mount == 'backwards':
        # the laser looks backwards: the wall it sees is behind the robot, the way is free
        ros_env.start_module(NODE, *NS, '-p', f'laser_yaw:={math.pi}', '-p', 'laser_x:=-0.1')
    else:
        ros_env.start_module(NODE, *NS)
    cmd = echo(ros_env, '/robot1/cmd_vel', 'geometry_msgs/msg/Twist', 'cmd')
    status = echo(ros_env, '/robot1/navigator/status', 'std_msgs/msg/String', 'status')
    angles = [-math.pi + math.radians(i) for i in range(360)]
    ranges = [0.5 / math.cos(a) if abs(a) < math.radians(70) else 30.0 for a in angles]
    pub(ros_env, '/robot1/odometry/filtered', 'nav_msgs/msg/Odometry', ODOM, 20)
    pub(ros_env, '/robot1/scan', 'sensor_msgs/msg/LaserScan', scan_json(ranges), 10,
        best_effort=True)
    pub(ros_env, '/robot1/goal_pose', 'geometry_msgs/msg/PoseStamped', goal_json(5.0, 0.0), 1)
    wait_message(status, lambda m: m['data'] in ('driving', 'blocked'))
    start = len(messages(cmd))
    wait_message(cmd, lambda m: True, start=start + 20)
    later = messages(cmd)[start:]
    if mount == 'backwards':
        assert all(m['linear']['x'] > 0.05 and abs(m['angular']['z']) < 0.05
                   for m in later), later
        return
    assert all(m['linear']['x'] == 0.0 for m in later), later
    assert any(abs(m['angular']['z']) > 0.1 for m in later), 'it should turn away'


def test_twist_stamped_output_and_nan_goal_dropped(ros_env):
    nav = ros_env.start_module(NODE, *NS, '-p', 'use_stamped:=true', '-p',
                               'base_frame:=robot1/base_link')
    cmd = echo(ros_env, '/robot1/cmd_vel', 'geometry_msgs/msg/TwistStamped', 'cmd')
    pub(ros_env, '/robot1/goal_pose', 'geometry_msgs/msg/PoseStamped',
        goal_json(float('nan'), 0.0), 2)
    i = wait_message(cmd, lambda m: m['header']['frame_id'] == 'robot1/base_link')
    msg = messages(cmd)[i]
    assert msg['header']['stamp']['sec'] > 0 and msg['twist']['linear']['x'] == 0.0
    nav.wait_for(r'goal_pose .* is not finite', timeout=60)
    assert nav.alive()


def test_bad_parameters_refused_and_node_constructible_in_process(ros_env):
    bad = ros_env.start_module(NODE, *NS, '-p', 'robot_radius:=-1.0', name='bad')
    assert bad.wait_exit(timeout=60) == 2
    assert 'robot_radius' in bad.output
    clash = ros_env.start_module(NODE, *NS, '-p', 'tau_low:=9000.0', name='clash')
    assert clash.wait_exit(timeout=60) == 2
    assert 'tau_low' in clash.output
    probe = ros_env.start(['-c', (
        'import rclpy\n'
        'from rclpy.parameter import Parameter\n'
        'from region_tracking.nodes.navigator_node import NavigatorNode\n'
        'rclpy.init()\n'
        "node = NavigatorNode(namespace='robot7', "
        "parameter_overrides=[Parameter('max_speed', value=0.5)])\n"
        "print('NAME', node.get_fully_qualified_name(), node.vfh.params.max_speed)\n"
        "ok = node.set_parameters([Parameter('tau_high', value=10.0)])[0].successful\n"
        "print('CLASH_ACCEPTED', ok)\n"
        "ok = node.set_parameters([Parameter('safety_distance', value=0.3)])[0].successful\n"
        "print('SAFETY', ok, node.vfh.params.safety_distance)\n"
        'node.destroy_node()\n'
        'rclpy.shutdown()\n')], name='inproc')
    assert probe.wait_exit(timeout=60) == 0, probe.output
    probe.wait_for(r'NAME /robot7/navigator 0.5')
    probe.wait_for(r'CLASH_ACCEPTED False')
    probe.wait_for(r'SAFETY True 0.3')


@pytest.mark.parametrize('sim_time', [False, True], ids=['wall_time', 'sim_time_2x'])
def test_sim_world_robot_reaches_goal_behind_obstacle(ros_env, sim_time):
    """sim_world publishes scan and ground-truth pose; the navigator drives robot1 round a disc."""
    clock = ['-p', 'publish_clock:=true', '-p', 'real_time_factor:=2.0'] if sim_time else []
    nav_clock = ['-p', 'use_sim_time:=true'] if sim_time else []
    obstacle = (9.0, 10.0, 0.6)
    radius = 0.4
    ros_env.start_module(
        SIM, '--ros-args', '-p', 'robot_names:=[robot1]', '-p', 'robot_poses:=[5.0, 10.0, 0.0]',
        '-p', 'world_bounds:=[0.0, 0.0, 20.0, 20.0]',
        '-p', f'obstacle_circles:=[{obstacle[0]}, {obstacle[1]}, {obstacle[2]}]',
        '-p', 'num_targets:=0', '-p', f'robot_radius:={radius}', *clock, name='sim')
    nav = ros_env.start_module(NODE, *NS, '-r', 'odometry/filtered:=sim/ground_truth',
                               *nav_clock)
    truth = ros_env.start_module(TOOL, 'echo', '/robot1/sim/ground_truth',
                                 'nav_msgs/msg/Odometry', name='truth')
    status = echo(ros_env, '/robot1/navigator/status', 'std_msgs/msg/String', 'status')
    wait_message(truth, lambda m: True, timeout=90)
    pub(ros_env, '/robot1/goal_pose', 'geometry_msgs/msg/PoseStamped', goal_json(13.0, 10.0),
        0.2)
    wait_message(status, lambda m: m['data'] == 'reached', timeout=120)
    poses = [(m['pose']['pose']['position']['x'], m['pose']['pose']['position']['y'])
             for m in messages(truth)]
    final = poses[-1]
    assert math.hypot(final[0] - 13.0, final[1] - 10.0) < 0.5, final
    clearance = min(math.hypot(x - obstacle[0], y - obstacle[1]) - obstacle[2] - radius
                    for x, y in poses)
    assert clearance > 0.0, clearance
    assert max(x for x, _ in poses) > 12.0
    assert nav.alive(), nav.output
    print(f'\nsim_world ({"sim" if sim_time else "wall"} time): reached (13, 10) with min '
          f'clearance {clearance:.3f} m')
