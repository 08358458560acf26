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
The spin loop of a process, and the console-script ``main()`` of a one-node process.

The loop reads the stop flag (:mod:`.stop`) between spins: ``robot`` (five nodes, hundreds
of messages a second) spins in slices of :data:`SPIN_SLICE` (its loop's own Python runs 5
times a second, not once per message; the stop is noticed up to a slice later); every other
process (one node each, as `ros2 launch` runs the team) spins once per callback.
"""

from __future__ import annotations

import sys
from typing import Callable, Optional, Sequence

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.task import Future
from region_tracking.ros.clock_watch import watch_clock
from region_tracking.ros.parameters import ParameterError
from region_tracking.runtime.executor import make_executor
from region_tracking.runtime.exit import finish
from region_tracking.runtime.same_process import SameProcessTransport
from region_tracking.runtime.stop import init, StopRequest
from region_tracking.runtime.teardown import teardown

#: Longest time one spin_once waits, or one slice of spinning runs, before the stop flag is
#: read, s.
SPIN_SLICE = 0.2


def spin_nodes(nodes: Sequence[Node], stop: StopRequest,
               done: Optional[Callable[[], bool]] = None, slices: bool = False,
               transport: Optional[SameProcessTransport] = None) -> None:
    """
    Spin nodes on a new executor until a stop signal (or done()), then tear them down.

    slices True: spin in slices of :data:`SPIN_SLICE` instead of one ``spin_once`` per
    callback. transport: the same-process transport the nodes were built with; it delivers
    through this executor while they spin.
    """
    executor = make_executor()
    try:
        if nodes:   # one voice per process: its nodes share the /clock topic
            watch_clock(next((node for node in nodes if node.get_parameter('use_sim_time').value),
                             nodes[0]))
        for node in nodes:
            executor.add_node(node)
        if transport is not None:
            transport.attach(executor)
        # A new future that never completes for each slice: rclpy's own executors add a done
        # callback to the future at every call and never take it back.
        while rclpy.ok() and not stop.requested.is_set() and not (done and done()) \
                and not _refused(transport, executor, nodes):
            if slices:
                executor.spin_until_future_complete(Future(), timeout_sec=SPIN_SLICE)
            else:
                executor.spin_once(timeout_sec=SPIN_SLICE)
    except ExternalShutdownException:
        pass
    finally:
        try:
            if transport is not None:
                transport.detach()
            executor.shutdown()
            for node in nodes:
                executor.remove_node(node)
        finally:
            # Drop the last reference before any node is destroyed (module .teardown).
            del executor
            teardown(nodes)


def _refused(transport: Optional[SameProcessTransport], executor, nodes) -> bool:
    """Check, whenever entities were added, that the transport carries every local pair."""
    if transport is None or not transport.in_process:
        return False
    spun = list(executor.get_nodes())
    if not transport.entities_changed(spun):
        return False
    return transport.refuse_unshared(spun, nodes[0].get_logger())


def run_node(factory: Callable[[], Node], args: Optional[list] = None) -> int:
    """
    Console-script main(): init rclpy, build the node, spin it, exit 0 on SIGINT/SIGTERM.

    A refused start-up parameter is reported on stderr and gives exit code 2. A stop signal
    while the node is being built stops it as soon as it is built.
    """
    stop = init(args)
    try:
        node = factory()
    except ParameterError as error:
        print(f'[FATAL] {error}', file=sys.stderr)
        teardown([])
        return 2
    except BaseException:
        teardown([])
        raise
    spin_nodes([node], stop)
    return finish(0, args, stop)
