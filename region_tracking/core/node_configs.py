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
The parameters of the robot's nodes, each declared once (see region_tracking.core.params).

The algorithm configs declare their own parameters where the algorithm lives
(:class:`~region_tracking.core.planner.PlannerConfig`,
:class:`~region_tracking.core.vfh.VfhParams`); this module holds the rest of each node's
parameters: rates, frames, timeouts, the EKF's sensor defaults, the Segway link. Each node
declares exactly the fields of its configs, so ``ros2 param describe``, config/<node>.yaml
and docs/parameters.md all come from here.

Every number has a range that makes sense physically, with an upper bound: a value that
would overflow (a 1e308 noise stddev squared), never expire (a 1e308 s timeout) or degenerate
(a 1e-300 regularisation) is refused with a reason.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
import math
from typing import Any

from region_tracking.core import rmp_protocol as rp
from region_tracking.core.ekf_config import EkfConfig
from region_tracking.core.geodesy import Datum
from region_tracking.core.params import include, param, specs, validate as validate_params

#: Largest environment side of the tracker_adapter's bounds (the planner's grid limit).
MAX_BOUNDS_SIDE = 1e5


# -- planner ------------------------------------------------------------------------------
@dataclass
class PlannerNodeConfig:
    """The planner node's own parameters (the algorithm's are PlannerConfig's)."""

    update_rate: float = param(2.0, 'Least rate of planning and of goal_pose (it also plans '
                               'when new team information arrives, up to max_replan_rate).',
                               unit='Hz', low=0.01, high=100.0)
    max_replan_rate: float = param(20.0, 'Most plans per second started by new team '
                                   'information (a team/targets whose count changed or whose '
                                   'targets moved half a grid cell or more, own included): a '
                                   'token bucket with bursts of 2; news over it waits. 0 = '
                                   'plan only at update_rate.', unit='Hz', low=0.0,
                                   high=1000.0)
    map_rate: float = param(0.5, 'Rate of planner/urgency and planner/utility (0 = never).',
                            unit='Hz', low=0.0, high=10.0)
    discovery_period: float = param(1.0, 'Period of the graph scan for teammates.', unit='s',
                                    low=0.1, high=60.0)


# -- localizer ----------------------------------------------------------------------------
@dataclass
@include(EkfConfig)
class LocalizerConfig:
    """
    The localizer node's parameters: its own, then every parameter of :class:`EkfConfig`.

    The EKF's are declared once, in core/ekf_config.py, and appended here by ``@include``; ekf()
    takes them back to an EkfConfig.

    Its frames (map_frame, odom_frame, base_frame) are core/frames.py's FrameConfig.
    """

    publish_rate: float = param(20.0, 'Rate of odometry/filtered.', unit='Hz', low=0.1,
                                high=1000.0)
    use_fixed_datum: bool = param(True, 'true: the map frame is ENU at `datum` (a team must '
                                  'share one datum); false: at the first good GPS fix.',
                                  read_only=True)
    datum: list = param([34.0205, -118.2856, 0.0], 'Map-frame origin [latitude deg, longitude '
                        'deg, ellipsoid altitude m], WGS84 (default: gps_datum of the sim '
                        'world); latitude within +-90, longitude +-180.', low=-180.0,
                        high=10000.0, length=3, read_only=True)
    gps_default_stddev: float = param(1.0, 'GPS position stddev when the fix says '
                                      'COVARIANCE_TYPE_UNKNOWN.', unit='m', low=0.001,
                                      high=1000.0)
    use_imu_orientation: bool = param(True, 'Use the IMU orientation (yaw).')
    use_imu_yaw_rate: bool = param(True, 'Use the IMU angular velocity about z.')
    imu_yaw_stddev: float = param(0.05, 'IMU yaw stddev when its orientation covariance is all '
                                  'zeros (unknown).', unit='rad', low=1e-4, high=math.pi)
    imu_yaw_rate_stddev: float = param(0.02, 'IMU yaw-rate stddev when its angular velocity '
                                       'covariance is all zeros.', unit='rad/s', low=1e-5,
                                       high=10.0)
    yaw_offset: float = param(0.0, 'Added to the IMU yaw so that it reads 0 facing east.',
                              unit='rad', low=-2.0 * math.pi, high=2.0 * math.pi)
    magnetic_declination: float = param(0.0, 'Magnetic declination (east positive) for an IMU '
                                        'referenced to magnetic north; map yaw = imu yaw + '
                                        'yaw_offset - magnetic_declination.', unit='rad',
                                        low=-math.pi, high=math.pi)
    use_odom: bool = param(True, 'Use the speed of wheel odometry (odom twist.twist.linear.x).',
                           read_only=True)
    odom_speed_stddev: float = param(0.05, 'Odometry speed stddev when its twist covariance[0] '
                                     'is 0 (unknown).', unit='m/s', low=1e-4, high=10.0)
    max_future: float = param(0.5, 'Measurements stamped more than this ahead of the clock are '
                              'dropped.', unit='s', low=0.0, high=60.0)
    sensor_timeout: float = param(2.0, 'No odometry/filtered is published when no sensor has '
                                  'spoken for this long.', unit='s', low=0.01, high=3600.0)

    #: The fields that are EkfConfig's parameters (included after these, same names).
    EKF_FIELDS = tuple(spec.name for spec in specs(EkfConfig))

    def validate(self) -> None:
        """Raise ValueError for a value out of range, a datum off WGS84 or one the EKF refuses."""
        validate_params(self)
        Datum(*[float(v) for v in self.datum])
        self.ekf()

    @classmethod
    def ekf_values(cls, values: dict) -> dict:
        """Return the EkfConfig fields among values (a {name: value} dict), converted."""
        out: dict[str, Any] = {n: float(v) for n, v in values.items()
                               if n in cls.EKF_FIELDS and n != 'gps_antenna'}
        if 'gps_antenna' in values:
            out['gps_antenna'] = tuple(float(v) for v in values['gps_antenna'])
        return out

    def ekf(self) -> EkfConfig:
        """Return the EkfConfig of these values."""
        return EkfConfig(**self.ekf_values(asdict(self)))


# -- navigator ----------------------------------------------------------------------------
@dataclass
class NavigatorNodeConfig:
    """The navigator node's own parameters (VFH+'s are VfhParams')."""

    control_rate: float = param(10.0, 'cmd_vel publishing rate.', unit='Hz', low=0.5,
                                high=100.0, read_only=True)
    scan_timeout: float = param(0.5, 'A scan older than this gives zero velocity.', unit='s',
                                low=0.01, high=60.0)
    pose_timeout: float = param(0.5, 'A pose older than this gives zero velocity.', unit='s',
                                low=0.01, high=60.0)
    use_stamped: bool = param(False, 'Publish geometry_msgs/TwistStamped instead of Twist (as '
                              'Nav2 on Jazzy allows).', read_only=True)
    scan_frame: str = param('', "Required frame_id of scan; '' = any frame but the global and "
                            'odom frames (robot frames such as base_link, robot1/base_link).')
    laser_x: float = param(0.0, 'Laser position ahead of the robot centre (no tf here).',
                           unit='m', low=-5.0, high=5.0)
    laser_y: float = param(0.0, 'Laser position left of the robot centre.', unit='m', low=-5.0,
                           high=5.0)
    laser_yaw: float = param(0.0, 'Laser mounting yaw relative to the robot heading.',
                             unit='rad', low=-math.pi, high=math.pi)


# -- tracker_adapter ----------------------------------------------------------------------
@dataclass
class TrackerAdapterConfig:
    """The tracker_adapter node's parameters."""

    broadcast_rate: float = param(5.0, 'Rate of team/pose and team/targets while no detections '
                                  'arrive (each detections message is broadcast at once).',
                                  unit='Hz', low=0.1, high=100.0)
    bounds: list = param([0.0, 0.0, 50.0, 50.0], 'Environment [xmin, ymin, xmax, ymax] in the '
                         'map frame; targets outside are dropped (default: the sim world); '
                         f'xmin < xmax, ymin < ymax, each side at most {MAX_BOUNDS_SIDE:g} m.',
                         unit='m', low=-1e6, high=1e6, length=4)
    max_targets: int = param(50, 'At most this many targets per team/targets (the nearest).',
                             low=0, high=10000)
    sensor_offset: list = param([0.0, 0.0, 0.0], 'Pose [x m, y m, yaw rad] of the sensor frame '
                                'of the tracker on the robot.', low=-100.0, high=100.0,
                                length=3)
    history_duration: float = param(5.0, 'Pose history kept to place detections at their '
                                    'stamp; older ones are dropped.', unit='s', low=0.1,
                                    high=600.0)
    max_pose_extrapolation: float = param(0.25, 'A detection stamped up to this long after the '
                                          'newest pose uses that pose.', unit='s', low=0.0,
                                          high=10.0)
    detection_timeout: float = param(1.0, 'Targets older than this (by their stamp) are no '
                                     'longer broadcast.', unit='s', low=0.01, high=3600.0)
    pose_timeout: float = param(1.0, 'team/pose is not broadcast while odometry/filtered is '
                                'older than this.', unit='s', low=0.01, high=3600.0)

    def validate(self) -> None:
        """Raise ValueError for a value out of range or bounds not a rectangle within limits."""
        validate_params(self)
        xmin, ymin, xmax, ymax = (float(v) for v in self.bounds)
        if not (xmin < xmax and ymin < ymax):
            raise ValueError(f'bounds must be [xmin, ymin, xmax, ymax] with xmin < xmax, '
                             f'ymin < ymax, got {list(self.bounds)}')
        if max(xmax - xmin, ymax - ymin) > MAX_BOUNDS_SIDE:
            raise ValueError(f'bounds sides must be at most {MAX_BOUNDS_SIDE:g} m, got '
                             f'{list(self.bounds)}')


# -- rmp_driver ---------------------------------------------------------------------------
@dataclass
class RmpDriverConfig:
    """The Segway RMP driver node's parameters (its frames: core/frames.py's FrameConfig)."""

    interface: str = param('serial', 'Transport to the base: serial (RS-232 or FTDI USB) or '
                           'can.', choices=('serial', 'can'), read_only=True)
    port: str = param('/dev/ttyUSB0', 'Serial device path (or pyserial URL).', read_only=True,
                      non_empty=True)
    baud: int = param(460800, 'Serial baud rate.', unit='bit/s', low=1200, high=4000000,
                      read_only=True)
    can_interface: str = param('socketcan', 'python-can interface (socketcan on robots; '
                               'udp_multicast or virtual to test).', read_only=True,
                               non_empty=True)
    can_channel: str = param('can0', 'python-can channel (e.g. can0; a multicast group for '
                             'udp_multicast).', read_only=True, non_empty=True)
    can_bitrate: int = param(500000, 'CAN bit rate (the RMP uses 500 kbit/s).', unit='bit/s',
                             low=10000, high=1000000, read_only=True)
    can_port: int = param(0, 'udp_multicast only: UDP port (0 = python-can default).', low=0,
                          high=65535, read_only=True)
    rmp_type: str = param(rp.DEFAULT_RMP_TYPE, 'RMP model for the scale factors.',
                          choices=sorted(rp.RMP_TYPES), read_only=True)
    keepalive_rate: float = param(20.0, 'Command re-send rate (the RMP wants one every '
                                  '10-300 ms).', unit='Hz', low=3.4, high=100.0, read_only=True)
    motor_timeout: float = param(0.5, 'Command zero when no cmd_vel came for this long.',
                                 unit='s', low=0.05, high=10.0)
    max_linear_velocity: float = param(1.0, 'Clamp of cmd_vel linear.x (also limited by the '
                                       'model, 3.54 m/s on an RMP 200).', unit='m/s', low=0.0,
                                       high=4.0)
    max_angular_velocity: float = param(1.0, 'Clamp of cmd_vel angular.z (protocol limit 2.29 '
                                        'rad/s).', unit='rad/s', low=0.0, high=2.3)
    max_linear_acceleration: float = param(1.0, 'Acceleration limit of the commanded velocity.',
                                           unit='m/s^2', low=0.01, high=20.0)
    max_angular_acceleration: float = param(2.0, 'Acceleration limit of the commanded yaw '
                                            'rate.', unit='rad/s^2', low=0.01, high=50.0)
    velocity_scale: float = param(1.0, 'RMP max velocity scale (config command 10).', low=0.0,
                                  high=1.0)
    acceleration_scale: float = param(1.0, 'RMP max acceleration scale (config command 11).',
                                      low=0.0, high=1.0)
    turn_rate_scale: float = param(1.0, 'RMP max turn-rate scale (config command 12).',
                                   low=0.0, high=1.0)
    gain_schedule: str = param('light', 'RMP gain schedule (config command 13).',
                               choices=tuple(rp.GAIN_SCHEDULES))
    current_limit_scale: float = param(1.0, 'RMP current limit scale (config command 14).',
                                       low=0.0, high=1.0)
    balance_lockout: bool = param(False, 'Lock out balance mode (config command 15).')
    operational_mode: str = param('keep', 'Operational mode to set (config command 16): keep '
                                  '(send nothing), tractor, balance, disabled.',
                                  choices=('keep', 'tractor', 'balance', 'disabled'))
    config_param_layout: str = param('word', "Config parameter bytes: 'word' (uint16 in bytes "
                                     "6-7, libsegwayrmp) or 'duplicate' (byte in 6 and 7, "
                                     'Player).', choices=('word', 'duplicate'), read_only=True)
    commanded_yaw_divisor: float = param(rp.COUNTS_PER_DEG, 'Counts per deg/s of the commanded '
                                         'yaw rate in status 0x0407 (sources disagree: 7.8 or '
                                         '1024).', low=0.1, high=10000.0, read_only=True)
    status_timeout: float = param(1.0, 'Link counts as lost after this long without a valid '
                                  'status cycle.', unit='s', low=0.1, high=30.0, read_only=True)
    reconnect_initial: float = param(0.5, 'First reconnect back-off delay (<= reconnect_max).',
                                     unit='s', low=0.05, high=60.0, read_only=True)
    reconnect_max: float = param(5.0, 'Largest reconnect back-off delay.', unit='s', low=0.05,
                                 high=300.0, read_only=True)
    start_enabled: bool = param(True, 'Accept cmd_vel from start (else call ~/enable first).',
                                read_only=True)
    publish_rate: float = param(50.0, 'odom and rmp/imu publish rate (the RMP streams 100 Hz).',
                                unit='Hz', low=1.0, high=100.0, read_only=True)
    diagnostics_period: float = param(1.0, 'Period of /diagnostics and battery.', unit='s',
                                      low=0.1, high=60.0, read_only=True)
    battery_empty_voltage: float = param(60.0, 'Powerbase voltage reported as 0 % charge.',
                                         unit='V', low=0.0, high=200.0)
    battery_full_voltage: float = param(80.0, 'Powerbase voltage reported as 100 % charge.',
                                        unit='V', low=0.0, high=200.0)
    odom_pose_variances: list = param([1e-3, 1e-3, 1e6, 1e6, 1e6, 1e-2], 'Diagonal of the odom '
                                      'pose covariance (x, y, z, roll, pitch, yaw); 1e6 = not '
                                      'measured (z, roll, pitch of a planar odometry).',
                                      unit='m^2 | rad^2', low=0.0, high=1e9, length=6)
    odom_twist_variances: list = param([1e-3, 1e-3, 1e6, 1e6, 1e6, 1e-3], 'Diagonal of the odom '
                                       'twist covariance (vx, vy, vz, wx, wy, wz); 1e6 = not '
                                       'measured.', unit='(m/s)^2 | (rad/s)^2', low=0.0,
                                       high=1e9, length=6)
    imu_tilt_stddev: float = param(math.radians(0.5), 'Stddev of the rmp/imu roll and pitch '
                                   '(its yaw is not measured: variance 1e6).', unit='rad',
                                   low=0.0, high=1.0, low_open=True)
    imu_rate_stddev: float = param(math.radians(1.0), 'Stddev of each rmp/imu angular '
                                   'velocity.', unit='rad/s', low=0.0, high=10.0,
                                   low_open=True)

    def validate(self) -> None:
        """Raise ValueError for a value out of range or reconnect_initial > reconnect_max."""
        validate_params(self)
        if self.reconnect_initial > self.reconnect_max:
            raise ValueError("parameter 'reconnect_initial' must be <= reconnect_max")
