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
runtime/exit_deadline.py: a stopping process ends even while native code holds the GIL.

The hang is stood in for by libc's sleep() called through ctypes.PyDLL, which keeps the GIL
as rclpy's teardown does: no Python thread or signal handler runs until it returns.
"""

import os
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

pytestmark = pytest.mark.skipif(not sys.platform.startswith('linux'),
                                reason='timer_create with SIGEV_THREAD is Linux (glibc)')


def run(script: str) -> subprocess.CompletedProcess:
    """Run a Python script with the package importable; give up after 60 s."""
    return subprocess.run([sys.executable, '-c', script], capture_output=True, text=True,
                          timeout=60, env=dict(os.environ, PYTHONPATH=ROOT))


def test_a_hang_with_the_gil_held_ends_with_the_message_and_its_own_code():
    from region_tracking.runtime.exit_deadline import DEADLINE_EXIT_CODE
    result = run(
        'import ctypes, sys\n'
        'from region_tracking.runtime import exit_deadline\n'
        'assert exit_deadline.arm(0.5, "clean-up hung: exiting")\n'
        'ctypes.PyDLL(None).sleep(45)\n'
        'print("the hang returned", file=sys.stderr)\n'
        'sys.exit(5)\n')
    assert DEADLINE_EXIT_CODE not in (0, 1, 2)
    assert result.returncode == DEADLINE_EXIT_CODE, result.stderr
    assert result.stdout.strip() == 'clean-up hung: exiting'
    assert 'the hang returned' not in result.stderr


def test_a_process_that_ends_first_keeps_its_own_exit_status():
    result = run(
        'import sys\n'
        'from region_tracking.runtime import exit_deadline\n'
        'assert exit_deadline.arm(30.0, "clean-up hung: exiting")\n'
        'sys.exit(3)\n')
    assert result.returncode == 3
    assert 'clean-up hung' not in result.stdout


def test_the_first_stop_signal_arms_it_and_a_second_is_only_noted():
    """Real SIGINT then SIGTERM to a process that then hangs with the GIL held."""
    from region_tracking.runtime.exit_deadline import DEADLINE_EXIT_CODE, EXIT_MARK
    result = run(
        'import ctypes, os, signal, sys, time\n'
        'from region_tracking.runtime import stop as stop_module\n'
        'stop = stop_module.StopRequest(stacks_after=0.5, exit_after=1.5)\n'
        'stop.install()\n'
        'os.kill(os.getpid(), signal.SIGINT)\n'
        'time.sleep(0.05)\n'
        'print("first", stop.requested.is_set(), stop.repeated.is_set(),\n'
        '      stop_module.STOPPING.is_set(), flush=True)\n'
        'os.kill(os.getpid(), signal.SIGTERM)\n'
        'time.sleep(0.05)\n'
        'print("second", stop.requested.is_set(), stop.repeated.is_set(), flush=True)\n'
        'ctypes.PyDLL(None).sleep(45)\n'
        'print("the hang returned", flush=True)\n')
    lines = result.stdout.splitlines()
    assert lines[:2] == ['first True False True', 'second True True'], result.stdout
    assert result.returncode == DEADLINE_EXIT_CODE, result.stdout + result.stderr
    assert EXIT_MARK in lines[2] and f'exiting with code {DEADLINE_EXIT_CODE}' in lines[2]
    assert 'the hang returned' not in result.stdout
    # the stacks of the hanging process, printed before the exit
    assert 'Thread' in result.stderr and 'line' in result.stderr, result.stderr


def test_a_supervisor_without_deadline_is_not_ended():
    result = run(
        'import os, signal, sys, time\n'
        'from region_tracking.runtime import stop as stop_module\n'
        'stop = stop_module.StopRequest(deadline=False, stacks_after=0.2, exit_after=0.5)\n'
        'stop.install()\n'
        'os.kill(os.getpid(), signal.SIGINT)\n'
        'time.sleep(1.5)\n'
        'print("still here", stop.requested.is_set(), flush=True)\n'
        'sys.exit(7)\n')
    assert result.returncode == 7 and result.stdout.strip() == 'still here True', result
