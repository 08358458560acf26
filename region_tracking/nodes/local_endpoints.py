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
A robot process whose DDS readers and writers do not match each other (Fast DDS property).

The nodes of a `robot` process hand their shared topics to each other in-process
(nodes/in_process.py). Through DDS each such message still came back to the process's
own readers, to be dropped there: odometry/filtered three times at 20 Hz, team/pose,
team/targets and goal_pose once, about 70 of the 180 messages a robot takes each second.
Fast DDS's participant property ``fastdds.ignore_local_endpoints`` keeps a participant's
writers from matching its own readers; the graph (``ros2 topic info``, ``count_publishers``)
and every other process are unchanged. rmw_fastrtps reads it from the default participant
profile of ``FASTRTPS_DEFAULT_PROFILES_FILE`` when the process's participant is made, with
its first node.

So a topic one node of the process publishes and another subscribes must then go through
in_process, and :func:`choose` turns the property on only where that is known: Fast DDS is
the RMW, no XML profile file of the user's is set (theirs rules), the RMP driver does not
run in this process (its cmd_vel and odom are plain DDS topics), and no remap other than the
namespace, node name or map input could join two endpoints of the process.
:func:`unshared_local_pairs` finds any pair that would then never be delivered.
:data:`OFF_ENV` ``=1`` keeps the default matching (for before/after measurements).
"""

from __future__ import annotations

import os
import tempfile
from typing import Iterable, Optional, Sequence

from rclpy.node import Node
from region_tracking.nodes import in_process

#: Environment variable: 1 keeps Fast DDS's default (a process's endpoints match).
OFF_ENV = 'REGION_TRACKING_MATCH_LOCAL_ENDPOINTS'
#: The environment variable rmw_fastrtps (Fast DDS 2.14) reads XML profiles from.
PROFILES_ENV = 'FASTRTPS_DEFAULT_PROFILES_FILE'
#: Fast DDS 3's name for it: set by the user, it is theirs too.
PROFILES_ENV_3 = 'FASTDDS_DEFAULT_PROFILES_FILE'
#: Remap sources that cannot join two endpoints of a robot process (it publishes no map).
SAFE_REMAPS = ('__ns', '__node', '__name', 'map', '/map')

PROFILE_XML = """<?xml version="1.0" encoding="UTF-8" ?>
<!-- region_tracking robot process: its own DDS readers and writers do not match. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="region_tracking_robot" is_default_profile="true">
      <rtps>
        <propertiesPolicy>
          <properties>
            <property>
              <name>fastdds.ignore_local_endpoints</name>
              <value>true</value>
            </property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>
  </profiles>
</dds>
"""


def reason_to_match(ros_args: Sequence[str],
                    environ: Optional[dict] = None) -> Optional[str]:
    """
    Return why this robot process must keep local matching, or None when it need not.

    ros_args: the process's --ros-args tokens. The driver runs here only with
    ``driver_process`` false, so any mention of that parameter (on the command line or in a
    parameters file) counts as "it may".
    """
    env = os.environ if environ is None else environ
    if env.get(OFF_ENV, '').strip() == '1':
        return f'{OFF_ENV}=1'
    rmw = env.get('RMW_IMPLEMENTATION', '').strip()
    if rmw and rmw != 'rmw_fastrtps_cpp':
        return f'RMW_IMPLEMENTATION={rmw}'
    for name in (PROFILES_ENV, PROFILES_ENV_3):
        if env.get(name, '').strip():
            return f'{name} is set'
    if _mentions(ros_args, 'driver_process'):
        return 'the RMP driver may run in this process (driver_process)'
    for source in _remap_sources(ros_args):
        if source not in SAFE_REMAPS:
            return f'remap of {source}'
    return None


def _mentions(ros_args: Sequence[str], name: str) -> bool:
    tokens = list(ros_args)
    if any(name in token for token in tokens):
        return True
    for i, token in enumerate(tokens[:-1]):
        if token == '--params-file':
            try:
                with open(tokens[i + 1], encoding='utf-8') as params:
                    if name in params.read():
                        return True
            except OSError:
                return True     # unreadable here: rclpy will say so; assume the worst
    return False


def _remap_sources(ros_args: Sequence[str]) -> Iterable[str]:
    tokens = list(ros_args)
    for i, token in enumerate(tokens[:-1]):
        if token in ('-r', '--remap') and ':=' in tokens[i + 1]:
            rule = tokens[i + 1]
            yield rule.split(':=', 1)[0].split(':', 1)[-1]   # "node:from:=to" -> from


def enable(xml: str = PROFILE_XML, name: str = 'ignore-local-endpoints') -> str:
    """Point rmw_fastrtps at the profile (before the first node); return the file's path."""
    path = os.path.join(tempfile.gettempdir(), f'region_tracking-{os.getuid()}-{name}.xml')
    try:
        with open(path, encoding='utf-8') as existing:
            current = existing.read()
    except OSError:
        current = None
    if current != xml:
        partial = f'{path}.{os.getpid()}'
        with open(partial, 'w', encoding='utf-8') as out:
            out.write(xml)
        os.replace(partial, path)
    os.environ[PROFILES_ENV] = path
    return path


def settle(path: Optional[str]) -> None:
    """Once the participant exists: child processes must not inherit the profile."""
    if path is not None and os.environ.get(PROFILES_ENV) == path:
        del os.environ[PROFILES_ENV]


def unshared_local_pairs(nodes: Sequence[Node]) -> list[str]:
    """Return 'topic (type)' of each subscription here that a publisher here feeds by DDS."""
    published = {(pub.topic_name, pub.msg_type) for node in nodes for pub in node.publishers}
    pairs = []
    for node in nodes:
        for sub in node.subscriptions:
            key = (sub.topic_name, sub.msg_type)
            if key in published and not in_process.is_shared(sub):
                pairs.append(f'{sub.topic_name} ({getattr(sub.msg_type, "__name__", "?")}) of '
                             f'{node.get_name()}')
    return pairs
