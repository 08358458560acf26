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
The `tracker_adapter` node: what this robot tells its team, in the map frame.

Subscribes to `odometry/filtered` (nav_msgs/Odometry, frame `map`) and `detections`
(geometry_msgs/PoseArray from any external tracker, SENSOR_QOS). Detections in frame `map`
are already global; any other frame is robot-relative (the sensor sits at `sensor_offset` on
the robot) and is transformed with the robot's pose at the detection's stamp, interpolated
in a `history_duration` s pose history (older detections are dropped with a warning).
Non-finite targets and targets outside `bounds` are dropped; at most `max_targets` (the
nearest to the robot) are kept. Each message is the tracker's whole current set.

Publishes on every accepted detections message, and at `broadcast_rate` while none arrives
(RELIABLE_QOS, frame `map`, stamped now): `team/pose`
(geometry_msgs/PoseWithCovarianceStamped, from the latest odometry/filtered, only while it
is younger than `pose_timeout`) and `team/targets` (geometry_msgs/PoseArray; empty when the
latest set is older than `detection_timeout` or there is none, so teammates know).
"""

from __future__ import annotations

import math
import sys
from typing import Optional

from geometry_msgs.msg import PoseArray, PoseWithCovarianceStamped
from nav_msgs.msg import Odometry
import numpy as np

from region_tracking.core import pose_history as ph
from region_tracking.core.detections import detections_to_targets, TargetSet
from region_tracking.core.frames import FrameConfig
from region_tracking.core.geometry import Pose2D
from region_tracking.core.node_configs import TrackerAdapterConfig
from region_tracking.core.pose_history import PoseHistory
from region_tracking.ros import convert
from region_tracking.ros.guarded_node import GuardedNode
from region_tracking.ros.parameters import (add_combination_check, declare_parameters, param_specs,
                                            validate_config)
from region_tracking.ros.qos import RELIABLE_QOS, SENSOR_QOS
from region_tracking.ros.throttle import ThrottledWarnings
from region_tracking.runtime.spin import run_node

#: Repeats of one kind of warning are logged at most this often, s (steady time).
WARN_PERIOD = 5.0


#: The parameters (declared once in region_tracking.core.node_configs).
PARAMS = param_specs(TrackerAdapterConfig, FrameConfig)


class TrackerAdapterNode(GuardedNode):
    """Bridge of one robot's tracker to the team: team/pose and team/targets in map."""

    def __init__(self, **kwargs):
        super().__init__('tracker_adapter', **kwargs)
        self._warn = ThrottledWarnings(self.get_logger(), WARN_PERIOD)
        self.params = declare_parameters(self, PARAMS, on_change=self._on_params)
        self.frame = self.params['map_frame']
        add_combination_check(self, self.params, validate_config(TrackerAdapterConfig))
        self.history = PoseHistory(self.params['history_duration'],
                                   self.params['max_pose_extrapolation'])
        self.targets = TargetSet(self.params['detection_timeout'])
        self._odometry: Optional[Odometry] = None
        self._odometry_t = -math.inf
        self._pub_pose = self.create_publisher(PoseWithCovarianceStamped, 'team/pose',
                                               RELIABLE_QOS)
        self._pub_targets = self.create_publisher(PoseArray, 'team/targets', RELIABLE_QOS)
        self.create_subscription(Odometry, 'odometry/filtered', self._on_odometry, SENSOR_QOS)
        self.create_subscription(PoseArray, 'detections', self._on_detections, SENSOR_QOS)
        self._timer = self.create_timer(1.0 / self.params['broadcast_rate'], self._broadcast)
        self.get_logger().info(f'tracker_adapter up: broadcasting at '
                               f'{self.params["broadcast_rate"]} Hz')

    def _on_params(self, changed: dict) -> None:
        if 'history_duration' in changed:
            self.history.duration = float(changed['history_duration'])
        if 'max_pose_extrapolation' in changed:
            self.history.max_extrapolation = float(changed['max_pose_extrapolation'])
        if 'detection_timeout' in changed:
            self.targets.timeout = float(changed['detection_timeout'])
        if 'broadcast_rate' in changed:
            self._timer.cancel()
            self.destroy_timer(self._timer)
            self._timer = self.create_timer(1.0 / changed['broadcast_rate'], self._broadcast)

    def _now(self) -> float:
        return convert.clock_seconds(self.get_clock())

    def _stamp(self, header) -> float:
        return convert.stamp_or_now(header.stamp, self._now())

    # ------------------------------------------------------------------ callbacks
    def _on_odometry(self, msg: Odometry) -> None:
        try:
            if msg.header.frame_id != self.frame:
                self._warn(f'odometry/filtered in frame {msg.header.frame_id!r}, not '
                           f'{self.frame!r}: dropped')
                return
            p = msg.pose.pose.position
            yaw = convert.checked_yaw(msg.pose.pose)
            pose = Pose2D(p.x, p.y, yaw)
            covariance = np.asarray(msg.pose.covariance, dtype=float)
            if not pose.is_finite() or not np.all(np.isfinite(covariance)):
                self._warn('odometry/filtered with non-finite pose or covariance: dropped')
                return
            t = self._stamp(msg.header)
            latest = self.history.latest
            if latest is not None and t < latest[0] - self.history.duration:
                self.get_logger().warning('odometry/filtered went back in time: pose history '
                                          'cleared')
                self.history.clear()
                self.targets.clear()
                self._odometry_t = -math.inf
            self.history.add(t, pose)
            if t >= self._odometry_t:
                self._odometry, self._odometry_t = msg, t
        except Exception as error:  # noqa: B902 - a callback must never die on input
            self._warn(f'odometry/filtered: could not use the message ({error!r}): dropped')

    def _on_detections(self, msg: PoseArray) -> None:
        try:
            t = self._stamp(msg.header)
            robot = None
            if msg.header.frame_id != self.frame:
                robot, reason = self.history.lookup(t)
                if robot is None:
                    self._warn(self._lookup_failure(reason, t, msg.header.frame_id))
                    return
            points = np.array([[p.position.x, p.position.y, convert.checked_yaw(p)]
                               for p in msg.poses],
                              dtype=float).reshape(-1, 3)
            latest = self.history.latest
            reference = None if latest is None else (latest[1].x, latest[1].y)
            offset = Pose2D(*[float(v) for v in self.params['sensor_offset']])
            result = detections_to_targets(points, robot, self.params['bounds'],
                                           self.params['max_targets'], offset, reference)
            if result.non_finite or result.out_of_bounds:
                self._warn(f'detections: dropped {result.non_finite} non-finite and '
                           f'{result.out_of_bounds} out-of-bounds targets')
            if result.over_cap:
                self._warn(f'detections: {result.over_cap} targets over max_targets dropped')
            if not self.targets.update(t, result.targets):
                self._warn('detections older than the current set: dropped')
                return
        except Exception as error:  # noqa: B902 - a callback must never die on input
            self._warn(f'detections: could not use the message ({error!r}): dropped')
            return
        # The team hears of a new set at once; the timer (broadcast_rate) covers the silences.
        self._broadcast()
        self._timer.reset()

    def _lookup_failure(self, reason: str, t: float, frame: str) -> str:
        if reason == ph.EMPTY:
            return f'detections in frame {frame!r} but no robot pose yet: dropped'
        latest = self.history.latest
        age = (latest[0] - t) if latest else math.nan
        if reason == ph.TOO_OLD and age <= self.history.duration:
            # within the history's duration, but it holds less so far (just started)
            return (f'detections {age:.2f} s older than the newest pose, before the oldest '
                    f'pose kept ({self.history.span:.2f} s of pose history so far, up to '
                    f'{self.history.duration} s): dropped')
        if reason == ph.TOO_OLD:
            return (f'detections {age:.2f} s older than the newest pose, beyond the '
                    f'{self.history.duration} s pose history: dropped')
        return (f'detections {-age:.2f} s newer than the newest pose (max '
                f'{self.history.max_extrapolation} s): dropped')

    # ------------------------------------------------------------------ output
    def _broadcast(self) -> None:
        now = self.get_clock().now()
        if now.nanoseconds == 0:
            return
        now_s = now.nanoseconds * 1e-9
        stamp = now.to_msg()
        odometry = self._odometry
        if odometry is not None and now_s - self._odometry_t <= self.params['pose_timeout']:
            msg = PoseWithCovarianceStamped()
            msg.header.stamp = stamp
            msg.header.frame_id = self.frame
            msg.pose.pose = odometry.pose.pose
            msg.pose.covariance = odometry.pose.covariance
            self._pub_pose.publish(msg)
        elif odometry is not None:
            self._warn(f'odometry/filtered is {now_s - self._odometry_t:.1f} s old: '
                       'team/pose not broadcast')
        targets = PoseArray()
        targets.header.stamp = stamp
        targets.header.frame_id = self.frame
        for x, y, yaw in self.targets.current(now_s):
            targets.poses.append(convert.pose_msg(x, y, yaw))
        self._pub_targets.publish(targets)


def main(args=None):
    """Run the tracker_adapter node."""
    return run_node(TrackerAdapterNode, args)


if __name__ == '__main__':
    sys.exit(main())
