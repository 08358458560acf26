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
Radio mode's second context (runtime/team_participant.py): the contract it relies on.

A node of a second rclpy context, on another domain, spins on the executor of the
process's own nodes (the EventsExecutor and rclpy's SingleThreadedExecutor), each context
sees its own domain only, the team node announces no service, rosout or parameter events,
and the environment is as it was once the contexts are made. Plus the pure parts: the
networks resolved from the environment, the scoped environment, the profile texts.
"""

import os
import sys

import pytest
from region_tracking.runtime import team_participant as tp
from ros_harness import RosEnv

PROBE = os.path.join(os.path.dirname(__file__), 'processes', 'probe_team_participant.py')


@pytest.mark.ros
@pytest.mark.parametrize('executor', ['events', 'single'])
def test_two_contexts_on_one_executor_see_their_own_domain(ros_env, executor):
    local = RosEnv()        # a second domain, held for the test
    try:
        team_echo = ros_env.start_module('region_tracking.tools.topic', 'echo', '/probe_team',
                                         'std_msgs/msg/String', name='team_echo')
        team_cross = ros_env.start_module('region_tracking.tools.topic', 'echo',
                                          '/probe_local', 'std_msgs/msg/String',
                                          name='team_cross')
        local_echo = local.start_module('region_tracking.tools.topic', 'echo', '/probe_local',
                                        'std_msgs/msg/String', name='local_echo')
        local_cross = local.start_module('region_tracking.tools.topic', 'echo', '/probe_team',
                                         'std_msgs/msg/String', name='local_cross')
        _, result = ros_env.run_probe([PROBE, '--local-domain', str(local.domain_id),
                                       '--executor', executor, '--duration', '10'])
        assert result['team_domain'] == ros_env.domain_id
        assert result['local_domain'] == local.domain_id
        assert result['team_got'] == ['team'] and result['local_got'] == ['local'], result
        assert result['team_sees'] == {'/probe_team': 1, '/probe_local': 0}, result
        assert result['local_sees'] == {'/probe_team': 0, '/probe_local': 1}, result
        # no parameter services, type description, rosout or parameter events
        assert result['team_services'] == [], result
        assert result['team_publishers'] == ['/probe_team'], result
        assert result['environment_kept'], result
        # other processes on each domain: each hears its own domain's topic, not the other
        team_echo.wait_message(lambda msgs: len(msgs) > 0, timeout=5.0)
        local_echo.wait_message(lambda msgs: len(msgs) > 0, timeout=5.0)
        for cross in (team_cross, local_cross):
            assert cross.messages() == [], cross.output
    finally:
        local.close()


def test_team_network_from_the_environment():
    env = {'ROS_DOMAIN_ID': '7', 'ROS_STATIC_PEERS': '10.0.0.2; 10.0.0.3;',
           'ROS_AUTOMATIC_DISCOVERY_RANGE': 'subnet'}
    net = tp.team_network(environ=env)
    assert net == tp.Network(7, 'SUBNET', ('10.0.0.2', '10.0.0.3')) and not net.multicast
    assert tp.team_network(environ={}).multicast
    assert tp.team_network(static_peers='none', environ=env).static_peers == ()
    assert tp.team_network(domain=9, environ=env).domain == 9
    with pytest.raises(ValueError):
        tp.team_network(domain=233, environ={})
    local = tp.local_network(231, ['10.199.100.1'])
    assert local.environment() == {'ROS_DOMAIN_ID': '231',
                                   'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST',
                                   'ROS_STATIC_PEERS': '10.199.100.1',
                                   'ROS_LOCALHOST_ONLY': None}


def test_radio_process_refuses_one_domain_for_both():
    with pytest.raises(ValueError, match='own'):
        tp.RadioProcess(5, '', environ={'ROS_DOMAIN_ID': '5'})
    radio = tp.RadioProcess(231, '10.0.0.9', environ={'ROS_DOMAIN_ID': '5'})
    assert radio.team.domain == 5 and radio.local.static_peers == ('10.0.0.9',)


def test_scoped_environment_restores_even_on_error(monkeypatch):
    monkeypatch.setenv('ROS_STATIC_PEERS', 'a')
    monkeypatch.delenv('ROS_AUTOMATIC_DISCOVERY_RANGE', raising=False)
    with pytest.raises(RuntimeError):
        with tp.scoped_environment({'ROS_STATIC_PEERS': None,
                                    'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST'}):
            assert 'ROS_STATIC_PEERS' not in os.environ
            assert os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] == 'LOCALHOST'
            raise RuntimeError('inside')
    assert os.environ['ROS_STATIC_PEERS'] == 'a'
    assert 'ROS_AUTOMATIC_DISCOVERY_RANGE' not in os.environ


def test_namespace_of_the_ros_arguments():
    assert tp.namespace_of(['-r', '__ns:=/robot1', '-p', 'x:=1']) == '/robot1'
    assert tp.namespace_of(['--remap', '__ns:=robot2']) == '/robot2'
    assert tp.namespace_of(['-p', 'a:=b']) == '/'


def test_profiles_name_the_multicast_port_and_the_one_port_range():
    xml = tp.fastdds_profile(True, ['/team/reports'], 7)
    assert '<port>9151</port>' in xml and 'profile_name="/team/reports"' in xml
    assert '<maxInitialPeersRange>1</maxInitialPeersRange>' in xml
    assert 'fastdds.ignore_local_endpoints' in xml
    assert 'ignore_local_endpoints' not in tp.fastdds_profile(False, [], 7)
    assert 'avoid_builtin_multicast' not in xml


def test_discovery_leaves_once_by_multicast_only_where_the_radio_carries_it(monkeypatch):
    for name in ('FASTRTPS_DEFAULT_PROFILES_FILE', 'FASTDDS_DEFAULT_PROFILES_FILE'):
        monkeypatch.delenv(name, raising=False)
    multicast = tp.RadioProcess(231, environ={'ROS_DOMAIN_ID': '7'})
    xml = multicast.fastdds_profile_xml(True)
    assert '<avoid_builtin_multicast>false</avoid_builtin_multicast>' in xml
    assert 'profile_name="/team/reports"' in xml
    static = tp.RadioProcess(231, environ={'ROS_DOMAIN_ID': '7', 'ROS_STATIC_PEERS': '10.0.0.2'})
    xml = static.fastdds_profile_xml(True)
    assert 'avoid_builtin_multicast' not in xml and '/team/reports' not in xml
    assert tp.RadioProcess(231, environ={'ROS_DOMAIN_ID': '7', 'RMW_IMPLEMENTATION':
                                         'rmw_cyclonedds_cpp'}).fastdds_profile_xml(True) is None
    static = tp.Network(7, 'SUBNET', ('10.0.0.2',))
    assert 'AllowMulticast>false' in tp.cyclone_fragment(static)
    multicast = tp.cyclone_fragment(tp.Network(7, 'SUBNET', ()))
    assert 'AllowMulticast' not in multicast and '<SPDPInterval>2s' in multicast


if __name__ == '__main__':
    sys.exit(pytest.main([__file__, '-q']))
