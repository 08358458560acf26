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
Probe: radio mode's two contexts in one process (runtime/team_participant.py's contract).

    python test/processes/probe_team_participant.py --team-domain T --executor events

The process's environment is the team's network (ROS_DOMAIN_ID = T, as for robot --radio);
its own context runs on --local-domain. It makes the team participant first, then a local
node, puts both on one executor of the package (runtime/executor.py: events or single),
and publishes std_msgs/String 'team' on /probe_team (team node) and 'local' on /probe_local
(local node) until --duration. Other processes (the test's echoes) listen on each domain.
Prints a RESULT line: the publishers each node's graph knows, the team node's services and
publishers, the environment after the contexts were made, and what its own subscriptions got.
"""

import argparse
import json
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))

import rclpy  # noqa: E402
from region_tracking.ros.guarded_node import GuardedNode  # noqa: E402
from region_tracking.runtime import executor as runtime_executor  # noqa: E402
from region_tracking.runtime import team_participant  # noqa: E402
from std_msgs.msg import String  # noqa: E402

WATCHED = ('ROS_DOMAIN_ID', 'ROS_AUTOMATIC_DISCOVERY_RANGE', 'ROS_STATIC_PEERS',
           'CYCLONEDDS_URI')


def main() -> int:
    """Run the probe (see the module docstring)."""
    parser = argparse.ArgumentParser()
    parser.add_argument('--local-domain', type=int, required=True)
    parser.add_argument('--executor', choices=('events', 'single'), default='events')
    parser.add_argument('--duration', type=float, default=8.0)
    args = parser.parse_args()
    os.environ[runtime_executor.EXECUTOR_ENV] = args.executor
    before = {name: os.environ.get(name) for name in WATCHED}
    radio = team_participant.RadioProcess(args.local_domain, '')
    with radio.local_environment():
        rclpy.init(signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
    team = radio.open_team('/probe', GuardedNode)
    local = GuardedNode('local', namespace='/probe')
    got = {'team': [], 'local': []}
    team_pub = team.node.create_publisher(String, '/probe_team', 10)
    local_pub = local.create_publisher(String, '/probe_local', 10)
    team.node.create_subscription(String, '/probe_team', lambda m: got['team'].append(m.data),
                                  10)
    local.create_subscription(String, '/probe_local', lambda m: got['local'].append(m.data), 10)
    executor = runtime_executor.make_executor()
    executor.add_node(local)
    executor.add_node(team.node)
    end = time.monotonic() + args.duration
    next_publish = 0.0
    while time.monotonic() < end:
        if time.monotonic() >= next_publish:     # 10 Hz: spin_once returns at each message
            team_pub.publish(String(data='team'))
            local_pub.publish(String(data='local'))
            next_publish = time.monotonic() + 0.1
        executor.spin_once(timeout_sec=0.1)
    result = {
        'team_domain': team.context.get_domain_id(),
        'local_domain': local.context.get_domain_id(),
        'team_sees': {t: team.node.count_publishers(t) for t in ('/probe_team', '/probe_local')},
        'local_sees': {t: local.count_publishers(t) for t in ('/probe_team', '/probe_local')},
        'team_services': sorted(s for s, _ in team.node.get_service_names_and_types_by_node(
            'team_link', '/probe')),
        'team_publishers': sorted(p.topic_name for p in team.node.publishers),
        'environment_kept': before == {name: os.environ.get(name) for name in WATCHED},
        'team_got': sorted(set(got['team'])), 'local_got': sorted(set(got['local'])),
    }
    executor.shutdown()
    executor.remove_node(local)
    executor.remove_node(team.node)
    del executor
    local.destroy_node()
    team.node.destroy_node()
    team.close()
    rclpy.try_shutdown()
    print('RESULT ' + json.dumps(result), flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
