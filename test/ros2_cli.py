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
The package as a ROS user meets it: built with colcon, driven with the real `ros2` tools.

:func:`colcon_build` builds the package into a temporary workspace (against the venv, as
test_packaging checks). :func:`ros2_base_env` finds a `ros2` CLI: a full ROS install
(`ROS_DISTRO` set and `ros2` on PATH) or else the ros2-cli kit beside the project
(`../shared/ros2-cli/build.sh`, or `$REGION_TRACKING_ROS2_CLI_KIT`), which builds the upstream
ros2cli, launch, launch_ros and tf2_msgs onto the venv (about a minute the first time, cached
afterwards). :class:`Ros2` is the workspace sourced on top of that, with its own ROS_DOMAIN_ID,
ROS_HOME and localhost discovery; every process it starts runs in its own process group (as a
terminal would) and is stopped with SIGINT to that group, then SIGTERM, then SIGKILL.
"""

from __future__ import annotations

import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from typing import Optional

from rmw_kits import source
from ros_harness import _claim_domain, RosProcess

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
VENV = os.path.dirname(os.path.dirname(sys.executable))
SOURCES = ['package.xml', 'setup.py', 'setup.cfg', 'resource', 'region_tracking', 'config',
           'launch', 'rviz', 'foxglove', 'LICENSE', 'README.md']
#: The kit's place relative to the repository (CI copies shared/ beside the project).
KIT = os.environ.get('REGION_TRACKING_ROS2_CLI_KIT',
                     os.path.join(os.path.dirname(ROOT), 'shared', 'ros2-cli'))
#: build.sh messages that mean "this machine lacks a tool", not "the kit is broken".
MISSING_TOOL = re.compile(r'not found on PATH|too old|no C\+* compiler|headers missing|'
                          r'lacks the ROS 2 Jazzy wheels')


class Unavailable(RuntimeError):
    """No ros2 CLI can be had on this machine (the reason is the message)."""


def colcon_build(workspace: str) -> str:
    """Build the package with colcon in workspace; return the install directory."""
    colcon = os.path.join(VENV, 'bin', 'colcon')
    if not os.path.exists(colcon):
        raise AssertionError('colcon is not in the venv: run scripts/setup_venv.sh')
    src = os.path.join(workspace, 'src', 'region_tracking')
    os.makedirs(src)
    for name in SOURCES:
        path = os.path.join(ROOT, name)
        if os.path.isdir(path):
            shutil.copytree(path, os.path.join(src, name),
                            ignore=shutil.ignore_patterns('__pycache__'))
        elif os.path.exists(path):
            shutil.copy(path, os.path.join(src, name))
    env = dict(os.environ, AMENT_PREFIX_PATH=VENV, COLCON_HOME=os.path.join(workspace, '.colcon'))
    result = subprocess.run([colcon, 'build', '--base-paths', 'src', '--event-handlers',
                             'console_direct-'], cwd=workspace, env=env, capture_output=True,
                            text=True, timeout=600)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    install = os.path.join(workspace, 'install')
    # byte-compiled as an install without PYTHONDONTWRITEBYTECODE is (setuptools skips it when
    # that is set, as in CI): else every process of the tests compiles the package again
    subprocess.run([os.path.join(VENV, 'bin', 'python'), '-m', 'compileall', '-q', '-j', '0',
                    install], check=True, capture_output=True, timeout=300)
    return install


def ros2_base_env() -> tuple[dict, str]:
    """
    Return (environment with a ros2 CLI, where it comes from).

    Raises :class:`Unavailable` when there is neither a ROS install nor a usable kit.
    """
    if os.environ.get('ROS_DISTRO') and shutil.which('ros2'):
        return dict(os.environ), f'ROS {os.environ["ROS_DISTRO"]} install ({shutil.which("ros2")})'
    build = os.path.join(KIT, 'build.sh')
    if not os.path.isfile(build):
        raise Unavailable(f'no ros2 CLI: ROS_DISTRO/ros2 not set up and no kit at {KIT}')
    result = subprocess.run(['bash', build, sys.executable], capture_output=True, text=True,
                            timeout=900)
    if result.returncode != 0:
        if MISSING_TOOL.search(result.stderr):
            raise Unavailable('the ros2-cli kit cannot be built here: '
                              + result.stderr.strip().splitlines()[-1])
        raise AssertionError(f'{build} failed:\n{result.stderr[-3000:]}')
    env_sh = result.stdout.strip().splitlines()[-1]
    return source([env_sh], dict(os.environ)), f'ros2-cli kit ({env_sh})'


class Ros2:
    """The built workspace sourced on a ros2 CLI, isolated; starts and stops processes."""

    def __init__(self, base: dict, install: str, origin: str) -> None:
        """Source install/setup.bash on base and claim a ROS domain of its own."""
        self.origin = origin
        self.install = install
        self.domain_id, self._lock_fd = _claim_domain()
        self.home = tempfile.mkdtemp(prefix='rt_ros2_home_')
        env = source([os.path.join(install, 'setup.bash')], base)
        env.update({
            'ROS_DOMAIN_ID': str(self.domain_id), 'ROS_HOME': self.home,
            'ROS_LOG_DIR': os.path.join(self.home, 'log'),
            'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST', 'PYTHONUNBUFFERED': '1',
            'RCUTILS_COLORIZED_OUTPUT': '0', 'RCUTILS_LOGGING_BUFFERED_STREAM': '0',
        })
        env.pop('ROS_LOCALHOST_ONLY', None)
        self.env = env
        self.processes: list[RosProcess] = []

    def share(self, *parts: str) -> str:
        """Return a path under the installed share/region_tracking."""
        return os.path.join(self.install, 'region_tracking', 'share', 'region_tracking', *parts)

    def run(self, *args: str, timeout: float = 90.0, check: bool = False
            ) -> subprocess.CompletedProcess:
        """Run a command to its end (stdout and stderr merged into .stdout)."""
        result = subprocess.run(list(args), env=self.env, stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, text=True,
                                timeout=timeout, cwd=self.home)
        if check:
            assert result.returncode == 0, f'{args} -> {result.returncode}:\n{result.stdout}'
        return result

    def start(self, *args: str, name: Optional[str] = None) -> RosProcess:
        """Start a command in its own process group; its output lines are collected."""
        popen = subprocess.Popen(list(args), env=self.env, stdout=subprocess.PIPE,
                                 stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, text=True,
                                 bufsize=1, start_new_session=True, cwd=self.home)
        proc = RosProcess(name or ' '.join(args[:4]), popen, time.time())
        self.processes.append(proc)
        return proc

    @staticmethod
    def interrupt(proc: RosProcess, timeout: float = 40.0, signalled: bool = False) -> int:
        """
        Ctrl-C: SIGINT to the process group, then wait; escalate if it does not end.

        signalled: the SIGINT was sent already (interrupt_all); only wait and escalate.
        """
        pgid = proc.popen.pid
        for sig, wait in ((signal.SIGINT, timeout), (signal.SIGTERM, 10.0),
                          (signal.SIGKILL, 10.0)):
            if proc.popen.poll() is not None:
                break
            try:
                if not (signalled and sig == signal.SIGINT):
                    os.killpg(pgid, sig)
            except ProcessLookupError:
                break
            try:
                proc.popen.wait(timeout=wait)
            except subprocess.TimeoutExpired:
                continue
        # children of the group that outlived their parent
        try:
            os.killpg(pgid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass
        proc.popen.wait(timeout=10)
        proc._reader.join(timeout=2.0)
        return proc.popen.returncode

    def interrupt_all(self, procs: dict) -> dict:
        """Ctrl-C to several process groups at once, as in one terminal; return their codes."""
        for proc in procs.values():
            if proc.popen.poll() is None:
                try:
                    os.killpg(proc.popen.pid, signal.SIGINT)
                except ProcessLookupError:
                    pass
        return {key: self.interrupt(proc, signalled=True) for key, proc in procs.items()}

    def _node_list(self, *options: str) -> list[str]:
        result = self.run('ros2', 'node', 'list', *options, timeout=60)
        return [line.strip() for line in result.stdout.splitlines() if line.startswith('/')]

    def nodes(self, spin_time: float = 3.0) -> list[str]:
        """Return the node names in the graph (no daemon)."""
        return self._node_list('--no-daemon', '--spin-time', str(spin_time))

    def daemon_nodes(self, *options: str) -> list[str]:
        """Return the node names the ros2 daemon (a peer that stays) knows; starts it."""
        return self._node_list(*options)

    def wait_nodes(self, names, timeout: float = 90.0) -> list[str]:
        """Poll the graph until every node in names is there; return the last list seen."""
        deadline = time.monotonic() + timeout
        seen: list[str] = []
        while time.monotonic() < deadline:
            seen = self.nodes()
            if set(names) <= set(seen):
                return seen
        raise AssertionError(f'nodes {sorted(set(names) - set(seen))} never appeared; '
                             f'seen: {seen}')

    def close(self) -> None:
        """Stop every process still running, the daemon if one started, free the domain."""
        for proc in reversed(self.processes):
            if proc.popen.poll() is None:
                self.interrupt(proc, timeout=15.0)
        try:
            self.run('ros2', 'daemon', 'stop', timeout=30)
        except (subprocess.TimeoutExpired, OSError):
            pass
        os.close(self._lock_fd)
        shutil.rmtree(self.home, ignore_errors=True)
