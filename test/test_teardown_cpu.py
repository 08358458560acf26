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

"""runtime/affinity.py: the teardown on one CPU, only for the build it answers, then back."""

import os
import subprocess
import sys
import threading

import pytest
from region_tracking.runtime import affinity

pytestmark = pytest.mark.skipif(not hasattr(os, 'sched_getaffinity'), reason='Linux only')
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def affinities() -> dict:
    return {int(task): os.sched_getaffinity(int(task)) for task in os.listdir('/proc/self/task')}


def test_every_thread_shares_one_cpu_inside_and_each_gets_its_own_back():
    allowed = os.sched_getaffinity(0)
    release, pinned_ready = threading.Event(), threading.Event()
    pinned_cpus = {max(allowed)}

    def pinned():
        os.sched_setaffinity(0, pinned_cpus)     # a user's thread pinned to fewer CPUs
        pinned_ready.set()
        release.wait(30)

    other = threading.Thread(target=release.wait, args=(30,))
    user = threading.Thread(target=pinned)
    other.start()
    user.start()
    pinned_ready.wait(10)
    try:
        with affinity.threads_on_one_cpu(enabled=True) as cpu:
            assert cpu == sorted(allowed)[os.getpid() % len(allowed)]
            inside = affinities()
            assert other.native_id in inside and user.native_id in inside
            assert set(map(frozenset, inside.values())) == {frozenset({cpu})}, inside
        after = affinities()
        assert after[other.native_id] == allowed
        assert after[threading.get_native_id()] == allowed
        assert after[user.native_id] == pinned_cpus, 'the pinned thread lost its pinning'
    finally:
        release.set()
        other.join()
        user.join()


def test_off_touches_nothing():
    before = affinities()
    with affinity.threads_on_one_cpu(enabled=False) as cpu:
        assert cpu is None
        assert affinities() == before


def test_the_switch_overrides_the_detection():
    assert affinity.needed({affinity.SWITCH_ENV: 'on'}) is True
    assert affinity.needed({affinity.SWITCH_ENV: '0'}) is False
    assert affinity.needed({affinity.SWITCH_ENV: 'off'}) is False


def test_a_library_with_clockwait_is_not_the_affected_build(tmp_path):
    fixed = tmp_path / 'libfastrtps.so.2.14'
    fixed.write_bytes(b'\x7fELF...\0pthread_cond_timedwait\0pthread_cond_clockwait\0GLIBC_2.30\0')
    affected = tmp_path / 'libfastrtps.so.2.14.5'
    affected.write_bytes(b'\x7fELF...\0pthread_cond_timedwait\0GLIBC_2.28\0')
    assert affinity.library_has_clockwait(str(fixed))
    assert not affinity.library_has_clockwait(str(affected))


def test_the_library_is_found_in_the_process_maps(tmp_path):
    maps = tmp_path / 'maps'
    maps.write_text(
        '7f00-7f01 r-xp 00000000 fd:00 1 /usr/lib/libc.so.6\n'
        '7f02-7f03 r-xp 00000000 fd:00 2 /opt/ros/jazzy/lib/libfastrtps.so.2.14.6\n')
    assert affinity.loaded_fastdds_library(str(maps)) == '/opt/ros/jazzy/lib/libfastrtps.so.2.14.6'
    maps.write_text('7f00-7f01 r-xp 00000000 fd:00 1 /usr/lib/libc.so.6\n')
    assert affinity.loaded_fastdds_library(str(maps)) is None


@pytest.mark.ros
def test_the_wheels_fast_dds_is_detected_and_another_rmw_is_not():
    """In a process with rclpy: the detection says what the loaded library is."""
    script = ('import rclpy\n'
              'from rclpy.utilities import get_rmw_implementation_identifier as rmw\n'
              'from region_tracking.runtime import affinity\n'
              'path = affinity.loaded_fastdds_library()\n'
              'has = affinity.library_has_clockwait(path) if path else None\n'
              'print(rmw(), path is not None, has, affinity.needed({}))\n')
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        [ROOT] + [p for p in os.environ.get('PYTHONPATH', '').split(os.pathsep) if p]))
    env.pop(affinity.SWITCH_ENV, None)
    out = subprocess.run([sys.executable, '-c', script], capture_output=True, text=True,
                         timeout=60, env=env, check=True).stdout.split()
    rmw, found, has_clockwait, needed = out
    if rmw != 'rmw_fastrtps_cpp':
        assert needed == 'False'
    else:
        assert found == 'True'
        assert needed == str(has_clockwait == 'False')
