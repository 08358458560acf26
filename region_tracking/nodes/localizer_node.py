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
The `localizer` node: GPS + IMU (+ wheel odometry) fused by the EKF of core/ekf.py.

Subscribes (SENSOR_QOS) to `gps/fix` (sensor_msgs/NavSatFix), `imu/data` (sensor_msgs/Imu)
and, when `use_odom`, `odom` (nav_msgs/Odometry: its twist.twist.linear.x is the speed).
Publishes `odometry/filtered` (nav_msgs/Odometry, frame `map`, child `base_frame`; pose
covariance of x, y, yaw and twist covariance of v, yaw rate filled in) at `publish_rate`,
predicted to the publishing time, on RELIABLE_QOS (which best-effort subscribers accept too).
With it, TF per REP 105 on /tf: map -> odom (the odom frame named by the newest `odom`
message) while wheel odometry is fresh, else map -> base_link. Frame names come from
map_frame, odom_frame and base_frame (core/frames.py: `robot1/base_link` in /robot1).

Message conventions: a NavSatFix with status NO_FIX is dropped; position_covariance_type
decides which covariance is used (UNKNOWN: `gps_default_stddev`); a NaN altitude is allowed.
An Imu covariance whose element 0 is -1 means that field is absent; all zeros means unknown
(then `imu_yaw_stddev` / `imu_yaw_rate_stddev`). The map frame is ENU at `datum` (when
`use_fixed_datum`; a team must share it) or at the first good fix. A zero stamp means "now";
stamps more than `max_future` s ahead of the clock are dropped. Nothing is published before
the first fix, nor when no sensor has spoken for `sensor_timeout` s.
"""

from __future__ import annotations

import math
import sys
import time
from typing import Optional

from nav_msgs.msg import Odometry
import numpy as np
from region_tracking.core import ekf as core
from region_tracking.core.ekf import (EkfConfig, gps_covariance, GpsMeasurement, imu_variance,
                                      imu_yaw, ImuMeasurement, SpeedMeasurement, UnicycleEkf)
from region_tracking.core.frames import FrameConfig, Frames
from region_tracking.core.geodesy import Datum, enu_from_geodetic
from region_tracking.core.geometry import parent_of_odometry, Pose2D, yaw_from_quaternion
from region_tracking.core.node_configs import LocalizerConfig
from region_tracking.ros import convert
from region_tracking.ros.guarded_node import GuardedNode
from region_tracking.ros.parameters import (add_combination_check, config_from, declare_parameters,
                                            param_specs, ParameterError, validate_config)
from region_tracking.ros.qos import RELIABLE_QOS, SENSOR_QOS
from region_tracking.ros.tf import TfBroadcaster, transform as tf_transform
from region_tracking.ros.throttle import ThrottledWarnings
from region_tracking.runtime.spin import run_node
from sensor_msgs.msg import Imu, NavSatFix, NavSatStatus

#: How long the first GPS fix waits for an IMU heading before the filter starts without, s.
IMU_START_WAIT = 2.0
#: Variance put on the states a planar filter does not estimate (z, roll, pitch, vy, ...).
PLANAR_VARIANCE = 1e-6
#: Repeats of one kind of warning are logged at most this often, s (steady time).
WARN_PERIOD = 5.0


#: The parameters (declared once: region_tracking.core.node_configs and core/frames.py).
PARAMS = param_specs(LocalizerConfig, FrameConfig)


class LocalizerNode(GuardedNode):
    """EKF localizer of one robot: gps/fix, imu/data, odom -> odometry/filtered."""

    def __init__(self, **kwargs):
        super().__init__('localizer', **kwargs)
        self._warn = ThrottledWarnings(self.get_logger(), WARN_PERIOD)
        self.params = declare_parameters(self, PARAMS, on_change=self._on_params)
        add_combination_check(self, self.params, validate_config(LocalizerConfig))
        add_combination_check(self, self.params, validate_config(FrameConfig))
        self.frames = Frames.of(config_from(FrameConfig, self.params), self.get_namespace())
        # REP 105: map -> odom when wheel odometry (odom -> base_link) is fused, else
        # map -> base_link; _odom_pose is the newest base pose in odom
        self._tf = TfBroadcaster(self)
        self._odom_pose: Optional[tuple] = None
        #: the filter starts from the IMU's heading: fixes wait for one (_await_imu_heading)
        self._imu_heading_seen = False
        self._first_fix_wall: Optional[float] = None
        self.ekf = UnicycleEkf(self._ekf_config())
        self.datum: Optional[Datum] = None
        if self.params['use_fixed_datum']:
            self.datum = Datum(*[float(v) for v in self.params['datum']])
        self._pub = self.create_publisher(Odometry, 'odometry/filtered', RELIABLE_QOS)
        self.create_subscription(NavSatFix, 'gps/fix', self._on_fix, SENSOR_QOS)
        self.create_subscription(Imu, 'imu/data', self._on_imu, SENSOR_QOS)
        if self.params['use_odom']:
            self.create_subscription(Odometry, 'odom', self._on_odom, SENSOR_QOS)
        self._timer = self.create_timer(1.0 / self.params['publish_rate'], self._publish)
        where = (f'datum {self.datum}' if self.datum else 'the first good fix')
        self.get_logger().info(f'localizer up: map frame ENU at {where}, publishing '
                               f'odometry/filtered at {self.params["publish_rate"]} Hz')

    # ------------------------------------------------------------------ parameters
    def _ekf_config(self) -> EkfConfig:
        try:
            return EkfConfig(**LocalizerConfig.ekf_values(self.params))
        except ValueError as error:
            raise ParameterError(str(error)) from error

    def _on_params(self, changed: dict) -> None:
        if any(name in LocalizerConfig.EKF_FIELDS for name in changed):
            self.ekf.configure(**LocalizerConfig.ekf_values(changed))
        if 'publish_rate' in changed:
            self._timer.cancel()
            self.destroy_timer(self._timer)
            self._timer = self.create_timer(1.0 / changed['publish_rate'], self._publish)

    # ------------------------------------------------------------------ helpers
    def _stamp(self, header, what: str) -> Optional[float]:
        """Return the message time in s (a zero stamp is now), or None if in the future."""
        now = convert.clock_seconds(self.get_clock())
        if convert.is_zero(header.stamp):
            return now
        t = convert.seconds(header.stamp)
        if now > 0.0 and t > now + self.params['max_future']:
            self._warn(f'{what} stamped {t - now:.2f} s in the future: dropped')
            return None
        return t

    def _predates_filter(self, measurement) -> bool:
        """Return True for a backlog message older than the fix that started the filter."""
        started = self.ekf.started_at
        return started is not None and measurement.t < started

    def _fuse(self, measurement, what: str) -> str:
        outcome = self.ekf.process(measurement)
        if outcome == core.REJECTED:
            sensor = core.sensor_of(measurement)
            total = sum(self.ekf.sensor_counts.get(sensor, {}).values())
            self._warn(f'{what}: outside the Mahalanobis gate (outlier?), rejected '
                       f'({self.ekf.rejected(sensor)} of {total} {sensor} measurements so far)')
        elif outcome == core.RESET and isinstance(measurement, GpsMeasurement):
            self.get_logger().warning(f'{what}: GPS disagreed for '
                                      f'{self.params["gps_reset_timeout"]} s: re-centred on GPS')
        elif outcome == core.RESET:
            self.get_logger().warning(f'{what}: IMU yaw disagreed for '
                                      f'{self.params["imu_reset_timeout"]} s: heading set to it')
        elif outcome == core.TOO_OLD and not self._predates_filter(measurement):
            self._warn(f'{what} older than the {self.params["max_lag"]} s replay window: '
                       'dropped')
        elif outcome == core.INVALID:
            self._warn(f'{what} with non-finite or out-of-range values: dropped')
        elif outcome == core.RESTARTED:
            self.get_logger().warning(f'{what} after a gap over {self.params["max_gap"]} s: '
                                      'filter restarted, waiting for a GPS fix')
        elif outcome == core.DIVERGED:
            self._warn(f'{what} would have made the state non-finite: undone')
        elif outcome == core.INITIALIZED:
            x = self.ekf.x
            self.get_logger().info(f'filter started at ({x[0]:.2f}, {x[1]:.2f}) m, '
                                   f'yaw {x[2]:.2f} rad')
        return outcome

    # ------------------------------------------------------------------ callbacks
    def _on_fix(self, msg: NavSatFix) -> None:
        try:
            if msg.status.status <= NavSatStatus.STATUS_NO_FIX:
                self._warn('gps/fix: status NO_FIX: dropped')
                return
            lat, lon, alt = msg.latitude, msg.longitude, msg.altitude
            if not (math.isfinite(lat) and math.isfinite(lon) and -90.0 <= lat <= 90.0
                    and -180.0 <= lon <= 180.0):
                self._warn(f'gps/fix: bad latitude/longitude ({lat}, {lon}): dropped')
                return
            t = self._stamp(msg.header, 'gps/fix')
            if t is None or self._await_imu_heading():
                return
            if self.datum is None:
                self.datum = Datum(lat, lon, alt if math.isfinite(alt) else 0.0)
                self.get_logger().info(f'map frame datum set from the first fix: {self.datum}')
            east, north, _ = enu_from_geodetic(self.datum, lat, lon, alt)
            cov = gps_covariance(msg.position_covariance_type, msg.position_covariance,
                                 self.params['gps_default_stddev'])
            self._fuse(GpsMeasurement(t, east, north, cov), 'gps/fix')
        except Exception as error:  # noqa: B902 - a callback must never die on input
            self._warn(f'gps/fix: could not use the message ({error!r}): dropped')

    def _await_imu_heading(self) -> bool:
        """
        Return True to hold back the fix that would start the filter before any IMU heading.

        Started without one the filter would take yaw 0 (initial_yaw) and then gate the IMU's
        true heading out; GPS usually matches before the IMU at start-up. Held back for at
        most IMU_START_WAIT s of steady time (then initial_yaw it is).
        """
        if self.ekf.initialized or self._imu_heading_seen or \
                not self.params['use_imu_orientation']:
            return False
        now = time.monotonic()
        if self._first_fix_wall is None:
            self._first_fix_wall = now
            self.get_logger().info('first GPS fix: waiting for an IMU heading to start from')
        return now - self._first_fix_wall < IMU_START_WAIT

    def _on_imu(self, msg: Imu) -> None:
        try:
            yaw = yaw_var = rate = rate_var = None
            if self.params['use_imu_orientation']:
                yaw_var = imu_variance(msg.orientation_covariance, self.params['imu_yaw_stddev'])
            if yaw_var is not None:
                q = msg.orientation
                yaw = imu_yaw((q.x, q.y, q.z, q.w), self.params['yaw_offset'],
                              self.params['magnetic_declination'])
                if yaw is None:
                    self._warn('imu/data: orientation is not a unit quaternion: dropped')
                    return
            if self.params['use_imu_yaw_rate']:
                rate_var = imu_variance(msg.angular_velocity_covariance,
                                        self.params['imu_yaw_rate_stddev'])
            if rate_var is not None:
                rate = msg.angular_velocity.z
            if yaw is None and rate is None:
                return
            t = self._stamp(msg.header, 'imu/data')
            if t is None:
                return
            self._fuse(ImuMeasurement(t, yaw, yaw_var or 1.0, rate, rate_var or 1.0),
                       'imu/data')
            self._imu_heading_seen = self._imu_heading_seen or yaw is not None
        except Exception as error:  # noqa: B902 - a callback must never die on input
            self._warn(f'imu/data: could not use the message ({error!r}): dropped')

    def _on_odom(self, msg: Odometry) -> None:
        try:
            variance = msg.twist.covariance[0]
            if not (math.isfinite(variance) and variance > 0.0):
                variance = self.params['odom_speed_stddev'] ** 2
            t = self._stamp(msg.header, 'odom')
            if t is None:
                return
            self._fuse(SpeedMeasurement(t, msg.twist.twist.linear.x, variance), 'odom')
            q = msg.pose.pose.orientation
            self._odom_pose = (t, msg.header.frame_id or self.frames.odom, Pose2D(
                msg.pose.pose.position.x, msg.pose.pose.position.y,
                yaw_from_quaternion(q.x, q.y, q.z, q.w)))
        except Exception as error:  # noqa: B902 - a callback must never die on input
            self._warn(f'odom: could not use the message ({error!r}): dropped')

    # ------------------------------------------------------------------ output
    def _publish(self) -> None:
        now = self.get_clock().now()
        now_s = now.nanoseconds * 1e-9
        if now.nanoseconds == 0 or not self.ekf.initialized:
            self._warn('waiting for a GPS fix', level='info')
            return
        if now_s < self.ekf.t - max(5.0, 2.0 * self.params['max_lag']):
            self.get_logger().warning(f'the clock jumped back ({now_s:.2f} s < filter time '
                                      f'{self.ekf.t:.2f} s): filter restarted')
            self.ekf.reset()
            return
        if now_s - self.ekf.t > self.params['sensor_timeout']:
            self._warn(f'no sensor data for {now_s - self.ekf.t:.1f} s (by the stamps of the '
                       'newest measurement: check sensor clocks if data is flowing): not '
                       'publishing odometry/filtered')
            return
        x, P = self.ekf.predicted(now_s)
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(P))):
            self._warn('state is not finite: not publishing')
            return
        stamp = now.to_msg()
        self._pub.publish(self.to_odometry(x, P, stamp))
        if self._tf.enabled:
            self._tf.send([self._map_transform(x, now_s, stamp)])

    def _map_transform(self, x: np.ndarray, now_s: float, stamp):
        """Return map -> odom (with fresh wheel odometry) or map -> base_link."""
        base = Pose2D(float(x[core.X]), float(x[core.Y]), float(x[core.YAW]))
        odom = self._odom_pose
        if odom is not None and now_s - odom[0] <= self.params['sensor_timeout']:
            return tf_transform(self.frames.world, odom[1], stamp,
                                parent_of_odometry(base, odom[2]))
        return tf_transform(self.frames.world, self.frames.base, stamp, base)

    def to_odometry(self, x: np.ndarray, P: np.ndarray, stamp) -> Odometry:  # noqa: N803
        """
        Return the Odometry (frame map, child base_frame) of a state and covariance.

        A new message each time: the nodes of the same process that read it get this object
        (runtime/same_process.py), and may keep it.
        """
        msg = Odometry()
        msg.header.stamp = stamp
        msg.header.frame_id = self.frames.world
        msg.child_frame_id = self.frames.base
        convert.set_pose(msg.pose.pose, x[core.X], x[core.Y], x[core.YAW])
        msg.pose.covariance = convert.covariance_from(
            P, [core.X, core.Y, None, None, None, core.YAW], PLANAR_VARIANCE)
        msg.twist.twist.linear.x = float(x[core.V])
        msg.twist.twist.angular.z = float(x[core.W])
        msg.twist.covariance = convert.covariance_from(
            P, [core.V, None, None, None, None, core.W], PLANAR_VARIANCE)
        return msg


def main(args=None):
    """Run the localizer node."""
    return run_node(LocalizerNode, args)


if __name__ == '__main__':
    sys.exit(main())
