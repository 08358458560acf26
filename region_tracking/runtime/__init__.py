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
The process runtime: how every executable of the package runs, one concern per module.

- :mod:`.executor`: which executor spins the nodes (rclpy's C++ EventsExecutor by default).
- :mod:`.stop`: rclpy initialised without its signal handlers; SIGINT/SIGTERM as a flag.
- :mod:`.spin`: the spin loop of a process, and the console-script ``main()`` of one node.
- :mod:`.teardown`: executor, nodes and context torn down in an order that cannot hang.
- :mod:`.exit`: how a process ends once torn down (``os._exit``, waiting for launch).
- :mod:`.exit_deadline`: a native deadline on a teardown that hangs in the middleware.
- :mod:`.affinity`: the one build-specific teardown mitigation (Fast DDS of the PyPI wheels).
- :mod:`.same_process`: the same-process transport a composing process (``robot``) gives
  its nodes.
- :mod:`.local_endpoints`: Fast DDS's ``ignore_local_endpoints`` for such a process.
- :mod:`.clock_subscription`: one /clock subscription for every node of a process.
- :mod:`.team_participant`: radio mode's two graphs in one process: the robot's own and a
  small team participant on the team's domain.

Node classes live in :mod:`region_tracking.nodes`; rclpy helpers they share (parameters,
QoS, conversions, TF, throttled logs) in :mod:`region_tracking.ros`.
"""
