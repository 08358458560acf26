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
Test probe: call an std_srvs service or set a parameter, print the result as one JSON line.

    python test/processes/probe_rmp.py trigger /robot1/rmp_driver/stop
    python test/processes/probe_rmp.py setbool /robot1/rmp_driver/enable true
    python test/processes/probe_rmp.py param /robot1/rmp_driver velocity_scale 0.5
"""

import json
import sys

from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters
import rclpy
from std_srvs.srv import SetBool, Trigger


def call(node, srv_type, name, request, timeout=60.0):
    """Call service name and return its response (raise on timeout)."""
    client = node.create_client(srv_type, name)
    if not client.wait_for_service(timeout_sec=timeout):
        raise RuntimeError(f'service {name} not available')
    future = client.call_async(request)
    rclpy.spin_until_future_complete(node, future, timeout_sec=timeout)
    if future.result() is None:
        raise RuntimeError(f'service {name} did not answer')
    return future.result()


def main(argv):
    """Run one probe command."""
    rclpy.init()
    node = rclpy.create_node('rmp_probe')
    try:
        kind, name = argv[0], argv[1]
        if kind == 'trigger':
            res = call(node, Trigger, name, Trigger.Request())
            out = {'success': res.success, 'message': res.message}
        elif kind == 'setbool':
            res = call(node, SetBool, name, SetBool.Request(data=argv[2] == 'true'))
            out = {'success': res.success, 'message': res.message}
        elif kind == 'param':
            value = ParameterValue(type=ParameterType.PARAMETER_DOUBLE,
                                   double_value=float(argv[3]))
            req = SetParameters.Request(parameters=[Parameter(name=argv[2], value=value)])
            res = call(node, SetParameters, name + '/set_parameters', req)
            out = {'success': res.results[0].successful, 'message': res.results[0].reason}
        else:
            raise SystemExit(f'unknown probe {kind}')
        print('RESULT ' + json.dumps(out), flush=True)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
