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

"""Shared pytest fixtures."""

import fcntl
import json
import os
import pathlib
import resource
import shutil
import sys
import time

import pytest

sys.path.insert(0, os.path.dirname(__file__))

import rmw_kits  # noqa: E402
from ros_harness import RosEnv  # noqa: E402


def pytest_configure(config):
    config.addinivalue_line(
        'markers', 'both_rmws: run on Fast DDS and on Cyclone DDS (the rmw fixture, '
        'test/rmw_kits.py)')


def pytest_generate_tests(metafunc):
    """Run a test marked both_rmws once per open Tier-1 RMW of Jazzy."""
    if 'rmw' in metafunc.fixturenames and metafunc.definition.get_closest_marker('both_rmws'):
        metafunc.parametrize('rmw', rmw_kits.RMWS, ids=['fastdds', 'cyclonedds'],
                             scope='session')


def pytest_collection_modifyitems(config, items):
    """
    Run the slow tests first: those that start ROS processes, the ros2 CLI ones after them.

    Spread over pytest-xdist workers, the quick plain tests then fill the gaps at the end
    instead of a long DDS test starting last; the ros2 CLI kit (built in the background by
    scripts/test.sh) has the longest to get ready. The order within each kind is kept.
    """
    def kind(item) -> int:
        if item.get_closest_marker('ros') is None:
            return 2
        return 1 if 'ros2' in item.fixturenames else 0
    items.sort(key=kind)


def _unavailable(reason: str):
    """Skip for a reason this machine has; in CI (CI set) that is a failure instead."""
    if os.environ.get('CI'):
        pytest.fail(f'CI must run this test: {reason}')
    pytest.skip(reason)


@pytest.fixture(scope='session')
def rmw():
    """Return the RMW of a test's processes: Fast DDS unless the test is marked both_rmws."""
    return rmw_kits.FASTDDS


@pytest.fixture
def ros_env(rmw):
    """Yield an isolated :class:`RosEnv` on rmw; every process it started is stopped after."""
    try:
        env = RosEnv(rmw)
    except rmw_kits.Unavailable as reason:
        _unavailable(str(reason))
    try:
        yield env
    finally:
        env.close()


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    """On a failed test that used ros_env, add the domain's and the machine's state."""
    outcome = yield
    report = outcome.get_result()
    env = getattr(item, 'funcargs', {}).get('ros_env')
    if report.when == 'call' and report.failed and isinstance(env, RosEnv):
        report.sections.append(('DDS state at the failure', env.state()))


#: RT_TEST_CPU=<file>: each test's CPU seconds (this process and the children it waited for,
#: setup to teardown) appended to <file> as JSON lines with the end time and the worker: where
#: the suite's time goes.
CPU_LOG = os.environ.get('RT_TEST_CPU', '')


def _cpu_seconds() -> float:
    usages = (resource.getrusage(resource.RUSAGE_SELF),
              resource.getrusage(resource.RUSAGE_CHILDREN))
    return sum(u.ru_utime + u.ru_stime for u in usages)


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_protocol(item, nextitem):
    """With RT_TEST_CPU set, log the CPU seconds and wall seconds of each test."""
    if not CPU_LOG:
        yield
        return
    cpu, wall = _cpu_seconds(), time.monotonic()
    yield
    line = json.dumps({'test': item.nodeid, 'cpu_s': round(_cpu_seconds() - cpu, 2),
                       'wall_s': round(time.monotonic() - wall, 2), 'end': round(time.time(), 1),
                       'worker': os.environ.get('PYTEST_XDIST_WORKER', '')})
    with open(CPU_LOG, 'a') as log:
        log.write(line + '\n')


def shared_tmp(tmp_path_factory) -> pathlib.Path:
    """Return a temporary directory that every pytest-xdist worker of this run shares."""
    base = tmp_path_factory.getbasetemp()
    return base.parent if os.environ.get('PYTEST_XDIST_WORKER') else base


@pytest.fixture(scope='session')
def colcon_install(tmp_path_factory):
    """Build the package with colcon once per test run (the workers share the build)."""
    from ros2_cli import colcon_build
    shared = shared_tmp(tmp_path_factory)
    workspace, done = shared / 'colcon_ws', shared / 'colcon_ws.done'
    with open(shared / 'colcon_ws.lock', 'w') as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not done.exists():
            if workspace.exists():
                shutil.rmtree(workspace)     # a build that failed half-way
            workspace.mkdir()
            colcon_build(str(workspace))
            done.touch()
    return workspace / 'install' / 'region_tracking'


@pytest.fixture(scope='session')
def ros2(colcon_install, rmw):
    """
    Yield a :class:`ros2_cli.Ros2`: the colcon-built package on a real `ros2` CLI.

    A full ROS install is used when there is one, else the ros2-cli kit beside the project;
    the test is skipped (with the reason) only when neither exists.
    """
    from ros2_cli import Ros2, ros2_base_env, Unavailable
    try:
        base, origin = ros2_base_env()
        base = rmw_kits.rmw_environment(rmw, base)
    except (Unavailable, rmw_kits.Unavailable) as reason:
        _unavailable(str(reason))
    session = Ros2(base, str(colcon_install.parent), origin)
    try:
        yield session
    finally:
        session.close()
