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
Serve a running team (sim or real) live to Foxglove over a WebSocket (foxglove-sdk).

    python -m region_tracking.tools.live_view [--namespaces robot1 robot2 ...]
        [--host 127.0.0.1] [--port 8765] [--rate 5] [--bounds XMIN YMIN XMAX YMAX]
        [--sensing-range 8] [--ros-args -p use_sim_time:=true]

Open the printed address (ws://127.0.0.1:8765) in the Foxglove app or its web version
("Open connection" -> Foxglove WebSocket). Robots are the given namespaces, or, without
--namespaces, every namespace that broadcasts <ns>/team/pose (the graph is watched, so
robots that join later appear). Channels served:

    /live/scene          foxglove.SceneUpdate  world bounds, robots (pose, heading, sensing
                         disc, name), true targets (sim), reported targets coloured by robot,
                         goals, paths so far; all in frame map
    /live/tf             foxglove.FrameTransforms  the team's TF (/tf, /tf_static) where
                         tf2_msgs is installed, else map -> <ns>/base_link from each
                         robot's pose estimate (+ its scan frame on base_link)
    /live/observation    JSON  time, robots, reported targets, the sim's Observation
    /<ns>/planner/urgency, /<ns>/planner/utility   foxglove.Grid (0..100)
    /<ns>/scan           foxglove.LaserScan (frame <ns>/base_link, or <ns>/<its frame>)
    /<ns>/goal_pose      foxglove.PoseInFrame;  /<ns>/team/targets  foxglove.PosesInFrame
    /<ns>/gps/fix        foxglove.LocationFix (Map panel)
    /sim/targets         foxglove.PosesInFrame (sim only)

The scene, transforms and Observation are sent at --rate Hz of wall time (a steady timer, so
a fast sim does not cost more). To cost the team little, a channel nobody subscribes to
costs no conversion, and grids, scans and GPS are not even taken from ROS until a client
subscribes to their channel; the robot's pose comes from its 5 Hz team/pose broadcast, not
the 20 Hz odometry/filtered. Stamps and the server's time are the node's clock (sim time
under use_sim_time), or with --time stamps the newest stamp of the team's messages, which
follows sim time without the 50 Hz /clock (sim_team --live does that). It binds to
127.0.0.1 unless told otherwise: --host 0.0.0.0 opens it to the network (the protocol has
no authentication).
"""

from __future__ import annotations

import argparse
import math
import sys
from typing import Callable, Optional, Sequence

from geometry_msgs.msg import PoseArray, PoseStamped, PoseWithCovarianceStamped
from nav_msgs.msg import OccupancyGrid
import rclpy
from rclpy.clock import Clock, ClockType
from region_tracking.ros.convert import checked_yaw, pose_2d
from region_tracking.ros.guarded_node import GuardedNode
from region_tracking.ros.qos import RELIABLE_QOS, SENSOR_QOS
from region_tracking.ros.tf import TF_QOS, TF_STATIC_LISTENER_QOS
from region_tracking.runtime.exit import finish
from region_tracking.runtime.spin import spin_nodes
from region_tracking.runtime.stop import init
from region_tracking.runtime.teardown import teardown
from region_tracking.tools import live_scene as ls
from sensor_msgs.msg import LaserScan, NavSatFix
from std_msgs.msg import Float64, Int32

DEFAULT_HOST = '127.0.0.1'
DEFAULT_PORT = 8765
SCENE_TOPIC = '/live/scene'
TF_TOPIC = '/live/tf'
OBSERVATION_TOPIC = '/live/observation'
#: Per-robot channels: ROS topic (relative to the namespace) -> foxglove schema name.
ROBOT_CHANNELS = {
    'planner/urgency': 'foxglove.Grid', 'planner/utility': 'foxglove.Grid',
    'scan': 'foxglove.LaserScan', 'goal_pose': 'foxglove.PoseInFrame',
    'team/targets': 'foxglove.PosesInFrame', 'gps/fix': 'foxglove.LocationFix',
}
#: Team-wide channels -> schema name (JSON for the Observation series).
TEAM_CHANNELS = {SCENE_TOPIC: 'foxglove.SceneUpdate', TF_TOPIC: 'foxglove.FrameTransforms',
                 OBSERVATION_TOPIC: 'region_tracking.Observation',
                 '/sim/targets': 'foxglove.PosesInFrame'}


def channel_topics(namespaces: Sequence[str]) -> dict[str, str]:
    """Return {Foxglove topic: schema name} that the live view serves for these robots."""
    topics = dict(TEAM_CHANNELS)
    for ns in namespaces:
        for topic, schema in ROBOT_CHANNELS.items():
            topics[f'/{ns.strip("/")}/{topic}'] = schema
    return topics


def _nanoseconds(stamp) -> int:
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


class LiveView(GuardedNode):
    """Subscribe to the team's topics and serve them to Foxglove."""

    def __init__(self, options: argparse.Namespace, **kwargs) -> None:
        super().__init__('live_view', start_parameter_services=False, **kwargs)
        import foxglove
        from foxglove import channels as fc
        from foxglove.websocket import Capability
        self._fc = fc
        self.team = ls.TeamView(bounds=tuple(options.bounds) if options.bounds else None,
                                sensing_range=options.sensing_range)
        self.fixed = [n.strip('/') for n in options.namespaces or []]
        self.stamp_time = options.time == 'stamps'
        self._latest_stamp = 0
        self.server = foxglove.start_server(name='region_tracking live view',
                                            host=options.host, port=options.port,
                                            capabilities=[Capability.Time])
        self.scene = fc.SceneUpdateChannel(SCENE_TOPIC)
        self.tf = fc.FrameTransformsChannel(TF_TOPIC)
        self.observation_channel = foxglove.Channel(OBSERVATION_TOPIC,
                                                    schema=ls.OBSERVATION_SCHEMA)
        self.sim_targets = fc.PosesInFrameChannel('/sim/targets')
        self.observation: Optional[float] = None
        self.observed: Optional[int] = None
        self.robots: dict[str, dict] = {}      # namespace -> its channels
        self.on_demand: list[list] = []        # [channel, type, topic, callback, qos, sub]
        self.create_subscription(PoseArray, '/sim/targets', self._on_sim_targets, SENSOR_QOS)
        self.create_subscription(PoseArray, '/sim/robots', self._on_sim_robots, SENSOR_QOS)
        self.create_subscription(Float64, '/sim/observation', self._on_observation,
                                 RELIABLE_QOS)
        self.create_subscription(Int32, '/sim/observed_count', self._on_observed, RELIABLE_QOS)
        try:                          # the team's TF, where tf2_msgs is there (not on PyPI)
            from tf2_msgs.msg import TFMessage
        except ImportError:
            self.get_logger().info('no tf2_msgs: frames from the pose estimates '
                                   '(map -> <ns>/base_link)')
        else:
            self.create_subscription(TFMessage, '/tf', self._on_tf, TF_QOS)
            self.create_subscription(TFMessage, '/tf_static', self._on_tf,
                                     TF_STATIC_LISTENER_QOS)
        for ns in self.fixed:
            self._add_robot(ns)
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(1.0 / options.rate, self._tick, clock=steady)
        if not self.fixed:
            self.create_timer(2.0, self._discover, clock=steady)
            self._discover()

    @property
    def url(self) -> str:
        """Return the address to open in Foxglove."""
        host = self.server_host
        return f'ws://{host}:{self.server.port}'

    server_host = DEFAULT_HOST

    def close(self) -> None:
        """Stop the WebSocket server."""
        self.server.stop()

    def _now_ns(self) -> int:
        if self.stamp_time:
            return self._latest_stamp
        return self.get_clock().now().nanoseconds

    def _seen(self, stamp) -> None:
        """Note a message's stamp (the clock of --time stamps)."""
        self._latest_stamp = max(self._latest_stamp, _nanoseconds(stamp))

    # --- robots -------------------------------------------------------------------------
    def _discover(self) -> None:
        for topic, _types in self.get_topic_names_and_types():
            if topic.endswith('/team/pose') and topic.count('/') == 3:
                ns = topic.split('/')[1]
                if ns not in self.robots:
                    self._add_robot(ns)

    def _add_robot(self, ns: str) -> None:
        fc = self._fc
        base = f'/{ns}/'
        out = {
            'planner/urgency': fc.GridChannel(base + 'planner/urgency'),
            'planner/utility': fc.GridChannel(base + 'planner/utility'),
            'scan': fc.LaserScanChannel(base + 'scan'),
            'goal_pose': fc.PoseInFrameChannel(base + 'goal_pose'),
            'team/targets': fc.PosesInFrameChannel(base + 'team/targets'),
            'gps/fix': fc.LocationFixChannel(base + 'gps/fix'),
        }
        self.robots[ns] = out
        self.team.robot(ns)
        # Always: what the scene draws (the pose from the robot's own broadcast, 5 Hz; its
        # odometry/filtered says the same at 20 Hz).
        sub = self.create_subscription
        sub(PoseWithCovarianceStamped, base + 'team/pose', self._bind(self._on_team_pose, ns),
            RELIABLE_QOS)
        sub(PoseArray, base + 'team/targets', self._bind(self._on_targets, ns), RELIABLE_QOS)
        sub(PoseStamped, base + 'goal_pose', self._bind(self._on_goal, ns), RELIABLE_QOS)
        # Only while a client subscribes to the channel (_reconcile): grids, scans, GPS.
        for name in ('planner/urgency', 'planner/utility'):
            self.on_demand.append([out[name], OccupancyGrid, base + name,
                                   self._bind(self._on_grid, ns, name), RELIABLE_QOS, None])
        self.on_demand.append([out['scan'], LaserScan, base + 'scan',
                               self._bind(self._on_scan, ns), SENSOR_QOS, None])
        self.on_demand.append([out['gps/fix'], NavSatFix, base + 'gps/fix',
                               self._bind(self._on_fix, ns), SENSOR_QOS, None])
        self.get_logger().info(f'live view: robot {ns}')

    def _reconcile(self) -> None:
        """Subscribe to an on-demand ROS topic while its channel has a client, not longer."""
        for entry in self.on_demand:
            channel, kind, topic, callback, qos, subscription = entry
            wanted = channel.has_sinks()
            if wanted and subscription is None:
                entry[5] = self.create_subscription(kind, topic, callback, qos)
            elif not wanted and subscription is not None:
                self.destroy_subscription(subscription)
                entry[5] = None

    @staticmethod
    def _bind(callback: Callable, *bound) -> Callable:
        return lambda msg: callback(msg, *bound)

    # --- callbacks: plain data into the team view, on-demand Foxglove conversions --------
    def _on_team_pose(self, msg: PoseWithCovarianceStamped, ns: str) -> None:
        self._seen(msg.header.stamp)
        p = msg.pose.pose
        self.team.set_pose(ns, p.position.x, p.position.y, checked_yaw(p))

    def _on_targets(self, msg: PoseArray, ns: str) -> None:
        self._seen(msg.header.stamp)
        points = [(p.position.x, p.position.y) for p in msg.poses]
        self.team.robot(ns).set_targets(points)
        channel = self.robots[ns]['team/targets']
        if channel.has_sinks():
            channel.log(ls.poses_in_frame(points, msg.header.frame_id or ls.MAP_FRAME,
                                          _nanoseconds(msg.header.stamp)))

    def _on_goal(self, msg: PoseStamped, ns: str) -> None:
        self._seen(msg.header.stamp)
        p = msg.pose
        self.team.robot(ns).set_goal(p.position.x, p.position.y)
        channel = self.robots[ns]['goal_pose']
        yaw = checked_yaw(p)
        if channel.has_sinks() and math.isfinite(yaw + p.position.x + p.position.y):
            channel.log(ls.pose_in_frame(p.position.x, p.position.y, yaw,
                                         msg.header.frame_id or ls.MAP_FRAME,
                                         _nanoseconds(msg.header.stamp)))

    def _on_grid(self, msg: OccupancyGrid, ns: str, name: str) -> None:
        channel = self.robots[ns][name]
        if not channel.has_sinks():
            return
        info, origin = msg.info, pose_2d(msg.info.origin)
        channel.log(ls.grid_message(info.width, info.height, info.resolution, origin,
                                    bytes(memoryview(msg.data).cast('B')),
                                    msg.header.frame_id or ls.MAP_FRAME,
                                    _nanoseconds(msg.header.stamp),
                                    field_name=name.split('/')[-1]))

    def _on_scan(self, msg: LaserScan, ns: str) -> None:
        frame = ls.robot_frame(ns, msg.header.frame_id)
        self.team.robot(ns).sensor_frames.add(frame)
        channel = self.robots[ns]['scan']
        if channel.has_sinks():
            channel.log(ls.laser_scan(msg.ranges, msg.angle_min, msg.angle_max, frame,
                                      _nanoseconds(msg.header.stamp), msg.intensities))

    def _on_tf(self, msg) -> None:
        for t in msg.transforms:
            v, r = t.transform.translation, t.transform.rotation
            self.team.set_transform(t.header.frame_id, t.child_frame_id, (v.x, v.y, v.z),
                                    (r.x, r.y, r.z, r.w), _nanoseconds(t.header.stamp))

    def _on_fix(self, msg: NavSatFix, ns: str) -> None:
        channel = self.robots[ns]['gps/fix']
        if channel.has_sinks():
            channel.log(ls.location_fix(msg.latitude, msg.longitude, msg.altitude,
                                        msg.position_covariance, msg.position_covariance_type,
                                        ls.robot_frame(ns, msg.header.frame_id or 'gps'),
                                        _nanoseconds(msg.header.stamp),
                                        self.team.robot(ns).color))

    def _on_sim_targets(self, msg: PoseArray) -> None:
        self._seen(msg.header.stamp)
        points = [(p.position.x, p.position.y) for p in msg.poses]
        self.team.set_true_targets(points)
        if self.sim_targets.has_sinks():
            self.sim_targets.log(ls.poses_in_frame(points, msg.header.frame_id or ls.MAP_FRAME,
                                                   _nanoseconds(msg.header.stamp)))

    def _on_sim_robots(self, msg: PoseArray) -> None:
        self.team.set_true_robots([(p.position.x, p.position.y, checked_yaw(p))
                                   for p in msg.poses])

    def _on_observation(self, msg: Float64) -> None:
        self.observation = float(msg.data)

    def _on_observed(self, msg: Int32) -> None:
        self.observed = int(msg.data)

    # --- the periodic picture ------------------------------------------------------------
    def _tick(self) -> None:
        self._reconcile()
        now = self._now_ns()
        self.server.broadcast_time(now)
        if self.scene.has_sinks():
            self.scene.log(ls.scene_update(self.team, now), log_time=now)
        if self.tf.has_sinks():
            self.tf.log(ls.frame_transforms(self.team, now), log_time=now)
        if self.observation_channel.has_sinks():
            self.observation_channel.log(
                ls.observation_record(self.team, now * 1e-9, self.observation, self.observed),
                log_time=now)


def parse_args(argv: Sequence[str]) -> argparse.Namespace:
    """Parse the live view's own options (ROS arguments already removed)."""
    parser = argparse.ArgumentParser(prog='live_view',
                                     description=__doc__.strip().splitlines()[0])
    parser.add_argument('--namespaces', nargs='*', default=None, metavar='NS',
                        help='robot namespaces (default: every one that broadcasts team/pose)')
    parser.add_argument('--host', default=DEFAULT_HOST,
                        help='address to bind (default 127.0.0.1; 0.0.0.0 = every interface)')
    parser.add_argument('--port', type=int, default=DEFAULT_PORT,
                        help='TCP port (default 8765; 0 = any free port)')
    parser.add_argument('--rate', type=float, default=5.0,
                        help='scene, transform and Observation updates per wall second')
    parser.add_argument('--bounds', type=float, nargs=4, default=[0.0, 0.0, 50.0, 50.0],
                        metavar=('XMIN', 'YMIN', 'XMAX', 'YMAX'),
                        help='world bounds to draw (map frame, m)')
    parser.add_argument('--sensing-range', type=float, default=8.0,
                        help='radius of the sensing disc drawn around each robot (m)')
    parser.add_argument('--time', choices=('node', 'stamps'), default='node',
                        help="the live view's clock: 'node' (its ROS clock; use_sim_time "
                        "applies) or 'stamps' (the newest stamp of the team's messages: sim "
                        'time without subscribing to /clock)')
    args = parser.parse_args(list(argv))
    if not 0.1 <= args.rate <= 50.0 or not 0 <= args.port <= 65535 or \
            not args.sensing_range >= 0.0:
        parser.error('need 0.1 <= --rate <= 50, 0 <= --port <= 65535, --sensing-range >= 0')
    return args


def main(argv: Optional[list[str]] = None) -> int:
    """Run the live view until SIGINT/SIGTERM."""
    argv = sys.argv if argv is None else ['live_view'] + list(argv)
    own = rclpy.utilities.remove_ros_args(argv)[1:]
    options = parse_args(own)
    try:
        import foxglove  # noqa: F401
    except ImportError:
        print('[FATAL] live_view needs the foxglove-sdk package: '
              'pip install -r requirements-ros.txt', file=sys.stderr)
        return 2
    stop = init(argv)
    try:
        node = LiveView(options)
    except RuntimeError as error:           # e.g. the port is taken
        print(f'[FATAL] live_view: cannot serve on {options.host}:{options.port}: {error}',
              file=sys.stderr, flush=True)
        teardown([])
        return 1
    node.server_host = options.host
    print(f'live_view: serving on {node.url} (Foxglove: Open connection -> Foxglove '
          'WebSocket)', flush=True)
    try:
        spin_nodes([node], stop)
    finally:
        node.close()
    return finish(0, argv, stop)


if __name__ == '__main__':
    sys.exit(main())
