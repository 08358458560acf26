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
The two open Tier-1 RMWs of Jazzy for the tests: Fast DDS (the wheels') and Cyclone DDS.

Cyclone DDS comes from the rmw-cyclonedds kit beside the project (``../shared/rmw-cyclonedds``,
or ``$REGION_TRACKING_RMW_CYCLONEDDS_KIT``), built onto the venv once (cached by the kit):
its env.sh, sourced, makes the venv's Python processes run on Cyclone when
``RMW_IMPLEMENTATION=rmw_cyclonedds_cpp``. :func:`rmw_environment` is the environment of a
test's processes for one RMW.
"""

from __future__ import annotations

import functools
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FASTDDS, CYCLONEDDS = 'rmw_fastrtps_cpp', 'rmw_cyclonedds_cpp'
RMWS = (FASTDDS, CYCLONEDDS)
KIT = os.environ.get('REGION_TRACKING_RMW_CYCLONEDDS_KIT',
                     os.path.join(os.path.dirname(ROOT), 'shared', 'rmw-cyclonedds'))
#: build.sh messages that mean "this machine lacks a tool", not "the kit is broken".
MISSING_TOOL = re.compile(r'not found|too old|no C\+* compiler|install|lacks')


class Unavailable(RuntimeError):
    """This RMW cannot be had on this machine (the reason is the message)."""


def source(scripts: list[str], base: dict) -> dict:
    """Return the environment after sourcing scripts (bash) on top of base."""
    command = ' && '.join(f'source "${i + 1}" >/dev/null' for i in range(len(scripts)))
    result = subprocess.run(['bash', '-c', command + ' && env -0', '_'] + scripts, env=base,
                            capture_output=True, timeout=120)
    if result.returncode != 0:
        raise AssertionError(f'sourcing {scripts} failed: {result.stderr.decode()[-2000:]}')
    pairs = (item.split('=', 1) for item in result.stdout.decode().split('\0') if '=' in item)
    return dict(pairs)


@functools.lru_cache(maxsize=1)
def cyclonedds_env_sh() -> str:
    """Build (or reuse) rmw_cyclonedds_cpp onto this venv; return the env.sh to source."""
    build = os.path.join(KIT, 'build.sh')
    if not os.path.isfile(build):
        raise Unavailable(f'no rmw-cyclonedds kit at {KIT}')
    result = subprocess.run(['bash', build, sys.executable], capture_output=True, text=True,
                            timeout=900)
    if result.returncode != 0:
        last = (result.stderr.strip().splitlines() or ['?'])[-1]
        if MISSING_TOOL.search(last):
            raise Unavailable(f'rmw_cyclonedds_cpp cannot be built here: {last}')
        raise AssertionError(f'{build} failed:\n{result.stderr[-3000:]}')
    return result.stdout.strip().splitlines()[-1]


def rmw_environment(rmw: str, base: dict, scripts: tuple[str, ...] = ()) -> dict:
    """Return base with scripts sourced and the processes set to run on rmw."""
    if rmw == CYCLONEDDS:
        scripts = tuple(scripts) + (cyclonedds_env_sh(),)
    env = source(list(scripts), base) if scripts else dict(base)
    env['RMW_IMPLEMENTATION'] = rmw
    return env
