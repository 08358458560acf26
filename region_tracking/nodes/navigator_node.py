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
navigator: VFH+ point-to-point navigation, goal_pose + odometry/filtered + scan -> cmd_vel.

Subscribes ``goal_pose`` (geometry_msgs/PoseStamped, frame map, reliable),
``odometry/filtered`` (nav_msgs/Odometry, frame map) and ``scan`` (sensor_msgs/LaserScan,
sensor QoS, a robot frame; mounted at laser_x, laser_y, laser_yaw on the robot, no tf).
Publishes ``cmd_vel`` (geometry_msgs/Twist, or TwistStamped with ``use_stamped``, reliable)
at ``control_rate`` and ``navigator/status`` (std_msgs/String: idle, driving, blocked,
reached, stuck, stale; transient local) on every change and once a second.

Zero velocity without a goal, with a pose or scan older than its timeout, at the goal and
when stuck. A new goal replaces the old one. Bad input (NaN, wrong frame, malformed scan) is
dropped with a throttled warning. The algorithm is region_tracking.core.vfh; every VfhParams
field is a parameter of the same name.
"""

from __future__ import annotations

import dataclasses
import math
import sys
from typing import Optional

from geometry_msgs.msg import PoseStamped, Twist, TwistStamped
from nav_msgs.msg import Odometry
import numpy as np
from region_tracking.core.frames import FrameConfig, Frames
from region_tracking.core.geometry import compose, Pose2D
from region_tracking.core.node_configs import NavigatorNodeConfig
from region_tracking.core.vfh import VfhParams, VfhPlus
from region_tracking.ros import convert
from region_tracking.ros.guarded_node import GuardedNode
from region_tracking.ros.parameters import (add_combination_check, config_from, declare_parameters,
                                            param_specs, ParameterError, validate_config)
from region_tracking.ros.qos import LATCHED_QOS, RELIABLE_QOS, SENSOR_QOS
from region_tracking.ros.throttle import ThrottledWarnings
from region_tracking.runtime.spin import run_node
from sensor_msgs.msg import LaserScan
from std_msgs.msg import String

STALE = 'stale'
#: navigator/status is re-sent at least this often (s), besides on every change.
STATUS_PERIOD = 1.0
#: Scans with more beams than this are refused as garbage.
MAX_BEAMS = 20000
_THROTTLE = 5.0


#: The parameters: the node's own, then VFH+'s (one per VfhParams field).
PARAMS = param_specs(NavigatorNodeConfig, VfhParams, FrameConfig)
VFH_NAMES = [f.name for f in dataclasses.fields(VfhParams)]


class NavigatorNode(GuardedNode):
    """The navigator: thin plumbing around :class:`region_tracking.core.vfh.VfhPlus`."""

    def __init__(self, **kwargs) -> None:
        """Declare parameters, build VFH+, open topics, start the control timer."""
        super().__init__('navigator', **kwargs)
        self._warn = ThrottledWarnings(self.get_logger(), _THROTTLE)
        self.params = declare_parameters(self, PARAMS, on_change=self._on_params)
        try:
            vfh_params = self._vfh_params(self.params)
        except ValueError as error:
            raise ParameterError(f'VFH+ parameters are inconsistent: {error}') from error
        add_combination_check(self, self.params, self._vfh_params)
        add_combination_check(self, self.params, validate_config(FrameConfig))
        self.frames = Frames.of(config_from(FrameConfig, self.params), self.get_namespace())
        self.vfh = VfhPlus(vfh_params)
        self._pose: Optional[Pose2D] = None
        self._speed = 0.0
        self._pose_time: Optional[float] = None
        self._scan_time: Optional[float] = None
        self._last_linear = 0.0
        self._status = ''
        stamped = bool(self.params['use_stamped'])
        self._cmd_type = TwistStamped if stamped else Twist
        self._cmd_pub = self.create_publisher(self._cmd_type, 'cmd_vel', RELIABLE_QOS)
        self._status_pub = self.create_publisher(String, 'navigator/status', LATCHED_QOS)
        self._status_time = -math.inf
        self.create_subscription(PoseStamped, 'goal_pose', self._on_goal, RELIABLE_QOS)
        self.create_subscription(Odometry, 'odometry/filtered', self._on_odom, SENSOR_QOS)
        self.create_subscription(LaserScan, 'scan', self._on_scan, SENSOR_QOS)
        self.create_timer(1.0 / self.params['control_rate'], self._on_timer)
        self.get_logger().info(
            f"navigator: VFH+ at {self.params['control_rate']:g} Hz, "
            f"{'TwistStamped' if stamped else 'Twist'} on cmd_vel")

    # -- parameters -----------------------------------------------------------------------

    @staticmethod
    def _vfh_params(values: dict) -> VfhParams:
        """Build VfhParams from parameter values (raises ValueError when inconsistent)."""
        return VfhParams(**{name: values[name] for name in VFH_NAMES})

    def _on_params(self, changed: dict) -> None:
        if any(name in VFH_NAMES for name in changed):
            self.vfh.set_params(self._vfh_params(self.params))

    # -- inputs ---------------------------------------------------------------------------

    def _now(self) -> float:
        return convert.clock_seconds(self.get_clock())

    def _on_goal(self, msg: PoseStamped) -> None:
        frame = self.frames.world
        if msg.header.frame_id != frame:
            self._warn(f"goal_pose in frame '{msg.header.frame_id}', expected '{frame}': "
                       'dropped')
            return
        x, y = msg.pose.position.x, msg.pose.position.y
        old = self.vfh.goal
        if not self.vfh.set_goal(x, y, self._now()):
            self._warn(f'goal_pose ({x}, {y}) is not finite: dropped')
            return
        refresh = old is not None and \
            math.hypot(x - old[0], y - old[1]) <= self.vfh.params.goal_refresh_distance
        log = self.get_logger().debug if refresh else self.get_logger().info
        log(f'new goal ({x:.2f}, {y:.2f})')

    def _on_odom(self, msg: Odometry) -> None:
        frame = self.frames.world
        if msg.header.frame_id != frame:
            self._warn(f"odometry/filtered in frame '{msg.header.frame_id}', expected "
                       f"'{frame}': dropped")
            return
        q = msg.pose.pose.orientation
        norm = math.sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w)
        if not (math.isfinite(norm) and norm > 1e-6):
            self._warn('odometry/filtered orientation is not a valid quaternion: dropped')
            return
        pose = convert.pose_2d(msg.pose.pose)
        if not pose.is_finite():
            self._warn('odometry/filtered pose is not finite: dropped')
            return
        speed = msg.twist.twist.linear.x
        self._pose = pose
        self._speed = speed if math.isfinite(speed) else self._last_linear
        self._pose_time = self._now()

    def _on_scan(self, msg: LaserScan) -> None:
        frame = msg.header.frame_id
        wanted = self.params['scan_frame']
        world = self.frames.world
        if (wanted and frame != wanted) or (not wanted and (
                frame.split('/')[-1] in (world, 'odom') or frame == '')):
            self._warn(f"scan in frame '{frame}' is not a robot frame"
                       f"{' ' + repr(wanted) if wanted else ''}: dropped")
            return
        n = len(msg.ranges)
        numbers = (msg.angle_min, msg.angle_increment, msg.range_min, msg.range_max)
        if n == 0 or n > MAX_BEAMS or not all(math.isfinite(v) for v in numbers) \
                or msg.range_min < 0.0 \
                or msg.range_max <= msg.range_min or (n > 1 and msg.angle_increment == 0.0) \
                or abs(msg.angle_increment) * (n - 1) > 2.0 * math.pi + 1e-3:
            self._warn('malformed scan (angles or range limits): dropped')
            return
        if self._pose is None or not self._fresh(self._pose_time, 'pose_timeout'):
            self._warn('scan before a fresh odometry/filtered pose: dropped')
            return
        angles = msg.angle_min + msg.angle_increment * np.arange(n)
        ranges = np.asarray(msg.ranges, dtype=float)
        mount = Pose2D(self.params['laser_x'], self.params['laser_y'], self.params['laser_yaw'])
        sensor = compose(self._pose, mount)
        if self.vfh.add_scan(sensor, angles, ranges, msg.range_min, msg.range_max):
            self._scan_time = self._now()

    # -- output ---------------------------------------------------------------------------

    def _fresh(self, stamp: Optional[float], timeout: str) -> bool:
        return stamp is not None and self._now() - stamp <= self.params[timeout]

    def _on_timer(self) -> None:
        linear, angular = 0.0, 0.0
        if self.vfh.goal is None:
            status = self.vfh.status
        elif self._pose is None or not self._fresh(self._pose_time, 'pose_timeout'):
            status = STALE
            self._warn('no fresh odometry/filtered pose: zero velocity')
        elif not self._fresh(self._scan_time, 'scan_timeout'):
            status = STALE
            self._warn('no fresh scan: zero velocity')
        else:
            if self._status == STALE:
                self.vfh.restart_stuck_timer(self._now())
            cmd = self.vfh.compute(self._pose, self._speed, self._now())
            status = cmd.status
            if math.isfinite(cmd.linear) and math.isfinite(cmd.angular):
                linear, angular = cmd.linear, cmd.angular
            if status == 'reached' and self._status != status:
                self.get_logger().info(f'goal reached ({cmd.goal_distance:.2f} m off)')
            elif status == 'stuck' and self._status != status:
                self.get_logger().warning('stuck: no progress towards the goal, stopped')
        self._publish(linear, angular)
        self._last_linear = linear
        now = self._now()
        if status != self._status or now - self._status_time >= STATUS_PERIOD:
            self._status = status
            self._status_time = now
            self._status_pub.publish(String(data=status))

    def _publish(self, linear: float, angular: float) -> None:
        twist = Twist()
        twist.linear.x = float(linear)
        twist.angular.z = float(angular)
        if self._cmd_type is Twist:
            self._cmd_pub.publish(twist)
            return
        msg = TwistStamped()
        msg.header.stamp = self.get_clock().now().to_msg()
        msg.header.frame_id = self.frames.base
        msg.twist = twist
        self._cmd_pub.publish(msg)


def main(args=None):
    """Run the navigator node."""
    return run_node(NavigatorNode, args)


if __name__ == '__main__':
    sys.exit(main())
