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
The same-process transport and the local-endpoints property, over real DDS.

Each probe process is made as `robot` makes its own (runtime/local_endpoints.py,
runtime/same_process.py); a publisher in another process is the control that every
subscription can hear DDS at all.
"""

import os

import pytest
from region_tracking.runtime import local_endpoints
import rmw_kits

PROBE = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'processes',
                     'probe_same_process.py')


def test_reasons_not_to_ask_for_the_property():
    reason = local_endpoints.reason_not_to_ask
    assert reason('rmw_fastrtps_cpp', {}) is None
    assert 'rmw_cyclonedds_cpp' in reason('rmw_cyclonedds_cpp', {})
    assert 'FASTRTPS_DEFAULT_PROFILES_FILE' in reason(
        'rmw_fastrtps_cpp', {'FASTRTPS_DEFAULT_PROFILES_FILE': '/x.xml'})
    assert 'FASTDDS_DEFAULT_PROFILES_FILE' in reason(
        'rmw_fastrtps_cpp', {'FASTDDS_DEFAULT_PROFILES_FILE': '/x.xml'})
    assert local_endpoints.OFF_ENV in reason('rmw_fastrtps_cpp', {local_endpoints.OFF_ENV: '1'})


def test_the_profile_is_private_and_the_environment_restored(monkeypatch):
    monkeypatch.delenv(local_endpoints.PROFILES_ENV, raising=False)
    with pytest.raises(RuntimeError):
        with local_endpoints.asked(True):
            path = os.environ[local_endpoints.PROFILES_ENV]
            assert os.stat(path).st_mode & 0o077 == 0, 'readable by other users'
            with open(path, encoding='utf-8') as profile:
                assert 'fastdds.ignore_local_endpoints' in profile.read()
            raise RuntimeError('making the node failed')
    assert local_endpoints.PROFILES_ENV not in os.environ
    assert not os.path.exists(path)
    monkeypatch.setenv(local_endpoints.PROFILES_ENV, '/theirs.xml')
    with local_endpoints.asked(True):
        assert os.environ[local_endpoints.PROFILES_ENV] != '/theirs.xml'
    assert os.environ[local_endpoints.PROFILES_ENV] == '/theirs.xml'


def run_deliver(ros_env, executor: str, **env) -> dict:
    remote = ros_env.start([PROBE, 'remote'], name='remote')
    remote.wait_for('remote publishing', timeout=60)
    saved = dict(ros_env.env)
    ros_env.env.update(env)
    try:
        probe, result = ros_env.run_probe([PROBE, 'deliver', executor])
    finally:
        ros_env.env.clear()
        ros_env.env.update(saved)
        remote.stop()
    result['output'] = probe.output
    return result


@pytest.mark.ros
@pytest.mark.parametrize('executor', ['events', 'single', 'multi'])
def test_in_process_each_message_once_through_the_executor(ros_env, executor):
    result = run_deliver(ros_env, executor)
    assert result['in_process'] is True, 'the property was asked for but is not in effect'
    assert result['env_left'] is None, 'a child process would inherit the profile'
    # Every subscription hears DDS: a publisher in another process reaches all of them.
    assert result['remote_seen'] == {'near': True, 'early': True, 'plain': True}
    seen = result['seen']
    # Through the transport: once each, the published object itself, never inside publish().
    assert seen['near'] == [1.0, 2.0, 3.0, 5.0]          # 4.0: its subscription was destroyed
    assert result['same_object'] == [True, True, True, True]
    assert result['in_publish'] == [[], [1.0], [1.0, 2.0]]
    assert seen['early'] == [1.0, 2.0, 3.0, 4.0, 5.0]     # made before the publisher
    assert seen['failing'] == [1.0, 2.0, 3.0, 4.0, 5.0]
    assert '[failing]: subscription odometry/filtered callback failed' in result['output']
    # Transient local: what was published before the subscription (and the executor) came.
    assert seen['latched'] == [-1.0] and seen['late_latched'] == [-1.0]
    assert seen['strict'] == []                           # best effort to reliable: no match
    # A plain subscription of this process gets nothing from here, and is named.
    assert seen['plain'] == []
    assert result['unshared'] == ['/odometry/filtered (Odometry) from /pub to /plain']


@pytest.mark.ros
def test_the_team_multicast_profile_keeps_the_transport_in_process(ros_env, tmp_path):
    from region_tracking.tools.team_multicast_profile import write_profile
    profile = write_profile(str(tmp_path / 'team.xml'), ['robot1', 'robot2'], 0)
    result = run_deliver(ros_env, 'events', FASTRTPS_DEFAULT_PROFILES_FILE=profile)
    assert result['in_process'] is True
    assert result['seen']['near'] == [1.0, 2.0, 3.0, 5.0] and result['seen']['plain'] == []


@pytest.mark.ros
@pytest.mark.both_rmws
def test_where_the_endpoints_match_dds_delivers_everything_once(ros_env, rmw):
    # Fast DDS with the property turned off; Cyclone DDS as it is (detected: pass-through)
    off = {local_endpoints.OFF_ENV: '1'} if rmw == rmw_kits.FASTDDS else {}
    result = run_deliver(ros_env, 'events', **off)
    assert result['in_process'] is False and result['unshared'] == []
    seen = result['seen']
    assert seen['near'] == [1.0, 2.0, 3.0, 5.0]
    assert seen['plain'] == seen['early'] == [1.0, 2.0, 3.0, 4.0, 5.0]
    assert seen['latched'] == [-1.0] and seen['late_latched'] == [-1.0]
    assert seen['strict'] == []
    assert result['same_object'] == [False, False, False, False]   # DDS copies


@pytest.mark.ros
@pytest.mark.both_rmws
def test_callback_groups_hold_on_a_multithreaded_executor(ros_env):
    _, result = ros_env.run_probe([PROBE, 'groups'])
    assert result['exclusive']['calls'] >= 3 and result['reentrant']['calls'] >= 3
    # its node's default group is mutually exclusive: never beside the node's own timer
    assert result['exclusive']['overlaps'] == 0
    # the control: a reentrant group does run beside it, so an overlap would be seen
    assert result['reentrant']['overlaps'] >= 1
    assert not result['exclusive']['in_main_thread']


@pytest.mark.ros
@pytest.mark.both_rmws
@pytest.mark.parametrize('when', ['at_start', 'later'])
def test_a_pair_the_transport_cannot_carry_stops_the_spin(ros_env, when):
    probe, result = ros_env.run_probe([PROBE, 'refuse', when])
    assert result['refused'] == ['/odometry/filtered (Odometry) from /source to /plain']
    assert result['seconds'] < 15, 'it spun on'
    assert 'exiting with code 2' in probe.output
