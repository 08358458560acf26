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
Probe: run a node executable with a fault injected into every callback it creates.

    python test/processes/probe_faults.py --fail-every 3 region_tracking.nodes.robot \
        [executable arguments ...]

Before the executable's main() runs, the create_subscription / create_timer / create_service
methods of GuardedNode (ros/guarded_node.py: the node class of every node of the package) are
wrapped so that every callback they are given raises RuntimeError ('injected fault') on its
1st, (1+N)th, (1+2N)th, ... call and works normally otherwise, inside the nodes' own guard.
The executable then runs exactly as shipped (its own main(), spin_nodes and its executor).
The test checks that the process survives, its outputs keep flowing, and every node logged
its skipped steps.
"""

import argparse
import functools
import importlib
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))

from region_tracking.ros.guarded_node import GuardedNode  # noqa: E402


class InjectedFault(RuntimeError):
    """The failure this probe injects."""


def faulty(callback, every: int):
    """Wrap callback so that its 1st, (1+every)th, ... calls raise InjectedFault."""
    calls = [0]

    @functools.wraps(callback)
    def wrapper(*args, **kwargs):
        calls[0] += 1
        if (calls[0] - 1) % every == 0:
            raise InjectedFault(f'injected fault in {getattr(callback, "__qualname__", "?")}'
                                f' (call {calls[0]})')
        return callback(*args, **kwargs)
    return wrapper


def install(every: int) -> None:
    """Wrap the callbacks of every subscription, timer and service created from now on."""
    create_subscription = GuardedNode.create_subscription
    create_timer = GuardedNode.create_timer
    create_service = GuardedNode.create_service

    def subscription(self, msg_type, topic, callback, *args, **kwargs):
        return create_subscription(self, msg_type, topic, faulty(callback, every),
                                   *args, **kwargs)

    def timer(self, period, callback, *args, **kwargs):
        return create_timer(self, period, faulty(callback, every), *args, **kwargs)

    def service(self, srv_type, name, callback, *args, **kwargs):
        if name.split('/')[-1] in PARAMETER_SERVICES:
            return create_service(self, srv_type, name, callback, *args, **kwargs)
        return create_service(self, srv_type, name, faulty(callback, every), *args, **kwargs)

    GuardedNode.create_subscription = subscription
    GuardedNode.create_timer = timer
    GuardedNode.create_service = service


#: rclpy's own parameter services stay intact (the test may use them).
PARAMETER_SERVICES = {'describe_parameters', 'get_parameter_types', 'get_parameters',
                      'list_parameters', 'set_parameters', 'set_parameters_atomically',
                      'get_type_description'}


def main() -> int:
    """Install the faults and run the executable module's main with the rest of argv."""
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--fail-every', type=int, default=3)
    parser.add_argument('module')
    parser.add_argument('args', nargs=argparse.REMAINDER)
    options = parser.parse_args()
    install(options.fail_every)
    sys.argv = [options.module] + options.args
    print(f'probe_faults: every callback fails on call 1, 1+{options.fail_every}, ...',
          flush=True)
    return int(importlib.import_module(options.module).main() or 0)


if __name__ == '__main__':
    sys.exit(main())
