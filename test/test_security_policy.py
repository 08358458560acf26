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
The SROS2 policy (security/policies/team.policy.xml) matches what the nodes really use.

- the shipped file is what region_tracking.tools.security_policy generates, in the SROS2
  0.2.0 format (contexts = enclaves, one per robot plus the sim, a profile per node);
- every name the policy lists for a node occurs in that node's source (no stale entries);
- over real DDS, every topic each running node publishes or subscribes to and every service
  it serves (introspected from the ROS graph: the sim world, two `robot` processes) is
  allowed by that node's profile. (SROS2 itself cannot run here: the PyPI Fast DDS has no
  DDS-Security plugins; docs/reliability.md has the commands for a full install.)
"""

import fnmatch
import json
import os
import time
import xml.etree.ElementTree as ET

import pytest
from region_tracking.tools import security_policy as policy
from region_tracking.tools.sim_team import robot_command, sim_command

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
#: Where each node's endpoints are named, relative to region_tracking/.
SOURCES = {'robot': ['nodes/robot.py', 'runtime/local_endpoints.py'],
           'localizer': ['nodes/localizer_node.py'],
           'tracker_adapter': ['nodes/tracker_adapter_node.py'],
           'planner': ['nodes/planner_node.py'], 'navigator': ['nodes/navigator_node.py'],
           'rmp_driver': ['nodes/rmp_driver_node.py'],
           '_sim_clock': ['runtime/clock_subscription.py']}
INTROSPECT = """
import json, sys, time
import rclpy
rclpy.init()
node = rclpy.create_node('introspect', start_parameter_services=False)
end = time.monotonic() + 5.0
while time.monotonic() < end:
    rclpy.spin_once(node, timeout_sec=0.1)
out = {}
for name, ns in node.get_node_names_and_namespaces():
    if name != 'introspect':
        out[ns.rstrip('/') + '/' + name] = {
            'publish': [t for t, _ in node.get_publisher_names_and_types_by_node(name, ns)],
            'subscribe': [t for t, _ in node.get_subscriber_names_and_types_by_node(name, ns)],
            'reply': [t for t, _ in node.get_service_names_and_types_by_node(name, ns)]}
print('GRAPH ' + json.dumps(out), flush=True)
"""


def _allowed(tree):
    """Return {(ns, node): {kind: [resolved names]}} from a policy tree."""
    out = {}
    for profile in tree.iter('profile'):
        ns, node = profile.get('ns'), profile.get('node')
        kinds = out.setdefault((ns, node), {'publish': [], 'subscribe': [], 'reply': []})
        for group in profile:
            for kind in ('publish', 'subscribe', 'reply', 'request'):
                if group.get(kind) == 'ALLOW':
                    kinds.setdefault(kind, []).extend(
                        _resolve(ns, node, item.text) for item in group)
    return out


def _resolve(ns, node, name):
    base = ns.rstrip('/')
    if name.startswith('~/'):
        return f'{base}/{node}/{name[2:]}'
    return name if name.startswith('/') else f'{base}/{name}'


def test_shipped_policy_is_generated_and_well_formed():
    path = os.path.join(ROOT, 'security', 'policies', 'team.policy.xml')
    with open(path, encoding='utf-8') as handle:
        text = handle.read()
    assert text == policy.render(['robot1', 'robot2', 'robot3']), \
        'stale: run python -m region_tracking.tools.security_policy'
    tree = ET.fromstring(text)
    assert tree.tag == 'policy' and tree.get('version') == '0.2.0'
    paths = [c.get('path') for c in tree.iter('context')]
    assert paths == ['/region_tracking/robot1', '/region_tracking/robot2',
                     '/region_tracking/robot3', '/region_tracking/sim']
    nodes = [p.get('node') for p in tree.find('contexts/context/profiles')]
    assert nodes == list(policy.ENDPOINTS)


def test_every_listed_name_is_in_the_node_code():
    for node, endpoints in policy.ENDPOINTS.items():
        code = ''
        for source in SOURCES[node]:
            with open(os.path.join(ROOT, 'region_tracking', source), encoding='utf-8') as handle:
                code += handle.read()
        for kind, names in endpoints.items():
            for name in names:
                if name in ('/tf',) or '*' in name or name == '/map':
                    continue        # TF via tf2 broadcasters; teammates' topics; map QoS
                assert f"'{name}'" in code, f'{node} {kind} {name} not in {SOURCES[node]}'


@pytest.mark.ros
def test_nodes_use_only_what_the_policy_allows(ros_env):
    names = ['robot1', 'robot2']
    ros_env.start(sim_command(names, 4, 3, 1.0), name='sim')
    robots = [ros_env.start(robot_command(n, 'global_max'), name=n) for n in names]
    for name, proc in zip(names, robots):
        proc.wait_for(f'robot /{name} running', timeout=120)
    deadline = time.monotonic() + 120
    graph = {}
    while time.monotonic() < deadline:
        probe = ros_env.start(['-c', INTROSPECT], name='introspect')
        found = probe.wait_for(r'GRAPH (.*)', timeout=120)
        graph = json.loads(found.group(1))
        planner = graph.get('/robot1/planner', {}).get('subscribe', [])
        if '/robot2/team/pose' in planner and '/sim_world' in graph:
            break
        time.sleep(2.0)
    allowed = _allowed(ET.fromstring(policy.render(names)))
    checked = 0
    for full, endpoints in graph.items():
        ns, _, node = full.rpartition('/')
        profile = allowed.get((ns or '/', node))
        assert profile is not None, f'{full} has no profile in the policy'
        for kind, topics in endpoints.items():
            for topic in topics:
                assert any(fnmatch.fnmatchcase(topic, pattern) for pattern in profile[kind]), \
                    f'{full} {kind} {topic} is not allowed by the policy'
                checked += 1
    assert {'/robot1/planner', '/robot2/localizer', '/sim_world'} <= set(graph), graph.keys()
    assert checked > 100
