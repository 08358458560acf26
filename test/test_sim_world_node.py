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

"""sim_world over real DDS: sensors, cmd_vel and its watchdog, spawn/remove, /clock, truth."""

import json

import pytest

pytestmark = pytest.mark.ros

NODE = 'region_tracking.nodes.sim_world_node'
TOOL = 'region_tracking.tools.topic'

# A probe process: drives robot1 and watches its ground truth; prints one line per event.
DRIVE_PROBE = r"""
import math, sys, time
import rclpy
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from region_tracking.ros.qos import RELIABLE_QOS, SENSOR_QOS
rclpy.init()
node = rclpy.create_node('drive_probe')
pub = node.create_publisher(Twist, '/robot1/cmd_vel', RELIABLE_QOS)
seen = []
node.create_subscription(Odometry, '/robot1/sim/ground_truth',
                         lambda m: seen.append((m.pose.pose.position.x, m.twist.twist.linear.x)),
                         SENSOR_QOS)
def spin_until(cond, timeout, publish=None):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if publish is not None:
            pub.publish(publish)
        rclpy.spin_once(node, timeout_sec=0.1)
        if cond():
            return True
    return False
assert spin_until(lambda: len(seen) > 0, 60), 'no ground truth'
bad = Twist(); bad.linear.x = math.nan
for _ in range(5):
    pub.publish(bad)
go = Twist(); go.linear.x = 0.5
x0 = seen[-1][0]
assert spin_until(lambda: seen[-1][0] - x0 > 1.0, 60, go), 'robot did not move'
print('MOVED', seen[-1][0] - x0, flush=True)
assert spin_until(lambda: seen[-1][1] == 0.0, 30), 'robot did not stop'
n, x = len(seen), seen[-1][0]
assert spin_until(lambda: len(seen) >= n + 5, 30), 'truth stopped'
print('STOPPED', max(abs(s[0] - x) for s in seen[n:]), flush=True)
"""

# A probe that checks detections against ground truth at equal stamps.
TRUTH_PROBE = r"""
import json, math, time
import numpy as np
import rclpy
from geometry_msgs.msg import PoseArray
from nav_msgs.msg import Odometry
from region_tracking.core.geometry import Pose2D, to_global, yaw_from_quaternion
from region_tracking.ros.qos import SENSOR_QOS
rclpy.init()
node = rclpy.create_node('truth_probe')
det, truth, targets = {}, {}, {}
key = lambda h: (h.stamp.sec, h.stamp.nanosec)
def on_det(m):
    det[key(m.header)] = (m.header.frame_id, [(p.position.x, p.position.y) for p in m.poses])
def on_truth(m):
    q = m.pose.pose.orientation
    truth[key(m.header)] = Pose2D(m.pose.pose.position.x, m.pose.pose.position.y,
                                  yaw_from_quaternion(q.x, q.y, q.z, q.w))
def on_targets(m):
    targets[key(m.header)] = [(p.position.x, p.position.y) for p in m.poses]
node.create_subscription(PoseArray, '/robot1/detections', on_det, SENSOR_QOS)
node.create_subscription(Odometry, '/robot1/sim/ground_truth', on_truth, SENSOR_QOS)
node.create_subscription(PoseArray, '/sim/targets', on_targets, SENSOR_QOS)
end = time.monotonic() + 90
checked = detected = 0
done = set()
while time.monotonic() < end and checked < 10:
    rclpy.spin_once(node, timeout_sec=0.1)
    for k in set(det) & set(truth) & set(targets) - done:
        done.add(k)
        frame, local = det[k]
        assert frame == 'base_link', frame
        pose, tg = truth[k], np.array(targets[k])
        d_all = np.hypot(tg[:, 0] - pose.x, tg[:, 1] - pose.y)
        assert len(local) == int(np.sum(d_all <= 8.0)), (len(local), d_all)
        for g in to_global(pose, local) if local else []:
            assert np.min(np.hypot(*(tg - g).T)) < 1e-6
        checked += 1
        detected += len(local)
print(json.dumps({'checked': checked, 'detected': detected, 'n_targets': len(tg)}),
      flush=True)
"""


def sim_args(*extra):
    """Return --ros-args for a sim_world with one robot in the middle of the world."""
    return ['--ros-args', '--params-file', 'config/sim_world.yaml',
            '-p', 'robot_names:=[robot1]', '-p', 'robot_poses:=[25.0,25.0,0.0]',
            '-p', 'imu_rate:=10.0', '-p', 'scan_rate:=2.0'] + list(extra)


def test_cmd_vel_moves_robot_and_watchdog_stops_it(ros_env):
    sim = ros_env.start_module(NODE, *sim_args('-p', 'cmd_timeout:=0.5'))
    sim.wait_for(r'sim_world: 1 robots', timeout=60)
    probe = ros_env.start(['-c', DRIVE_PROBE], name='drive_probe')
    assert probe.wait_exit(timeout=180) == 0, probe.output + '\n--- sim:\n' + sim.output
    moved = float(probe.wait_for(r'MOVED (\S+)').group(1))
    drift = float(probe.wait_for(r'STOPPED (\S+)').group(1))
    assert moved > 1.0
    assert drift == 0.0  # once stale, the robot stays exactly where it stopped
    assert sim.alive(), sim.output
    assert 'non-finite command dropped' in sim.output
    assert 'Traceback' not in sim.output


def test_detections_match_ground_truth(ros_env):
    sim = ros_env.start_module(NODE, *sim_args('-p', 'publish_clock:=true',
                                               '-p', 'num_targets:=40'))
    sim.wait_for(r'sim_world: 1 robots', timeout=60)
    probe = ros_env.start(['-c', TRUTH_PROBE], name='truth_probe')
    assert probe.wait_exit(timeout=180) == 0, probe.output + '\n--- sim:\n' + sim.output
    result = json.loads([line for line in probe.lines if line.startswith('{')][-1])
    assert result['checked'] >= 10 and result['n_targets'] == 40
    assert result['detected'] > 0


def test_spawn_remove_clock_and_bad_input(ros_env):
    sim = ros_env.start_module(NODE, *sim_args('-p', 'publish_clock:=true',
                                               '-p', 'real_time_factor:=3.0'))
    sim.wait_for(r'sim_world: 1 robots', timeout=60)
    clock = ros_env.start_module(TOOL, 'echo', '/clock', 'rosgraph_msgs/msg/Clock',
                                 '--count', '20', '--reliable')
    assert clock.wait_exit(timeout=90) == 0, clock.output
    stamps = [json.loads(line)['clock'] for line in clock.lines if line.startswith('{')]
    seconds = [s['sec'] + 1e-9 * s['nanosec'] for s in stamps]
    assert all(b > a for a, b in zip(seconds, seconds[1:]))

    def send(topic, text, answer):
        """Publish text until the world logs its answer: three tries 2 s apart at most."""
        # a first message can go before discovery; the world's log lines are throttled 1 s
        pub = ros_env.start_module(TOOL, 'pub', topic, 'std_msgs/msg/String',
                                   json.dumps({'data': text}), '--times', '3', '--rate', '0.5')
        try:
            sim.wait_for(answer, timeout=60)
        finally:
            pub.stop()

    for text in ('!!bad name', 'robot9 1 2', 'robot9 60 5 0'):
        send('/sim/spawn', text, r"sim/spawn '%s' refused" % text)
    send('/sim/spawn', 'robot9 5 5 0', r'spawned robot robot9 at \(5\.00, 5\.00')
    odom = ros_env.start_module(TOOL, 'echo', '/robot9/odom', 'nav_msgs/msg/Odometry',
                                '--count', '1')
    assert odom.wait_exit(timeout=90) == 0, odom.output
    assert json.loads(odom.lines[-1])['header']['frame_id'] == 'odom'
    send('/sim/remove', 'robot9', r'removed robot robot9')
    send('/sim/spawn_target', '10 10', r'spawned target 12')
    send('/sim/remove_target', '12', r'removed target 12')
    send('/sim/remove_target', 'x', r'no target')
    obs = ros_env.start_module(TOOL, 'echo', '/sim/observation', 'std_msgs/msg/Float64',
                               '--count', '1', '--reliable')
    assert obs.wait_exit(timeout=90) == 0, obs.output
    assert 0.0 <= json.loads(obs.lines[-1])['data'] <= 100.0
    assert sim.alive() and 'Traceback' not in sim.output, sim.output


def test_bad_parameters_stop_the_node_with_a_reason(ros_env):
    sim = ros_env.start_module(NODE, '--ros-args', '-p', 'robot_names:=[a,b]',
                               '-p', 'robot_poses:=[1.0,2.0,0.0]')
    assert sim.wait_exit(timeout=60) == 2, sim.output
    assert 'robot_poses' in sim.output
