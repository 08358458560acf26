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
rmp_driver: a Segway RMP 50/100/200/400 base over serial (RS-232, FTDI USB) or CAN.

cmd_vel (geometry_msgs/Twist, reliable) becomes 0x0413 command frames re-sent at
keepalive_rate; when cmd_vel stops for motor_timeout, zero is commanded. Publishes odom
(nav_msgs/Odometry), rmp/imu (sensor_msgs/Imu: pitch, roll and rates) and battery
(sensor_msgs/BatteryState: the voltage and the percentage from it; what the base does not
measure is NaN), all reliable (REP 2003: a driver publishes sensor data with the default
reliable profile; subscribers choose best effort), covariances from parameters, and
/diagnostics. Services ~/stop (Trigger), ~/enable (SetBool) and ~/reset_integrators
(Trigger). The protocol lives in core/rmp_protocol.py, odometry and command shaping in
core/rmp_kinematics.py, the link in drivers/, the messages in ros/convert.py; this file is
plumbing.
"""

from __future__ import annotations

import collections
from dataclasses import dataclass
import math
import sys
import threading
import time
from typing import Optional

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rclpy.clock import Clock, ClockType
from region_tracking.core import rmp_protocol as rp
from region_tracking.core.frames import FrameConfig, Frames
from region_tracking.core.node_configs import RmpDriverConfig
from region_tracking.core.rmp_kinematics import CommandShaper, ShaperPreview, WheelOdometry
from region_tracking.drivers.can_transport import CanTransport
from region_tracking.drivers.keepalive import KeepAliveThread
from region_tracking.drivers.link import RmpLink
from region_tracking.drivers.serial_transport import SerialTransport
from region_tracking.drivers.transport import Backoff
from region_tracking.ros import convert
from region_tracking.ros.guarded_node import GuardedNode
from region_tracking.ros.parameters import (add_combination_check, config_from, declare_parameters,
                                            param_specs, validate_config)
from region_tracking.ros.qos import DRIVER_QOS, RELIABLE_QOS
from region_tracking.ros.tf import TfBroadcaster, transform as tf_transform
from region_tracking.ros.throttle import ThrottledWarnings
from region_tracking.runtime.spin import run_node
from region_tracking.runtime.stop import STOPPING
from sensor_msgs.msg import BatteryState, Imu
from std_srvs.srv import SetBool, Trigger


CONFIG_PARAMS = ('velocity_scale', 'acceleration_scale', 'turn_rate_scale', 'gain_schedule',
                 'current_limit_scale', 'balance_lockout', 'operational_mode')
SHAPER_PARAMS = ('max_linear_velocity', 'max_angular_velocity', 'max_linear_acceleration',
                 'max_angular_acceleration', 'motor_timeout')

#: The parameters (declared once: region_tracking.core.node_configs and core/frames.py).
PARAMS = param_specs(RmpDriverConfig, FrameConfig)


@dataclass(frozen=True)
class PreparedFrame:
    """
    The command frame for one keep-alive deadline, computed ahead (after the previous write).

    Valid at its tick only if nothing it was computed from changed: the shaper (version), the
    configuration queue (config_version), the link (still streaming, no loss since).
    """

    deadline: float
    preview: ShaperPreview
    config: Optional[tuple]
    config_version: int
    losses: int
    msg: rp.CanMessage


def _finite_status(s: rp.RmpStatus) -> bool:
    return all(math.isfinite(v) for v in (
        s.pitch, s.roll, s.pitch_rate, s.roll_rate, s.yaw_rate, s.left_wheel_speed,
        s.right_wheel_speed, s.ui_battery_voltage, s.powerbase_battery_voltage))


class RmpDriverNode(GuardedNode):
    """The Segway RMP driver node (see the module docstring)."""

    def __init__(self, **kwargs):
        """Declare parameters, open the link in the background, start the timers."""
        super().__init__('rmp_driver', **kwargs)
        self._warn = ThrottledWarnings(self.get_logger(), 5.0)
        self._warn_link = ThrottledWarnings(self.get_logger(), 30.0)
        self._warn_line = ThrottledWarnings(self.get_logger(), 10.0)
        self.params = declare_parameters(self, PARAMS, on_change=self._on_params)
        add_combination_check(self, self.params, validate_config(RmpDriverConfig))
        add_combination_check(self, self.params, validate_config(FrameConfig))
        p = self.params
        self.frames = Frames.of(config_from(FrameConfig, p), self.get_namespace())
        self._tf = TfBroadcaster(self)  # odom -> base_link, REP 105
        self.rmp = rp.rmp_type(p['rmp_type'])
        self.layout = p['config_param_layout']
        self.shaper = CommandShaper(*self._shaper_limits())
        self.shaper.set_enabled(p['start_enabled'])
        self.odometry = WheelOdometry(self.rmp)
        self._statuses: collections.deque = collections.deque(maxlen=400)
        self._config_queue: collections.deque = collections.deque()
        self._last_status: rp.RmpStatus | None = None
        self._lock = threading.Lock()
        #: the shaper, the configuration queue and the prepared frame: the keep-alive thread,
        #: the executor's callbacks and the link thread (on_streaming)
        self._command_lock = threading.Lock()
        #: the order of frames on the link: taken before _command_lock by whoever takes a
        #: frame and writes it after releasing _command_lock (keep-alive, ~/stop), so that a
        #: frame taken before a stop is never written after the stop's zero
        self._send_lock = threading.Lock()
        #: incremented with every change of _config_queue (under _command_lock)
        self._config_version = 0
        self._prepared: Optional[PreparedFrame] = None
        self._prepared_sent = 0
        self._computed_sent = 0
        self._max_write_late = 0.0
        self._dropped_cmds = 0
        self._last_shaped = None
        self._reported_errors = (0, 0, 0)

        if p['interface'] == 'serial':
            transport = SerialTransport(p['port'], p['baud'])
        else:
            extra = {'port': p['can_port']} if p['can_port'] else {}
            transport = CanTransport(p['can_interface'], p['can_channel'], p['can_bitrate'],
                                     **extra)
        decoder = rp.StatusDecoder(self.rmp, p['commanded_yaw_divisor'])
        self._zero_msg = rp.command_message(0.0, 0.0, self.rmp)
        self.link = RmpLink(transport, decoder, self._statuses.append,
                            self._zero_msg, log=self._link_log,
                            backoff=Backoff(p['reconnect_initial'], p['reconnect_max']),
                            status_timeout=p['status_timeout'],
                            on_streaming=self._queue_config)

        self.odom_pub = self.create_publisher(Odometry, 'odom', DRIVER_QOS)
        self.imu_pub = self.create_publisher(Imu, 'rmp/imu', DRIVER_QOS)
        self.battery_pub = self.create_publisher(BatteryState, 'battery', DRIVER_QOS)
        self.diag_pub = self.create_publisher(DiagnosticArray, '/diagnostics', 10)
        self.create_subscription(Twist, 'cmd_vel', self._on_cmd_vel, RELIABLE_QOS)
        self.create_service(Trigger, '~/stop', self._on_stop)
        self.create_service(SetBool, '~/enable', self._on_enable)
        self.create_service(Trigger, '~/reset_integrators', self._on_reset_integrators)
        # The keep-alive has a thread of its own (drivers/keepalive.py: on time whatever the
        # executor is doing); the timers run on the steady clock: the base must hear from us
        # every 10-300 ms and its data comes at its own pace, whatever /clock does under
        # use_sim_time. Message stamps use ROS time.
        # Its deadlines are on the clock of motor_timeout and the slew limits (_now).
        self.keepalive = KeepAliveThread(1.0 / p['keepalive_rate'], self._on_keepalive,
                                         name='rmp_keepalive', on_error=self._on_tick_error,
                                         clock=self._now)
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(1.0 / p['publish_rate'], self._on_publish, clock=steady)
        self.create_timer(p['diagnostics_period'], self._on_diagnostics, clock=steady)
        self.get_logger().info(
            f'RMP driver ({p["rmp_type"]}) on {transport.description}; keepalive '
            f'{p["keepalive_rate"]:.0f} Hz, motor_timeout {p["motor_timeout"]} s')
        self.link.start()
        self.keepalive.start()

    # -- parameters -------------------------------------------------------------------------
    def _shaper_limits(self) -> tuple:
        p = self.params
        return (min(p['max_linear_velocity'], self.rmp.max_velocity),
                min(p['max_angular_velocity'], rp.MAX_YAW_RATE),
                p['max_linear_acceleration'], p['max_angular_acceleration'],
                p['motor_timeout'])

    def _config_commands(self, names) -> list:
        p = self.params
        out = []
        for name in names:
            if name == 'velocity_scale':
                out.append(rp.config_max_velocity_scale(p[name]))
            elif name == 'acceleration_scale':
                out.append(rp.config_max_acceleration_scale(p[name]))
            elif name == 'turn_rate_scale':
                out.append(rp.config_max_turn_rate_scale(p[name]))
            elif name == 'gain_schedule':
                out.append(rp.config_gain_schedule(p[name]))
            elif name == 'current_limit_scale':
                out.append(rp.config_current_limit_scale(p[name]))
            elif name == 'balance_lockout':
                out.append(rp.config_balance_lockout(p[name]))
            elif name == 'operational_mode' and p[name] != 'keep':
                out.append(rp.config_operational_mode(p[name]))
        return out

    def _queue_config(self) -> None:
        """Queue every configuration command (when status starts to flow, after each connect)."""
        commands = self._config_commands(CONFIG_PARAMS)
        with self._command_lock:
            if len(self._config_queue) < 4 * len(CONFIG_PARAMS):
                self._extend_config_locked(commands)

    def _extend_config_locked(self, commands: list) -> None:
        self._config_queue.extend(commands)
        self._config_version += 1

    def _on_params(self, changed: dict) -> None:
        if any(name in SHAPER_PARAMS for name in changed):
            with self._command_lock:
                self.shaper.configure(*self._shaper_limits())
        names = [name for name in CONFIG_PARAMS if name in changed]
        if names:
            commands = self._config_commands(names)
            with self._command_lock:
                self._extend_config_locked(commands)
            self.get_logger().info(f'configuration changed, sending: {", ".join(names)}')

    # -- link -------------------------------------------------------------------------------
    def _link_log(self, level: str, text: str, throttled: bool) -> None:
        logger = self.get_logger()
        if level == 'info':
            logger.info(text)
        elif throttled:
            self._warn_link(text)
        elif level == 'warn':
            logger.warning(text)
        else:
            logger.error(text)

    # -- commands ---------------------------------------------------------------------------
    @staticmethod
    def _now() -> float:
        # motor_timeout and the acceleration limits run on the steady clock, not ROS time:
        # a paused or stalled /clock must never keep a real base moving. Stamps use ROS time.
        return time.monotonic()

    def _on_cmd_vel(self, msg: Twist) -> None:
        linear, angular = msg.linear.x, msg.angular.z
        with self._command_lock:
            reason = self.shaper.request(linear, angular, self._now())
        if reason is not None:
            self._dropped_cmds += 1
            self._warn(f'cmd_vel dropped: {reason}', key='cmd_vel dropped')
            return
        # the request made the prepared frame stale: prepare the next deadline's again, here
        # rather than in the keep-alive tick
        self._prepare(self.keepalive.next_deadline)

    def _on_tick_error(self, error: BaseException) -> None:
        # the guard's throttled report (traceback the first time, then counts), as for any
        # callback; the keep-alive thread goes on either way
        self._failures().report(error, 'keep-alive tick', self)

    # The keep-alive tick (keep-alive thread). After each write the frame of the next deadline
    # is computed ahead (_prepare: the shaper's preview at that deadline, the configuration
    # command at the head of the queue, encoded), committing nothing. At the deadline, if
    # nothing it was computed from changed, the tick takes those bytes and commits the
    # preview under the lock (a few comparisons and assignments) and writes them: the tick
    # after waking is one write. Anything else (no prepared frame, another deadline, a
    # cmd_vel, ~/stop, ~/enable, new limits, a configuration command queued, the link not
    # streaming or lost since, STOPPING, motor_timeout passed since the preview) takes the
    # path that computes the command at the tick, as before. A cmd_vel prepares the frame
    # again in its own callback.
    def _on_keepalive(self) -> None:
        """Send the prepared or shaped command (zero without a streaming base)."""
        deadline = self.keepalive.deadline
        with self._send_lock:
            with self._command_lock:
                now = self._now()
                frame = self._take_prepared_locked(deadline, now)
                if frame is None:
                    shaped, config = self._shape_locked(now)
            msg: Optional[rp.CanMessage]
            if frame is not None:
                msg, config = frame.msg, frame.config
            elif shaped is None or isinstance(shaped, rp.CanMessage):
                msg = shaped                       # nothing to send, or the zero message
            else:
                msg = self._encode(shaped, config)
            sent = self.link.send(msg) if msg is not None else False
            written = self._now()
        if msg is not None:
            if deadline is not None:
                self._max_write_late = max(self._max_write_late, written - deadline)
            if frame is not None:
                self._prepared_sent += 1
            else:
                self._computed_sent += 1
        if config is not None and not sent:
            with self._command_lock:
                self._config_queue.appendleft(config)
                self._config_version += 1
        self._prepare(self.keepalive.next_deadline)

    def _take_prepared_locked(self, deadline: Optional[float],
                              now: float) -> Optional[PreparedFrame]:
        """Return the prepared frame, committed, if it is the one to send now; else None."""
        frame, self._prepared = self._prepared, None
        if (frame is None or frame.deadline != deadline or STOPPING.is_set()
                or frame.preview.version != self.shaper.version
                or frame.config_version != self._config_version
                or not self.link.streaming or frame.losses != self.link.losses
                or (not frame.preview.command.timed_out and self.shaper.timed_out_at(now))):
            return None
        self._last_shaped = self.shaper.commit(frame.preview)
        if frame.config is not None:
            self._config_queue.popleft()     # frame.config: the queue is as it was
            self._config_version += 1
        return frame

    def _shape_locked(self, now: float) -> tuple:
        """
        Shape the command at now; return (velocities or the zero message or None, config).

        The velocities are (linear, angular), to encode; None: nothing to send.
        """
        if STOPPING.is_set():
            # Ctrl-C / SIGTERM: the process is stopping; the keep-alive outlives the
            # executor for a moment, and sends zero in it, not the last command
            self.shaper.stop()
        if not self.link.streaming:
            # A base we do not hear from gets only zero (keepalive); motion restarts from
            # zero, ramped, with the next cmd_vel once status flows again.
            self.shaper.stop()
            self._last_shaped = self.shaper.step(now)
            return (self._zero_msg if self.link.is_open else None), None
        shaped = self.shaper.step(now)
        self._last_shaped = shaped
        config = self._config_queue.popleft() if self._config_queue else None
        if config is not None:
            self._config_version += 1
        return (shaped.linear, shaped.angular), config

    def _encode(self, velocities: tuple, config: Optional[tuple]) -> Optional[rp.CanMessage]:
        config_id, config_param = config if config is not None else (rp.CFG_NONE, 0)
        try:
            return rp.command_message(velocities[0], velocities[1], self.rmp, config_id,
                                      config_param, self.layout)
        except rp.ProtocolError as error:  # cannot happen with finite shaped values
            self._warn(f'command not encoded: {error}', key='command not encoded',
                       level='error')
            return None

    def _prepare(self, deadline: Optional[float]) -> None:
        """
        Compute the frame of the keep-alive deadline ahead of it, committing nothing.

        The shaper is previewed at the deadline, or now if that is later (a frame never
        predates the request it carries; at the tick, motor_timeout is checked again at the
        real time). Computed outside the lock and kept only if nothing changed meanwhile
        (the versions, compared under the lock, say so).
        """
        losses = self.link.losses        # before streaming: a loss after it changes losses
        if deadline is None or STOPPING.is_set() or not self.link.streaming:
            return
        at = max(deadline, self._now())
        with self._command_lock:
            version, config_version = self.shaper.version, self._config_version
            config = self._config_queue[0] if self._config_queue else None
        # outside the lock: any change to the shaper meanwhile changes its version
        preview = self.shaper.preview(at)
        if preview.version != version:
            return
        command = preview.command
        msg = self._encode((command.linear, command.angular), config)
        if msg is None:
            return
        frame = PreparedFrame(deadline, preview, config, config_version, losses, msg)
        with self._command_lock:
            if (self.shaper.version == version and self._config_version == config_version
                    and (self._prepared is None or self._prepared.deadline <= deadline)):
                self._prepared = frame

    def _on_stop(self, request, response):
        # under _send_lock: a frame the keep-alive took before this stop is written before
        # the zero, not after it
        with self._send_lock:
            with self._command_lock:
                self.shaper.set_enabled(False)
                self._prepared = None
            sent = self.link.send(self._zero_msg)
        response.success = True
        response.message = ('base stopped and disabled; call ~/enable to move again'
                            + ('' if sent else ' (link down: nothing sent)'))
        self.get_logger().info(response.message)
        return response

    def _on_enable(self, request, response):
        with self._command_lock:
            self.shaper.set_enabled(bool(request.data))
        response.success = True
        response.message = 'base enabled' if request.data else 'base stopped and disabled'
        self.get_logger().info(response.message)
        return response

    def _on_reset_integrators(self, request, response):
        if not self.link.streaming:
            response.success = False
            response.message = 'RMP link is down: integrators not reset'
            return response
        with self._command_lock:
            self._extend_config_locked([rp.config_reset_integrators(rp.RESET_ALL)])
        with self._lock:
            self.odometry.reset()
        response.success = True
        response.message = 'integrators reset requested; odometry restarts at zero'
        self.get_logger().info(response.message)
        return response

    # -- status -----------------------------------------------------------------------------
    def _publish(self, publisher, msg) -> None:
        """Publish, unless the context is going down (SIGINT can land mid-callback)."""
        if not self.context.ok():
            return
        try:
            publisher.publish(msg)
        except Exception as error:  # noqa: B902 - rclpy raises RCLError (private type)
            if self.context.ok():
                self._warn(f'publish on {publisher.topic_name} failed: {error}',
                           key=f'publish {publisher.topic_name}', level='error')

    def _on_publish(self) -> None:
        latest = None
        while self._statuses:
            status = self._statuses.popleft()
            if not _finite_status(status):
                continue
            with self._lock:
                self.odometry.update(status.left_wheel_counts, status.right_wheel_counts,
                                     status.yaw_counts)
            latest = status
        if latest is None:
            return
        self._last_status = latest
        stamp = self.get_clock().now().to_msg()
        self._publish(self.odom_pub, self._odometry_msg(latest, stamp))
        self._tf.send([tf_transform(self.frames.odom, self.frames.base, stamp,
                                    self.odometry.pose)])
        self._publish(self.imu_pub, self._imu_msg(latest, stamp))

    def _odometry_msg(self, s: rp.RmpStatus, stamp) -> Odometry:
        p = self.params
        return convert.wheel_odometry_msg(
            self.odometry.pose, 0.5 * (s.left_wheel_speed + s.right_wheel_speed), s.yaw_rate,
            stamp, self.frames.odom, self.frames.base, p['odom_pose_variances'],
            p['odom_twist_variances'])

    def _imu_msg(self, s: rp.RmpStatus, stamp) -> Imu:
        p = self.params
        return convert.tilt_imu_msg(s.roll, s.pitch, (s.roll_rate, s.pitch_rate, s.yaw_rate),
                                    stamp, self.frames.base, p['imu_tilt_stddev'],
                                    p['imu_rate_stddev'])

    def _on_diagnostics(self) -> None:
        stamp = self.get_clock().now().to_msg()
        s = self._last_status
        stats = self.link.stats()
        self._log_line_errors(stats)
        status = DiagnosticStatus()
        status.name = 'rmp_driver: Segway RMP base'
        status.hardware_id = self.link.transport.description
        if not stats['streaming']:
            status.level = DiagnosticStatus.ERROR
            status.message = ('no RMP status: ' + (stats['last_error'] or 'connecting'))
        elif s is not None and s.fault_status:
            status.level = DiagnosticStatus.WARN
            status.message = f'RMP reports faults {s.fault_status:#06x}'
        else:
            status.level = DiagnosticStatus.OK
            status.message = 'streaming'
        shaped = self._last_shaped
        values = {
            'enabled': self.shaper.enabled,
            'cmd_vel_timed_out': shaped.timed_out if shaped else True,
            'commanded_linear': f'{self.shaper.output[0]:.3f}',
            'commanded_angular': f'{self.shaper.output[1]:.3f}',
            'cmd_vel_dropped': self._dropped_cmds,
            'odometry_rebaselines': self.odometry.rebaselines,
            'keepalive_ticks': self.keepalive.ticks,
            'keepalive_max_late_ms': f'{1e3 * self.keepalive.max_late:.1f}',
            # deadline to the return of the write (the tick's start is keepalive_max_late_ms)
            'keepalive_max_write_late_ms': f'{1e3 * self._max_write_late:.1f}',
            'keepalive_prepared_frames': self._prepared_sent,
            'keepalive_computed_frames': self._computed_sent,
            'keepalive_skipped': self.keepalive.skipped,
            'keepalive_scheduling': self.keepalive.scheduling,
        }
        values.update(stats)
        if s is not None:
            values.update({
                'ui_battery_voltage': f'{s.ui_battery_voltage:.2f}',
                'powerbase_battery_voltage': f'{s.powerbase_battery_voltage:.2f}',
                'operational_mode': s.mode_name, 'gain_schedule': s.gain_name,
                'motors_enabled': s.motors_enabled, 'balance_mode': s.balance_mode,
                'fault_status': f'{s.fault_status:#06x}',
                'rmp_commanded_velocity': f'{s.commanded_velocity:.3f}',
                'rmp_commanded_yaw_rate': f'{s.commanded_yaw_rate:.3f}',
            })
        status.values = [KeyValue(key=k, value=str(v)) for k, v in values.items()]
        array = DiagnosticArray()
        array.header.stamp = stamp
        array.status = [status]
        self._publish(self.diag_pub, array)
        if s is not None and stats['streaming']:
            self._publish(self.battery_pub, self._battery_msg(s, stamp))

    def _log_line_errors(self, stats: dict) -> None:
        """Warn (throttled) when bad frames, stray bytes or incomplete cycles were seen."""
        errors = (stats.get('bad_checksum', 0) + stats.get('bad_channel', 0)
                  + stats.get('bad_frames', 0), stats.get('garbage_bytes', 0),
                  stats.get('incomplete_cycles', 0))
        if any(now > before for now, before in zip(errors, self._reported_errors)):
            self._warn_line(
                f'line errors on {self.link.transport.description}: {errors[0]} bad frames, '
                f'{errors[1]} stray bytes, {errors[2]} incomplete status cycles so far '
                '(dropped; see /diagnostics)')
        self._reported_errors = errors

    def _battery_msg(self, s: rp.RmpStatus, stamp) -> BatteryState:
        p = self.params
        return convert.battery_msg(s.powerbase_battery_voltage, p['battery_empty_voltage'],
                                   p['battery_full_voltage'], stamp, self.frames.base,
                                   'powerbase')

    def destroy_node(self) -> None:
        """Stop the keep-alive, send a zero command, stop the link thread, destroy the node."""
        self.keepalive.stop()
        self.link.stop(send_zero=True)
        super().destroy_node()


def main(args=None):
    """Console-script entry point: rmp_driver."""
    return run_node(RmpDriverNode, args)


if __name__ == '__main__':
    sys.exit(main())
