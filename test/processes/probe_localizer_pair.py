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
Probe: the localizer and the tracker adapter in ONE process, on one executor (spin_nodes).

    python test/processes/probe_localizer_pair.py --ros-args -r __ns:=/robot1 --params-file ...

The ROS arguments apply to both nodes, as in the per-robot `robot` executable.
"""

import sys

from rclpy.parameter import Parameter

from region_tracking.nodes.localizer_node import LocalizerNode
from region_tracking.nodes.tracker_adapter_node import TrackerAdapterNode
from region_tracking.runtime.spin import spin_nodes
from region_tracking.runtime.stop import init


def main() -> int:
    """Build both nodes in this process and spin them together until SIGINT."""
    stop = init(sys.argv)
    # keyword arguments go to rclpy's Node, as the per-robot `robot` executable passes them
    nodes = [LocalizerNode(cli_args=['--ros-args', '-p', 'publish_rate:=25.0']),
             TrackerAdapterNode(parameter_overrides=[Parameter('broadcast_rate', value=4.0)])]
    print('PAIR UP ' + ' '.join(n.get_fully_qualified_name() for n in nodes)
          + f" rates {nodes[0].params['publish_rate']} {nodes[1].params['broadcast_rate']}",
          flush=True)
    spin_nodes(nodes, stop)
    return 0


if __name__ == '__main__':
    sys.exit(main())
