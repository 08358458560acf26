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
Record the team's topics into a rosbag2 directory with MCAP storage (a `ros2 bag record`).

    python -m region_tracking.tools.record -o team_bag [--duration 60] [--topic PATTERN]...
        [--all] [--ros-args -p use_sim_time:=true]

The graph is watched once a second, so robots that join later are recorded from the moment
they appear. Each subscription matches the QoS its publishers offer (reliable only if all
are); should a later publisher offer less, the topic is re-subscribed best effort.
Messages are taken as raw CDR bytes (no deserialisation) and written with rosbags;
`ros2 bag info` / `ros2 bag play` on Jazzy read the result. Timestamps are the recorder's
clock at reception: sim time under use_sim_time (messages before the first /clock are
skipped), else wall time. SIGINT or SIGTERM (or --duration) closes the bag properly.
"""

from __future__ import annotations

import argparse
import fnmatch
import os
import sys
from typing import Iterable, Optional

import rclpy
from rclpy.clock import Clock, ClockType
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node
from rclpy.qos import (QoSDurabilityPolicy, QoSHistoryPolicy, QoSProfile,
                       QoSReliabilityPolicy)
from region_tracking.runtime.exit import finish
from region_tracking.runtime.spin import spin_nodes
from region_tracking.runtime.stop import init
from region_tracking.runtime.teardown import teardown
from region_tracking.tools.topic import message_class
from rosbags.interfaces import (Qos, QosDurability, QosHistory, QosLiveliness,
                                QosReliability, QosTime)
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import get_typestore, Stores

#: What a debugging session needs: ground truth, team traffic, goals, commands, grids.
DEFAULT_PATTERNS = (
    '/sim/targets', '/sim/robots', '/sim/observation',
    '/*/team/pose', '/*/team/targets', '/*/goal_pose', '/*/odometry/filtered',
    '/*/detections', '/*/cmd_vel', '/*/planner/urgency', '/*/planner/utility',
)


def select_topics(graph: Iterable[tuple[str, list[str]]], patterns: Iterable[str],
                  record_all: bool = False) -> dict[str, str]:
    """Return {topic: type} of the graph's topics that match one of the fnmatch patterns."""
    patterns = list(patterns)
    chosen = {}
    for name, types in graph:
        if not types or name.endswith(('/rosout', '/parameter_events')) or name == '/rosout':
            continue
        if record_all or any(fnmatch.fnmatchcase(name, p) for p in patterns):
            chosen[name] = types[0]
    return chosen


def _bag_time(duration) -> QosTime:
    nanoseconds = int(duration.nanoseconds)
    return QosTime(sec=nanoseconds // 1_000_000_000, nsec=nanoseconds % 1_000_000_000)


def bag_qos(profile: QoSProfile) -> Qos:
    """
    Return a publisher's QoS as rosbag2 metadata's offered_qos_profiles entry.

    `ros2 bag play` replays each topic with the QoS its publishers offered (without it, with
    the defaults: a latched map would not be latched).
    """
    return Qos(history=QosHistory(int(profile.history)), depth=int(profile.depth),
               reliability=QosReliability(int(profile.reliability)),
               durability=QosDurability(int(profile.durability)),
               deadline=_bag_time(profile.deadline), lifespan=_bag_time(profile.lifespan),
               liveliness=QosLiveliness(int(profile.liveliness)),
               liveliness_lease_duration=_bag_time(profile.liveliness_lease_duration),
               avoid_ros_namespace_conventions=bool(profile.avoid_ros_namespace_conventions))


class Recorder(Node):
    """Subscribe raw to the matching topics as they appear and write every message to a bag."""

    def __init__(self, output: str, patterns: Iterable[str], record_all: bool = False,
                 duration: float = 0.0, **kwargs) -> None:
        super().__init__('recorder', start_parameter_services=False, **kwargs)
        self.patterns = list(patterns)
        self.record_all = record_all
        self.duration = duration
        self.typestore = get_typestore(Stores.ROS2_JAZZY)
        if os.path.exists(output):
            raise FileExistsError(f'{output} exists; rosbag2 needs a new directory')
        self.output = output
        self.writer = Writer(output, version=9, storage_plugin=StoragePlugin.MCAP)
        self.writer.open()
        self.connections: dict = {}
        self.subscriptions_by_topic: dict = {}
        self.counts: dict[str, int] = {}
        self.classes: dict = {}
        self.fallback: set[str] = set()      # topics re-subscribed best effort / volatile
        self.incompatible: set[str] = set()  # topics waiting for that re-subscription
        self.waiting: set[str] = set()       # topics seen without a publisher
        self.skipped_types: set[str] = set()
        self.start_time: Optional[int] = None
        self.done = False
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(1.0, self._discover, clock=steady)
        self._discover()

    def _qos_for(self, topic: str) -> QoSProfile:
        """Match the publishers: best effort if any is, transient local only if all are."""
        infos = self.get_publishers_info_by_topic(topic)
        if topic in self.fallback:
            infos = []
        reliable = bool(infos) and all(
            i.qos_profile.reliability == QoSReliabilityPolicy.RELIABLE for i in infos)
        latched = bool(infos) and all(
            i.qos_profile.durability == QoSDurabilityPolicy.TRANSIENT_LOCAL for i in infos)
        return QoSProfile(
            history=QoSHistoryPolicy.KEEP_LAST, depth=50,
            reliability=(QoSReliabilityPolicy.RELIABLE if reliable
                         else QoSReliabilityPolicy.BEST_EFFORT),
            durability=(QoSDurabilityPolicy.TRANSIENT_LOCAL if latched
                        else QoSDurabilityPolicy.VOLATILE))

    def _discover(self) -> None:
        """Subscribe to matching topics not yet recorded; stop after the duration."""
        if self.done:
            return
        now = self.get_clock().now().nanoseconds
        if self.duration > 0 and self.start_time is not None and \
                now - self.start_time >= self.duration * 1e9:
            self.done = True
            return
        chosen = select_topics(self.get_topic_names_and_types(), self.patterns, self.record_all)
        for topic, type_name in sorted(chosen.items()):
            if topic in self.subscriptions_by_topic:
                continue
            if type_name not in self.typestore.fielddefs:
                if type_name not in self.skipped_types:
                    self.get_logger().warning(f'{topic}: type {type_name} unknown to the '
                                              'Jazzy typestore, not recorded')
                    self.skipped_types.add(type_name)
                continue
            if self.count_publishers(topic) == 0:
                # Seen through a subscriber only: the QoS to match is unknown yet.
                if topic not in self.waiting:
                    self.waiting.add(topic)
                    self.get_logger().info(f'{topic}: waiting for a publisher')
                continue
            try:
                self.classes[topic] = message_class(type_name)
            except (ImportError, AttributeError, ValueError) as error:
                self.get_logger().warning(f'{topic}: cannot import {type_name}: {error}')
                self.skipped_types.add(type_name)
                continue
            self.connections[topic] = self.writer.add_connection(
                topic, type_name, typestore=self.typestore,
                offered_qos_profiles=[bag_qos(i.qos_profile)
                                      for i in self.get_publishers_info_by_topic(topic)])
            self.counts[topic] = 0
            self._subscribe(topic)
            self.get_logger().info(f'recording {topic} [{type_name}]')
        for topic in sorted(self.incompatible):
            # A publisher that joined later offers less (best effort / volatile): take the
            # lowest common QoS, which matches every publisher.
            self.incompatible.discard(topic)
            self.fallback.add(topic)
            self.destroy_subscription(self.subscriptions_by_topic.pop(topic))
            self._subscribe(topic)
            self.get_logger().info(f'{topic}: a publisher offers less; now best effort')

    def _subscribe(self, topic: str) -> None:
        """Subscribe raw to topic with the QoS its publishers offer."""
        def on_incompatible(_info: object) -> None:
            self._on_incompatible(topic)

        def on_data(data: bytes) -> None:
            self._write(topic, data)

        events = SubscriptionEventCallbacks(incompatible_qos=on_incompatible)
        self.subscriptions_by_topic[topic] = self.create_subscription(
            self.classes[topic], topic, on_data, self._qos_for(topic), raw=True,
            event_callbacks=events)

    def _on_incompatible(self, topic: str) -> None:
        """Note a publisher this subscription cannot match; re-subscribe in _discover."""
        if topic not in self.fallback:
            self.incompatible.add(topic)

    def _write(self, topic: str, data: bytes) -> None:
        """Write one raw message, stamped with the recorder clock at reception."""
        if self.done:
            return
        stamp = self.get_clock().now().nanoseconds
        if stamp <= 0:
            return  # use_sim_time and no /clock yet
        if self.start_time is None:
            self.start_time = stamp
        self.writer.write(self.connections[topic], stamp, data)
        self.counts[topic] += 1

    def close(self) -> None:
        """Close the bag (writes metadata.yaml) and print a per-topic summary."""
        self.writer.close()
        for topic in sorted(self.counts):
            print(f'{topic}: {self.counts[topic]} messages', flush=True)
        print(f'bag written: {self.output}', flush=True)


def parse_args(argv: list[str]) -> argparse.Namespace:
    """Parse the non-ROS command line arguments."""
    parser = argparse.ArgumentParser(prog='record', description=__doc__.strip().splitlines()[0])
    parser.add_argument('-o', '--output', required=True, help='new rosbag2 directory')
    parser.add_argument('--topic', action='append', default=[], metavar='PATTERN',
                        help='fnmatch pattern of topics to record (repeatable); '
                             'default: the team topics')
    parser.add_argument('--all', action='store_true', help='record every topic')
    parser.add_argument('--duration', type=float, default=0.0,
                        help='stop after this many seconds of the node clock (0 = until SIGINT)')
    return parser.parse_args(argv)


def main(argv: Optional[list[str]] = None) -> int:
    """Record until SIGINT/SIGTERM or --duration, then close the bag."""
    own_main = argv is None
    argv = sys.argv[1:] if argv is None else list(argv)
    args = parse_args(rclpy.utilities.remove_ros_args(['record'] + argv)[1:])
    if args.duration < 0:
        print('[FATAL] --duration must be >= 0', file=sys.stderr)
        return 2
    stop = init(['record'] + argv)
    try:
        recorder = Recorder(args.output, args.topic or DEFAULT_PATTERNS, args.all,
                            args.duration)
    except FileExistsError as error:
        print(f'[FATAL] {error}', file=sys.stderr)
        teardown([])
        return 2
    try:
        spin_nodes([recorder], stop, done=lambda: recorder.done)
    finally:
        recorder.close()
    return finish(0, None if own_main else argv, stop)


if __name__ == '__main__':
    sys.exit(main())
