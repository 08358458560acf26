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

"""runtime.threads_on_one_cpu: every thread of the process on one CPU for a teardown, then back."""

import os
import threading

import pytest
from region_tracking.nodes import runtime

pytestmark = pytest.mark.skipif(not hasattr(os, 'sched_getaffinity'), reason='Linux only')


def affinities() -> dict:
    return {int(task): os.sched_getaffinity(int(task)) for task in os.listdir('/proc/self/task')}


def test_every_thread_shares_one_cpu_inside_and_gets_its_cpus_back():
    before = os.sched_getaffinity(0)
    release = threading.Event()
    other = threading.Thread(target=release.wait, args=(30,))
    other.start()
    try:
        with runtime.threads_on_one_cpu() as cpu:
            assert cpu in before
            inside = affinities()
            assert other.native_id in inside
            assert set(map(frozenset, inside.values())) == {frozenset({cpu})}, inside
        after = affinities()
        assert after[other.native_id] == before and after[threading.get_native_id()] == before
    finally:
        release.set()
        other.join()


def test_the_cpu_follows_the_process_id():
    allowed = sorted(os.sched_getaffinity(0))
    with runtime.threads_on_one_cpu() as cpu:
        assert cpu == allowed[os.getpid() % len(allowed)]
