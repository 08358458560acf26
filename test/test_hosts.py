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
The team as several computers on one radio: every robot and the sim world on a host of its own.

Each host is a network namespace with its own /dev/shm (region_tracking/tools/hosts.py), so
DDS between them goes over UDP on a Linux bridge (the radio), with
ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET, this test's ROS_DOMAIN_ID and ROS_HOME. Faults: a robot
out of radio range for longer than the DDS lease (20 s) and back, a robot computer that
reboots (every process on it killed, started again), the sim host lost (robots stop on the
sim's command timeout), a radio that drops multicast (teammates then found through
ROS_STATIC_PEERS). Skipped, with the reason, where namespaces cannot be made (not root, no
bridge or htb). Every namespace is deleted at the end, also when a test fails.
"""

import math
import os
import subprocess
import sys
import time

import pytest
from region_tracking.tools import hosts as hostlib
from region_tracking.tools.host_team import HostTeam, LoggedProcess
from region_tracking.tools.team_multicast_profile import write_profile
from ros_harness import json_messages
from team_goals import plans_for

REASON = hostlib.unavailable_reason()
pytestmark = [pytest.mark.ros,
              pytest.mark.skipif(REASON is not None,
                                 reason=f'network namespaces cannot be made here: {REASON}')]

PEER_TIMEOUT = 3.0
#: Longer than Fast DDS's participant lease (20 s): the teammates' DDS forgets the robot too.
PARTITION = 30.0
START_TIMEOUT = 120.0


def our_namespaces() -> list:
    """Return the names of every namespace of the hosts module that exists now."""
    out = subprocess.run(['ip', 'netns', 'list'], capture_output=True, text=True).stdout
    return [line.split()[0] for line in out.splitlines()
            if line.startswith(hostlib.PREFIX)]


@pytest.fixture
def team_on_hosts(ros_env, tmp_path):
    """Yield make(robots, static_peers=False) -> (Hosts, HostTeam); all removed afterwards."""
    made = []

    def make(robots, static_peers=False):
        hosts = hostlib.Hosts(robots, sim=True)
        team = HostTeam(hosts, ros_env.env, str(tmp_path), static_peers=static_peers,
                        robot_params=[f'peer_timeout:={PEER_TIMEOUT}'])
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


def echo_on(hosts, team, host, topic, type_name, tmp_path) -> LoggedProcess:
    """Start a JSON echo of topic on host (reliable), logged in tmp_path."""
    argv = [sys.executable, '-m', 'region_tracking.tools.topic', 'echo', topic, type_name,
            '--reliable']
    name = f'echo_{host}_{topic.strip("/").replace("/", "_")}'
    proc = LoggedProcess(name, hosts[host], argv, hosts.environment(host, team.env),
                         str(tmp_path / f'{name}.log'))
    team.processes[name] = proc
    return proc


def messages(proc: LoggedProcess) -> list:
    """Return the JSON messages proc printed so far."""
    return json_messages(proc.lines())


def test_team_plans_across_hosts(team_on_hosts):
    hosts, team = team_on_hosts(['robot1', 'robot2'])
    # Addresses exist inside the namespaces only, never in the caller's.
    assert hostlib.RADIO_NET not in subprocess.run(['ip', '-4', 'addr'], capture_output=True,
                                                   text=True).stdout
    team.start()
    team.wait_heard(START_TIMEOUT)
    for name in hosts.robots:
        plans_for(team.processes[name], 2)
    # Each host has /dev/shm of its own (Fast DDS shared memory cannot cross): a file made in
    # robot1's is in neither robot2's nor the caller's, and the sim host uses its own.
    probe = f'rt_hosts_probe_{os.getpid()}'
    subprocess.run(hosts['robot1'].prefix() + ['touch', f'/dev/shm/{probe}'], check=True)
    listing = {name: subprocess.run(hosts[name].prefix() + ['ls', '/dev/shm'],
                                    capture_output=True, text=True).stdout.split()
               for name in ('robot1', 'robot2', 'sim')}
    assert probe in listing['robot1'] and probe not in listing['robot2'], listing
    assert not os.path.exists(f'/dev/shm/{probe}')
    assert any(n.startswith('fastrtps_') for n in listing['sim']), listing
    # The team's reports cross the radio as RTPS user data; the sensors do not: the sim's
    # stream to robot1 (its own wire) is far larger than what robot1 receives by radio.
    before_radio = hosts.radio_counts('robot1')
    before_wire = hosts.link_bytes('robot1')['eth1'][1]
    time.sleep(5.0)
    after_radio = hosts.radio_counts('robot1')
    wire = hosts.link_bytes('robot1')['eth1'][1] - before_wire
    for way in ('sent', 'received'):
        data = after_radio[way]['data'][0] - before_radio[way]['data'][0]
        assert data > 1000, (way, before_radio, after_radio)
    radio_in = sum(after_radio['received'][k][0] - before_radio['received'][k][0]
                   for k in after_radio['received'])
    assert wire > 5 * radio_in, (wire, radio_in)
    codes = team.stop_all()
    assert all(code == 0 for code in codes.values()), codes
    hosts.close()
    assert not [n for n in our_namespaces() if n.startswith(hosts.tag)]


def test_partition_and_heal(team_on_hosts):
    hosts, team = team_on_hosts(['robot1', 'robot2'])
    team.start()
    team.wait_heard(START_TIMEOUT)
    robot1, robot2 = team.processes['robot1'], team.processes['robot2']
    plans_for(robot1, 2)     # both: a planner that logged no 2-robot goal before the cut
    plans_for(robot2, 2)     # logs no 1-robot goal after it (its summary did not change)
    mark1, mark2 = len(robot1.lines()), len(robot2.lines())
    hosts.radio_link('robot1', up=False)
    cut = time.time()
    for proc, mark, other in ((robot1, mark1, 'robot2'), (robot2, mark2, 'robot1')):
        _, stamp, _ = proc.wait_for(f'forgot /{other}: silent', 30.0, mark)
        assert stamp - cut >= PEER_TIMEOUT - 0.5, 'forgotten before peer_timeout'
        plans_for(proc, 1, mark)
    time.sleep(max(0.0, cut + PARTITION - time.time()))
    mark1, mark2 = len(robot1.lines()), len(robot2.lines())
    hosts.radio_link('robot1', up=True)
    healed = time.time()
    heard = []
    for proc, mark, other in ((robot1, mark1, 'robot2'), (robot2, mark2, 'robot1')):
        # rediscovered past the lease (a liveness bound: the re-merge time is a benchmark's,
        # benchmarks/bench_radio_hosts.py --heal)
        _, stamp, _ = proc.wait_for(f'teammate /{other} heard', 60.0, mark)
        heard.append(stamp - healed)
        plans_for(proc, 2, mark)
    print(f'partition of {PARTITION:.0f} s: teammates heard again {max(heard):.1f} s after the '
          'heal')
    assert robot1.alive() and robot2.alive()


def test_robot_host_reboots_and_rejoins(team_on_hosts):
    hosts, team = team_on_hosts(['robot1', 'robot2'])
    team.start()
    team.wait_heard(START_TIMEOUT)
    robot1 = team.processes['robot1']
    plans_for(robot1, 2)
    mark = len(robot1.lines())
    killed = hosts['robot2'].kill_all()      # power cut: the robot process and all else
    assert killed >= 2, killed               # the robot and the host's /dev/shm holder
    assert team.processes['robot2'].popen.wait(timeout=10) == -9     # SIGKILL
    robot1.wait_for('forgot /robot2: silent', 30.0, mark)
    plans_for(robot1, 1, mark)
    hosts['robot2'].boot()                   # back on, with an empty /dev/shm
    mark = len(robot1.lines())
    robot2 = team.start_robot('robot2')
    robot2.wait_for('teammate /robot1 heard', START_TIMEOUT)
    robot1.wait_for('teammate /robot2 heard', 60.0, mark)
    plans_for(robot1, 2, mark)
    plans_for(robot2, 2)
    assert robot1.alive()


def test_sim_host_lost_robots_stop(team_on_hosts, tmp_path):
    hosts, team = team_on_hosts(['robot1', 'robot2'])
    team.start()
    team.wait_heard(START_TIMEOUT)
    truth = echo_on(hosts, team, 'sim', '/sim/robots', 'geometry_msgs/msg/PoseArray', tmp_path)

    def positions(msg):
        return [(p['position']['x'], p['position']['y']) for p in msg['poses']]

    def moved(msgs):
        return len(msgs) > 2 and max(math.dist(a, b) for a, b in
                                     zip(positions(msgs[0]), positions(msgs[-1]))) > 0.5

    deadline = time.monotonic() + 90.0
    while not moved(messages(truth)) and time.monotonic() < deadline:
        time.sleep(0.5)
    assert moved(messages(truth)), messages(truth)[-2:]
    # The sim host's wires go down: the robots' commands no longer reach the world, which
    # stops every robot once its command is older than cmd_timeout (0.5 s).
    hosts.wire_links('sim', up=False)
    time.sleep(2.0)
    first = len(messages(truth))
    time.sleep(4.0)
    still = messages(truth)[first:]
    assert len(still) >= 10, 'the sim stopped publishing its truth'
    for a, b in zip(positions(still[0]), positions(still[-1])):
        assert math.dist(a, b) < 1e-6, (still[0], still[-1])
    # The robot processes wait for the world (their sim time stands still); none dies.
    for name in hosts.robots:
        assert team.processes[name].alive(), team.processes[name].tail()
    # ... and drive again when it comes back.
    hosts.wire_links('sim', up=True)
    mark = len(messages(truth))
    deadline = time.monotonic() + 60.0
    while not moved(messages(truth)[mark:]) and time.monotonic() < deadline:
        time.sleep(0.5)
    assert moved(messages(truth)[mark:]), 'robots did not drive again after the sim came back'


def test_discovery_without_multicast_through_static_peers(team_on_hosts):
    hosts, team = team_on_hosts(['robot1', 'robot2', 'robot3'], static_peers=True)
    hosts.drop_multicast()
    peers = hosts.environment('robot1', {}, static_peers=True)['ROS_STATIC_PEERS']
    assert set(peers.split(';')) == {'10.199.27.12', '10.199.27.13', '10.199.100.1'}, peers
    team.start()
    team.wait_heard(START_TIMEOUT)
    for name in hosts.robots:
        plans_for(team.processes[name], 3)
    sent, dropped = hosts.multicast_counts()
    # Fast DDS did try multicast (SPDP announcements), and not one packet got through.
    assert dropped > 0 and sent == 0, (sent, dropped)


def test_team_topics_by_multicast_leave_a_robot_once(team_on_hosts, tmp_path):
    names = ['robot1', 'robot2', 'robot3']
    hosts, team = team_on_hosts(names)
    team.team_profile = write_profile(str(tmp_path / 'team_profile.xml'), names,
                                      int(team.env['ROS_DOMAIN_ID']))
    team.start()
    team.wait_heard(START_TIMEOUT)
    for name in names:
        plans_for(team.processes[name], 3)
    before = {n: hosts.radio_counts(n) for n in names}
    time.sleep(6.0)
    after = {n: hosts.radio_counts(n) for n in names}

    def data(name, way):
        return after[name][way]['data'][0] - before[name][way]['data'][0]

    # Unicast would send each report twice (once per teammate) and receive two teammates'
    # reports once each: sent ~ received. By multicast each report leaves once.
    for name in names:
        assert 0 < data(name, 'sent') < 0.75 * data(name, 'received'), (
            name, data(name, 'sent'), data(name, 'received'))


def test_no_namespace_left():
    # Runs after the others in this file: whatever they made is gone (sweep included).
    hostlib.sweep()
    mine = [n for n in our_namespaces() if n.startswith(f'{hostlib.PREFIX}{os.getpid()}x')]
    assert not mine, mine
