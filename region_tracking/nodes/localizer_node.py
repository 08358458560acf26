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
from typing import Optional

from nav_msgs.msg import Odometry
import numpy as np
from rclpy.node import Node
from rclpy.time import Time
from region_tracking.core import ekf as core
from region_tracking.core.ekf import (EkfConfig, gps_covariance, GpsMeasurement, imu_variance,
                                      imu_yaw, ImuMeasurement, SpeedMeasurement, UnicycleEkf)
from region_tracking.core.geodesy import Datum, enu_from_geodetic
from region_tracking.core.geometry import quaternion_from_yaw
from region_tracking.nodes.common import (boolean, declare_parameters, float_list, in_range,
                                          non_negative, Param, ParameterError, positive,
                                          RELIABLE_QOS, run_node, SENSOR_QOS, ThrottledWarnings)
from sensor_msgs.msg import Imu, NavSatFix, NavSatStatus

MAP_FRAME = 'map'
#: Variance put on the states a planar filter does not estimate (z, roll, pitch, vy, ...).
PLANAR_VARIANCE = 1e-6
#: Repeats of one kind of warning are logged at most this often, s (steady time).
WARN_PERIOD = 5.0


def _datum(value) -> Optional[str]:
    reason = float_list(3)(value)
    if reason:
        return reason
    try:
        Datum(*[float(v) for v in value])
    except ValueError as error:
        return str(error)
    return None


def _antenna(value) -> Optional[str]:
    reason = float_list(2)(value)
    if reason is None and any(abs(float(v)) > 10.0 for v in value):
        reason = f'must be within 10 m of base_link, got {value!r}'
    return reason


def _frame(value) -> Optional[str]:
    if not isinstance(value, str) or not value.strip() or value == MAP_FRAME:
        return f'must be a non-empty frame name other than {MAP_FRAME!r}, got {value!r}'
    return None


_D = EkfConfig()
PARAMS = [
    Param('publish_rate', 20.0, 'Rate of odometry/filtered, Hz.', in_range(0.1, 1000.0)),
    Param('base_frame', 'base_link', 'child_frame_id of odometry/filtered.', _frame),
    Param('use_fixed_datum', True,
          'true: the map frame is ENU at `datum` (a team must share one datum); false: at '
          'the first good GPS fix.', boolean, read_only=True),
    Param('datum', [34.0205, -118.2856, 0.0],
          'Map-frame origin [latitude deg, longitude deg, ellipsoid altitude m], WGS84 '
          '(default: gps_datum of the sim world).', _datum, read_only=True),
    Param('gps_default_stddev', 1.0,
          'GPS position stddev (m) when the fix says COVARIANCE_TYPE_UNKNOWN.', positive),
    Param('gps_antenna', [0.0, 0.0],
          'Position [x forward, y left] (m) of the GPS antenna on base_link.',
          _antenna),
    Param('gps_gate', _D.gps_gate,
          'Chi-square threshold on the squared Mahalanobis distance of a GPS innovation '
          '(2 dof; 13.8 = 99.9 %); fixes beyond it are rejected as outliers; 0 = no gate.',
          non_negative),
    Param('gps_reset_timeout', _D.gps_reset_timeout,
          'After this many seconds of nothing but rejected fixes the filter re-centres on GPS.',
          positive),
    Param('use_imu_orientation', True, 'Use the IMU orientation (yaw).', boolean),
    Param('imu_yaw_gate', _D.imu_yaw_gate,
          'Chi-square threshold (1 dof; 10.8 = 99.9 %) on an IMU yaw innovation (magnetic '
          'disturbances); 0 = no gate. The gyro is never gated.', non_negative),
    Param('imu_reset_timeout', _D.imu_reset_timeout,
          'After this many seconds of nothing but rejected IMU yaw the heading is set to it.',
          positive),
    Param('use_imu_yaw_rate', True, 'Use the IMU angular velocity about z.', boolean),
    Param('imu_yaw_stddev', 0.05,
          'IMU yaw stddev (rad) when its orientation covariance is all zeros (unknown).',
          positive),
    Param('imu_yaw_rate_stddev', 0.02,
          'IMU yaw-rate stddev (rad/s) when its angular velocity covariance is all zeros.',
          positive),
    Param('yaw_offset', 0.0,
          'Added to the IMU yaw so that it reads 0 facing east (rad).',
          in_range(-2.0 * math.pi, 2.0 * math.pi)),
    Param('magnetic_declination', 0.0,
          'Magnetic declination (rad, east positive) for an IMU referenced to magnetic north; '
          'map yaw = imu yaw + yaw_offset - magnetic_declination.',
          in_range(-math.pi, math.pi)),
    Param('use_odom', True, 'Use the speed of wheel odometry (odom twist.twist.linear.x).',
          boolean, read_only=True),
    Param('odom_speed_stddev', 0.05,
          'Odometry speed stddev (m/s) when its twist covariance[0] is 0 (unknown).', positive),
    Param('accel_stddev', _D.accel_stddev, 'Process noise: white forward acceleration, m/s^2.',
          positive),
    Param('yaw_accel_stddev', _D.yaw_accel_stddev,
          'Process noise: white yaw acceleration, rad/s^2.', positive),
    Param('slip_stddev', _D.slip_stddev,
          'Process noise: position random walk not explained by the unicycle, m/sqrt(s).',
          non_negative),
    Param('gyro_bias_walk', _D.gyro_bias_walk,
          'Process noise: random walk of the gyro bias, rad/s/sqrt(s).', non_negative),
    Param('initial_yaw', _D.initial_yaw,
          'Heading at the first fix when no IMU orientation has been seen (rad).',
          in_range(-math.pi, math.pi)),
    Param('initial_yaw_stddev', _D.initial_yaw_stddev,
          'Stddev of initial_yaw (rad).', in_range(0.0, 10.0, low_open=True)),
    Param('max_lag', _D.max_lag,
          'Out-of-order window, s: a measurement up to this much older than the newest is '
          'inserted in order (later ones replayed); older ones are dropped.',
          in_range(0.0, 30.0)),
    Param('max_future', 0.5,
          'Measurements stamped more than this ahead of the clock are dropped, s.',
          in_range(0.0, 60.0)),
    Param('sensor_timeout', 2.0,
          'No odometry/filtered is published when no sensor has spoken for this long, s.',
          positive),
    Param('max_gap', _D.max_gap,
          'A measurement this long after the previous one restarts the filter, s.', positive),
]

#: Parameters that are EkfConfig fields of the same name.
_EKF_FIELDS = ('gps_antenna', 'gps_gate', 'gps_reset_timeout', 'imu_yaw_gate',
               'imu_reset_timeout', 'accel_stddev', 'yaw_accel_stddev', 'slip_stddev',
               'gyro_bias_walk', 'initial_yaw', 'initial_yaw_stddev', 'max_lag', 'max_gap')


def _ekf_values(params: dict) -> dict:
    """Return the EkfConfig fields among params, converted."""
    values = {n: float(v) for n, v in params.items() if n in _EKF_FIELDS and n != 'gps_antenna'}
    if 'gps_antenna' in params:
        values['gps_antenna'] = tuple(float(v) for v in params['gps_antenna'])
    return values


def _seconds(stamp) -> float:
    return Time.from_msg(stamp).nanoseconds * 1e-9


class LocalizerNode(Node):
    """EKF localizer of one robot: gps/fix, imu/data, odom -> odometry/filtered."""

    def __init__(self, **kwargs):
        super().__init__('localizer', **kwargs)
        self._warn = ThrottledWarnings(self.get_logger(), WARN_PERIOD)
        self.params = declare_parameters(self, PARAMS, on_change=self._on_params)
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
            return EkfConfig(**_ekf_values(self.params))
        except ValueError as error:
            raise ParameterError(str(error)) from error

    def _on_params(self, changed: dict) -> None:
        if any(name in _EKF_FIELDS for name in changed):
            self.ekf.configure(**_ekf_values(changed))
        if 'publish_rate' in changed:
            self._timer.cancel()
            self.destroy_timer(self._timer)
            self._timer = self.create_timer(1.0 / changed['publish_rate'], self._publish)

    # ------------------------------------------------------------------ helpers
    def _stamp(self, header, what: str) -> Optional[float]:
        """Return the message time in s (a zero stamp is now), or None if in the future."""
        now = self.get_clock().now().nanoseconds * 1e-9
        if header.stamp.sec == 0 and header.stamp.nanosec == 0:
            return now
        t = _seconds(header.stamp)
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
            self._warn(f'{what}: outside the Mahalanobis gate (outlier?), rejected '
                       f'({self.ekf.counts.get(core.REJECTED, 0)} so far)')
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
            if t is None:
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
        except Exception as error:  # noqa: B902 - a callback must never die on input
            self._warn(f'odom: could not use the message ({error!r}): dropped')

    # ------------------------------------------------------------------ output
    def _publish(self) -> None:
        now = self.get_clock().now()
        now_s = now.nanoseconds * 1e-9
        if now.nanoseconds == 0 or not self.ekf.initialized:
            self.get_logger().info('waiting for a GPS fix', throttle_duration_sec=WARN_PERIOD)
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
        self._pub.publish(self.to_odometry(x, P, now.to_msg()))

    def to_odometry(self, x: np.ndarray, P: np.ndarray, stamp) -> Odometry:  # noqa: N803
        """Fill an Odometry (frame map, child base_frame) from a state and its covariance."""
        msg = Odometry()
        msg.header.stamp = stamp
        msg.header.frame_id = MAP_FRAME
        msg.child_frame_id = self.params['base_frame']
        msg.pose.pose.position.x = float(x[core.X])
        msg.pose.pose.position.y = float(x[core.Y])
        qx, qy, qz, qw = quaternion_from_yaw(float(x[core.YAW]))
        o = msg.pose.pose.orientation
        o.x, o.y, o.z, o.w = qx, qy, qz, qw
        pose_cov = np.diag([0.0, 0.0, PLANAR_VARIANCE, PLANAR_VARIANCE, PLANAR_VARIANCE, 0.0])
        index = [core.X, core.Y, None, None, None, core.YAW]
        twist_cov = np.diag([0.0, PLANAR_VARIANCE, PLANAR_VARIANCE, PLANAR_VARIANCE,
                             PLANAR_VARIANCE, 0.0])
        twist_index = [core.V, None, None, None, None, core.W]
        for i, a in enumerate(index):
            for j, b in enumerate(index):
                if a is not None and b is not None:
                    pose_cov[i, j] = P[a, b]
        for i, a in enumerate(twist_index):
            for j, b in enumerate(twist_index):
                if a is not None and b is not None:
                    twist_cov[i, j] = P[a, b]
        msg.pose.covariance = [float(v) for v in pose_cov.reshape(-1)]
        msg.twist.twist.linear.x = float(x[core.V])
        msg.twist.twist.angular.z = float(x[core.W])
        msg.twist.covariance = [float(v) for v in twist_cov.reshape(-1)]
        return msg


def main(args=None):
    """Run the localizer node."""
    return run_node(LocalizerNode, args)


if __name__ == '__main__':
    sys.exit(main())
