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
One /clock subscription per process: the nodes of a process on sim time share it.

rclpy gives every node a TimeSource of its own, and each one on ``use_sim_time`` subscribes
to /clock: five subscriptions in a robot process, each message taken, converted and handled
five times (50 Hz from the sim world). :func:`share_sim_clock` makes one hidden node
(:data:`HUB_NAME`, no parameter services, no /rosout) whose public TimeSource feeds the clocks
of every node on sim time, and withdraws those nodes' own /clock subscriptions (public
``Node.subscriptions`` and ``destroy_subscription``). Each node keeps its own TimeSource and
``use_sim_time`` parameter: set to false, its clock is on wall time (the hub's updates of an
inactive ROS clock are ignored); set to true again, its TimeSource subscribes once more.
"""

from __future__ import annotations

from typing import Optional, Sequence

from rclpy.clock import ROSClock
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.time_source import CLOCK_TOPIC, TimeSource
from region_tracking.ros.guarded_node import GuardedNode

#: The hidden node that holds a process's one /clock subscription (a leading _ hides it;
#: one per namespace, as every robot process has its own; a fixed name, so an SROS2 policy
#: can give it a profile).
HUB_NAME = '_sim_clock'


def clock_subscriptions(node: Node) -> list:
    """Return the node's subscriptions to /clock (after remapping)."""
    clock = node.resolve_topic_name(CLOCK_TOPIC)
    return [sub for sub in node.subscriptions if sub.topic_name == clock]


class SimClockHub(GuardedNode):
    """The hidden node whose one /clock subscription drives the clocks of the others."""

    def __init__(self) -> None:
        # Its own use_sim_time is false (its own TimeSource does nothing); nobody can set it
        # (no parameter services), so nothing but the process turns the shared source off.
        # Global arguments apply: the namespace, and a remap of /clock.
        super().__init__(HUB_NAME, enable_rosout=False,
                         start_parameter_services=False,
                         parameter_overrides=[Parameter('use_sim_time', value=False)])
        self.source = TimeSource(node=self)
        self.source.ros_time_is_active = True     # subscribes to /clock on this node


def share_sim_clock(nodes: Sequence[Node]) -> Optional[Node]:
    """
    Feed the clocks of the nodes on sim time from one /clock subscription.

    Returns the hub node to spin and destroy with the others, or None when fewer than two of
    the nodes are on sim time (nothing to share).
    """
    on_sim_time = [node for node in nodes if node.get_parameter('use_sim_time').value]
    if len(on_sim_time) < 2:
        return None
    hub = SimClockHub()
    for node in on_sim_time:
        clock = node.get_clock()
        if isinstance(clock, ROSClock):
            hub.source.attach_clock(clock)
            for sub in clock_subscriptions(node):
                node.destroy_subscription(sub)
    return hub
