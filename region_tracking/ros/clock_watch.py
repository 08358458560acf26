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


"""The /clock watchdog: a node on sim time says when no /clock comes, or when it stopped."""

from __future__ import annotations

from typing import Optional

from rclpy.clock import Clock, ClockType
from rclpy.node import Node

#: How often a node on sim time without a (moving) /clock says so, s of steady time.
CLOCK_WARN_PERIOD = 5.0


def watch_clock(node: Node, period: float = CLOCK_WARN_PERIOD) -> None:
    """
    Make a node on sim time say (every period s) that no /clock came, or that it stopped.

    Without it a node on use_sim_time with no simulator or bag running only warns about the
    symptoms (no fresh pose, nothing to publish), if anything.
    """
    steady = Clock(clock_type=ClockType.STEADY_TIME)
    last_value: list[Optional[int]] = [None]     # the node clock's last value, ns
    since = [steady.now().nanoseconds * 1e-9]     # steady time it has had that value since, s

    def check() -> None:
        if not node.get_parameter('use_sim_time').value:
            return
        now = node.get_clock().now().nanoseconds
        wall = steady.now().nanoseconds * 1e-9
        if now != last_value[0]:
            last_value[0], since[0] = now, wall
            if now != 0:
                return
        waited = wall - since[0]
        if waited < period:
            return
        if now == 0:
            node.get_logger().warning(
                f'use_sim_time is true but no /clock message came in {waited:.0f} s: waiting '
                'for a simulator (sim_world publish_clock) or `ros2 bag play --clock`')
        else:
            node.get_logger().warning(
                f'use_sim_time is true and /clock has not moved for {waited:.0f} s '
                f'(stuck at {now * 1e-9:.2f} s): is the simulator or bag paused?')

    node.create_timer(period, check, clock=steady)
