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
RMP base kinematics: odometry from the integrators, and the shaping of motion commands.

:class:`WheelOdometry` turns the RMP's int32 integrators (wheel distances, yaw) into a planar
pose, with the 32-bit wrap-around handled and implausible jumps (an integrator reset, a
reboot) absorbed. :class:`CommandShaper` turns cmd_vel requests into the velocities to send:
finite-checked, clamped, acceleration-limited, and zeroed when requests stop arriving.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Optional

from region_tracking.core.geometry import Pose2D, wrap_angle
from region_tracking.core.rmp_protocol import RmpType

_MOD32 = 1 << 32


def int32_delta(new: int, old: int) -> int:
    """Signed difference new - old of two int32 counters, across the 32-bit wrap-around."""
    d = (new - old) % _MOD32
    return d - _MOD32 if d >= (1 << 31) else d


@dataclass(frozen=True)
class OdometryStep:
    """What one update of :class:`WheelOdometry` changed."""

    distance: float
    dyaw: float
    rebaselined: bool


class WheelOdometry:
    """
    Dead reckoning from the integrated left/right wheel distances and the integrated yaw.

    Forward distance is the mean of the two wheels; heading follows the RMP's integrated yaw
    (CCW positive). A step longer than max_step metres or turning more than max_yaw_step
    radians is not motion but a reset of the integrators: the baseline is taken again.
    """

    def __init__(self, rmp: RmpType, max_step: float = 0.5, max_yaw_step: float = 1.0):
        """Odometry for an RMP of type rmp; steps beyond the limits re-baseline."""
        self.rmp = rmp
        self.max_step = max_step
        self.max_yaw_step = max_yaw_step
        self.pose = Pose2D(0.0, 0.0, 0.0)
        self.distance = 0.0
        self.rebaselines = 0
        self._last: Optional[tuple[int, int, int]] = None

    def reset(self, pose: Pose2D = Pose2D(0.0, 0.0, 0.0)) -> None:
        """Set the pose and take the next reading as the new baseline."""
        self.pose = pose
        self._last = None

    def update(self, left_counts: int, right_counts: int, yaw_counts: int) -> OdometryStep:
        """Advance the pose with one reading of the integrators (raw int32 counts)."""
        reading = (int(left_counts), int(right_counts), int(yaw_counts))
        if self._last is None:
            self._last = reading
            return OdometryStep(0.0, 0.0, True)
        dl = int32_delta(reading[0], self._last[0]) / self.rmp.counts_per_m
        dr = int32_delta(reading[1], self._last[1]) / self.rmp.counts_per_m
        dyaw = int32_delta(reading[2], self._last[2]) / self.rmp.counts_per_rad
        self._last = reading
        ds = 0.5 * (dl + dr)
        if abs(ds) > self.max_step or abs(dyaw) > self.max_yaw_step:
            self.rebaselines += 1
            return OdometryStep(0.0, 0.0, True)
        heading = self.pose.yaw + 0.5 * dyaw
        self.pose = Pose2D(self.pose.x + ds * math.cos(heading),
                           self.pose.y + ds * math.sin(heading),
                           wrap_angle(self.pose.yaw + dyaw))
        self.distance += abs(ds)
        return OdometryStep(ds, dyaw, False)


def slew(current: float, target: float, max_rate: float, dt: float) -> float:
    """Move current toward target by at most max_rate * dt."""
    step = max_rate * max(dt, 0.0)
    return current + max(-step, min(step, target - current))


@dataclass(frozen=True)
class ShapedCommand:
    """The velocities to send now and why."""

    linear: float
    angular: float
    timed_out: bool
    enabled: bool


@dataclass(frozen=True)
class ShaperPreview:
    """
    What :meth:`CommandShaper.step` would do at time now, not done yet.

    :meth:`CommandShaper.commit` does it, if the shaper has not changed since (version).
    """

    now: float
    command: ShapedCommand
    target: tuple[float, float]
    version: int


class StalePreviewError(ValueError):
    """A preview committed after the shaper changed (a request, stop, limits, a commit)."""


class CommandShaper:
    """
    From cmd_vel requests to the command to send at each keepalive tick.

    Requests are refused when not finite, clamped to the velocity limits, and approached with
    the acceleration limits. When no request came for motor_timeout seconds, when disabled,
    or after stop(), the output is zero at once (the RMP's own controller decelerates).

    :meth:`step` is :meth:`preview` then :meth:`commit`: a command can be computed ahead for
    a later time (the next keep-alive deadline) and committed only when it is sent. Every
    change of state increments :attr:`version`, so a preview knows whether it still holds.
    """

    def __init__(self, max_linear: float, max_angular: float, max_linear_accel: float,
                 max_angular_accel: float, motor_timeout: float):
        """Set the limits (m/s, rad/s, m/s^2, rad/s^2, s)."""
        self._version = 0
        self.configure(max_linear, max_angular, max_linear_accel, max_angular_accel,
                       motor_timeout)
        self.enabled = True
        self._target = (0.0, 0.0)
        self._output = (0.0, 0.0)
        self._last_request: Optional[float] = None
        self._last_step: Optional[float] = None

    @property
    def version(self) -> int:
        """Return the count of state changes so far (requests taken, stops, limits, commits)."""
        return self._version

    def configure(self, max_linear: float, max_angular: float, max_linear_accel: float,
                  max_angular_accel: float, motor_timeout: float) -> None:
        """Change the limits."""
        self.max_linear = max_linear
        self.max_angular = max_angular
        self.max_linear_accel = max_linear_accel
        self.max_angular_accel = max_angular_accel
        self.motor_timeout = motor_timeout
        self._version += 1

    def request(self, linear: float, angular: float, now: float) -> Optional[str]:
        """Take a cmd_vel request at time now (s); return None, or why it was refused."""
        if not (math.isfinite(linear) and math.isfinite(angular)):
            return f'non-finite cmd_vel (linear {linear!r}, angular {angular!r})'
        if not self.enabled:
            return 'the base is disabled (call the enable service)'
        self._target = (max(-self.max_linear, min(self.max_linear, linear)),
                        max(-self.max_angular, min(self.max_angular, angular)))
        self._last_request = now
        self._version += 1
        return None

    def stop(self) -> None:
        """Zero target and output at once; later requests are taken again."""
        self._target = (0.0, 0.0)
        self._output = (0.0, 0.0)
        self._last_request = None
        self._version += 1

    def set_enabled(self, enabled: bool) -> None:
        """Enable or disable motion; disabling stops at once."""
        self.enabled = enabled
        self._version += 1
        if not enabled:
            self.stop()

    @property
    def output(self) -> tuple[float, float]:
        """Return the last (linear, angular) committed (returned by :meth:`step`)."""
        return self._output

    def timed_out_at(self, now: float) -> bool:
        """Return True if a command at time now (s) is zero for want of a recent request."""
        return self._last_request is None or now - self._last_request > self.motor_timeout

    def preview(self, now: float) -> ShaperPreview:
        """Return what :meth:`step` at time now (s) would do, changing nothing."""
        dt = 0.0 if self._last_step is None else now - self._last_step
        timed_out = self.timed_out_at(now)
        if timed_out or not self.enabled:
            target = (0.0, 0.0)
            output = (0.0, 0.0)
        else:
            target = self._target
            output = (slew(self._output[0], target[0], self.max_linear_accel, dt),
                      slew(self._output[1], target[1], self.max_angular_accel, dt))
        return ShaperPreview(now, ShapedCommand(output[0], output[1], timed_out, self.enabled),
                             target, self._version)

    def commit(self, preview: ShaperPreview) -> ShapedCommand:
        """
        Do what preview computed (the command was sent) and return its command.

        Raise :class:`StalePreviewError` if the shaper changed since the preview.
        """
        if preview.version != self._version:
            raise StalePreviewError(f'preview of version {preview.version} committed at '
                                    f'version {self._version}')
        command = preview.command
        self._last_step = preview.now
        self._target = preview.target
        self._output = (command.linear, command.angular)
        self._version += 1
        return command

    def step(self, now: float) -> ShapedCommand:
        """Return the command to send at time now (s), and commit it."""
        return self.commit(self.preview(now))
