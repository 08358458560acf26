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
An emulated Segway RMP base as a plain model: commands in, status cycle out, no I/O.

It reads 0x0413 commands (velocity, yaw rate, configuration commands) and 0x0412 shutdown,
follows the commanded velocities with bounded accelerations, integrates the wheel distances
and yaw into int32 counters that wrap, and produces the status cycle 0x0400..0x0407 plus
the CU status 0x0680. Its hardware watchdog brings the base to zero when no command came
for ``watchdog`` seconds (about 0.4 s on the real RMP). Time is passed in, so it runs as fast
or as slow as its caller.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Optional

from region_tracking.core import rmp_protocol as rp
from region_tracking.core.rmp_kinematics import slew

#: Hardware acceleration limits at scale 1 (m/s^2, rad/s^2).
MAX_ACCEL = 2.0
MAX_YAW_ACCEL = 4.0


@dataclass
class EmulatorEvents:
    """Counters of what the emulated base saw."""

    commands: int = 0
    config_commands: int = 0
    watchdog_trips: int = 0
    shutdowns: int = 0
    unknown_messages: int = 0


class RmpEmulator:
    """
    One emulated RMP: call :meth:`handle` for each received message, :meth:`step` to move.

    :meth:`status_cycle` returns the messages of one status cycle. ``log`` (if given) is
    called with a one-line description of each notable event (config, watchdog, shutdown).
    """

    def __init__(self, rmp: rp.RmpType, watchdog: float = 0.4, track: float = 0.54,
                 initial_counts: int = 0, mode: str = 'tractor', layout: str = 'word',
                 ui_battery: float = 12.0, powerbase_battery: float = 72.0, log=None):
        """Build an RMP of type rmp at rest; integrators start at initial_counts."""
        self.rmp = rmp
        self.watchdog = watchdog
        self.track = track
        self.layout = layout
        self.log = log or (lambda text: None)
        self.events = EmulatorEvents()
        self.mode = rp.OPERATIONAL_MODES[mode]
        self.gain_schedule = 0
        self.velocity_scale = 1.0
        self.accel_scale = 1.0
        self.turn_scale = 1.0
        self.current_limit = 1.0
        self.balance_locked = False
        self.powered = True
        self.ui_battery = ui_battery
        self.powerbase_battery = powerbase_battery
        self.faults = 0
        self.commanded = (0.0, 0.0)
        self.last_command_raw = (0, 0)
        self.velocity = 0.0
        self.yaw_rate = 0.0
        self._prev_velocity = 0.0
        self.left = float(initial_counts)
        self.right = float(initial_counts)
        self.fore_aft = float(initial_counts)
        self.yaw = float(initial_counts)
        self.time = 0.0
        self._last_command_time: Optional[float] = None
        self._watchdog_tripped = True

    # -- input ------------------------------------------------------------------------------
    def handle(self, msg: rp.CanMessage, now: float) -> None:
        """Take one message received at time now (s)."""
        if msg.can_id == rp.SHUTDOWN_ID:
            self.events.shutdowns += 1
            self.powered = False
            self.mode = rp.OPERATIONAL_MODES['power_down']
            self.commanded = (0.0, 0.0)
            self.log('shutdown 0x0412 received: powered down')
            return
        if msg.can_id != rp.CMD_ID or len(msg.data) != 8:
            self.events.unknown_messages += 1
            return
        cmd = rp.decode_command(msg, self.rmp, self.layout)
        self.events.commands += 1
        self._last_command_time = now
        if self._watchdog_tripped:
            self._watchdog_tripped = False
            self.log('command stream started')
        self.last_command_raw = (cmd.velocity_counts, cmd.yaw_rate_counts)
        self.commanded = (cmd.velocity, cmd.yaw_rate)
        if cmd.config_id != rp.CFG_NONE:
            self.events.config_commands += 1
            self._configure(cmd.config_id, cmd.config_param)

    def _configure(self, config_id: int, param: int) -> None:
        if config_id == rp.CFG_MAX_VELOCITY_SCALE:
            self.velocity_scale = min(param, 16) / 16.0
            self.log(f'config: max velocity scale {param}/16')
        elif config_id == rp.CFG_MAX_ACCELERATION_SCALE:
            self.accel_scale = min(param, 16) / 16.0
            self.log(f'config: max acceleration scale {param}/16')
        elif config_id == rp.CFG_MAX_TURN_RATE_SCALE:
            self.turn_scale = min(param, 16) / 16.0
            self.log(f'config: max turn rate scale {param}/16')
        elif config_id == rp.CFG_GAIN_SCHEDULE:
            self.gain_schedule = param
            self.log(f'config: gain schedule {rp.GAIN_NAMES.get(param, param)}')
        elif config_id == rp.CFG_CURRENT_LIMIT_SCALE:
            self.current_limit = min(param, 256) / 256.0
            self.log(f'config: current limit scale {param}/256')
        elif config_id == rp.CFG_BALANCE_LOCKOUT:
            self.balance_locked = bool(param)
            self.log(f'config: balance lockout {param}')
        elif config_id == rp.CFG_OPERATIONAL_MODE:
            if param == rp.OPERATIONAL_MODES['balance'] and self.balance_locked:
                self.log('config: balance mode refused (locked out)')
            elif param in rp.MODE_NAMES:
                self.mode = param
                self.log(f'config: operational mode {rp.MODE_NAMES[param]}')
        elif config_id == rp.CFG_RESET_INTEGRATORS:
            if param & rp.RESET_RIGHT_WHEEL:
                self.right = 0.0
            if param & rp.RESET_LEFT_WHEEL:
                self.left = 0.0
            if param & rp.RESET_YAW:
                self.yaw = 0.0
            if param & rp.RESET_FORE_AFT:
                self.fore_aft = 0.0
            self.log(f'config: reset integrators {param:#04x}')
        else:
            self.log(f'config: unknown command {config_id} ({param})')

    # -- motion -----------------------------------------------------------------------------
    @property
    def moving_allowed(self) -> bool:
        """Return True when the base is powered and in tractor or balance mode."""
        return self.powered and self.mode in (1, 2)

    def step(self, now: float) -> None:
        """Advance the base to time now (s): watchdog, velocity tracking, integrators."""
        dt = max(0.0, now - self.time)
        self.time = now
        if (self._last_command_time is None
                or now - self._last_command_time > self.watchdog):
            if not self._watchdog_tripped:
                self._watchdog_tripped = True
                self.events.watchdog_trips += 1
                self.log(f'watchdog: no command for {self.watchdog:.2f} s, stopping')
            self.commanded = (0.0, 0.0)
        target_v, target_w = self.commanded if self.moving_allowed else (0.0, 0.0)
        v_max = self.rmp.max_velocity * self.velocity_scale
        w_max = rp.MAX_YAW_RATE * self.turn_scale
        target_v = max(-v_max, min(v_max, target_v))
        target_w = max(-w_max, min(w_max, target_w))
        self._prev_velocity = self.velocity
        accel = MAX_ACCEL * max(self.accel_scale, 1.0 / 16.0)
        self.velocity = slew(self.velocity, target_v, accel, dt)
        self.yaw_rate = slew(self.yaw_rate, target_w, MAX_YAW_ACCEL, dt)
        v_left = self.velocity - 0.5 * self.track * self.yaw_rate
        v_right = self.velocity + 0.5 * self.track * self.yaw_rate
        self.left += v_left * dt * self.rmp.counts_per_m
        self.right += v_right * dt * self.rmp.counts_per_m
        self.fore_aft += self.velocity * dt * self.rmp.counts_per_m
        self.yaw += self.yaw_rate * dt * self.rmp.counts_per_rad
        self._dt = dt

    @property
    def watchdog_tripped(self) -> bool:
        """Return True while the hardware watchdog holds the base at zero."""
        return self._watchdog_tripped

    # -- output -----------------------------------------------------------------------------
    def status(self) -> rp.RmpStatus:
        """Return the current state as a status record (counters wrapped to int32)."""
        dt = getattr(self, '_dt', 0.0)
        accel = (self.velocity - self._prev_velocity) / dt if dt > 0 else 0.0
        v_left = self.velocity - 0.5 * self.track * self.yaw_rate
        v_right = self.velocity + 0.5 * self.track * self.yaw_rate
        torque = 20.0 * accel / MAX_ACCEL
        pitch = math.radians(2.0) * accel / MAX_ACCEL if self.mode == 2 else 0.0
        mode_word = (rp.CU_MOTORS_ENABLED if self.moving_allowed else 0) | (
            rp.CU_BALANCE_MODE if self.mode == 2 else 0)
        return rp.RmpStatus(
            pitch=pitch, roll=0.0, pitch_rate=0.0, roll_rate=0.0,
            left_wheel_speed=v_left, right_wheel_speed=v_right, yaw_rate=self.yaw_rate,
            servo_frames=self.time % 655.35,
            left_wheel_counts=rp.to_int32(int(round(self.left))),
            right_wheel_counts=rp.to_int32(int(round(self.right))),
            fore_aft_counts=rp.to_int32(int(round(self.fore_aft))),
            yaw_counts=rp.to_int32(int(round(self.yaw))),
            left_torque=torque, right_torque=torque,
            operational_mode=self.mode, gain_schedule=self.gain_schedule,
            ui_battery_voltage=self.ui_battery,
            powerbase_battery_voltage=self.powerbase_battery,
            commanded_velocity=self.commanded[0], commanded_yaw_rate=self.commanded[1],
            fault_status=self.faults, mode_status=mode_word, has_cu_status=True)

    def status_cycle(self) -> list[rp.CanMessage]:
        """Return the messages of one status cycle (0x0400..0x0407, 0x0680)."""
        return rp.encode_status_cycle(self.status(), self.rmp, include_cu=True)
