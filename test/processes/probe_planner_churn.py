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
Probe: a planner node and PEERS short-lived fake teammates, churned; print what is retained.

    python test/processes/probe_planner_churn.py [--peers 60] [--alive 1.0] [--overlap 3]

The planner (/r0, peer_timeout 1 s, discovery every 0.2 s) and a peer node run on one guarded
executor in this process; the peers are publishers of /peerN/team/pose and /peerN/team/targets
(N = 0 ..), `overlap` of them alive at a time, each publishing at 5 Hz for `alive` s and then
destroyed (it leaves the graph). After the churn and 3 s of quiet the probe prints one JSON
line 'retained: {...}' with the planner's per-peer containers (team_subs, heard,
known_targets, team entries, warning kinds), the node's subscriptions, and the RSS (kB) after
the first and after the last peer batch.
"""

import argparse
import ctypes
import json
import os
import sys
import time

from geometry_msgs.msg import Pose, PoseArray, PoseWithCovarianceStamped
import rclpy
from rclpy.qos import QoSProfile, QoSReliabilityPolicy

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))

from region_tracking.nodes.planner_node import PlannerNode  # noqa: E402
from region_tracking.runtime.executor import make_executor  # noqa: E402

RELIABLE = QoSProfile(depth=10, reliability=QoSReliabilityPolicy.RELIABLE)


def rss_kb() -> int:
    """Return this process's resident set size in kB."""
    with open('/proc/self/status', encoding='ascii') as status:
        for line in status:
            if line.startswith('VmRSS:'):
                return int(line.split()[1])
    return -1


def retained(planner: PlannerNode) -> dict:
    """Return the sizes of the planner's per-peer containers."""
    warn = getattr(planner, '_warn', None)
    return {'team_subs': len(planner.team_subs), 'heard': len(planner.heard),
            'known_targets': len(planner._known_targets),
            'entries': len(planner.team.entries),
            'subscriptions': len(list(planner.subscriptions)),
            'warning_kinds': len(getattr(warn, '_last', {}))}


def main() -> int:
    """Churn the peers and print what the planner retained."""
    parser = argparse.ArgumentParser()
    parser.add_argument('--peers', type=int, default=60)
    parser.add_argument('--alive', type=float, default=1.0)
    parser.add_argument('--overlap', type=int, default=3)
    parser.add_argument('--trim', action='store_true',
                        help="also report the RSS after glibc's malloc_trim(0)")
    options = parser.parse_args()
    rclpy.init()
    planner = PlannerNode(cli_args=['--ros-args', '-r', '__ns:=/r0', '-p', 'peer_timeout:=1.0',
                                    '-p', 'discovery_period:=0.2'])
    peers = rclpy.create_node('churn_peers', start_parameter_services=False)
    executor = make_executor()
    executor.add_node(planner)
    executor.add_node(peers)
    alive: list = []      # (until, name, pose publisher, targets publisher)
    started = 0
    rss = {}

    def spin_for(seconds: float) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            executor.spin_once(timeout_sec=0.05)

    def publish(name, pose_pub, targets_pub, i) -> None:
        msg = PoseWithCovarianceStamped()
        msg.header.frame_id = 'map'
        msg.header.stamp = planner.get_clock().now().to_msg()
        msg.pose.pose.position.x, msg.pose.pose.position.y = 5.0 + i % 40, 5.0 + i % 30
        msg.pose.pose.orientation.w = 1.0
        pose_pub.publish(msg)
        targets = PoseArray()
        targets.header = msg.header
        target = Pose()
        target.position.x, target.position.y = 6.0 + i % 40, 6.0 + i % 30
        target.orientation.w = 1.0
        targets.poses.append(target)
        targets_pub.publish(targets)

    try:
        while started < options.peers or alive:
            now = time.monotonic()
            while started < options.peers and len(alive) < options.overlap:
                name = f'/peer{started}'
                alive.append((now + options.alive, name, started,
                              peers.create_publisher(PoseWithCovarianceStamped,
                                                     f'{name}/team/pose', RELIABLE),
                              peers.create_publisher(PoseArray, f'{name}/team/targets',
                                                     RELIABLE)))
                started += 1
            for until, name, i, pose_pub, targets_pub in list(alive):
                if now >= until:
                    peers.destroy_publisher(pose_pub)
                    peers.destroy_publisher(targets_pub)
                    alive.remove((until, name, i, pose_pub, targets_pub))
                else:
                    publish(name, pose_pub, targets_pub, i)
            spin_for(0.2)
            if started == options.overlap and 'first' not in rss:
                rss['first'] = rss_kb()
        spin_for(3.0)
        rss['last'] = rss_kb()
        extra = {}
        if options.trim:
            ctypes.CDLL('libc.so.6').malloc_trim(0)
            extra['rss_trimmed_kb'] = rss_kb()
        print('retained: ' + json.dumps(dict(retained(planner), rss_first_kb=rss.get('first'),
                                             rss_last_kb=rss['last'], peers=options.peers,
                                             **extra)), flush=True)
    finally:
        executor.shutdown()
        peers.destroy_node()
        planner.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
