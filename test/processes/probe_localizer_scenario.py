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
A synthetic robot trajectory with noisy GPS, IMU and odometry, for the localizer's tests.

As a module: :func:`truth` (closed form, so separate processes agree on it) and
:func:`measurements` (the core EKF's inputs). As a script it stands in for the sensors over
DDS, publishing gps/fix, imu/data, odom and detections of one fixed target in real time::

    python test/processes/probe_localizer_scenario.py --ros-args -r __ns:=/robot1

It prints ``START <t0>`` (the ROS time of trajectory time 0) and ``FIRST FIX <t>`` (the
stamp of its first fix), then runs until stopped.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import math
import sys
from typing import Optional

import numpy as np

from region_tracking.core.ekf import GpsMeasurement, ImuMeasurement, SpeedMeasurement
from region_tracking.core.geodesy import Datum, geodetic_from_enu
from region_tracking.core.geometry import Pose2D, quaternion_from_yaw, to_local

#: The figure eight: centre, half-widths, period.
CENTRE = (25.0, 25.0)
HALF_X, HALF_Y = 12.0, 8.0
OMEGA = 2.0 * math.pi / 120.0
#: Default datum of the DDS stand-in (any valid one works; tests pass it to both sides).
DATUM = Datum(40.4433, -79.9436, 280.0)
#: The fixed target the stand-in detects (map frame).
TARGET = (30.0, 30.0)


def truth(t: float) -> tuple[float, float, float, float, float]:
    """Return the true (x, y, yaw, speed, yaw_rate) at time t (s) on the figure eight."""
    a = OMEGA * t
    x = CENTRE[0] + HALF_X * math.sin(a)
    y = CENTRE[1] + HALF_Y * math.sin(2.0 * a)
    dx = HALF_X * OMEGA * math.cos(a)
    dy = 2.0 * HALF_Y * OMEGA * math.cos(2.0 * a)
    ddx = -HALF_X * OMEGA ** 2 * math.sin(a)
    ddy = -4.0 * HALF_Y * OMEGA ** 2 * math.sin(2.0 * a)
    speed2 = dx * dx + dy * dy
    return x, y, math.atan2(dy, dx), math.sqrt(speed2), (dx * ddy - dy * ddx) / speed2


@dataclass
class SensorModel:
    """Rates (Hz) and noise of the synthetic sensors; a 'typical' DGPS + AHRS + wheels."""

    gps_rate: float = 5.0
    gps_stddev: float = 1.0
    imu_rate: float = 50.0
    imu_orientation: bool = True
    yaw_stddev: float = 0.02
    yaw_rate_stddev: float = 0.01
    yaw_rate_bias: float = 0.002
    odom_rate: float = 20.0
    odom: bool = True
    speed_stddev: float = 0.02
    speed_scale: float = 1.01
    #: GPS antenna position on the robot (x forward, y left), m.
    antenna: tuple = (0.0, 0.0)
    #: (start, end) windows without GPS.
    outages: list = field(default_factory=list)
    #: (start, end, dx, dy) windows where GPS is displaced (multipath).
    jumps: list = field(default_factory=list)
    #: (start, end, dyaw) windows where the IMU yaw is off (magnetic disturbance).
    yaw_jumps: list = field(default_factory=list)


def _in(windows, t):
    return any(w[0] <= t < w[1] for w in windows)


def measurements(duration: float, model: Optional[SensorModel] = None,
                 seed: int = 0) -> tuple[list, list]:
    """
    Return (measurements sorted by time, raw GPS [(t, east, north)]) over duration seconds.

    The GPS fixes inside outages are missing; those inside jumps are displaced; they are
    where the antenna is (model.antenna on the robot).
    """
    model = model or SensorModel()
    rng = np.random.default_rng(seed)
    out, raw = [], []
    cov = np.eye(2) * model.gps_stddev ** 2
    for k in range(int(duration * model.gps_rate) + 1):
        t = k / model.gps_rate
        if _in(model.outages, t):
            continue
        x, y, yaw = truth(t)[:3]
        ax, ay = model.antenna
        x += math.cos(yaw) * ax - math.sin(yaw) * ay
        y += math.sin(yaw) * ax + math.cos(yaw) * ay
        east, north = x + rng.normal(0, model.gps_stddev), y + rng.normal(0, model.gps_stddev)
        for start, end, dx, dy in model.jumps:
            if start <= t < end:
                east, north = east + dx, north + dy
        out.append(GpsMeasurement(t, east, north, cov))
        raw.append((t, east, north))
    for k in range(int(duration * model.imu_rate) + 1):
        t = k / model.imu_rate
        _, _, yaw, _, w = truth(t)
        yaw_m = yaw + rng.normal(0, model.yaw_stddev) if model.imu_orientation else None
        if yaw_m is not None:
            yaw_m += sum(d for start, end, d in model.yaw_jumps if start <= t < end)
        out.append(ImuMeasurement(t, yaw_m, model.yaw_stddev ** 2,
                                  w + model.yaw_rate_bias + rng.normal(0, model.yaw_rate_stddev),
                                  model.yaw_rate_stddev ** 2))
    if model.odom:
        for k in range(int(duration * model.odom_rate) + 1):
            t = k / model.odom_rate
            v = truth(t)[3] * model.speed_scale + rng.normal(0, model.speed_stddev)
            out.append(SpeedMeasurement(t, v, model.speed_stddev ** 2))
    out.sort(key=lambda m: m.t)
    return out, raw


# ------------------------------------------------------------------ DDS stand-in
def main(argv=None) -> int:
    """Publish the synthetic sensors of one robot until interrupted (see module doc)."""
    import argparse

    from geometry_msgs.msg import Pose, PoseArray
    from nav_msgs.msg import Odometry
    import rclpy
    from rclpy.executors import ExternalShutdownException
    from rclpy.time import Time
    from sensor_msgs.msg import Imu, NavSatFix, NavSatStatus

    from region_tracking.ros.qos import SENSOR_QOS

    argv = sys.argv if argv is None else argv
    parser = argparse.ArgumentParser(description='synthetic gps/imu/odom/detections')
    parser.add_argument('--datum', type=float, nargs=3, default=[DATUM.latitude,
                                                                 DATUM.longitude,
                                                                 DATUM.altitude])
    parser.add_argument('--rate', type=float, default=25.0, help='IMU and odom rate, Hz')
    parser.add_argument('--gps-every', type=int, default=5, help='one fix every N ticks')
    parser.add_argument('--gps-stddev', type=float, default=1.0)
    parser.add_argument('--bad', action='store_true',
                        help='also publish garbage: NaN and NO_FIX fixes, NaN IMU and odom, '
                             'non-finite detections')
    parser.add_argument('--seed', type=int, default=1)
    parser.add_argument('--gps-delay', type=float, default=0.0,
                        help='publish no fix during the first S seconds (IMU, odom only)')
    parser.add_argument('--imu-no-orientation', action='store_true',
                        help='IMU without orientation (covariance[0] = -1, zero quaternion) '
                             'and with unknown (all zero) gyro covariance')
    parser.add_argument('--gps-latency', type=float, default=0.0,
                        help='fixes arrive S seconds late (stamped when they were taken)')
    parser.add_argument('--outage', type=float, nargs=2, action='append', default=[],
                        metavar=('START', 'END'), help='no fixes in [START, END) s')
    parser.add_argument('--jump', type=float, nargs=3, action='append', default=[],
                        metavar=('START', 'END', 'DX'),
                        help='fixes displaced DX m east in [START, END) s (multipath)')
    args = parser.parse_args(rclpy.utilities.remove_ros_args(argv)[1:])
    datum = Datum(*args.datum)
    rng = np.random.default_rng(args.seed)

    rclpy.init(args=argv)
    node = rclpy.create_node('localizer_scenario')
    pub_fix = node.create_publisher(NavSatFix, 'gps/fix', SENSOR_QOS)
    pub_imu = node.create_publisher(Imu, 'imu/data', SENSOR_QOS)
    pub_odom = node.create_publisher(Odometry, 'odom', SENSOR_QOS)
    pub_det = node.create_publisher(PoseArray, 'detections', SENSOR_QOS)
    t0 = node.get_clock().now().nanoseconds * 1e-9
    print(f'START {t0:.9f}', flush=True)
    tick = [0]
    first_fix = []

    def publish():
        now = node.get_clock().now()
        t = now.nanoseconds * 1e-9 - t0
        stamp = now.to_msg()
        x, y, yaw, v, w = truth(t)
        imu = Imu()
        imu.header.stamp, imu.header.frame_id = stamp, 'imu_link'
        qx, qy, qz, qw = quaternion_from_yaw(yaw + rng.normal(0, 0.02))
        imu.orientation.x, imu.orientation.y, imu.orientation.z, imu.orientation.w = \
            qx, qy, qz, qw
        imu.orientation_covariance = [0.0004, 0, 0, 0, 0.0004, 0, 0, 0, 0.0004]
        imu.angular_velocity.z = w + rng.normal(0, 0.01)
        imu.angular_velocity_covariance = [0.0001, 0, 0, 0, 0.0001, 0, 0, 0, 0.0001]
        if args.imu_no_orientation:
            imu.orientation.x = imu.orientation.y = imu.orientation.z = 0.0
            imu.orientation.w = 0.0
            imu.orientation_covariance = [-1.0] + [0.0] * 8
            imu.angular_velocity_covariance = [0.0] * 9
        imu.linear_acceleration_covariance[0] = -1.0
        pub_imu.publish(imu)
        odom = Odometry()
        odom.header.stamp, odom.header.frame_id = stamp, 'odom'
        odom.child_frame_id = 'base_link'
        odom.twist.twist.linear.x = v + rng.normal(0, 0.02)
        odom.twist.covariance[0] = 0.0004
        pub_odom.publish(odom)
        taken = t - args.gps_latency
        if (tick[0] % args.gps_every == 0 and taken >= args.gps_delay
                and not _in(args.outage, taken)):
            if not first_fix:
                first_fix.append(taken)
                print(f'FIRST FIX {t0 + taken:.9f}', flush=True)
            fix = NavSatFix()
            fix.header.stamp = Time(seconds=t0 + taken).to_msg() if args.gps_latency else stamp
            fix.header.frame_id = 'gps'
            fix.status.status = NavSatStatus.STATUS_FIX
            fix.status.service = NavSatStatus.SERVICE_GPS
            fx, fy = truth(taken)[:2]
            fx += sum(dx for start, end, dx in args.jump if start <= taken < end)
            lat, lon, _ = geodetic_from_enu(datum, fx + rng.normal(0, args.gps_stddev),
                                            fy + rng.normal(0, args.gps_stddev))
            fix.latitude, fix.longitude, fix.altitude = lat, lon, math.nan
            fix.position_covariance = [args.gps_stddev ** 2, 0, 0, 0, args.gps_stddev ** 2, 0,
                                       0, 0, 4.0 * args.gps_stddev ** 2]
            fix.position_covariance_type = NavSatFix.COVARIANCE_TYPE_DIAGONAL_KNOWN
            pub_fix.publish(fix)
        if tick[0] % args.gps_every == 0:
            det = PoseArray()
            det.header.stamp, det.header.frame_id = stamp, 'base_link'
            (lx, ly), = to_local(Pose2D(x, y, yaw), [TARGET])
            pose = Pose()
            pose.position.x, pose.position.y = float(lx), float(ly)
            det.poses.append(pose)
            if args.bad:
                bad = Pose()
                bad.position.x = math.nan
                det.poses.append(bad)
            pub_det.publish(det)
            if args.bad:
                far = NavSatFix()
                far.header.stamp = stamp
                far.status.status = NavSatStatus.STATUS_NO_FIX
                far.latitude, far.longitude = 10.0, 10.0
                pub_fix.publish(far)
                nan_fix = NavSatFix()
                nan_fix.header.stamp = stamp
                nan_fix.latitude, nan_fix.longitude = math.nan, datum.longitude
                pub_fix.publish(nan_fix)
                nan_imu = Imu()
                nan_imu.header.stamp = stamp
                nan_imu.orientation.z = math.nan
                nan_imu.angular_velocity.z = math.inf
                pub_imu.publish(nan_imu)
                nan_odom = Odometry()
                nan_odom.header.stamp = stamp
                nan_odom.twist.twist.linear.x = math.nan
                pub_odom.publish(nan_odom)
        tick[0] += 1

    node.create_timer(1.0 / args.rate, publish)
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
