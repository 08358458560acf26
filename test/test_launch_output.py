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

"""Telling launch's own Ctrl-C noise from a node's traceback in `ros2 launch` output."""

import launch_output

# What CI printed on 2026-12-22: launch's main thread got the SIGINT inside a weakref callback.
LAUNCH_NOISE = '\n'.join([
    '[planner-10] [INFO] [1797950847.845870071] [robot3.planner]: goal (22.50, 17.50)',
    'Exception ignored in: <function WeakSet.__init__.<locals>._remove at 0x7f35aa76c5e0>',
    'Traceback (most recent call last):',
    '  File "/root/.pyenv/versions/3.11.7/lib/python3.11/_weakrefset.py", line 45, in _remove',
    '    self.data.discard(item)',
    'KeyboardInterrupt: ',      # Python prints the colon and a space
    '[WARNING] [launch]: user interrupted with ctrl-c (SIGINT)',
    '[INFO] [planner-6]: process has finished cleanly [pid 25666]', ''])

NODE_TRACEBACK = """\
[planner-6] [INFO] [1797950847.8] [robot2.planner]: goal (35.00, 12.50)
[navigator-5] [INFO] [1797950847.9] [robot1.navigator]: new goal (20.50, 16.50)
[planner-6] Traceback (most recent call last):
[navigator-5] [INFO] [1797950848.0] [robot1.navigator]: new goal (20.50, 16.60)
[planner-6]   File "/x/planner.py", line 3, in step
[planner-6]     raise ValueError('bad')
[planner-6] ValueError: bad
[INFO] [planner-6]: process has died [pid 1, exit code 1]
"""

# A node's own KeyboardInterrupt in a weakref callback: a fault (our nodes handle SIGINT).
NODE_NOISE = '\n'.join('[planner-6] ' + line for line in LAUNCH_NOISE.splitlines()[1:6])


def test_launchs_own_keyboard_interrupt_in_a_weakref_callback_is_not_a_fault():
    found = launch_output.tracebacks(LAUNCH_NOISE)
    assert len(found) == 1 and found[0][0] == ''
    assert found[0][1].startswith('Exception ignored in: <function WeakSet')
    assert found[0][1].splitlines()[-1].startswith('KeyboardInterrupt')
    assert launch_output.faults(LAUNCH_NOISE, launched=True) == []
    assert launch_output.launch_sigint_noise(LAUNCH_NOISE) == 1


def test_the_same_text_from_ros2_run_is_a_fault():
    """Under `ros2 run` the node's lines have no prefix: nothing can be left out."""
    assert len(launch_output.faults(LAUNCH_NOISE, launched=False)) == 1


def test_a_nodes_traceback_is_a_fault_and_read_through_other_nodes_lines():
    faults = launch_output.faults(NODE_TRACEBACK, launched=True)
    assert faults == ['[planner-6] Traceback (most recent call last):\n'
                      '  File "/x/planner.py", line 3, in step\n'
                      "    raise ValueError('bad')\n"
                      'ValueError: bad']
    assert launch_output.launch_sigint_noise(NODE_TRACEBACK) == 0


def test_a_nodes_keyboard_interrupt_in_a_weakref_callback_is_a_fault():
    assert len(launch_output.faults(NODE_NOISE, launched=True)) == 1
    assert launch_output.launch_sigint_noise(NODE_NOISE) == 0


def test_launchs_own_other_tracebacks_are_faults():
    crash = LAUNCH_NOISE.replace('Exception ignored in: <function WeakSet.__init__.<locals>.'
                                 '_remove at 0x7f35aa76c5e0>\n', '')
    assert len(launch_output.faults(crash, launched=True)) == 1
    other = LAUNCH_NOISE.replace('KeyboardInterrupt: ', 'RuntimeError: loop closed')
    assert len(launch_output.faults(other, launched=True)) == 1
