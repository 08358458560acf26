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


"""runtime/give_way.py: a long teardown's thread is pulsed at idle priority, then left alone."""

import os
import threading
import time

import pytest
from region_tracking.runtime import give_way

pytestmark = pytest.mark.skipif(not hasattr(os, 'SCHED_IDLE') or give_way.shutil.which('chrt')
                                is None, reason='Linux with chrt (util-linux) only')


def watchers(thread_id: int) -> list:
    """Return the pids of shell processes still watching that thread of this process."""
    script = give_way.watch_command(os.getpid(), thread_id, give_way.shutil.which('chrt'))[-1]
    found = []
    for pid in os.listdir('/proc'):
        try:
            with open(f'/proc/{pid}/cmdline', 'rb') as cmdline:
                if script.encode() in cmdline.read():
                    found.append(int(pid))
        except (OSError, ValueError):
            pass
    return found


def watchers_after(thread_id: int, within: float = 5.0) -> list:
    """Return the thread's watchers left after `within` s (a killed one may still be dying)."""
    deadline = time.monotonic() + within
    while watchers(thread_id) and time.monotonic() < deadline:
        time.sleep(0.05)
    return watchers(thread_id)


def test_a_long_work_is_pulsed_at_idle_priority_and_given_back_its_policy():
    seen = []
    thread_ids = []

    def work():
        thread_ids.append(threading.get_native_id())
        assert watchers(thread_ids[0]), 'no watcher while the work runs'
        end = time.monotonic() + give_way.AFTER + 4 * (give_way.PULSE + give_way.BETWEEN)
        while time.monotonic() < end:
            policy = os.sched_getscheduler(0)
            if not seen or seen[-1] != policy:
                seen.append(policy)
            time.sleep(0.01)

    caller = os.sched_getscheduler(0)
    give_way.run_giving_way(work)
    assert seen[0] == os.SCHED_OTHER
    assert os.SCHED_IDLE in seen, seen
    if os.geteuid() == 0:                  # where the policy may be set back
        assert seen.index(os.SCHED_IDLE) < len(seen) - 1 and os.SCHED_OTHER in seen[1:], seen
    assert os.sched_getscheduler(0) == caller
    assert watchers_after(thread_ids[0]) == []


def test_a_short_work_is_left_alone_and_its_watcher_ended():
    seen = []
    thread_ids = []

    def work():
        thread_ids.append(threading.get_native_id())
        seen.append(os.sched_getscheduler(0))

    give_way.run_giving_way(work)
    assert seen == [os.SCHED_OTHER]
    assert thread_ids[0] != threading.get_native_id()    # a thread of its own
    assert watchers_after(thread_ids[0]) == []


def test_the_work_error_reaches_the_caller_and_disabled_runs_inline():
    failed_in = []

    def fail():
        failed_in.append(threading.get_native_id())
        raise KeyError('from the work')

    with pytest.raises(KeyError, match='from the work'):
        give_way.run_giving_way(fail)
    assert watchers_after(failed_in[0]) == []
    thread_ids = []
    give_way.run_giving_way(lambda: thread_ids.append(threading.get_native_id()), enabled=False)
    assert thread_ids == [threading.get_native_id()]
