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
sim_world: the whole simulated world as one node (stands in for robots, sensors, trackers).

Per robot ``<name>`` (relative names, so ``__ns`` prefixes them): publishes
``<name>/gps/fix``, ``<name>/imu/data``, ``<name>/odom``, ``<name>/scan``,
``<name>/detections`` (robot-relative PoseArray, as an external tracker) and
``<name>/sim/ground_truth`` (Odometry, frame map); consumes ``<name>/cmd_vel`` (a robot
whose command is older than cmd_timeout stops). Global: ``/clock`` (publish_clock),
``sim/targets``, ``sim/robots`` (PoseArray, map), ``sim/markers`` (MarkerArray),
``sim/observation`` (Float64, running Eq. 1 in percent), ``sim/observed_count`` (Int32).
Run-time changes: ``sim/spawn`` "name [x y yaw]", ``sim/remove`` "name",
``sim/spawn_target`` "[x y]", ``sim/remove_target`` "id" (std_msgs/String).

The world runs on a steady (wall) timer at real_time_factor x real time. Stamps are the
world's time when publish_clock is on (that is what /clock says), else the node clock.
"""

from __future__ import annotations

import math
import time

from builtin_interfaces.msg import Time
from geometry_msgs.msg import Point, PoseArray, Twist
from nav_msgs.msg import OccupancyGrid, Odometry
import numpy as np
from rclpy.clock import Clock, ClockType
from region_tracking.core.geodesy import Datum
from region_tracking.core.geometry import Pose2D
from region_tracking.core.grid import Grid
from region_tracking.ros import convert
from region_tracking.ros.guarded_node import GuardedNode
from region_tracking.ros.parameters import (add_combination_check, declare_parameters, param_specs,
                                            ParameterError, validate_config)
from region_tracking.ros.qos import DRIVER_QOS, MAP_QOS, RELIABLE_QOS
from region_tracking.ros.tf import StaticTfBroadcaster, TfBroadcaster, transform as tf_transform
from region_tracking.ros.throttle import ThrottledWarnings
from region_tracking.runtime.spin import run_node
from region_tracking.sim.node_config import NAME_RE, SimWorldNodeConfig
from region_tracking.sim.obstacles import ObstacleMap
from region_tracking.sim.sensors import (GpsSensor, ImuSensor, LaserScanner, TargetSensor,
                                         WheelOdometry)
from region_tracking.sim.simulation import SensorModels, SensorRates, Simulation
from region_tracking.sim.world import World, WorldConfig
from rosgraph_msgs.msg import Clock as ClockMsg
from sensor_msgs.msg import Imu, LaserScan, NavSatFix, NavSatStatus
from std_msgs.msg import ColorRGBA, Float64, Int32, String
from visualization_msgs.msg import Marker, MarkerArray

#: The parameters (declared once in region_tracking.sim.node_config).
PARAMS = param_specs(SimWorldNodeConfig)

TICK = 0.02  # wall seconds between timer callbacks


class SimWorldNode(GuardedNode):
    """The simulated world: robots, targets, sensors, ground truth, Observation."""

    def __init__(self, **kwargs) -> None:
        """Declare parameters, build the world and its robots, start the timer."""
        super().__init__('sim_world', **kwargs)
        self._warn = ThrottledWarnings(self.get_logger(), 5.0)
        self._warn_input = ThrottledWarnings(self.get_logger(), 1.0)
        self._warn_slow = ThrottledWarnings(self.get_logger(), 10.0)
        self.params = p = declare_parameters(self, PARAMS, on_change=self._on_params)
        add_combination_check(self, p, validate_config(SimWorldNodeConfig))
        self.sim = self._build(p)
        self._robot_io: dict[str, dict] = {}
        self._tf = TfBroadcaster(self)  # odom -> base_link per robot, as its driver would
        self._tf_static = StaticTfBroadcaster(self)  # base_link -> laser: the scanner mount
        self._pub_targets = self.create_publisher(PoseArray, 'sim/targets', DRIVER_QOS)
        self._pub_robots = self.create_publisher(PoseArray, 'sim/robots', DRIVER_QOS)
        self._pub_markers = self.create_publisher(MarkerArray, 'sim/markers', RELIABLE_QOS)
        self._pub_obs = self.create_publisher(Float64, 'sim/observation', RELIABLE_QOS)
        self._pub_count = self.create_publisher(Int32, 'sim/observed_count', RELIABLE_QOS)
        self._pub_map = self.create_publisher(OccupancyGrid, 'map', MAP_QOS)
        self._pub_clock = (self.create_publisher(ClockMsg, '/clock', 10)
                           if p['publish_clock'] else None)
        self.create_subscription(String, 'sim/spawn', self._on_spawn, RELIABLE_QOS)
        self.create_subscription(String, 'sim/remove', self._on_remove, RELIABLE_QOS)
        self.create_subscription(String, 'sim/spawn_target', self._on_spawn_target,
                                 RELIABLE_QOS)
        self.create_subscription(String, 'sim/remove_target', self._on_remove_target,
                                 RELIABLE_QOS)
        for name in self.sim.world.robot_names:
            self._open_robot(name)
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._clock_sent = -1.0
        self._rebase()
        self._publish_map()
        self.create_timer(TICK, self._tick, clock=self._steady)
        self.get_logger().info(
            f'sim_world: {len(self.sim.world.robot_names)} robots '
            f'{self.sim.world.robot_names}, {len(self.sim.world.target_ids)} targets '
            f"({p['target_model']}), seed {p['seed']}, {p['real_time_factor']}x real time, "
            f"clock {'on' if p['publish_clock'] else 'off'}")

    # -- construction ---------------------------------------------------------------------

    def _build(self, p: dict) -> Simulation:
        try:
            polygons = []
            for text in p['obstacle_polygons']:
                if text:
                    nums = [float(v) for v in str(text).replace(',', ' ').split()]
                    polygons.append([nums[i:i + 2] for i in range(0, len(nums), 2)])
            circles = [] if list(p['obstacle_circles']) == [0.0] else p['obstacle_circles']
            rects = [] if list(p['obstacle_rectangles']) == [0.0] else p['obstacle_rectangles']
            obstacles = ObstacleMap.from_dict({'circles': circles, 'rectangles': rects,
                                               'polygons': polygons})
            config = WorldConfig(
                bounds=tuple(p['world_bounds']), robot_max_speed=p['robot_max_speed'],
                robot_max_turn_rate=p['robot_max_turn_rate'],
                robot_max_accel=p['robot_max_accel'], robot_radius=p['robot_radius'],
                cmd_timeout=p['cmd_timeout'], target_model=p['target_model'],
                target_speed=p['target_speed'], heading_change_rate=p['heading_change_rate'])
            world = World(config, obstacles, seed=p['seed'])
            names = list(p['robot_names'])
            poses = [float(v) for v in p['robot_poses']]
            if poses == [0.0]:
                poses = []
            elif len(poses) != 3 * len(names):
                raise ValueError(f'robot_poses needs 3 numbers per robot ({3 * len(names)}), '
                                 f'got {len(poses)}')
            for i, name in enumerate(names):
                pose = Pose2D(*poses[3 * i:3 * i + 3]) if poses else None
                world.add_robot(name, pose)
            world.add_targets(p['num_targets'])
            models = SensorModels(
                targets=TargetSensor(p['sensing_range'], p['detection_noise_std'],
                                     p['detection_miss_prob'],
                                     p['detection_false_alarm_rate'],
                                     p['detection_occlusion']),
                gps=GpsSensor(Datum(*p['gps_datum']), p['gps_noise_std'],
                              dropout_prob=p['gps_dropout_prob']),
                imu=ImuSensor(p['imu_orientation_noise_std'], p['imu_gyro_noise_std'],
                              p['imu_gyro_bias'], p['imu_accel_noise_std'],
                              p['imu_accel_bias']),
                odometry=WheelOdometry(p['odom_scale_error'], p['odom_yaw_rate_bias'],
                                       p['odom_noise_v'], p['odom_noise_w']),
                laser=LaserScanner(num_beams=p['scan_beams'],
                                   angle_max=math.pi - 2.0 * math.pi / p['scan_beams'],
                                   range_max=p['scan_range_max'],
                                   noise_std=p['scan_noise_std']),
                odom_origin=p['odom_origin'])
            rates = SensorRates(p['odom_rate'], p['imu_rate'], p['gps_rate'], p['scan_rate'],
                                p['detections_rate'], p['truth_rate'])
            return Simulation(world, models, rates, step=p['step'])
        except (ValueError, RuntimeError) as error:
            raise ParameterError(f'sim_world: {error}') from error

    def _publish_map(self) -> None:
        """Publish the static obstacles once as the team's map (latched: late joiners get it)."""
        bounds = self.sim.world.bounds
        resolution = self.params['map_resolution']
        occupied = self.sim.world.obstacles.occupancy(bounds, resolution)
        msg = convert.grid_msg(Grid.from_bounds(bounds, resolution),
                               occupied.astype(np.int8) * 100, 'map',
                               self.get_clock().now().to_msg())
        self._pub_map.publish(msg)

    def _frame(self, robot: str, frame: str) -> str:
        return f'{robot}/{frame}' if self.params['frame_prefix'] else frame

    def _open_robot(self, name: str) -> None:
        io = {
            'gps': self.create_publisher(NavSatFix, f'{name}/gps/fix', DRIVER_QOS),
            'imu': self.create_publisher(Imu, f'{name}/imu/data', DRIVER_QOS),
            'odom': self.create_publisher(Odometry, f'{name}/odom', DRIVER_QOS),
            'scan': self.create_publisher(LaserScan, f'{name}/scan', DRIVER_QOS),
            'detections': self.create_publisher(PoseArray, f'{name}/detections', DRIVER_QOS),
            'truth': self.create_publisher(Odometry, f'{name}/sim/ground_truth', DRIVER_QOS),
        }
        io['cmd'] = self.create_subscription(
            Twist, f'{name}/cmd_vel', lambda msg, n=name: self._on_cmd(n, msg), RELIABLE_QOS)
        self._robot_io[name] = io
        # the simulated scanner sits at the robot's centre, facing forward
        self._tf_static.send([tf_transform(self._frame(name, 'base_link'),
                                           self._frame(name, 'laser'),
                                           self._now(self.sim.time), Pose2D(0.0, 0.0, 0.0))])

    def _close_robot(self, name: str) -> None:
        self._tf_static.remove([self._frame(name, 'laser')])
        io = self._robot_io.pop(name, {})
        for key, entity in io.items():
            if key == 'cmd':
                self.destroy_subscription(entity)
            else:
                self.destroy_publisher(entity)

    # -- time -----------------------------------------------------------------------------

    def _rebase(self) -> None:
        self._wall0 = self._steady.now().nanoseconds * 1e-9
        self._sim0 = self.sim.time

    def _on_params(self, changed: dict) -> None:
        if 'real_time_factor' in changed:
            self._rebase()

    def _tick(self) -> None:
        wall = self._steady.now().nanoseconds * 1e-9
        target = self._sim0 + self.params['real_time_factor'] * (wall - self._wall0)
        max_steps = max(1, int(math.ceil(0.25 * self.params['real_time_factor']
                                         / self.params['step'])))
        start = time.monotonic()
        for _ in range(max_steps):
            if self.sim.time + self.sim.step_size > target + 1e-9:
                break
            for reading in self.sim.step():
                self._publish(reading)
            if time.monotonic() - start > 0.2:
                break
        if target - self.sim.time > 1.0:
            self._warn_slow(f'sim_world cannot keep {self.params["real_time_factor"]}x real '
                            'time; slipping')
            self._rebase()
        if self._pub_clock is not None and self.sim.time > self._clock_sent:
            self._clock_sent = self.sim.time  # only when time moved: /clock never repeats
            self._pub_clock.publish(ClockMsg(clock=convert.stamp(self.sim.time)))

    def _now(self, sim_time: float) -> Time:
        if self.params['publish_clock']:
            return convert.stamp(sim_time)
        return self.get_clock().now().to_msg()

    # -- publishing -----------------------------------------------------------------------

    def _publish(self, reading) -> None:
        if reading.kind == 'truth':
            self._publish_truth(reading.stamp)
            return
        io = self._robot_io.get(reading.robot)
        if io is None:
            return
        stamp = self._now(reading.stamp)
        kind, name, data = reading.kind, reading.robot, reading.data
        if kind == 'odom':
            odom = self._odom_msg(name, stamp, data)
            io['odom'].publish(odom)
            self._tf.send([tf_transform(odom.header.frame_id, odom.child_frame_id, stamp,
                                        data.pose)])
        elif kind == 'imu':
            io['imu'].publish(self._imu_msg(name, stamp, data))
        elif kind == 'gps':
            io['gps'].publish(self._gps_msg(name, stamp, data))
        elif kind == 'scan':
            io['scan'].publish(self._scan_msg(name, stamp, data))
        elif kind == 'detections':
            msg = PoseArray()
            msg.header.stamp = stamp
            msg.header.frame_id = self._frame(name, 'base_link')
            msg.poses = [convert.pose_msg(x, y, 0.0) for x, y in np.asarray(data).reshape(-1, 2)]
            io['detections'].publish(msg)

    def _odom_msg(self, name: str, stamp: Time, snap) -> Odometry:
        msg = Odometry()
        msg.header.stamp = stamp
        msg.header.frame_id = self._frame(name, 'odom')
        msg.child_frame_id = self._frame(name, 'base_link')
        msg.pose.pose = convert.pose_msg(snap.pose.x, snap.pose.y, snap.pose.yaw)
        pos_var, yaw_var = snap.pose_variance
        # z, roll, pitch: not measured
        msg.pose.covariance = convert.diagonal_covariance(
            (pos_var, pos_var, 1e6, 1e6, 1e6, yaw_var))
        msg.twist.twist.linear.x = float(snap.velocity[0])
        msg.twist.twist.angular.z = float(snap.velocity[1])
        v_var, w_var = snap.twist_variance
        # vy, vz, wx, wy: non-holonomic, ~0
        msg.twist.covariance = convert.diagonal_covariance(
            (v_var, 1e-6, 1e-6, 1e-6, 1e-6, w_var))
        return msg

    def _imu_msg(self, name: str, stamp: Time, reading) -> Imu:
        msg = Imu()
        msg.header.stamp = stamp
        msg.header.frame_id = self._frame(name, 'base_link')
        (msg.orientation.x, msg.orientation.y, msg.orientation.z,
         msg.orientation.w) = reading.orientation
        (msg.angular_velocity.x, msg.angular_velocity.y,
         msg.angular_velocity.z) = reading.angular_velocity
        (msg.linear_acceleration.x, msg.linear_acceleration.y,
         msg.linear_acceleration.z) = reading.linear_acceleration
        msg.orientation_covariance = np.diag([reading.orientation_variance] * 3).reshape(
            -1).tolist()
        msg.angular_velocity_covariance = np.diag(
            [reading.angular_velocity_variance] * 3).reshape(-1).tolist()
        msg.linear_acceleration_covariance = np.diag(
            [reading.linear_acceleration_variance] * 3).reshape(-1).tolist()
        return msg

    def _gps_msg(self, name: str, stamp: Time, fix) -> NavSatFix:
        msg = NavSatFix()
        msg.header.stamp = stamp
        msg.header.frame_id = self._frame(name, 'base_link')
        msg.status.status = NavSatStatus.STATUS_FIX
        msg.status.service = NavSatStatus.SERVICE_GPS
        msg.latitude, msg.longitude, msg.altitude = fix.latitude, fix.longitude, fix.altitude
        msg.position_covariance = [fix.horizontal_variance, 0.0, 0.0,
                                   0.0, fix.horizontal_variance, 0.0,
                                   0.0, 0.0, fix.vertical_variance]
        msg.position_covariance_type = NavSatFix.COVARIANCE_TYPE_DIAGONAL_KNOWN
        return msg

    def _scan_msg(self, name: str, stamp: Time, ranges: np.ndarray) -> LaserScan:
        laser = self.sim.models.laser
        msg = LaserScan()
        msg.header.stamp = stamp
        msg.header.frame_id = self._frame(name, 'laser')
        msg.angle_min, msg.angle_max = float(laser.angle_min), float(laser.angle_max)
        msg.angle_increment = float(laser.angle_increment)
        msg.scan_time = 1.0 / self.sim.rates.scan if self.sim.rates.scan > 0 else 0.0
        msg.range_min, msg.range_max = float(laser.range_min), float(laser.range_max)
        msg.ranges = np.asarray(ranges, dtype=np.float32).tolist()
        return msg

    def _publish_truth(self, sim_time: float) -> None:
        stamp = self._now(sim_time)
        world = self.sim.world
        targets = PoseArray()
        targets.header.stamp, targets.header.frame_id = stamp, 'map'
        targets.poses = [convert.pose_msg(x, y, h) for (x, y), h in
                         zip(world.targets_xy(), world.target_headings())]
        self._pub_targets.publish(targets)
        robots = PoseArray()
        robots.header.stamp, robots.header.frame_id = stamp, 'map'
        robots.poses = [convert.pose_msg(*row) for row in world.robot_poses()]
        self._pub_robots.publish(robots)
        for name in world.robot_names:
            io = self._robot_io.get(name)
            if io is None:
                continue
            pose = world.robot_pose(name)
            v, w = world.robot_velocity(name)
            msg = Odometry()
            msg.header.stamp, msg.header.frame_id = stamp, 'map'
            msg.child_frame_id = self._frame(name, 'base_link')
            msg.pose.pose = convert.pose_msg(pose.x, pose.y, pose.yaw)
            msg.twist.twist.linear.x, msg.twist.twist.angular.z = v, w
            io['truth'].publish(msg)
        self._pub_obs.publish(Float64(data=float(self.sim.meter.value)))
        self._pub_count.publish(Int32(data=self.sim.observed_count()))
        self._pub_markers.publish(self._markers(stamp))

    def _markers(self, stamp: Time) -> MarkerArray:
        world = self.sim.world
        out = MarkerArray()
        clear = Marker(action=Marker.DELETEALL)
        clear.header.stamp, clear.header.frame_id = stamp, 'map'
        out.markers.append(clear)
        seen = world.observed_mask(self.sim.models.targets.max_range)
        tm = Marker(ns='targets', id=0, type=Marker.SPHERE_LIST, action=Marker.ADD)
        tm.header.stamp, tm.header.frame_id = stamp, 'map'
        tm.pose.orientation.w = 1.0
        tm.scale.x = tm.scale.y = tm.scale.z = 2.0 * world.config.target_radius
        for (x, y), s in zip(world.targets_xy(), seen):
            tm.points.append(Point(x=float(x), y=float(y), z=0.3))
            tm.colors.append(ColorRGBA(r=0.1, g=0.8, b=0.1, a=1.0) if s
                             else ColorRGBA(r=0.9, g=0.1, b=0.1, a=1.0))
        out.markers.append(tm)
        rng = self.sim.models.targets.max_range
        circle = [Point(x=rng * math.cos(a), y=rng * math.sin(a))
                  for a in np.linspace(0.0, 2.0 * math.pi, 49)]
        for i, name in enumerate(world.robot_names):
            pose = world.robot_pose(name)
            body = Marker(ns='robots', id=i, type=Marker.CYLINDER, action=Marker.ADD)
            body.header.stamp, body.header.frame_id = stamp, 'map'
            body.pose = convert.pose_msg(pose.x, pose.y, pose.yaw)
            body.scale.x = body.scale.y = 2.0 * world.config.robot_radius
            body.scale.z = 0.8
            body.color = ColorRGBA(r=0.2, g=0.3, b=0.9, a=1.0)
            label = Marker(ns='robot_names', id=i, type=Marker.TEXT_VIEW_FACING,
                           action=Marker.ADD, text=name)
            label.header.stamp, label.header.frame_id = stamp, 'map'
            label.pose = convert.pose_msg(pose.x, pose.y, 0.0)
            label.pose.position.z = 1.4
            label.scale.z = 0.6
            label.color = ColorRGBA(r=1.0, g=1.0, b=1.0, a=1.0)
            ring = Marker(ns='sensing_range', id=i, type=Marker.LINE_STRIP, action=Marker.ADD)
            ring.header.stamp, ring.header.frame_id = stamp, 'map'
            ring.pose = convert.pose_msg(pose.x, pose.y, 0.0)
            ring.scale.x = 0.05
            ring.color = ColorRGBA(r=0.2, g=0.3, b=0.9, a=0.6)
            ring.points = circle
            out.markers += [body, label, ring]
        return out

    # -- inputs ---------------------------------------------------------------------------

    def _on_cmd(self, name: str, msg: Twist) -> None:
        v, w = msg.linear.x, msg.angular.z
        if not (math.isfinite(v) and math.isfinite(w)):
            self._warn(f'{name}/cmd_vel: non-finite command dropped')
            return
        self.sim.world.command(name, v, w)

    def _on_spawn(self, msg: String) -> None:
        parts = msg.data.split()
        try:
            if not parts or not NAME_RE.match(parts[0]) or len(parts) not in (1, 4):
                raise ValueError('expected "name" or "name x y yaw"')
            name = parts[0]
            pose = Pose2D(*map(float, parts[1:])) if len(parts) == 4 else None
            pose = self.sim.add_robot(name, pose)
        except (ValueError, RuntimeError) as error:
            self._warn_input(f'sim/spawn {msg.data!r} refused: {error}')
            return
        self._open_robot(name)
        self.get_logger().info(f'spawned robot {name} at ({pose.x:.2f}, {pose.y:.2f}, '
                               f'{pose.yaw:.2f})')

    def _on_remove(self, msg: String) -> None:
        name = msg.data.strip()
        if not self.sim.remove_robot(name):
            self._warn_input(f'sim/remove: no robot {name!r}')
            return
        self._close_robot(name)
        self.get_logger().info(f'removed robot {name}')

    def _on_spawn_target(self, msg: String) -> None:
        parts = msg.data.split()
        try:
            if len(parts) not in (0, 2):
                raise ValueError('expected "" or "x y"')
            tid = self.sim.world.add_target([float(v) for v in parts] if parts else None)
        except (ValueError, RuntimeError) as error:
            self._warn_input(f'sim/spawn_target {msg.data!r} refused: {error}')
            return
        self.get_logger().info(f'spawned target {tid}')

    def _on_remove_target(self, msg: String) -> None:
        try:
            tid = int(msg.data.strip())
        except ValueError:
            tid = None
        if tid is None or not self.sim.world.remove_target(tid):
            self._warn_input(f'sim/remove_target: no target {msg.data!r}')
            return
        self.get_logger().info(f'removed target {tid}')


def main(args=None):
    """Run the sim_world node."""
    return run_node(SimWorldNode, args)


if __name__ == '__main__':
    raise SystemExit(main())
