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
Teardown in an order that cannot hang: executor first, then the nodes, then the context.

An EventsExecutor's queued events keep the nodes' handles in use until the executor is
gone, and ``Node.destroy_node()`` would wait for them for ever, spinning with the GIL held:
so the executor is shut down, the nodes removed from it and it is dropped before any node
is destroyed (:mod:`.spin`). The last node takes the DDS participant with it: Fast DDS closes
its shared-memory ports and joins its threads, and the peers drop the participant at once.
A process must not end with a live participant: a Fast DDS thread that holds a port's
interprocess mutex, or is in the middle of a received message, when the process ends leaves
that port locked, and every peer that writes to it then waits for the lock's timeout, again
and again (docs/reliability.md). Where the teardown runs on one CPU (:mod:`.affinity`), it
runs in a thread that gives way when it runs long (:mod:`.give_way`).
"""

from __future__ import annotations

import faulthandler
from typing import Sequence

import rclpy
from rclpy.node import Node
from region_tracking.runtime.affinity import threads_on_one_cpu
from region_tracking.runtime.give_way import run_giving_way


def teardown(nodes: Sequence[Node]) -> None:
    """Destroy the nodes (no executor holds them any more), then shut the context down."""
    try:
        with threads_on_one_cpu() as cpu:
            run_giving_way(lambda: _destroy(nodes), enabled=cpu is not None)
    finally:
        rclpy.try_shutdown()
        faulthandler.cancel_dump_traceback_later()


def _destroy(nodes: Sequence[Node]) -> None:
    for node in nodes:
        node.destroy_node()
