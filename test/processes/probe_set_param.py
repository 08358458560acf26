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
Probe: set one parameter of a running node, the way `ros2 param set` would.

    python test/processes/probe_set_param.py /robot1/tracker_adapter max_targets 1

The value is JSON (1, 1.0, true, [0.0, 0.0, 50.0, 50.0]). Prints
``RESULT ok`` or ``RESULT refused <reason>``; exits 0 either way, 1 if the node is not found.
"""

import json
import sys

import rclpy
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient


def main() -> int:
    """Send one SetParameters request and print its outcome."""
    args = rclpy.utilities.remove_ros_args(sys.argv)[1:]
    target, name, value = args[0], args[1], json.loads(args[2])
    rclpy.init(args=sys.argv)
    node = rclpy.create_node('localizer_set_param')
    try:
        client = AsyncParameterClient(node, target)
        if not client.wait_for_services(timeout_sec=60.0):
            print(f'RESULT no parameter services on {target}', flush=True)
            return 1
        future = client.set_parameters([Parameter(name, value=value)])
        rclpy.spin_until_future_complete(node, future, timeout_sec=60.0)
        if not future.done():
            print('RESULT no answer', flush=True)
            return 1
        result = future.result().results[0]
        print('RESULT ok' if result.successful else f'RESULT refused {result.reason}',
              flush=True)
        return 0
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    sys.exit(main())
