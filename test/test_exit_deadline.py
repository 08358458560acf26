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
nodes/exit_deadline.py: a stopping process ends even while native code holds the GIL.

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
    from region_tracking.nodes.exit_deadline import DEADLINE_EXIT_CODE
    result = run(
        'import ctypes, sys\n'
        'from region_tracking.nodes import exit_deadline\n'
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
        'from region_tracking.nodes import exit_deadline\n'
        'assert exit_deadline.arm(30.0, "clean-up hung: exiting")\n'
        'sys.exit(3)\n')
    assert result.returncode == 3
    assert 'clean-up hung' not in result.stdout


def test_the_stop_signal_arms_it(monkeypatch):
    from region_tracking.nodes import exit_deadline, runtime
    armed = []
    monkeypatch.setattr(runtime.exit_deadline, 'arm', lambda after, text: armed.append(
        (after, text)))
    monkeypatch.setattr(runtime.faulthandler, 'dump_traceback_later', lambda *a, **k: None)
    stop = runtime.StopRequest()
    stop._on_signal(2, None)
    assert not stop.repeated.is_set()
    stop._on_signal(15, None)       # a second signal: noted, nothing more
    runtime.STOPPING.clear()
    assert stop.requested.is_set() and stop.repeated.is_set()
    assert len(armed) == 1 and armed[0][0] == runtime.STOP_EXIT_AFTER
    assert f'exiting with code {exit_deadline.DEADLINE_EXIT_CODE}' in armed[0][1]
    assert str(os.getpid()) in armed[0][1]
    assert exit_deadline.EXIT_MARK in armed[0][1]
