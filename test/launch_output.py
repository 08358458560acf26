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
Tracebacks in the output of a stopped `ros2 launch` or `ros2 run`, told apart by who printed them.

`ros2 launch` prefixes every line of a launched process with `[name-N] `; its own lines have
no prefix. Launch keeps Python's default SIGINT handler (it learns of signals through
`signal.set_wakeup_fd` and ignores the KeyboardInterrupt), so a Ctrl-C that lands while the
launch process runs a weakref callback makes Python print `Exception ignored in: ...` and a
KeyboardInterrupt traceback. That one is launch's own, harmless (launch goes on and stops every
process), and not ours to mend: :func:`launch_sigint_noise` counts it, :func:`faults` leaves it
out. Every other traceback, and every traceback of a launched process or of `ros2 run`, is a
fault.
"""

from __future__ import annotations

import re

#: The prefix `ros2 launch` puts before each line of a launched process.
PROCESS_PREFIX = re.compile(r'^\[[\w.-]+-\d+\] ')
#: Where a traceback starts.
TRACEBACK_START = 'Traceback (most recent call last):'
#: Python's report of an exception it could not raise (from a weakref callback, a __del__).
UNRAISABLE_START = 'Exception ignored in: '


def _prefix(line: str) -> str:
    match = PROCESS_PREFIX.match(line)
    return match.group(0) if match else ''


def tracebacks(output: str) -> list[tuple[str, str]]:
    """
    Return every traceback in output as (prefix, text).

    prefix is the launched process's `[name-N] ` or '' for the printing process's own lines;
    text is the traceback without prefixes, from the line before it when that is Python's
    `Exception ignored in:` report, to its exception line.
    """
    lines = output.splitlines()
    found = []
    for start, line in enumerate(lines):
        if TRACEBACK_START not in line:
            continue
        prefix = _prefix(line)
        # the same process's lines from this traceback on, to its exception line
        block = []
        for text in lines[start:]:
            if _prefix(text) == prefix:
                block.append(text[len(prefix):])
                if len(block) > 1 and not block[-1].startswith(' '):
                    break
        # the same process's line before it: Python's "Exception ignored in:" report?
        before = next((text[len(prefix):] for text in reversed(lines[:start])
                       if _prefix(text) == prefix), '')
        if before.startswith(UNRAISABLE_START):
            block.insert(0, before)
        found.append((prefix, '\n'.join(block)))
    return found


def is_launch(command) -> bool:
    """Return whether command (an argv list or a command line) is a `ros2 launch`."""
    words = command.split() if isinstance(command, str) else list(command)
    return words[:2] == ['ros2', 'launch']


def is_launch_sigint_noise(prefix: str, text: str) -> bool:
    """Return whether a traceback is launch's own KeyboardInterrupt in a weakref callback."""
    body = text.splitlines()
    return (prefix == '' and len(body) >= 3 and body[0].startswith(UNRAISABLE_START)
            and body[1].strip() == TRACEBACK_START
            and all(line.startswith('  ') for line in body[2:-1])
            and body[-1].rstrip() in ('KeyboardInterrupt', 'KeyboardInterrupt:'))


def faults(output: str, launched: bool) -> list[str]:
    """
    Return the tracebacks in output that are faults.

    launched: output is `ros2 launch`'s, so its unprefixed lines are launch's own and its
    KeyboardInterrupt in a weakref callback is left out. Otherwise (`ros2 run`, a node started
    directly) the process's lines cannot be told from the tool's, and every traceback counts.
    """
    return [f'{prefix}{text}' for prefix, text in tracebacks(output)
            if not (launched and is_launch_sigint_noise(prefix, text))]


def launch_sigint_noise(output: str) -> int:
    """Return how many of launch's own KeyboardInterrupts in a weakref callback output holds."""
    return sum(is_launch_sigint_noise(prefix, text) for prefix, text in tracebacks(output))
