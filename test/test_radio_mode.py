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
Radio mode across hosts: every robot and the base station a computer of its own.

The hosts harness (tools/hosts.py, root needed; skipped with the reason elsewhere): each
robot runs ``robot --radio``, its own graph on a local domain that reaches its own host
and the sim world on its wire, the team on this test's ROS_DOMAIN_ID over the radio through
its team_link. Checked: a robot joining a running team is heard by it and hears it; only
the team's topics and team_link nodes are on the radio's domain; a base station's real
``ros2 topic echo /robot1/team/pose`` gets robot1's pose; the same base station reaches
robot1's own graph (its domain, robot1's radio address as static peer) and no other
robot's; a robot cut off for longer than the DDS lease is heard again after the link
returns; with every multicast packet dropped, static peers alone form the team. Each test
is bounded (about a minute here), and every namespace and process is removed at the end,
also on failure (test_hosts.py's fixture pattern).
"""

import os
import subprocess
import sys
import time

import pytest
from region_tracking.tools import hosts as hostlib
from region_tracking.tools.host_team import HostTeam
from team_goals import plans_for

REASON = hostlib.unavailable_reason()
pytestmark = [pytest.mark.ros,
              pytest.mark.skipif(REASON is not None,
                                 reason=f'network namespaces cannot be made here: {REASON}')]

PEER_TIMEOUT = 3.0
#: Longer than the DDS participant lease (20 s): the teammates' DDS forgets the robot too.
PARTITION = 25.0
START_TIMEOUT = 90.0
#: The robots' own graphs (inside the namespaces only: any domain is free there).
LOCAL_DOMAIN = 231


@pytest.fixture(scope='module')
def cli_env():
    """Return the environment of a real ros2 CLI (a ROS install, or the ros2-cli kit)."""
    sys.path.insert(0, os.path.dirname(__file__))
    from ros2_cli import ros2_base_env, Unavailable
    try:
        return ros2_base_env()[0]
    except Unavailable as reason:
        pytest.skip(str(reason))


@pytest.fixture
def radio_team(ros_env, tmp_path):
    """Yield make(robots, static_peers=False, base=False) -> (Hosts, HostTeam), radio mode."""
    made = []

    def make(robots, static_peers=False, base=False, env=None):
        hosts = hostlib.Hosts(robots, sim=True, base=base)
        team_env = dict(env or ros_env.env)
        for name in ('ROS_DOMAIN_ID', 'ROS_HOME', 'ROS_LOG_DIR'):
            team_env[name] = ros_env.env[name]
        team = HostTeam(hosts, team_env, str(tmp_path), static_peers=static_peers,
                        robot_params=[f'peer_timeout:={PEER_TIMEOUT}'], radio=True,
                        local_domain=LOCAL_DOMAIN)
        made.append((hosts, team))
        return hosts, team

    try:
        yield make
    finally:
        for hosts, team in made:
            try:
                team.stop_all()
            finally:
                hosts.close()
        hostlib.sweep()


def on_host(hosts, host: str, env: dict, *argv: str, timeout: float = 60.0) -> str:
    """Run argv on host with env to its end; return its output."""
    result = subprocess.run(hosts[host].prefix() + list(argv), env=env, capture_output=True,
                            text=True, timeout=timeout)
    return result.stdout + result.stderr


def test_join_base_station_echo_and_one_robots_graph(radio_team, cli_env):
    hosts, team = radio_team(['robot1', 'robot2'], base=True, env=cli_env)
    robot1 = team.start_robot('robot1')
    team.start_sim()
    robot1.wait_for(r'robot /robot1 running', START_TIMEOUT)
    plans_for(robot1, 1)
    robot2 = team.start_robot('robot2')          # joins the running team
    team.wait_heard(START_TIMEOUT)
    plans_for(robot1, 2)
    plans_for(robot2, 2)
    base_team = hosts.environment('base', team.env)
    # The base station on the team domain, as a user there: its ros2 daemon (on the base
    # host) learns the graph, then a real `ros2 topic echo` (no type given) of robot1's pose.
    on_host(hosts, 'base', base_team, 'ros2', 'daemon', 'start')
    deadline = time.monotonic() + 45.0
    while True:
        topics = set(on_host(hosts, 'base', base_team, 'ros2', 'topic', 'list').split())
        nodes = set(on_host(hosts, 'base', base_team, 'ros2', 'node', 'list').split())
        if ({'/robot1/team/pose', '/robot2/team/targets'} <= topics
                and {'/robot1/team_link', '/robot2/team_link'} <= nodes) \
                or time.monotonic() > deadline:
            break
        time.sleep(1.0)
    echo = on_host(hosts, 'base', base_team, 'ros2', 'topic', 'echo', '--once', '--timeout',
                   '30', '/robot1/team/pose')
    assert 'frame_id: map' in echo and 'covariance' in echo, echo
    # On the radio's domain: the team's topics and each robot's team_link, nothing else.
    assert {'/team/reports', '/robot1/team/pose', '/robot2/team/targets'} <= topics, topics
    assert not [t for t in topics if t.startswith('/robot') and '/team/' not in t], topics
    assert '/clock' not in topics and '/tf' not in topics, topics
    assert {'/robot1/team_link', '/robot2/team_link'} <= nodes, nodes
    assert not [n for n in nodes if n.startswith('/robot') and not n.endswith('/team_link')]
    on_host(hosts, 'base', base_team, 'ros2', 'daemon', 'stop')
    # One robot's own graph from the base station: its local domain, its radio address.
    base_local = dict(base_team, ROS_DOMAIN_ID=str(LOCAL_DOMAIN),
                      ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST',
                      ROS_STATIC_PEERS=hosts['robot1'].radio_address)
    deadline = time.monotonic() + 45.0
    while True:
        nodes = on_host(hosts, 'base', base_local, 'ros2', 'node', 'list', '--no-daemon',
                        '--spin-time', '4').split()
        if '/robot1/planner' in nodes or time.monotonic() > deadline:
            break
    assert {'/robot1/planner', '/robot1/localizer', '/robot1/team_link'} <= set(nodes), nodes
    assert not [n for n in nodes if n.startswith('/robot2')], nodes
    codes = team.stop_all()
    assert all(code == 0 for code in codes.values()), codes


def test_partition_and_heal(radio_team):
    hosts, team = radio_team(['robot1', 'robot2'])
    team.start()
    team.wait_heard(START_TIMEOUT)
    robot1, robot2 = team.processes['robot1'], team.processes['robot2']
    plans_for(robot1, 2)     # both: a planner that logged no 2-robot goal before the cut
    plans_for(robot2, 2)     # logs no 1-robot goal after it (its summary did not change)
    mark1, mark2 = len(robot1.lines()), len(robot2.lines())
    hosts.radio_link('robot1', up=False)
    cut = time.time()
    for proc, mark, other in ((robot1, mark1, 'robot2'), (robot2, mark2, 'robot1')):
        proc.wait_for(f'forgot /{other}: silent', 20.0, mark)
        plans_for(proc, 1, mark)
    time.sleep(max(0.0, cut + PARTITION - time.time()))
    mark1, mark2 = len(robot1.lines()), len(robot2.lines())
    hosts.radio_link('robot1', up=True)
    for proc, mark, other in ((robot1, mark1, 'robot2'), (robot2, mark2, 'robot1')):
        # a liveness bound; the re-merge time is bench_radio_hosts.py --heal's
        proc.wait_for(f'teammate /{other} heard', 30.0, mark)
        plans_for(proc, 2, mark)
    assert robot1.alive() and robot2.alive()


def test_static_peers_with_multicast_dropped(radio_team):
    names = ['robot1', 'robot2', 'robot3']
    hosts, team = radio_team(names, static_peers=True)
    hosts.drop_multicast()
    env = hosts.environment('robot1', {}, static_peers=True, radio_only=True)
    assert set(env['ROS_STATIC_PEERS'].split(';')) == {'10.199.27.12', '10.199.27.13'}
    team.start()
    team.wait_heard(START_TIMEOUT)
    for name in names:
        plans_for(team.processes[name], 3)
    # Not one multicast packet got through (SPDP tried), and the team's reports flow.
    sent, dropped = hosts.multicast_counts()
    assert dropped > 0 and sent == 0, (sent, dropped)
    before = hosts.radio_counts('robot1')
    time.sleep(3.0)
    after = hosts.radio_counts('robot1')
    assert after['received']['data'][0] - before['received']['data'][0] > 500
