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
SROS2 access-control policy of the team: one enclave per robot process, one profile per node.

    python -m region_tracking.tools.security_policy [--robots robot1 robot2 robot3]
        [--no-sim] [-o security/policies/team.policy.xml] [--check]

Writes an SROS2 policy (format 0.2.0 of ros2/sros2: policy / contexts / context path =
enclave / profiles / profile ns node / topics publish|subscribe / services reply|request)
with an enclave ``/region_tracking/<robot>`` per robot (the `robot` process: its robot,
localizer, tracker_adapter, planner, navigator and rmp_driver nodes) and, unless --no-sim,
``/region_tracking/sim`` for the sim world. Topic names in a profile are relative to its
namespace (as the nodes use them); the planner subscribes to every teammate's team topics
(``/*/team/pose``: DDS permissions match topic names with fnmatch wildcards).

:data:`ENDPOINTS` is the one table of what each node publishes, subscribes to and serves;
test/test_security_policy.py checks it against the endpoints the nodes really create over
DDS, and the shipped file against this generator.
"""

from __future__ import annotations

import argparse
import os
import sys
from typing import Sequence
from xml.sax.saxutils import escape

#: Every node: rosout, parameter events, parameter services, sim time.
COMMON = {
    'publish': ['/rosout', '/parameter_events'],
    'subscribe': ['/parameter_events', '/clock'],
    'reply': ['~/describe_parameters', '~/get_parameter_types', '~/get_parameters',
              '~/list_parameters', '~/set_parameters', '~/set_parameters_atomically',
              '~/get_type_description'],
}

#: What each node of a robot process uses, beyond COMMON (names as in the node code).
ENDPOINTS = {
    # the probe pair of runtime/local_endpoints.py, made and destroyed at start-up
    'robot': {'publish': ['_local_endpoints_probe'],
              'subscribe': ['_local_endpoints_probe']},
    'localizer': {
        'publish': ['odometry/filtered', '/tf'],
        'subscribe': ['gps/fix', 'imu/data', 'odom'],
    },
    'tracker_adapter': {
        'publish': ['team/pose', 'team/targets'],
        'subscribe': ['odometry/filtered', 'detections'],
    },
    'planner': {
        'publish': ['goal_pose', 'planner/urgency', 'planner/utility'],
        'subscribe': ['odometry/filtered', '/map', '/*/team/pose', '/*/team/targets'],
    },
    'navigator': {
        'publish': ['cmd_vel', 'navigator/status'],
        'subscribe': ['goal_pose', 'odometry/filtered', 'scan'],
    },
    'rmp_driver': {
        'publish': ['odom', 'rmp/imu', 'battery', '/diagnostics', '/tf'],
        'subscribe': ['cmd_vel'],
        'reply': ['~/stop', '~/enable', '~/reset_integrators'],
    },
    # The robot process's one /clock subscription (runtime/clock_subscription.py): COMMON.
    '_sim_clock': {},
}

#: The sim world (namespace /): per-robot sensor topics are filled in per robot.
SIM_ENDPOINTS = {
    'publish': ['/clock', '/map', '/tf', '/tf_static', '/sim/targets', '/sim/robots',
                '/sim/markers', '/sim/observation', '/sim/observed_count'],
    'subscribe': ['/sim/spawn', '/sim/remove', '/sim/spawn_target', '/sim/remove_target'],
    'per_robot_publish': ['gps/fix', 'imu/data', 'odom', 'scan', 'detections',
                          'sim/ground_truth'],
    'per_robot_subscribe': ['cmd_vel'],
}

ENCLAVE_ROOT = '/region_tracking'


def node_endpoints(node: str) -> dict:
    """Return {'publish': [...], 'subscribe': [...], 'reply': [...]} of a robot's node."""
    own = ENDPOINTS[node]
    return {kind: COMMON.get(kind, []) + own.get(kind, [])
            for kind in ('publish', 'subscribe', 'reply')}


def sim_endpoints(robots: Sequence[str]) -> dict:
    """Return the sim world's endpoints for these robots."""
    out = {kind: list(COMMON.get(kind, [])) for kind in ('publish', 'subscribe', 'reply')}
    out['publish'] = out['publish'] + SIM_ENDPOINTS['publish'] + [
        f'/{r}/{t}' for r in robots for t in SIM_ENDPOINTS['per_robot_publish']]
    out['subscribe'] = out['subscribe'] + SIM_ENDPOINTS['subscribe'] + [
        f'/{r}/{t}' for r in robots for t in SIM_ENDPOINTS['per_robot_subscribe']]
    return out


def _profile(ns: str, node: str, endpoints: dict, indent: str) -> list:
    lines = [f'{indent}<profile ns="{escape(ns)}" node="{escape(node)}">']
    for kind, tag, attr in (('publish', 'topics', 'publish'),
                            ('subscribe', 'topics', 'subscribe'),
                            ('reply', 'services', 'reply')):
        names = endpoints.get(kind, [])
        if not names:
            continue
        item = tag[:-1]
        lines.append(f'{indent}  <{tag} {attr}="ALLOW">')
        lines += [f'{indent}    <{item}>{escape(n)}</{item}>' for n in names]
        lines.append(f'{indent}  </{tag}>')
    lines.append(f'{indent}</profile>')
    return lines


def render(robots: Sequence[str], sim: bool = True) -> str:
    """Return the policy XML for these robots (and the sim world)."""
    lines = ['<?xml version="1.0" encoding="UTF-8"?>',
             '<!-- Generated by python -m region_tracking.tools.security_policy; see',
             '     docs/reliability.md (Security) for the ros2 security commands. -->',
             '<policy version="0.2.0">', '  <contexts>']
    for robot in robots:
        lines += [f'    <context path="{ENCLAVE_ROOT}/{robot}">', '      <profiles>']
        for node in ENDPOINTS:
            lines += _profile(f'/{robot}', node, node_endpoints(node), '        ')
        lines += ['      </profiles>', '    </context>']
    if sim:
        lines += [f'    <context path="{ENCLAVE_ROOT}/sim">', '      <profiles>']
        lines += _profile('/', 'sim_world', sim_endpoints(robots), '        ')
        lines += ['      </profiles>', '    </context>']
    lines += ['  </contexts>', '</policy>']
    return '\n'.join(lines) + '\n'


DEFAULT_OUT = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__)))), 'security', 'policies', 'team.policy.xml')


def main(argv: list | None = None) -> int:
    """Write (or --check) the policy file."""
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--robots', nargs='+', default=['robot1', 'robot2', 'robot3'])
    parser.add_argument('--no-sim', action='store_true')
    parser.add_argument('-o', '--out', default=DEFAULT_OUT)
    parser.add_argument('--check', action='store_true', help='exit 1 if the file differs')
    options = parser.parse_args(argv)
    text = render(options.robots, not options.no_sim)
    if options.check:
        with open(options.out, encoding='utf-8') as current:
            same = current.read() == text
        print(f'{options.out}: ' + ('current' if same else 'stale'))
        return 0 if same else 1
    os.makedirs(os.path.dirname(os.path.abspath(options.out)), exist_ok=True)
    with open(options.out, 'w', encoding='utf-8') as out:
        out.write(text)
    print(f'wrote {options.out}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
