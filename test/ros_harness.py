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
The one helper for tests that use DDS: isolation and processes that always stop.

Every :class:`RosEnv` takes its own ROS_DOMAIN_ID (held by a lock file, so parallel test
runs never share one; consecutive environments take different ones, so nothing a test left
behind reaches the next), a temporary ROS_HOME / ROS_LOG_DIR, and localhost-only discovery.
Children run with this interpreter (the venv's), and :meth:`RosEnv.stop_all` stops them with
SIGINT, then SIGTERM, then SIGKILL plus removal of the Fast DDS shared memory they left.
:meth:`RosEnv.close` then kills whatever still runs with the environment's ROS_HOME (a child's
own children) and warns about it.
"""

from __future__ import annotations

import fcntl
import itertools
import json
import os
import queue
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
from typing import Callable, Optional
import warnings

from region_tracking.tools.processes import remove_orphan_shm, stop_process
from rmw_kits import FASTDDS, rmw_environment

DOMAIN_RANGE = range(20, 101)
_LOCK_DIR = os.path.join(tempfile.gettempdir(), 'region_tracking_domains')
#: environments made by this test run so far: each starts its search one domain further on
_CLAIMS = itertools.count()


def _claim_domain() -> tuple[int, int]:
    """Lock and return (domain_id, lock_fd) for a domain no other test run holds."""
    os.makedirs(_LOCK_DIR, exist_ok=True)
    start = (os.getpid() + 7 * next(_CLAIMS)) % len(DOMAIN_RANGE)
    for offset in range(len(DOMAIN_RANGE)):
        domain = DOMAIN_RANGE[(start + offset) % len(DOMAIN_RANGE)]
        fd = os.open(os.path.join(_LOCK_DIR, f'{domain}.lock'), os.O_CREAT | os.O_RDWR)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            return domain, fd
        except OSError:
            os.close(fd)
    raise RuntimeError('no free ROS_DOMAIN_ID for the test')


def json_messages(lines) -> list[dict]:
    """Return the JSON messages among a topic echo's output lines (one per '{' line)."""
    out = []
    for line in lines:
        if line.startswith('{'):
            try:
                out.append(json.loads(line))
            except ValueError:
                pass
    return out


class RosProcess:
    """A child process whose merged stdout/stderr lines are collected in the background."""

    def __init__(self, name: str, popen: subprocess.Popen, started: float):
        self.name = name
        self.popen = popen
        self.started = started
        self.lines: list[str] = []
        self._queue: 'queue.Queue[str]' = queue.Queue()
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self) -> None:
        for line in self.popen.stdout:
            line = line.rstrip('\n')
            self.lines.append(line)
            self._queue.put(line)

    @property
    def output(self) -> str:
        """Everything the process printed so far."""
        return '\n'.join(self.lines)

    def alive(self) -> bool:
        """Return True while the process runs."""
        return self.popen.poll() is None

    def wait_for(self, pattern: str, timeout: float = 30.0) -> re.Match:
        """Wait for an output line matching pattern (regex); raise with the output if none."""
        regex = re.compile(pattern)
        for line in list(self.lines):
            match = regex.search(line)
            if match:
                return match
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            try:
                line = self._queue.get(timeout=0.1)
            except queue.Empty:
                if not self.alive() and self._queue.empty():
                    break
                continue
            match = regex.search(line)
            if match:
                return match
        raise AssertionError(f'{self.name}: no line matching {pattern!r} within {timeout} s; '
                             f'exit={self.popen.poll()}; output:\n{self.output[-4000:]}')

    def messages(self) -> list[dict]:
        """Return the JSON messages a topic echo printed so far (one per '{' line)."""
        return json_messages(list(self.lines))

    def wait_message(self, predicate: Callable[[list[dict]], bool],
                     timeout: float = 60.0) -> list[dict]:
        """Wait until predicate(messages so far) is true; return those messages."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            msgs = self.messages()
            if predicate(msgs):
                return msgs
            if not self.alive():
                break
            time.sleep(0.2)
        raise AssertionError(f'{self.name}: no matching messages within {timeout} s; last: '
                             f'{self.messages()[-3:]}\n{self.output[-2000:]}')

    def first_message(self, predicate: Callable[[dict], bool], timeout: float = 60.0,
                      start: int = 0) -> tuple[int, dict]:
        """Wait for the first message (index >= start) satisfying predicate; (index, msg)."""
        def found(msgs):
            return any(predicate(m) for m in msgs[start:])
        msgs = self.wait_message(found, timeout)
        return next((i, m) for i, m in enumerate(msgs) if i >= start and predicate(m))

    def wait_exit(self, timeout: float = 30.0) -> int:
        """Wait for the process to exit by itself; return its exit code."""
        code = self.popen.wait(timeout=timeout)
        self._reader.join(timeout=2.0)
        return code

    def stop(self, grace: float = 10.0) -> Optional[int]:
        """Stop: SIGINT, then SIGTERM, then SIGKILL and shared-memory clean-up."""
        code = stop_process(self.popen, grace)
        self._reader.join(timeout=2.0)
        return code


class RosEnv:
    """An isolated ROS 2 environment for one test: own domain, own ROS_HOME, own processes."""

    def __init__(self, rmw: str = FASTDDS) -> None:
        """Claim a domain and make the environment of the processes (on rmw, test/rmw_kits.py)."""
        self.rmw = rmw
        self.domain_id, self._lock_fd = _claim_domain()
        remove_orphan_shm()   # what earlier SIGKILLed processes left (on any domain)
        self.home = tempfile.mkdtemp(prefix='rt_ros_home_')
        self.env = rmw_environment(rmw, dict(os.environ))
        self.env.update({
            'ROS_DOMAIN_ID': str(self.domain_id),
            'ROS_HOME': self.home,
            'ROS_LOG_DIR': os.path.join(self.home, 'log'),
            'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST',
            'PYTHONUNBUFFERED': '1',
            'PYTHONFAULTHANDLER': '1',  # a crash prints every thread's Python stack
            'RCUTILS_COLORIZED_OUTPUT': '0',
        })
        self.env.pop('ROS_LOCALHOST_ONLY', None)
        self.processes: list[RosProcess] = []

    def start(self, args: list[str], name: Optional[str] = None,
              env: Optional[dict] = None) -> RosProcess:
        """Start a child process with this interpreter and the isolated environment."""
        child_env = dict(self.env)
        child_env.update(env or {})
        popen = subprocess.Popen([sys.executable] + list(args), env=child_env,
                                 stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                 stdin=subprocess.DEVNULL, text=True, bufsize=1)
        proc = RosProcess(name or ' '.join(args[:2]), popen, time.time())
        self.processes.append(proc)
        return proc

    def run_probe(self, args: list[str], timeout: float = 120.0) -> tuple[RosProcess, dict]:
        """Run a probe to its exit 0; return it and the JSON of its last 'RESULT ' line."""
        probe = self.start(args, name='probe')
        assert probe.wait_exit(timeout=timeout) == 0, probe.output
        line = [ln for ln in probe.lines if ln.startswith('RESULT ')][-1]
        return probe, json.loads(line.split(' ', 1)[1])

    def list_graph(self, options: list[str], until: Callable[[list[str]], bool],
                   timeout: float = 90.0, wait: float = 2.0) -> list[str]:
        """
        Run `topic list OPTIONS` again until `until(lines)` holds or the time is up.

        One listing is a snapshot of a discovery still under way: on a loaded machine a
        process's nodes can be known before its endpoints. Returns the last listing's lines.
        """
        deadline = time.monotonic() + timeout
        while True:
            lister = self.start_module('region_tracking.tools.topic', 'list', *options,
                                       '--wait', str(wait), name='topic_list')
            assert lister.wait_exit(timeout=60) == 0, lister.output
            if until(lister.lines) or time.monotonic() > deadline:
                return lister.lines

    def start_module(self, module: str, *args: str, name: Optional[str] = None) -> RosProcess:
        """Start python -m module args..."""
        return self.start(['-m', module] + list(args), name=name or module.rsplit('.', 1)[-1])

    def stop_all(self) -> None:
        """Stop every process this environment started, newest first."""
        for proc in reversed(self.processes):
            proc.stop()

    def leftovers(self) -> list[tuple[int, str]]:
        """(pid, command line) of live processes with this environment's ROS_HOME."""
        found = []
        mark = b'ROS_HOME=' + self.home.encode() + b'\0'
        for pid in filter(str.isdigit, os.listdir('/proc')):
            if int(pid) == os.getpid():
                continue
            try:
                with open(f'/proc/{pid}/environ', 'rb') as environ:
                    if mark not in environ.read() + b'\0':
                        continue
                with open(f'/proc/{pid}/cmdline', 'rb') as cmdline:
                    found.append((int(pid), cmdline.read().replace(b'\0', b' ').decode()))
            except OSError:
                continue
        return found

    def state(self) -> str:
        """Describe the machine and this domain in a few lines, for a failed test's report."""
        base = 7400 + 250 * self.domain_id
        ids = set()
        for table in ('/proc/net/udp', '/proc/net/udp6'):
            try:
                with open(table, encoding='ascii') as udp:
                    ports = [int(line.split()[1].rsplit(':', 1)[1], 16)
                             for line in list(udp)[1:]]
            except (OSError, IndexError, ValueError):
                continue
            ids.update((port - base - 10) // 2 for port in ports
                       if base + 10 <= port < base + 250 and port % 2 == 0)
        try:
            shm = [n for n in os.listdir('/dev/shm') if 'fastrtps' in n]
            usage = shutil.disk_usage('/dev/shm')
            shm_line = (f'/dev/shm: {len(shm)} Fast DDS files, {usage.used >> 20} MiB used of '
                        f'{usage.total >> 20} MiB')
        except OSError as error:
            shm_line = f'/dev/shm: {error}'
        lines = [f'ROS_DOMAIN_ID {self.domain_id}: participant ids bound {sorted(ids)}',
                 'load average ' + ' '.join(f'{x:.2f}' for x in os.getloadavg()),
                 shm_line]
        lines += [f'{p.name}: pid {p.popen.pid}, '
                  + ('running' if p.alive() else f'exit {p.popen.returncode}')
                  for p in self.processes]
        return '\n'.join(lines)

    def close(self) -> None:
        """Stop everything, release the domain id and remove the temporary ROS_HOME."""
        self.stop_all()
        left = self.leftovers()
        for pid, _ in left:
            try:
                os.kill(pid, signal.SIGKILL)
            except OSError:
                pass
        if left:
            time.sleep(0.5)
            remove_orphan_shm()
            warnings.warn('processes left running after the test, killed: '
                          + '; '.join(f'{pid} {cmd[:120]}' for pid, cmd in left))
        os.close(self._lock_fd)
        shutil.rmtree(self.home, ignore_errors=True)
