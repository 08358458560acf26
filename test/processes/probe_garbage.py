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
Test probe: a burst of garbage on the team topics, as a broken or hostile teammate would send.

    python test/processes/probe_garbage.py VICTIM [--seconds 5] [--rate 20]

On /<VICTIM>/team/pose and /<VICTIM>/team/targets (a real robot's topics, so every planner
listens) and on a made-up teammate /ghost: NaN and infinite poses, NaN covariances, wrong
frames, positions far out of bounds, a 5000-pose PoseArray, raw bytes that are not CDR, and
a wrong message type on a team topic name (/liar/team/pose as std_msgs/String).
Prints 'garbage sent N' and exits 0.
"""

import argparse
import math
import random
import sys
import time

from geometry_msgs.msg import Pose, PoseArray, PoseWithCovarianceStamped
import rclpy
from rclpy.qos import QoSProfile, QoSReliabilityPolicy
from std_msgs.msg import String

QOS = QoSProfile(depth=10, reliability=QoSReliabilityPolicy.RELIABLE)


def bad_pose(rng, now):
    """Return a team/pose message with one kind of garbage in it."""
    msg = PoseWithCovarianceStamped()
    msg.header.stamp = now
    kind = rng.randrange(6)
    msg.header.frame_id = 'base_link' if kind == 0 else ('' if kind == 1 else 'map')
    p = msg.pose.pose.position
    p.x, p.y = [(1.0, 1.0), (2.0, 2.0), (math.nan, 3.0), (math.inf, -math.inf),
                (1e12, -1e12), (25.0, 25.0)][kind]
    msg.pose.pose.orientation.w = math.nan if kind == 5 else 1.0
    msg.pose.covariance = [math.nan if kind == 5 else 1e308] * 36
    return msg


def bad_targets(rng, now):
    """Return a team/targets message with one kind of garbage in it."""
    msg = PoseArray()
    msg.header.stamp = now
    kind = rng.randrange(4)
    msg.header.frame_id = 'base_link' if kind == 0 else 'map'
    count = 5000 if kind == 3 else 20
    poses = []
    for i in range(count):
        pose = Pose()
        pose.position.x = [math.nan, 1e9, -math.inf, rng.uniform(-1e6, 1e6)][i % 4]
        pose.position.y = rng.uniform(0.0, 50.0)
        pose.orientation.w = 1.0
        poses.append(pose)
    msg.poses = poses
    return msg


def main():
    """Publish the garbage burst, then exit."""
    parser = argparse.ArgumentParser()
    parser.add_argument('victim')
    parser.add_argument('--seconds', type=float, default=5.0)
    parser.add_argument('--rate', type=float, default=20.0)
    args = parser.parse_args()
    rclpy.init()
    node = rclpy.create_node('probe_garbage', start_parameter_services=False)
    rng = random.Random(1)
    pubs = []
    for name in (args.victim, 'ghost'):
        pubs.append(('pose', node.create_publisher(PoseWithCovarianceStamped,
                                                   f'/{name}/team/pose', QOS)))
        pubs.append(('targets', node.create_publisher(PoseArray, f'/{name}/team/targets', QOS)))
    liar = node.create_publisher(String, '/liar/team/pose', QOS)
    time.sleep(2.0)   # let the planners discover /ghost and /liar
    sent = 0
    end = time.monotonic() + args.seconds
    while time.monotonic() < end:
        now = node.get_clock().now().to_msg()
        for kind, pub in pubs:
            if rng.random() < 0.2:
                pub.publish(bytes(rng.randrange(256) for _ in range(rng.randrange(1, 64))))
            else:
                pub.publish(bad_pose(rng, now) if kind == 'pose' else bad_targets(rng, now))
            sent += 1
        liar.publish(String(data='\x00garbage'))
        sent += 1
        rclpy.spin_once(node, timeout_sec=1.0 / args.rate)
    print(f'garbage sent {sent}', flush=True)
    time.sleep(1.0)
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
